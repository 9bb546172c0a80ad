//! One link's `<inertial>`, validated and turned into mass properties in the link frame
//! (spec S-4: the masses and inertias aggregated into `m_C`, `I_C`, `m_w`, `I_w`, `I_m`).

use nalgebra::Matrix3;

use super::UrdfError;
use super::spatial::{MassProps, pose_from_xyz_rpy};
use super::warning::UrdfWarning;

/// What a link contributes to the mass of the body it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LinkMass {
    /// No `<inertial>` element: a massless frame (e.g. `base_footprint`, a sensor frame).
    Absent,
    /// An `<inertial>` with mass 0 and a zero tensor: also a massless frame; reported in the
    /// diagnostics. (Mass 0 with a nonzero tensor is a [`LinkMass::Body`] of mass 0.)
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
/// `inertial_line` is the line of the `<inertial>` element, `None` when the XML holds none
/// (urdf-rs's model fills a missing one with zeros). Rules: mass, inertial origin and tensor
/// finite and within [`super::MAX_MAGNITUDE`]; a negative mass is an error. Everything else is
/// used as given, as Pinocchio uses it: mass 0 with a zero tensor is a massless frame; a tensor
/// that is not positive definite (zero, a small negative eigenvalue) or breaks the triangle
/// inequality of principal moments (`I₁ ≤ I₂ + I₃`, true of every real body) gets ONE warning
/// naming the link, the smallest eigenvalue and the inequality broken. Whether the tree's
/// `M(q)` stays positive definite is checked where `M` is evaluated
/// ([`crate::multibody::MultibodyModel::check_mass_matrix`]).
pub(crate) fn link_mass(
    link: &urdf_rs::Link,
    inertial_line: Option<usize>,
    source: &str,
    warnings: &mut Vec<UrdfWarning>,
) -> Result<LinkMass, UrdfError> {
    let Some(line) = inertial_line else {
        return Ok(LinkMass::Absent);
    };
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    finite(&link.name, "mass", &[mass])?;
    if mass < 0.0 {
        return Err(UrdfError::NonPositiveMass {
            link: link.name.clone(),
            mass,
        });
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
    if mass == 0.0 && tensor == Matrix3::zeros() {
        return Ok(LinkMass::ZeroMass);
    }
    if let Some(problem) = inertia_problem(&tensor) {
        let what = if mass == 0.0 {
            format!("mass 0 with a nonzero inertia tensor; {problem}")
        } else {
            problem
        };
        warnings.push(UrdfWarning::new(
            source,
            line,
            "inertia tensor not physical",
            format!("link '{}': {what}; used as given", link.name),
        ));
    } else if mass == 0.0 {
        warnings.push(UrdfWarning::new(
            source,
            line,
            "mass 0 with a nonzero inertia tensor",
            format!(
                "link '{}': mass 0 with a nonzero inertia tensor; used as given (rotational \
                 inertia only)",
                link.name
            ),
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

/// What is wrong with an inertia tensor, if anything: not positive definite (smallest
/// eigenvalue), and/or principal moments breaking the triangle inequality (which one).
pub(crate) fn inertia_problem(tensor: &Matrix3<f64>) -> Option<String> {
    let mut eigen: Vec<f64> = tensor.symmetric_eigenvalues().iter().copied().collect();
    eigen.sort_by(f64::total_cmp);
    let (a, b, c) = (eigen[0], eigen[1], eigen[2]);
    let mut parts = Vec::new();
    // Eigenvalues are finite here (the tensor is checked finite first).
    if a <= 0.0 {
        parts.push(format!(
            "inertia tensor is not positive definite (smallest eigenvalue {a:.3e} kg m²)"
        ));
    }
    // Principal moments sorted: only the largest can exceed the sum of the other two.
    let slack = 1e-9 * (a.abs() + b.abs() + c.abs());
    if c > a + b + slack {
        parts.push(format!(
            "principal moments {a:.3e}, {b:.3e}, {c:.3e} kg m² break the triangle \
             inequality I3 <= I1 + I2 ({c:.3e} > {:.3e})",
            a + b
        ));
    }
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// [`link_mass`] of every link of `robot`, in file order (`facts`: which links wrote an
/// `<inertial>`, and where).
pub(crate) fn link_masses(
    robot: &urdf_rs::Robot,
    facts: &super::reader::XmlFacts,
    source: &str,
    warnings: &mut Vec<UrdfWarning>,
) -> Result<Vec<LinkMass>, UrdfError> {
    robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let line = facts
                .links_with_inertial
                .contains(&l.name)
                .then(|| facts.inertial_line.get(i).copied().unwrap_or(0));
            link_mass(l, line, source, warnings)
        })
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
        let at = Some(3);
        assert_eq!(
            link_mass(&link(0.0, [0.0; 3], 0.0), None, "f", &mut w),
            Ok(LinkMass::Absent)
        );
        assert_eq!(
            link_mass(&link(0.0, [0.0; 3], 0.0), at, "f", &mut w),
            Ok(LinkMass::ZeroMass)
        );
        assert!(matches!(
            link_mass(&link(-1.0, [1.0; 3], 0.0), at, "f", &mut w),
            Err(UrdfError::NonPositiveMass { mass: -1.0, .. })
        ));
        assert!(w.is_empty());
        // [[1, 2], [2, 1]] block: eigenvalues 3, −1 (and 1) → used as given, one warning with
        // the smallest eigenvalue; 3 > −1 + 1 also breaks the triangle inequality.
        let Ok(LinkMass::Body(p)) = link_mass(&link(1.0, [1.0; 3], 2.0), at, "f", &mut w) else {
            panic!("used as given");
        };
        assert_eq!(p.inertia[(0, 1)], 2.0);
        assert_eq!(w.len(), 1);
        let text = w[0].to_string();
        assert!(
            text.starts_with(
                "f:3: link 'l': inertia tensor is not positive definite \
                                  (smallest eigenvalue -1.000e0 kg m²)"
            ),
            "{text}"
        );
        assert!(text.contains("I3 <= I1 + I2"), "{text}");
        // diag(1, 1, 3): positive definite, but 3 > 1 + 1.
        w.clear();
        assert!(matches!(
            link_mass(&link(1.0, [1.0, 1.0, 3.0], 0.0), at, "f", &mut w),
            Ok(LinkMass::Body(_))
        ));
        assert_eq!(w.len(), 1);
        assert!(!w[0].message.contains("positive definite"), "{}", w[0]);
        // Mass 0 with a tensor: kept, with a warning; a point mass (zero tensor) is warned about.
        w.clear();
        assert!(matches!(
            link_mass(&link(0.0, [1.0; 3], 0.0), at, "f", &mut w),
            Ok(LinkMass::Body(p)) if p.mass == 0.0 && p.inertia[(2, 2)] == 1.0
        ));
        assert!(matches!(
            link_mass(&link(2.0, [0.0; 3], 0.0), at, "f", &mut w),
            Ok(LinkMass::Body(p)) if p.mass == 2.0
        ));
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[1].message.contains("smallest eigenvalue 0.000e0"),
            "{}",
            w[1]
        );
    }
}
