//! URDF text → [`MultibodyModel`]: validate (sharing the URDF module's tree and inertial
//! checks), merge fixed joints, number the coordinates, resolve mimic and locked joints.

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use super::model::{Body, JointCoord, JointKind, Link, MultibodyModel};
use super::{MAX_BODIES, MultibodyError, MultibodyOptions, RootJoint};
use crate::urdf::inertial::LinkMass;
use crate::urdf::spatial::{MassProps, Pose, rotation_matrix};
use crate::urdf::tree::{Tree, joint_kind, joint_pose};
use crate::urdf::{UrdfDocument, UrdfWarning, check_magnitude};

/// A body before its mass is known.
fn body(
    parent: Option<usize>,
    placement: Pose,
    kind: JointKind,
    coord: JointCoord,
    name: &str,
) -> Body {
    let mut b = Body {
        parent,
        placement,
        placement_rot: nalgebra::Matrix3::identity(),
        rot_k: nalgebra::Matrix3::zeros(),
        rot_k2: nalgebra::Matrix3::zeros(),
        shape: super::model::PoseShape::General,
        kind,
        coord,
        joint_name: name.to_owned(),
        mass: 0.0,
        com: Vector3::zeros(),
        inertia: nalgebra::Matrix3::zeros(),
    };
    b.set_placement_rot(rotation_matrix(&placement));
    b
}

