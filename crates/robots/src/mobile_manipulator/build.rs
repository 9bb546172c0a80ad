//! Building a [`MobileManipulator`] from URDF text: the base as the WMR loader reads it, the
//! arm joints, and the planar-root rigid-body tree.

use std::path::Path;

use nalgebra::{Isometry3, SMatrix, SVector, Translation3};
use pfaff_model::Scalar;
use urdf_rs::JointType;

use super::MobileManipulatorError;
use crate::multibody::{Multibody, MultibodyError, MultibodyModel, MultibodyOptions, RootJoint};
use crate::urdf::{UrdfDocument, UrdfOptions, UrdfWarning, UrdfWmr};

/// How to read a mobile manipulator from a URDF.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MobileManipulatorOptions {
    /// The base: wheel joints and base link, found as the WMR loader finds them
    /// ([`crate::urdf`]); defaults auto-detect.
    pub base: UrdfOptions,
    /// The arm joints by name. `None`: every movable joint that is not a wheel, not a mimic
    /// follower and not a gripper joint (a joint with mimic followers, or whose name contains
    /// `gripper`). Either way the coordinates follow the tree's depth-first order, and every
    /// other movable joint is locked at 0.
    pub arm_joints: Option<Vec<String>>,
}

/// A differential-drive base carrying an arm (see the [module docs](super)), with `N = 3 + n`
/// coordinates, `K = 2 + n` pseudo-velocities and inputs, and a full tree of `NF = N + 2`
/// coordinates (the wheel angles added).
#[derive(Debug, Clone)]
pub struct MobileManipulator<const N: usize, const K: usize, const NF: usize> {
    pub(super) tree: MultibodyModel,
    pub(super) base: UrdfWmr,
    /// Wheel radius `r`, m.
    pub(super) r: f64,
    /// Half the wheel track `b`, m.
    pub(super) b: f64,
    /// Per wheel (right, left): `+1` if a positive joint rotation rolls forward.
    pub(super) sign: [f64; 2],
    /// Full-tree coordinate indices of the right and left wheel joints.
    pub(super) wheel_index: [usize; 2],
    /// Full-tree coordinate index of each arm joint, in order.
    pub(super) arm_index: Vec<usize>,
    pub(super) arm_joints: Vec<String>,
    pub(super) locked: Vec<String>,
    /// The child link of the last arm joint.
    pub(super) last_arm_child: String,
    /// Largest change of a wheel's inertia made by averaging it about its spin axis, kg m².
    pub(super) wheel_asymmetry: f64,
    /// Every warning of the load: the document's, the base's and the tree's.
    pub(super) warnings: Vec<UrdfWarning>,
}

