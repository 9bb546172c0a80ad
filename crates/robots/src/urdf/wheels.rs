//! The two drive wheels: which joints they are, and each wheel's radius, spin axis, mass and
//! inertias (spec S-4: `r`, `m_w`, `I_w` about the wheel axis, `I_m` about a diameter).

use nalgebra::Vector3;
use urdf_rs::{Geometry, JointType};

use super::UrdfError;
use super::body::{Body, aggregate};
use super::document::UrdfDocument;
use super::inertial::LinkMass;
use super::options::UrdfOptions;
use super::reader::XmlFacts;
use super::spatial::rpy_matrix;
use super::tree::{Tree, joint_kind};
use super::warning::UrdfWarning;

/// The radii of a link's `<collision>` cylinders, with each cylinder's axis (its local `z`)
/// in the link frame.
fn collision_cylinders(link: &urdf_rs::Link) -> Vec<(f64, Vector3<f64>)> {
    link.collision
        .iter()
        .filter_map(|c| match c.geometry {
            Geometry::Cylinder { radius, .. } => {
                Some((radius, rpy_matrix(c.origin.rpy.0) * Vector3::z()))
            }
            _ => None,
        })
        .collect()
}

/// Checks a wheel joint named in the options: it exists, is continuous, hangs from the chassis.
fn named_joint(tree: &Tree<'_>, name: &str, in_chassis: &[bool]) -> Result<usize, UrdfError> {
    let j = tree
        .joint_index(name)
        .ok_or_else(|| UrdfError::WheelJointNotFound {
            name: name.to_owned(),
        })?;
    let joint = &tree.robot.joints[j];
    if joint.joint_type != JointType::Continuous {
        let kind = joint_kind(&joint.joint_type).to_owned();
        return Err(UrdfError::WheelJointNotContinuous {
            joint: name.to_owned(),
            kind,
        });
    }
    if !in_chassis[tree.joint_parent(j)] {
        let parent = joint.parent.link.clone();
        return Err(UrdfError::WheelNotOnChassis {
            joint: name.to_owned(),
            parent,
        });
    }
    Ok(j)
}

/// The two wheel joints, plus which of them (if any) the options named right and left.
///
/// Auto-detected candidates: continuous joints whose parent is in the chassis and whose child
/// link has a collision cylinder. With one joint named, the other is the only other candidate.
pub(crate) fn select(
    tree: &Tree<'_>,
    in_chassis: &[bool],
    opts: &UrdfOptions,
) -> Result<([usize; 2], [Option<usize>; 2]), UrdfError> {
    let right = opts
        .right_wheel_joint
        .as_deref()
        .map(|n| named_joint(tree, n, in_chassis));
    let left = opts
        .left_wheel_joint
        .as_deref()
        .map(|n| named_joint(tree, n, in_chassis));
    let named = [right.transpose()?, left.transpose()?];
    if let [Some(r), Some(l)] = named {
        if r == l {
            return Err(UrdfError::SameWheelJoint {
                joint: tree.robot.joints[r].name.clone(),
            });
        }
        return Ok(([r, l], named));
    }
    let candidates: Vec<usize> = (0..tree.robot.joints.len())
        .filter(|&j| {
            tree.robot.joints[j].joint_type == JointType::Continuous
                && in_chassis[tree.joint_parent(j)]
                && !collision_cylinders(&tree.robot.links[tree.joint_child(j)]).is_empty()
        })
        .collect();
    let not_found = || UrdfError::WheelJointsNotFound {
        found: candidates
            .iter()
            .map(|&j| tree.robot.joints[j].name.clone())
            .collect(),
    };
    let pair = match named {
        [Some(given), None] | [None, Some(given)] => {
            let others: Vec<usize> = candidates.iter().copied().filter(|&j| j != given).collect();
            match others.as_slice() {
                [other] => [given, *other],
                _ => return Err(not_found()),
            }
        }
        _ => match candidates.as_slice() {
            [a, b] => [*a, *b],
            _ => return Err(not_found()),
        },
    };
    Ok((pair, named))
}