/// The unit axis of a movable joint, checked as the WMR loader checks wheel axes. Without an
/// `<axis>` element the URDF default `1 0 0` is used, as urdfdom uses it, with a warning.
fn unit_axis(
    doc: &UrdfDocument,
    j: usize,
    warnings: &mut Vec<UrdfWarning>,
) -> Result<Vector3<f64>, MultibodyError> {
    let joint = &doc.robot.joints[j];
    if !doc.facts.joints_with_axis.contains(&joint.name) {
        warnings.push(doc.warning(
            doc.joint_line(j),
            "movable joint without <axis>",
            format!(
                "joint '{}' has no <axis>; the URDF default 1 0 0 is used",
                joint.name
            ),
        ));
        return Ok(Vector3::x());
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

/// See [`UrdfDocument::multibody`]: the model, and the warnings of building it (not the
/// document's). Read from a file, errors name it and the line of the joint or link at fault.
pub(crate) fn build(
    doc: &UrdfDocument,
    opts: &MultibodyOptions,
) -> Result<(MultibodyModel, Vec<UrdfWarning>), MultibodyError> {
    build_unlocated(doc, opts).map_err(|e| locate(doc, e))
}

/// `e` naming `doc`'s file and the line of the joint or link it names, if read from a file.
fn locate(doc: &UrdfDocument, e: MultibodyError) -> MultibodyError {
    use MultibodyError as E;
    let e = match e {
        E::Urdf(u) => return E::Urdf(doc.locate(u)),
        E::InFile { .. } | E::MassMatrixNotPositiveDefinite { .. } => return e,
        other => other,
    };
    if !doc.is_file() {
        return e;
    }
    let joint = |name: &str| {
        doc.robot
            .joints
            .iter()
            .position(|j| j.name == name)
            .map(|j| doc.joint_line(j))
    };
    let link = |name: &str| {
        doc.robot
            .links
            .iter()
            .position(|l| l.name == name)
            .map(|l| doc.link_line(l))
    };
    let line = match &e {
        E::UnsupportedJoint { joint: j, .. }
        | E::MissingAxis { joint: j }
        | E::DegenerateAxis { joint: j }
        | E::BaseNotRoot { joint: j, .. }
        | E::MimicLeaderNotFound { joint: j, .. }
        | E::InvalidMimicLeader { joint: j, .. }
        | E::NonFiniteMimic { joint: j } => joint(j),
        E::Disconnected { links } => links.first().and_then(|l| link(l)),
        _ => None,
    };
    E::InFile {
        source_name: doc.source_name().to_owned(),
        line: line.unwrap_or(0),
        error: Box::new(e),
    }
}

fn build_unlocated(
    doc: &UrdfDocument,
    opts: &MultibodyOptions,
) -> Result<(MultibodyModel, Vec<UrdfWarning>), MultibodyError> {
    let robot = &doc.robot;
    let tree = Tree::build(robot, opts.base_link.as_deref())?;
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
    let masses = &doc.masses;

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
        RootJoint::Planar { offset } | RootJoint::Floating { offset } => {
            let planar = [
                ("root_x", JointKind::Prismatic(Vector3::x())),
                ("root_y", JointKind::Prismatic(Vector3::y())),
                ("root_yaw", JointKind::Revolute(Vector3::z())),
            ];
            let floating = [
                ("root_x", JointKind::Prismatic(Vector3::x())),
                ("root_y", JointKind::Prismatic(Vector3::y())),
                ("root_z", JointKind::Prismatic(Vector3::z())),
                ("root_yaw", JointKind::Revolute(Vector3::z())),
                ("root_roll", JointKind::Revolute(Vector3::x())),
                ("root_pitch", JointKind::Revolute(Vector3::y())),
            ];
            let parts: &[(&str, JointKind)] = if matches!(opts.root, RootJoint::Planar { .. }) {
                &planar
            } else {
                &floating
            };
            for (k, &(name, kind)) in parts.iter().enumerate() {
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
    // A locked joint's value: its own, or its mimic leader's through the mimic law.
    let locked_at = |j: usize| {
        locked.get(&j).copied().or_else(|| {
            let &(leader, multiplier, offset) = mimic.get(&j)?;
            locked.get(&leader).map(|&v| multiplier * v + offset)
        })
    };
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
            let axis = unit_axis(doc, j, &mut warnings)?;
            let kind = match joint.joint_type {
                JointType::Prismatic => JointKind::Prismatic(axis),
                _ => JointKind::Revolute(axis),
            };
            if let Some(v) = locked_at(j) {
                // Held at `v`: a fixed joint placed at its motion by `v` (Pinocchio's
                // `buildReducedModel` merges locked joints the same way).
                let motion = match kind {
                    JointKind::Prismatic(_) => Isometry3::from_parts(
                        Translation3::from(axis * v),
                        UnitQuaternion::identity(),
                    ),
                    _ => Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&Unit::new_unchecked(axis), v),
                    ),
                };
                link_body[c] = link_body[p];
                link_pose[c] = in_parent_body * motion;
            } else {
                let coord = if mimic.contains_key(&j) {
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
        bodies[b].coord = match joint_body.get(&leader).map(|&lb| bodies[lb].coord) {
            Some(JointCoord::Free(k)) => JointCoord::Free(k).mimic(multiplier, offset),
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
            pose_rot: rotation_matrix(&link_pose[l]),
            pose_is_identity: link_pose[l] == Isometry3::identity(),
        })
        .collect();
    Ok((
        MultibodyModel {
            bodies,
            links,
            coordinates,
            root: opts.root.clone(),
            gravity: super::GRAVITY,
            warnings: Vec::new(),
        },
        warnings,
    ))
}

/// [`UrdfDocument::multibody`]: the model with every warning (the document's and the tree's).
pub(crate) fn from_document(
    doc: &UrdfDocument,
    opts: &MultibodyOptions,
) -> Result<MultibodyModel, MultibodyError> {
    let (mut model, own) = build(doc, opts)?;
    model.warnings = doc
        .with_warnings(own)
        .iter()
        .map(ToString::to_string)
        .collect();
    Ok(model)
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

impl MultibodyModel {
    /// Replaces the warnings (the mobile manipulator's builder gathers its own list).
    pub(crate) fn set_warnings(&mut self, warnings: Vec<String>) {
        self.warnings = warnings;
    }

    /// Checks `M(q)` evaluated at some state (`m`: the `nv × nv` matrix of
    /// [`super::Multibody::mass_matrix`]) against the inertias the file gave: an error
    /// ([`MultibodyError::MassMatrixNotPositiveDefinite`], naming the links) if a tensor that is
    /// not positive definite, used as given, makes `M` indefinite (an eigenvalue below
    /// `−10⁻¹² max |M_ij|`); a warning if `M` is singular (within that tolerance), naming the
    /// coordinates that move no mass or inertia (a massless link on a movable joint: Pinocchio
    /// loads such trees too). `doc` is the document the model was built from (for lines).
    pub fn check_mass_matrix(
        &self,
        doc: &UrdfDocument,
        m: &nalgebra::DMatrix<f64>,
    ) -> Result<Vec<UrdfWarning>, MultibodyError> {
        let n = self.nv();
        if m.nrows() != n || m.ncols() != n || n == 0 {
            return Ok(Vec::new());
        }
        let scale = m.amax().max(f64::MIN_POSITIVE);
        let tol = 1e-12 * scale;
        let sym = (m + m.transpose()) * 0.5;
        let min = sym
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let joint_line = |name: &str| {
            doc.robot
                .joints
                .iter()
                .position(|j| j.name == name)
                .map_or(0, |j| doc.joint_line(j))
        };
        if min < -tol || min.is_nan() {
            // The bodies whose (composed) tensor about their centre of mass is not positive
            // semi-definite: M = Σ Jᵢᵀ Iᵢ Jᵢ is indefinite only through them.
            let mut links = Vec::new();
            let mut line = 0;
            for (b, body) in self.bodies.iter().enumerate() {
                let lowest = body
                    .inertia
                    .symmetric_eigenvalues()
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                if lowest < 0.0 || body.mass < 0.0 {
                    for (l, link) in self.links.iter().enumerate() {
                        if link.body == b {
                            if line == 0 {
                                line = doc.link_line(l);
                            }
                            links.push(link.name.clone());
                        }
                    }
                }
            }
            return Err(MultibodyError::MassMatrixNotPositiveDefinite {
                source_name: doc.source_name().to_owned(),
                line,
                min_eigenvalue: min,
                links,
            });
        }
        if min > tol {
            return Ok(Vec::new());
        }
        let idle: Vec<&str> = (0..n)
            .filter(|&i| m[(i, i)].abs() <= tol)
            .map(|i| self.coordinates[i].as_str())
            .collect();
        let (line, what) = match idle.first() {
            Some(first) => (
                joint_line(first),
                format!(
                    "; coordinate(s) {} move no mass or inertia",
                    idle.iter()
                        .map(|c| format!("'{c}'"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ),
            None => (0, String::new()),
        };
        Ok(vec![doc.warning(
            line,
            "M(q) singular",
            format!("M(q) is singular at this state (smallest eigenvalue {min:.3e}){what}"),
        )])
    }

    /// The same tree with `nv − self.nv()` extra coordinates that move nothing (massless
    /// prismatic bodies on the root, named `padding_k`, after the model's own), so that a
    /// const-generic size [`Self::with_dof`]`::<NV>` larger than the model's can run it: the
    /// first `self.nv()` rows and columns of every result are the model's, the rest zero.
    /// [`MultibodyError::TooManyBodies`] beyond [`MAX_BODIES`]; `nv < self.nv()` is
    /// [`MultibodyError::DofMismatch`].
    pub fn with_padding(&self, nv: usize) -> Result<Self, MultibodyError> {
        let own = self.nv();
        if nv < own {
            return Err(MultibodyError::DofMismatch {
                nv: own,
                requested: nv,
            });
        }
        let count = self.bodies.len() + (nv - own);
        if count > MAX_BODIES {
            return Err(MultibodyError::TooManyBodies {
                count,
                max: MAX_BODIES,
            });
        }
        let mut padded = self.clone();
        for k in own..nv {
            let name = format!("padding_{}", k - own);
            padded.bodies.push(body(
                Some(0),
                Isometry3::identity(),
                JointKind::Prismatic(Vector3::x()),
                JointCoord::Free(k),
                &name,
            ));
            padded.coordinates.push(name);
        }
        Ok(padded)
    }
}
