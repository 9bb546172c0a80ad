//! URDF text → [`MultibodyModel`]: validate (sharing the URDF module's tree and inertial
//! checks), merge fixed joints, number the coordinates, resolve mimic and locked joints.

use std::collections::HashMap;

use nalgebra::{Isometry3, Vector3};
use urdf_rs::JointType;

use super::model::{Body, JointCoord, JointKind, Link, MultibodyModel};
use super::{MAX_BODIES, MultibodyError, MultibodyOptions, RootJoint};
use crate::urdf::inertial::{LinkMass, link_masses};
use crate::urdf::spatial::{MassProps, Pose, rotation_matrix};
use crate::urdf::tree::{Tree, joint_kind, joint_pose};
use crate::urdf::xml_scan;
use crate::urdf::{UrdfError, check_magnitude};

/// A body before its mass is known.
fn body(
    parent: Option<usize>,
    placement: Pose,
    kind: JointKind,
    coord: JointCoord,
    name: &str,
) -> Body {
    Body {
        parent,
        placement,
        placement_rot: rotation_matrix(&placement),
        kind,
        coord,
        joint_name: name.to_owned(),
        mass: 0.0,
        com: Vector3::zeros(),
        inertia: nalgebra::Matrix3::zeros(),
    }
}

/// The unit axis of a movable joint, checked as the WMR loader checks wheel axes.
fn unit_axis(joint: &urdf_rs::Joint, has_axis: bool) -> Result<Vector3<f64>, MultibodyError> {
    if !has_axis {
        return Err(MultibodyError::MissingAxis {
            joint: joint.name.clone(),
        });
    }
    let a = Vector3::from(joint.axis.xyz.0);
    if !a.iter().all(|x| x.is_finite()) {
        return Err(MultibodyError::DegenerateAxis {
            joint: joint.name.clone(),
        });
    }
    // A huge component would overflow the norm and normalise to the zero vector.
    check_magnitude(&joint.name, "axis xyz", a.as_slice())?;
    a.try_normalize(1e-12)
        .ok_or_else(|| MultibodyError::DegenerateAxis {
            joint: joint.name.clone(),
        })
}

