//! One link's `<inertial>`, validated and turned into mass properties in the link frame
//! (spec S-4: the masses and inertias aggregated into `m_C`, `I_C`, `m_w`, `I_w`, `I_m`).

use nalgebra::Matrix3;

use super::UrdfError;
use super::spatial::{MassProps, pose_from_xyz_rpy};

/// What a link contributes to the mass of the body it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LinkMass {
    /// No `<inertial>` element: a massless frame (e.g. `base_footprint`, a sensor frame).
    Absent,
    /// An `<inertial>` with mass exactly 0: also a massless frame, its tensor ignored;
    /// reported in the diagnostics.
    ZeroMass,
    /// A body with positive mass, in the link frame.
    Body(MassProps),
}

impl LinkMass {
    /// The mass, 0 for massless frames.
    pub(crate) fn mass(&self) -> f64 {
        match self {
            Self::Body(p) => p.mass,
            Self::Absent | Self::ZeroMass => 0.0,
        }
    }
}

use super::check_magnitude as finite;

/// The symmetric tensor of a URDF `<inertia>` element.
pub(crate) fn inertia_matrix(i: &urdf_rs::Inertia) -> Matrix3<f64> {
    Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    )
}

/// Validates `link`'s inertial block and returns its mass properties in the link frame.
///
/// `has_inertial` says whether the XML actually holds an `<inertial>` element (urdf-rs fills a
/// missing one with zeros). Rules: mass, inertial origin `xyz` and tensor finite and within
/// [`super::MAX_MAGNITUDE`]; negative mass is an error; mass 0 is a
/// massless frame; positive mass needs a finite origin and a positive-definite tensor. A
/// tensor that breaks the triangle inequality (`I_a ≤ I_b + I_c`, necessary for a real body)
/// is accepted with a warning pushed to `warnings`.
pub(crate) fn link_mass(
    link: &urdf_rs::Link,
    has_inertial: bool,
    warnings: &mut Vec<String>,
) -> Result<LinkMass, UrdfError> {
    if !has_inertial {
        return Ok(LinkMass::Absent);
    }
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    finite(&link.name, "mass", &[mass])?;
    if mass < 0.0 {
        return Err(UrdfError::NonPositiveMass {
            link: link.name.clone(),
            mass,
        });
    }
    if mass == 0.0 {
        return Ok(LinkMass::ZeroMass);
    }
    finite(&link.name, "inertial origin xyz", &inertial.origin.xyz.0)?;
    if !inertial.origin.rpy.0.iter().all(|v| v.is_finite()) {
        return Err(UrdfError::NonFinite {
            owner: link.name.clone(),
            field: "inertial origin rpy",
        });
    }
    let tensor = inertia_matrix(&inertial.inertia);
    finite(&link.name, "inertia", tensor.as_slice())?;
    let eigen = tensor.symmetric_eigenvalues();
    let min_eigenvalue = eigen.min();
    if min_eigenvalue.is_nan() || min_eigenvalue <= 0.0 {
        return Err(UrdfError::InertiaNotPositiveDefinite {
            link: link.name.clone(),
            min_eigenvalue,
        });
    }
    let (a, b, c) = (eigen[0], eigen[1], eigen[2]);
    let slack = 1e-9 * (a + b + c);
    if a > b + c + slack || b > a + c + slack || c > a + b + slack {
        warnings.push(format!(
            "link '{}': principal moments {a:e}, {b:e}, {c:e} break the triangle inequality \
             (no real body has this tensor)",
            link.name
        ));
    }
    let origin = pose_from_xyz_rpy(inertial.origin.xyz.0, inertial.origin.rpy.0);
    let in_inertial_frame = MassProps {
        mass,
        com: nalgebra::Vector3::zeros(),
        inertia: tensor,
    };
    Ok(LinkMass::Body(in_inertial_frame.expressed_in(&origin)))
}

/// [`link_mass`] of every link of `robot`, in file order (`facts`: which links wrote an
/// `<inertial>`).
pub(crate) fn link_masses(
    robot: &urdf_rs::Robot,
    facts: &super::xml_scan::XmlFacts,
    warnings: &mut Vec<String>,
) -> Result<Vec<LinkMass>, UrdfError> {
    robot
        .links
        .iter()
        .map(|l| link_mass(l, facts.links_with_inertial.contains(&l.name), warnings))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(mass: f64, diag: [f64; 3], ixy: f64) -> urdf_rs::Link {
        urdf_rs::Link {
            name: "l".into(),
            inertial: urdf_rs::Inertial {
                origin: urdf_rs::Pose::default(),
                mass: urdf_rs::Mass { value: mass },
                inertia: urdf_rs::Inertia {
                    ixx: diag[0],
                    ixy,
                    ixz: 0.0,
                    iyy: diag[1],
                    iyz: 0.0,
                    izz: diag[2],
                },
            },
            visual: vec![],
            collision: vec![],
        }
    }

    #[test]
    fn rules_for_mass_and_tensor() {
        let mut w = Vec::new();
        assert_eq!(
            link_mass(&link(0.0, [0.0; 3], 0.0), false, &mut w),
            Ok(LinkMass::Absent)
        );
        assert_eq!(
            link_mass(&link(0.0, [1.0; 3], 0.0), true, &mut w),
            Ok(LinkMass::ZeroMass)
        );
        assert!(matches!(
            link_mass(&link(-1.0, [1.0; 3], 0.0), true, &mut w),
            Err(UrdfError::NonPositiveMass { mass: -1.0, .. })
        ));
        // [[1, 2], [2, 1]] block: eigenvalues 3 and −1 → not positive definite.
        assert!(matches!(
            link_mass(&link(1.0, [1.0; 3], 2.0), true, &mut w),
            Err(UrdfError::InertiaNotPositiveDefinite { .. })
        ));
        assert!(w.is_empty());
        // diag(1, 1, 3): positive definite, but 3 > 1 + 1.
        assert!(matches!(
            link_mass(&link(1.0, [1.0, 1.0, 3.0], 0.0), true, &mut w),
            Ok(LinkMass::Body(_))
        ));
        assert_eq!(w.len(), 1);
    }
}