/// One drive wheel, in the base frame unless said otherwise.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Wheel {
    /// The wheel joint.
    pub(crate) joint: usize,
    /// The wheel (child) link.
    pub(crate) link: usize,
    /// The joint origin (the wheel centre on the axle).
    pub(crate) origin: Vector3<f64>,
    /// Unit spin axis.
    pub(crate) axis: Vector3<f64>,
    /// Collision-cylinder radius `r`.
    pub(crate) radius: f64,
    /// The wheel's links and aggregated mass, in the wheel (child) frame.
    pub(crate) body: Body,
    /// `I_w = aᵀ I a` about the spin axis through the wheel's centre of mass.
    pub(crate) i_w: f64,
    /// `I_m = ẑᵀ I ẑ` about the vertical through the wheel's centre of mass.
    pub(crate) i_m: f64,
    /// Distance of the wheel's centre of mass from the joint origin.
    pub(crate) com_offset: f64,
}

/// Validates wheel joint `j` (axis given and nonzero, collision cylinder) and computes the
/// wheel's properties from the validated link masses `masses`. `tolerance` (rad) bounds the
/// cylinder-vs-axis misalignment that passes without a warning.
pub(crate) fn analyse(
    doc: &UrdfDocument,
    tree: &Tree<'_>,
    j: usize,
    facts: &XmlFacts,
    masses: &[LinkMass],
    tolerance: f64,
    warnings: &mut Vec<UrdfWarning>,
) -> Result<Wheel, UrdfError> {
    let joint = &tree.robot.joints[j];
    let link_index = tree.joint_child(j);
    let link = &tree.robot.links[link_index];
    if !facts.joints_with_axis.contains(&joint.name) {
        return Err(UrdfError::MissingAxis {
            joint: joint.name.clone(),
        });
    }
    let axis_child = Vector3::from(joint.axis.xyz.0);
    super::check_magnitude(&joint.name, "axis xyz", axis_child.as_slice())?;
    let Some(axis_child) = axis_child.try_normalize(0.0) else {
        return Err(UrdfError::DegenerateAxis {
            joint: joint.name.clone(),
        });
    };
    let cylinders = collision_cylinders(link);
    let Some(&(radius, cylinder_axis)) = cylinders.first() else {
        return Err(UrdfError::NoCollisionCylinder {
            link: link.name.clone(),
        });
    };
    super::check_magnitude(&link.name, "cylinder radius", &[radius])?;
    if radius <= 0.0 {
        return Err(UrdfError::NonPositiveRadius {
            link: link.name.clone(),
            radius,
        });
    }
    if cylinders
        .iter()
        .any(|&(other, _)| !same(other, radius, 1e-9))
    {
        let radii = cylinders.iter().map(|c| c.0).collect();
        return Err(UrdfError::AmbiguousCollisionCylinder {
            link: link.name.clone(),
            radii,
        });
    }
    if axis_child.dot(&cylinder_axis).abs() < tolerance.cos() {
        warnings.push(doc.warning(
            doc.link_line(link_index),
            "wheel cylinder off the spin axis",
            format!(
                "wheel link '{}': collision cylinder axis is not along the spin axis of joint \
                 '{}'",
                link.name, joint.name
            ),
        ));
    }
    // Poses in the base's tree exist: the wheel hangs from the chassis.
    let pose = tree
        .pose(link_index)
        .unwrap_or_else(super::spatial::Pose::identity);
    let body = aggregate(tree, tree.fixed_component(link_index), &pose, masses);
    let mass = body.props.mass;
    if mass.is_nan() || mass <= 0.0 {
        return Err(UrdfError::NonPositiveMass {
            link: link.name.clone(),
            mass,
        });
    }
    let vertical = super::spatial::rotation_matrix(&pose).transpose() * Vector3::z();
    let inertia = &body.props.inertia;
    Ok(Wheel {
        joint: j,
        link: link_index,
        origin: pose.translation.vector,
        axis: super::spatial::rotation_matrix(&pose) * axis_child,
        radius,
        i_w: axis_child.dot(&(inertia * axis_child)),
        i_m: vertical.dot(&(inertia * vertical)),
        com_offset: body.props.com.norm(),
        body,
    })
}

/// `a` and `b` equal to a relative tolerance.
pub(crate) fn same(a: f64, b: f64, relative: f64) -> bool {
    (a - b).abs() <= relative * a.abs().max(b.abs())
}