/// See [`MultibodyModel::from_urdf_str`]; `source_name` (the path, or `URDF text`) names the
/// input in the xacro error.
pub(crate) fn build(
    xml: &str,
    opts: &MultibodyOptions,
    source_name: &str,
) -> Result<MultibodyModel, MultibodyError> {
    xml_scan::reject_xacro(xml, source_name)?;
    let robot = urdf_rs::read_from_string(xml).map_err(|e| UrdfError::Parse {
        message: e.to_string(),
    })?;
    let facts = xml_scan::scan(xml)?;
    let tree = Tree::build(&robot, opts.base_link.as_deref())?;
    let joints = &robot.joints;
    for j in joints {
        if matches!(
            j.joint_type,
            JointType::Floating | JointType::Planar | JointType::Spherical
        ) {
            return Err(MultibodyError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: joint_kind(&j.joint_type),
            });
        }
    }
    let base = tree.base;
    if let Some(j) = tree.parent_joint(base) {
        return Err(MultibodyError::BaseNotRoot {
            link: robot.links[base].name.clone(),
            joint: joints[j].name.clone(),
        });
    }
    let outside: Vec<String> = (0..robot.links.len())
        .filter(|&l| tree.pose(l).is_none())
        .map(|l| robot.links[l].name.clone())
        .collect();
    if !outside.is_empty() {
        return Err(MultibodyError::Disconnected { links: outside });
    }
    let mut warnings = Vec::new();
    let masses = link_masses(&robot, &facts, &mut warnings)?;

    // Locked joints: must exist and be movable.
    let mut locked: HashMap<usize, f64> = HashMap::new();
    for (name, value) in &opts.locked_joints {
        let j = tree
            .joint_index(name)
            .ok_or_else(|| MultibodyError::UnknownLockedJoint {
                joint: name.clone(),
            })?;
        if joints[j].joint_type == JointType::Fixed {
            return Err(MultibodyError::LockedJointNotMovable {
                joint: name.clone(),
            });
        }
        if !value.is_finite() {
            return Err(MultibodyError::NonFiniteLockedValue {
                joint: name.clone(),
            });
        }
        locked.insert(j, *value);
    }
    // Mimic leaders: must exist, be movable and not mimic themselves.
    let mut mimic: HashMap<usize, (usize, f64, f64)> = HashMap::new();
    for (j, joint) in joints.iter().enumerate() {
        let Some(m) = &joint.mimic else { continue };
        if joint.joint_type == JointType::Fixed {
            continue;
        }
        let leader =
            tree.joint_index(&m.joint)
                .ok_or_else(|| MultibodyError::MimicLeaderNotFound {
                    joint: joint.name.clone(),
                    leader: m.joint.clone(),
                })?;
        let lj = &joints[leader];
        if lj.mimic.is_some() || lj.joint_type == JointType::Fixed || leader == j {
            return Err(MultibodyError::InvalidMimicLeader {
                joint: joint.name.clone(),
                leader: m.joint.clone(),
            });
        }
        let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
        if !(multiplier.is_finite() && offset.is_finite()) {
            return Err(MultibodyError::NonFiniteMimic {
                joint: joint.name.clone(),
            });
        }
        check_magnitude(
            &joint.name,
            "mimic multiplier and offset",
            &[multiplier, offset],
        )?;
        mimic.insert(j, (leader, multiplier, offset));
    }

    // Root bodies.
    let mut bodies = Vec::new();
    let mut coordinates = Vec::new();
    let root_offset = match &opts.root {
        RootJoint::Fixed => {
            let name = &robot.links[base].name;
            bodies.push(body(
                None,
                Isometry3::identity(),
                JointKind::Rigid,
                JointCoord::None,
                name,
            ));
            Isometry3::identity()
        }
        RootJoint::Planar { offset } => {
            let parts = [
                ("root_x", JointKind::Prismatic(Vector3::x())),
                ("root_y", JointKind::Prismatic(Vector3::y())),
                ("root_yaw", JointKind::Revolute(Vector3::z())),
            ];
            for (k, (name, kind)) in parts.into_iter().enumerate() {
                let parent = k.checked_sub(1);
                bodies.push(body(
                    parent,
                    Isometry3::identity(),
                    kind,
                    JointCoord::Free(k),
                    name,
                ));
                coordinates.push(name.to_owned());
            }
            *offset
        }
    };
    let root_body = bodies.len() - 1;

    // Depth-first from the base, children in file order: fixed joints merge the child link
    // into the parent's body, movable ones start a body.
    let n_links = robot.links.len();
    let mut link_body = vec![root_body; n_links];
    let mut link_pose = vec![Isometry3::identity(); n_links];
    link_pose[base] = root_offset;
    let mut joint_body: HashMap<usize, usize> = HashMap::new();
    let mut stack: Vec<usize> = tree.child_joints(base).iter().rev().copied().collect();
    while let Some(j) = stack.pop() {
        let joint = &joints[j];
        let (p, c) = (tree.joint_parent(j), tree.joint_child(j));
        let in_parent_body = link_pose[p] * joint_pose(joint);
        if joint.joint_type == JointType::Fixed {
            link_body[c] = link_body[p];
            link_pose[c] = in_parent_body;
        } else {
            let axis = unit_axis(joint, facts.joints_with_axis.contains(&joint.name))?;
            let kind = match joint.joint_type {
                JointType::Prismatic => JointKind::Prismatic(axis),
                _ => JointKind::Revolute(axis),
            };
            let coord = if let Some(&v) = locked.get(&j) {
                JointCoord::Locked(v)
            } else if mimic.contains_key(&j) {
                JointCoord::None // resolved below, once every leader has its coordinate
            } else {
                coordinates.push(joint.name.clone());
                JointCoord::Free(coordinates.len() - 1)
            };
            joint_body.insert(j, bodies.len());
            bodies.push(body(
                Some(link_body[p]),
                in_parent_body,
                kind,
                coord,
                &joint.name,
            ));
            link_body[c] = bodies.len() - 1;
        }
        stack.extend(tree.child_joints(c).iter().rev());
    }
    if bodies.len() > MAX_BODIES {
        return Err(MultibodyError::TooManyBodies {
            count: bodies.len(),
            max: MAX_BODIES,
        });
    }
    for (&j, &(leader, multiplier, offset)) in &mimic {
        let Some(&b) = joint_body.get(&j) else {
            continue;
        };
        if bodies[b].coord != JointCoord::None {
            continue; // locked
        }
        bodies[b].coord = match joint_body.get(&leader).map(|&lb| bodies[lb].coord) {
            Some(JointCoord::Free(k)) => JointCoord::Free(k).mimic(multiplier, offset),
            Some(JointCoord::Locked(v)) => JointCoord::Locked(multiplier * v + offset),
            _ => {
                return Err(MultibodyError::InvalidMimicLeader {
                    joint: joints[j].name.clone(),
                    leader: joints[leader].name.clone(),
                });
            }
        };
    }

    // Mass properties per body, in the body frame.
    let mut parts: Vec<Vec<MassProps>> = vec![Vec::new(); bodies.len()];
    for (l, m) in masses.iter().enumerate() {
        if let LinkMass::Body(props) = m {
            parts[link_body[l]].push(props.expressed_in(&link_pose[l]));
        }
    }
    for (b, p) in bodies.iter_mut().zip(&parts) {
        let props = MassProps::combine(p);
        (b.mass, b.com, b.inertia) = (props.mass, props.com, props.inertia);
    }
    let links = robot
        .links
        .iter()
        .enumerate()
        .map(|(l, link)| Link {
            name: link.name.clone(),
            body: link_body[l],
            pose: link_pose[l],
        })
        .collect();
    Ok(MultibodyModel {
        bodies,
        links,
        coordinates,
        root: opts.root.clone(),
        warnings,
    })
}

impl JointCoord {
    /// A follower of this free coordinate.
    fn mimic(self, multiplier: f64, offset: f64) -> Self {
        match self {
            Self::Free(leader) => Self::Mimic {
                leader,
                multiplier,
                offset,
            },
            other => other,
        }
    }
}
