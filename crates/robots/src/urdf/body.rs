//! A rigid body made of links joined by fixed joints: its aggregated mass, centre of mass and
//! inertia tensor (spec S-4: the chassis gives `m_C`, `P_C`, `I_C`; each wheel `m_w`, `I_w`,
//! `I_m`).

use super::inertial::LinkMass;
use super::spatial::{MassProps, Pose};
use super::tree::Tree;

/// The aggregate of a set of rigidly joined links.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Body {
    /// The links, in tree order from the body's reference link.
    pub(crate) links: Vec<usize>,
    /// Links with an `<inertial>` of mass 0 (massless frames, or rotational inertia only).
    pub(crate) zero_mass: Vec<usize>,
    /// Total mass, centre of mass and inertia about it, in the frame passed to [`aggregate`].
    pub(crate) props: MassProps,
}

/// Aggregates `links` (all in the base's tree) in the frame `frame` (`base ← frame`): each
/// link's validated inertial (`masses`, by link index, in the link frame, already holding its
/// `<inertial><origin>` rotation `R I Rᵀ`) is moved through the composed joint origins, and
/// the parts are summed with the parallel-axis theorem about the common centre of mass.
pub(crate) fn aggregate(
    tree: &Tree<'_>,
    links: Vec<usize>,
    frame: &Pose,
    masses: &[LinkMass],
) -> Body {
    let frame_from_base = frame.inverse();
    let mut parts = Vec::with_capacity(links.len());
    let mut zero_mass = Vec::new();
    for &l in &links {
        match masses[l] {
            LinkMass::Absent => {}
            LinkMass::ZeroMass => zero_mass.push(l),
            LinkMass::Body(props) => {
                if props.mass == 0.0 {
                    zero_mass.push(l);
                }
                // Links of a body are fixed to its reference link, hence in the base's tree.
                let in_base = tree.pose(l).unwrap_or_else(Pose::identity);
                parts.push(props.expressed_in(&(frame_from_base * in_base)));
            }
        }
    }
    let props = MassProps::combine(&parts);
    Body {
        links,
        zero_mass,
        props,
    }
}