fn movable(kind: &JointType) -> bool {
    matches!(
        kind,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

impl<const N: usize, const K: usize, const NF: usize> MobileManipulator<N, K, NF> {
    /// Reads the URDF file at `path` (see [`Self::from_document`]).
    pub fn from_urdf_file(
        path: &Path,
        opts: &MobileManipulatorOptions,
    ) -> Result<Self, MobileManipulatorError> {
        Self::from_document(&UrdfDocument::load(path)?, opts)
    }

    /// Reads URDF text, named `URDF text` in messages (see [`Self::from_document`]).
    pub fn from_urdf_str(
        xml: &str,
        opts: &MobileManipulatorOptions,
    ) -> Result<Self, MobileManipulatorError> {
        let doc = UrdfDocument::parse(xml, crate::urdf::URDF_TEXT)?;
        Self::from_document(&doc, opts)
    }

    /// Builds from a document read once: the base's wheels, `r` and `b` as the WMR loader finds
    /// them, the arm joints (see [`MobileManipulatorOptions::arm_joints`]), and the tree on a
    /// planar root at the wheel-axle midpoint on the ground.
    pub fn from_document(
        doc: &UrdfDocument,
        opts: &MobileManipulatorOptions,
    ) -> Result<Self, MobileManipulatorError> {
        const { assert!(N == K + 1 && NF == N + 2, "N = K + 1 = n + 3, NF = N + 2") };
        let Selection { base, arm, locked } = select(doc, opts)?;
        let robot = &doc.robot;
        let [right, left] = base.wheel_joints.clone();
        if arm.len() + 3 != N {
            return Err(MobileManipulatorError::ArmSize {
                expected: N - 3,
                found: arm.len(),
                names: arm,
            });
        }
        // The planar frame sits at the axle midpoint on the ground, x forward, z up.
        let p0 = base.diagnostics.axle_midpoint;
        let r = base.r;
        let offset = Isometry3::from_parts(
            Translation3::new(-p0[0], -p0[1], r - p0[2]),
            nalgebra::UnitQuaternion::identity(),
        );
        let (mut tree, tree_warnings) = crate::multibody::build_tree(
            doc,
            &MultibodyOptions {
                base_link: Some(base.diagnostics.base_link.clone()),
                root: RootJoint::Planar { offset },
                locked_joints: locked.iter().map(|n| (n.clone(), 0.0)).collect(),
            },
        )?;
        // The base's warnings hold the document's; the tree adds its own.
        let mut all = base.warnings.clone();
        all.extend(tree_warnings);
        let warnings = crate::urdf::condense_warnings(all);
        tree.set_warnings(warnings.iter().map(ToString::to_string).collect());
        tree.with_dof::<NF>()?;
        let index = |n: &str| {
            tree.coordinate_index(n)
                .ok_or_else(|| MobileManipulatorError::NotAnArmJoint {
                    name: n.to_owned(),
                    reason: "the rigid-body tree has no coordinate for it".into(),
                })
        };
        let wheel_index = [index(&right)?, index(&left)?];
        let mut arm_index = arm
            .iter()
            .map(|n| index(n))
            .collect::<Result<Vec<_>, _>>()?;
        let wheel_asymmetry = [&right, &left]
            .map(|w| tree.make_axisymmetric(w))
            .into_iter()
            .fold(0.0, f64::max);
        // Tree (depth-first) order.
        let mut order: Vec<(usize, String)> = arm_index.iter().copied().zip(arm).collect();
        order.sort_by_key(|(i, _)| *i);
        arm_index = order.iter().map(|(i, _)| *i).collect();
        let arm_joints: Vec<String> = order.into_iter().map(|(_, n)| n).collect();
        let last_arm_child = arm_joints
            .last()
            .and_then(|n| robot.joints.iter().find(|j| &j.name == n))
            .map(|j| j.child.link.clone())
            .unwrap_or_else(|| base.diagnostics.base_link.clone());
        Ok(Self {
            sign: base.diagnostics.forward_sign,
            r,
            b: base.b,
            tree,
            base,
            wheel_index,
            arm_index,
            arm_joints,
            locked,
            last_arm_child,
            wheel_asymmetry,
            warnings,
        })
    }

    /// Every warning of the load (the document's, the base's, the tree's), one line each.
    pub fn warnings(&self) -> &[UrdfWarning] {
        &self.warnings
    }

    /// Wheel radius `r`, m.
    pub fn wheel_radius(&self) -> f64 {
        self.r
    }

    /// Half the wheel track `b`, m.
    pub fn half_track(&self) -> f64 {
        self.b
    }

    /// The arm joints, in coordinate order (`q₁ … q_n`).
    pub fn arm_joints(&self) -> &[String] {
        &self.arm_joints
    }

    /// How far the file's wheels were from axisymmetric: the largest entry change, kg m², made
    /// by replacing each wheel's inertia with its average over a turn about the spin axis.
    /// With that average the wheel angles are cyclic coordinates and `M = Tᵀ M_f T` is the
    /// exact kinetic energy; the real TurtleBot3 wheels differ by ~1e-8 kg m² (of ~2e-5).
    pub fn wheel_asymmetry(&self) -> f64 {
        self.wheel_asymmetry
    }

    /// The child link of the last arm joint (the base link with no arm joints).
    pub fn last_arm_child(&self) -> &str {
        &self.last_arm_child
    }

    /// The end-effector link's index in [`Self::tree_model`]: `link` by name, or (`None`) the
    /// only link whose name contains `end_effector`, else the child link of the last arm joint.
    pub fn end_effector_link(&self, link: Option<&str>) -> Result<usize, MobileManipulatorError> {
        let names = self.tree.link_names();
        let name = match link {
            Some(n) => n.to_owned(),
            None => {
                let ee: Vec<&&str> = names
                    .iter()
                    .filter(|n| n.contains("end_effector"))
                    .collect();
                match ee.as_slice() {
                    [one] => (**one).to_owned(),
                    _ => self.last_arm_child.clone(),
                }
            }
        };
        self.tree
            .link_index(&name)
            .ok_or(MobileManipulatorError::EndEffector {
                link: name,
                reason: "no such link".into(),
            })
    }

    /// The drive wheel joints, right then left.
    pub fn wheel_joints(&self) -> &[String; 2] {
        &self.base.wheel_joints
    }

    /// The movable joints locked at 0 (grippers, unselected joints).
    pub fn locked_joints(&self) -> &[String] {
        &self.locked
    }

    /// The base as the WMR loader read it (wheels, chassis, diagnostics).
    pub fn base(&self) -> &UrdfWmr {
        &self.base
    }

    /// The rigid-body tree on the planar root (coordinates `q_f`).
    pub fn tree_model(&self) -> &MultibodyModel {
        &self.tree
    }

    /// The tree with its size; checked at construction.
    pub(super) fn tree(&self) -> Multibody<'_, NF> {
        self.tree.with_dof_unchecked::<NF>()
    }

    /// State names `x = [q; v]`: `x0, y0, phi, <arm joints>, v, omega, <arm joints>_dot`.
    pub fn state_names(&self) -> Vec<String> {
        let mut s: Vec<String> = ["x0", "y0", "phi"].map(String::from).to_vec();
        s.extend(self.arm_joints.iter().cloned());
        s.extend(["v", "omega"].map(String::from));
        s.extend(self.arm_joints.iter().map(|n| format!("{n}_dot")));
        s
    }

    /// Input names: `tau_R, tau_L, tau_<arm joint>…`.
    pub fn input_names(&self) -> Vec<String> {
        let mut s: Vec<String> = ["tau_R", "tau_L"].map(String::from).to_vec();
        s.extend(self.arm_joints.iter().map(|n| format!("tau_{n}")));
        s
    }

    /// The full-tree configuration `q_f` of `q` (wheel angles 0).
    #[inline(always)]
    pub fn full_configuration<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, NF> {
        let mut qf = SVector::<T, NF>::zeros();
        for i in 0..3 {
            qf[i] = q[i];
        }
        for (a, &i) in self.arm_index.iter().enumerate() {
            qf[i] = q[3 + a];
        }
        qf
    }

    /// The rolling map `T(q)`, `q̇_f = T q̇` (see the [module docs](super)).
    #[inline(always)]
    pub fn rolling_map<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, NF, N> {
        let (s, c) = q[2].sin_cos();
        let mut t = SMatrix::<T, NF, N>::zeros();
        for i in 0..3 {
            t[(i, i)] = T::one();
        }
        for (a, &i) in self.arm_index.iter().enumerate() {
            t[(i, 3 + a)] = T::one();
        }
        for (w, turn) in [(0, self.b), (1, -self.b)] {
            let k = self.sign[w] / self.r;
            let row = self.wheel_index[w];
            t[(row, 0)] = c * k;
            t[(row, 1)] = s * k;
            t[(row, 2)] = T::from(turn * k);
        }
        t
    }

    /// `S_f(q) = T(q) S(q)`: full-tree velocities from pseudo-velocities, `q̇_f = S_f v`.
    #[inline(always)]
    pub fn full_null_space<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, NF, K> {
        let (s, c) = q[2].sin_cos();
        let mut sf = SMatrix::<T, NF, K>::zeros();
        sf[(0, 0)] = c;
        sf[(1, 0)] = s;
        sf[(2, 1)] = T::one();
        for (w, turn) in [(0, self.b), (1, -self.b)] {
            let k = self.sign[w] / self.r;
            sf[(self.wheel_index[w], 0)] = T::from(k);
            sf[(self.wheel_index[w], 1)] = T::from(turn * k);
        }
        for (a, &i) in self.arm_index.iter().enumerate() {
            sf[(i, 2 + a)] = T::one();
        }
        sf
    }

    /// `E`: where each input torque acts in the full tree (`τ_f = E u`).
    #[inline(always)]
    pub fn input_placement(&self) -> SMatrix<f64, NF, K> {
        let mut e = SMatrix::<f64, NF, K>::zeros();
        e[(self.wheel_index[0], 0)] = 1.0;
        e[(self.wheel_index[1], 1)] = 1.0;
        for (a, &i) in self.arm_index.iter().enumerate() {
            e[(i, 2 + a)] = 1.0;
        }
        e
    }
}

/// The base, the arm joints and the joints to lock.
struct Selection {
    base: UrdfWmr,
    arm: Vec<String>,
    locked: Vec<String>,
}

/// The arm joints a [`MobileManipulator`] built from `xml` with `opts` has, in file order
/// (the model orders them depth-first): use it to pick the type's sizes (`N = 3 + n`).
/// Reads the text; with a document at hand use [`arm_joint_names_of`].
pub fn arm_joint_names(
    xml: &str,
    opts: &MobileManipulatorOptions,
) -> Result<Vec<String>, MobileManipulatorError> {
    arm_joint_names_of(&UrdfDocument::parse(xml, crate::urdf::URDF_TEXT)?, opts)
}

/// [`arm_joint_names`] of a document read once.
pub fn arm_joint_names_of(
    doc: &UrdfDocument,
    opts: &MobileManipulatorOptions,
) -> Result<Vec<String>, MobileManipulatorError> {
    Ok(select(doc, opts)?.arm)
}

fn select(
    doc: &UrdfDocument,
    opts: &MobileManipulatorOptions,
) -> Result<Selection, MobileManipulatorError> {
    // The arm and every other joint are the tree's: the base reads only the wheels.
    let base = doc.wmr(&UrdfOptions {
        ignore_other_joints: true,
        ..opts.base.clone()
    })?;
    let robot = &doc.robot;
    if let Some(j) = robot.joints.iter().find(|j| {
        matches!(
            j.joint_type,
            JointType::Floating | JointType::Planar | JointType::Spherical
        )
    }) {
        return Err(MultibodyError::UnsupportedJoint {
            joint: j.name.clone(),
            kind: crate::urdf::tree::joint_kind(&j.joint_type),
        }
        .into());
    }
    let [right, left] = base.wheel_joints.clone();
    let is_wheel = |n: &str| n == right || n == left;
    let followers: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| j.mimic.is_some())
        .map(|j| j.name.as_str())
        .collect();
    let leaders: Vec<&str> = robot
        .joints
        .iter()
        .filter_map(|j| j.mimic.as_ref().map(|m| m.joint.as_str()))
        .collect();
    let movable_names: Vec<String> = robot
        .joints
        .iter()
        .filter(|j| movable(&j.joint_type))
        .map(|j| j.name.clone())
        .collect();
    let candidate =
        |n: &str| movable_names.iter().any(|m| m == n) && !is_wheel(n) && !followers.contains(&n);
    let arm: Vec<String> = match &opts.arm_joints {
        None => movable_names
            .iter()
            .filter(|n| {
                candidate(n)
                    && !leaders.contains(&n.as_str())
                    && !n.to_lowercase().contains("gripper")
            })
            .cloned()
            .collect(),
        Some(names) => {
            for (i, n) in names.iter().enumerate() {
                let Some(joint) = robot.joints.iter().find(|j| &j.name == n) else {
                    return Err(MobileManipulatorError::UnknownArmJoint {
                        name: n.clone(),
                        available: movable_names.clone(),
                    });
                };
                let reason = if is_wheel(n) {
                    Some("it is a drive wheel".to_owned())
                } else if !movable(&joint.joint_type) {
                    Some("it is not a movable (revolute, continuous, prismatic) joint".into())
                } else if followers.contains(&n.as_str()) {
                    Some("it is a mimic follower (it moves with its leader)".to_owned())
                } else if names[..i].contains(n) {
                    Some("it is listed twice".to_owned())
                } else {
                    None
                };
                if let Some(reason) = reason {
                    return Err(MobileManipulatorError::NotAnArmJoint {
                        name: n.clone(),
                        reason,
                    });
                }
            }
            names.clone()
        }
    };
    let locked: Vec<String> = movable_names
        .iter()
        .filter(|n| candidate(n) && !arm.contains(n))
        .cloned()
        .collect();
    Ok(Selection { base, arm, locked })
}
