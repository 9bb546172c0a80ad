//! The model that never changes (Pinocchio's `Model`): bodies, joints, placements, parents,
//! spatial inertias. Per-call buffers live on the stack inside each algorithm.

use nalgebra::{Isometry3, Matrix3, Vector3};
use pfaff_model::Scalar;

use super::{MultibodyError, RootJoint};

/// A joint's motion between its placement frame and the child body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum JointKind {
    /// No motion (the root body of a fixed root).
    Rigid,
    /// Rotation by the angle `q` about the unit `axis` (child frame); motion subspace
    /// `S = (axis, 0)` (Featherstone, Table 4.1).
    Revolute(Vector3<f64>),
    /// Translation by `q` along the unit `axis`; `S = (0, axis)`.
    Prismatic(Vector3<f64>),
}

/// Where a body's joint value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum JointCoord {
    /// No joint value (rigid root).
    None,
    /// Coordinate `index` of `q`.
    Free(usize),
    /// A mimic follower: `q_f = multiplier · q[leader] + offset`, `q̇_f = multiplier · q̇[leader]`.
    Mimic {
        /// The leader's coordinate.
        leader: usize,
        /// `multiplier`.
        multiplier: f64,
        /// `offset`.
        offset: f64,
    },
    /// A steering hinge that follows another through the exact Ackermann relation:
    /// `q_f = φ(q[leader])` ([`AckermannLaw`]), `q̇_f = φ'(q_l) q̇_l`.
    Ackermann {
        /// The leader's coordinate.
        leader: usize,
        /// The relation.
        law: AckermannLaw,
    },
}

/// The exact Ackermann relation between two steering hinges (vertical axes at `p_l`, `p_f` in
/// the root frame, straight ahead at 0, the root's `x` forward), for a rear axle (the wheels
/// fixed to the root) at `x = x_r`: every wheel's axle line meets the rear axle's line at one
/// point. With the hinges' world steering angles `β = σ q` (`σ = ±1`, the sign of the hinge
/// axis' `z`), `L_l = p_l.x − x_r`, `L_f = p_f.x − x_r` and `Δy = p_l.y − p_f.y`:
///
/// ```text
/// β_f = atan2(L_f sin β_l, L_l cos β_l + Δy sin β_l)
/// ```
///
/// (for a symmetric front axle, `cot β_f − cot β_l = Δy / L`), smooth in `β_l`, with
/// `dβ_f/dβ_l = L_f L_l / D`, `D = (L_f sin β_l)² + (L_l cos β_l + Δy sin β_l)²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AckermannLaw {
    /// `L_l`, m.
    pub(crate) leader_wheelbase: f64,
    /// `L_f`, m.
    pub(crate) follower_wheelbase: f64,
    /// `Δy = p_l.y − p_f.y`, m.
    pub(crate) track: f64,
    /// `σ_l`.
    pub(crate) leader_sign: f64,
    /// `σ_f`.
    pub(crate) follower_sign: f64,
}

impl AckermannLaw {
    /// `(q_f, dq_f/dq_l, d²q_f/dq_l²)` at the leader's angle `q_l`.
    #[inline]
    pub(crate) fn eval<T: Scalar>(&self, q_l: T) -> (T, T, T) {
        let beta = q_l * self.leader_sign;
        let (s, c) = beta.sin_cos();
        let (lf, ll, dy) = (self.follower_wheelbase, self.leader_wheelbase, self.track);
        let u = s * lf;
        let w = c * ll + s * dy;
        let d = u * u + w * w;
        let d1 = u * c * (2.0 * lf) + w * (c * dy - s * ll) * 2.0;
        let g1 = T::from(lf * ll) / d;
        let g2 = -(T::from(lf * ll) * d1) / (d * d);
        let sf = self.follower_sign;
        (u.atan2(w) * sf, g1 * (sf * self.leader_sign), g2 * sf)
    }
}

impl JointCoord {
    /// A follower's joint value with the leader at coordinate `leader` (other kinds as they
    /// are).
    pub(crate) fn with_leader(self, leader: usize) -> Self {
        match self {
            Self::Mimic {
                multiplier, offset, ..
            } => Self::Mimic {
                leader,
                multiplier,
                offset,
            },
            Self::Ackermann { law, .. } => Self::Ackermann { leader, law },
            other => other,
        }
    }

    /// The coordinate the body's joint value is made from.
    pub(crate) fn coordinate(&self) -> Option<usize> {
        match *self {
            Self::Free(k) => Some(k),
            Self::Mimic { leader, .. } | Self::Ackermann { leader, .. } => Some(leader),
            Self::None => None,
        }
    }

    /// `(coordinate, weight)` for the body's joint rate `q̇_body = weight · q̇[coordinate]` at
    /// `q` (constant but for an Ackermann follower).
    #[inline]
    pub(crate) fn rate_column<T: Scalar, const NV: usize>(
        &self,
        q: &nalgebra::SVector<T, NV>,
    ) -> Option<(usize, T)> {
        match *self {
            Self::Free(k) => Some((k, T::one())),
            Self::Mimic {
                leader, multiplier, ..
            } => Some((leader, T::from(multiplier))),
            Self::Ackermann { leader, law } => Some((leader, law.eval(q[leader]).1)),
            Self::None => None,
        }
    }

    /// The body's joint acceleration `q̈_body = weight · q̈[k] + weight' · q̇[k]²` (the second
    /// term only for an Ackermann follower).
    #[inline]
    pub(crate) fn joint_acceleration<T: Scalar, const NV: usize>(
        &self,
        q: &nalgebra::SVector<T, NV>,
        q_dot: &nalgebra::SVector<T, NV>,
        q_ddot: &nalgebra::SVector<T, NV>,
    ) -> T {
        match *self {
            Self::Free(k) => q_ddot[k],
            Self::Mimic {
                leader, multiplier, ..
            } => q_ddot[leader] * multiplier,
            Self::Ackermann { leader, law } => {
                let (_, w, w1) = law.eval(q[leader]);
                w * q_ddot[leader] + w1 * q_dot[leader] * q_dot[leader]
            }
            Self::None => T::zero(),
        }
    }
}

/// One rigid body: a movable joint's child link and every link fixed to it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Body {
    /// The parent body, `None` for the first body.
    pub(crate) parent: Option<usize>,
    /// The joint's placement: the joint frame in the parent body frame (URDF `<origin>`).
    pub(crate) placement: Isometry3<f64>,
    /// `placement` as a rotation matrix (for the scalar-generic products).
    pub(crate) placement_rot: Matrix3<f64>,
    /// `P [a]×` for a revolute joint of unit axis `a` (`P` = [`Self::placement_rot`]), zero
    /// otherwise: with [`Self::rot_k2`] `= P [a]×²`, the joint frame's rotation in the parent
    /// body is Rodrigues' formula premultiplied at load,
    /// `P R(a, q) = P + sin q · P [a]× + (1 − cos q) · P [a]×²` (18 products per call instead
    /// of 45).
    pub(crate) rot_k: Matrix3<f64>,
    /// `P [a]×²` for a revolute joint, zero otherwise (see [`Self::rot_k`]).
    pub(crate) rot_k2: Matrix3<f64>,
    /// Which cheaper form of the pose product applies (from `placement_rot` and the axis).
    pub(crate) shape: PoseShape,
    /// The joint's motion.
    pub(crate) kind: JointKind,
    /// Where the joint value comes from.
    pub(crate) coord: JointCoord,
    /// The URDF joint's name (`root_*` for the planar root's parts, the root link's name for a
    /// rigid root).
    pub(crate) joint_name: String,
    /// Mass `m`, kg.
    pub(crate) mass: f64,
    /// Centre of mass `c` in the body frame, m.
    pub(crate) com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body frame, kg m².
    pub(crate) inertia: Matrix3<f64>,
}

/// The shape of a body's joint rotation `placement_rot · R_joint(q)`, for forward kinematics
/// to skip products by the identity (set with [`Body::set_placement_rot`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PoseShape {
    /// Any placement and axis: the general product.
    General,
    /// The placement's rotation is exactly the identity and the joint does not rotate (rigid
    /// or prismatic): the body turns with its parent.
    Unrotated,
    /// The placement's rotation is exactly the identity and the joint is revolute about
    /// `sign · e_axis` (a coordinate axis): `R_parent · R(e_axis, sign · q)` mixes two columns
    /// of `R_parent` (12 products instead of 72, the same sums of the same nonzero products
    /// as the general form, so the same rounding).
    AxisAligned {
        /// The coordinate axis, 0, 1 or 2.
        axis: usize,
        /// `±1`.
        sign: f64,
    },
}

impl Body {
    /// Sets the joint placement's rotation, the Rodrigues terms ([`Self::rot_k`],
    /// [`Self::rot_k2`]) and the [`PoseShape`] made from it; the only way `placement_rot`
    /// changes after the body is made.
    pub(crate) fn set_placement_rot(&mut self, rot: Matrix3<f64>) {
        self.placement_rot = rot;
        (self.rot_k, self.rot_k2) = match self.kind {
            JointKind::Revolute(a) => {
                let k = a.cross_matrix();
                (rot * k, rot * (k * k))
            }
            JointKind::Rigid | JointKind::Prismatic(_) => (Matrix3::zeros(), Matrix3::zeros()),
        };
        self.shape = if rot != Matrix3::identity() {
            PoseShape::General
        } else {
            match self.kind {
                JointKind::Rigid | JointKind::Prismatic(_) => PoseShape::Unrotated,
                JointKind::Revolute(a) => (0..3)
                    .find(|&i| a[i].abs() == 1.0 && a[(i + 1) % 3] == 0.0 && a[(i + 2) % 3] == 0.0)
                    .map_or(PoseShape::General, |i| PoseShape::AxisAligned {
                        axis: i,
                        sign: a[i],
                    }),
            }
        };
    }

    /// Whether the body has neither mass nor rotational inertia (it adds nothing to any
    /// inertia, force or energy).
    #[inline]
    pub(crate) fn is_massless(&self) -> bool {
        self.mass == 0.0 && self.inertia == Matrix3::zeros()
    }
}

/// One URDF link: the body it belongs to and its frame in that body's frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Link {
    /// The URDF name.
    pub(crate) name: String,
    /// The body index.
    pub(crate) body: usize,
    /// The link frame in the body frame.
    pub(crate) pose: Isometry3<f64>,
    /// `pose`'s rotation as a matrix.
    pub(crate) pose_rot: Matrix3<f64>,
    /// Whether `pose` is exactly the identity (the link frame is the body frame).
    pub(crate) pose_is_identity: bool,
}

/// A tree of rigid bodies read from URDF (see the [module docs](super)): joint types, axes and
/// placements, parents, spatial inertias; fixed joints merged, mimic and locked joints
/// resolved. Never changes after loading; the algorithms run on [`super::Multibody`].
#[derive(Debug, Clone, PartialEq)]
pub struct MultibodyModel {
    /// Bodies, every parent before its children (depth-first from the root).
    pub(crate) bodies: Vec<Body>,
    /// Every URDF link, in file order.
    pub(crate) links: Vec<Link>,
    /// Coordinate names, in `q` order.
    pub(crate) coordinates: Vec<String>,
    /// The root joint used.
    pub(crate) root: RootJoint,
    /// `g`, m/s², along −z of the root frame.
    pub(crate) gravity: f64,
    /// Warnings found while loading (e.g. tensors breaking the triangle inequality).
    pub(crate) warnings: Vec<String>,
}

impl MultibodyModel {
    /// The number of coordinates `nv` (= the length of `q` and `q̇`).
    pub fn nv(&self) -> usize {
        self.coordinates.len()
    }

    /// Coordinate names in `q` order: a planar root's `root_x`, `root_y`, `root_yaw` first,
    /// then the movable joints (neither locked nor mimic followers) depth-first from the root,
    /// children in file order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinates
    }

    /// The index in `q` of a coordinate, by name.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c == name)
    }

    /// Every URDF link's name, in file order (the index used by
    /// [`super::Multibody::link_position`]).
    pub fn link_names(&self) -> Vec<&str> {
        self.links.iter().map(|l| l.name.as_str()).collect()
    }

    /// A link's index in [`Self::link_names`], by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The number of rigid bodies (movable joints' bodies, mimic followers included, plus the
    /// root body; a planar root adds two massless bodies). A locked joint, like a fixed one,
    /// merges its child link into its parent's body.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// The mass of all links, kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// The root joint the model was built with.
    pub fn root(&self) -> &RootJoint {
        &self.root
    }

    /// The gravitational acceleration `g`, m/s², along −z of the root frame (world frame for
    /// a planar or floating root); [`super::GRAVITY`] unless [`Self::set_gravity`] changed it.
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Sets `g` (m/s², along −z of the root frame): every algorithm and
    /// [`super::Multibody::potential_energy`] use it. A non-finite value is refused with
    /// [`MultibodyError::NonFiniteGravity`], and the model is unchanged.
    pub fn set_gravity(&mut self, g: f64) -> Result<(), MultibodyError> {
        if !g.is_finite() {
            return Err(MultibodyError::NonFiniteGravity { value: g });
        }
        self.gravity = g;
        Ok(())
    }

    /// Warnings found while loading (accepted but suspicious inputs).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Replaces the body of the revolute joint `joint` by its average over one turn about the
    /// joint axis (centre of mass moved onto the axis, the inertia about the joint origin
    /// averaged: `(aᵀ I a) a aᵀ + ½ (tr I − aᵀ I a)(E − a aᵀ)`), so the joint angle no longer
    /// enters `M`. Returns the largest change of an inertia entry (kg m²) or of `m c` (kg m);
    /// 0 for a joint that is not revolute or not in the model.
    pub(crate) fn make_axisymmetric(&mut self, joint: &str) -> f64 {
        let Some(b) = self.bodies.iter_mut().find(|b| b.joint_name == joint) else {
            return 0.0;
        };
        let JointKind::Revolute(axis) = b.kind else {
            return 0.0;
        };
        let Some(a) = axis.try_normalize(1e-12) else {
            return 0.0;
        };
        let (m, c) = (b.mass, b.com);
        let steiner =
            |c: &Vector3<f64>| (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
        let about_origin = b.inertia + steiner(&c);
        let p = a * a.transpose();
        let aia = a.dot(&(about_origin * a));
        let averaged = p * aia + (Matrix3::identity() - p) * (0.5 * (about_origin.trace() - aia));
        let com = a * a.dot(&c);
        let inertia = averaged - steiner(&com);
        let change = (inertia - b.inertia).amax().max(((com - c) * m).amax());
        b.com = com;
        b.inertia = inertia;
        change
    }

    /// Makes the joint of coordinate `follower` follow coordinate `leader`: its body's joint
    /// value becomes `coord` (a [`JointCoord::Mimic`] or [`JointCoord::Ackermann`]) with the
    /// leader's index after the removal, and `follower`'s coordinate is removed, the later ones
    /// moving down by one. `Err` with the reason if `follower` is not a body's own coordinate,
    /// or a mimic joint follows it.
    pub(crate) fn couple(
        &mut self,
        follower: usize,
        leader: usize,
        coord: JointCoord,
    ) -> Result<(), String> {
        if follower == leader
            || follower >= self.coordinates.len()
            || leader >= self.coordinates.len()
        {
            return Err("the two joints must be two different coordinates".into());
        }
        if !self
            .bodies
            .iter()
            .any(|b| b.coord == JointCoord::Free(follower))
        {
            return Err(format!(
                "'{}' is not a joint of its own",
                self.coordinates[follower]
            ));
        }
        if self.bodies.iter().any(|b| {
            matches!(b.coord, JointCoord::Mimic { leader: l, .. } | JointCoord::Ackermann { leader: l, .. } if l == follower)
        }) {
            return Err(format!(
                "another joint already follows '{}' (a mimic joint of the file)",
                self.coordinates[follower]
            ));
        }
        let shift = |k: usize| if k > follower { k - 1 } else { k };
        let new_leader = shift(leader);
        for b in &mut self.bodies {
            b.coord = match b.coord {
                JointCoord::Free(k) if k == follower => coord.with_leader(new_leader),
                JointCoord::Free(k) => JointCoord::Free(shift(k)),
                JointCoord::Mimic {
                    leader,
                    multiplier,
                    offset,
                } => JointCoord::Mimic {
                    leader: shift(leader),
                    multiplier,
                    offset,
                },
                JointCoord::Ackermann { leader, law } => JointCoord::Ackermann {
                    leader: shift(leader),
                    law,
                },
                other => other,
            };
        }
        self.coordinates.remove(follower);
        Ok(())
    }

    /// [`Self::with_dof`] without the size check, for a caller that checked `NV == nv()` once
    /// (the mobile manipulator, at construction).
    pub(crate) fn with_dof_unchecked<const NV: usize>(&self) -> super::Multibody<'_, NV> {
        debug_assert_eq!(NV, self.nv(), "size checked by the caller at construction");
        super::Multibody { model: self }
    }

    /// The model as a [`super::Multibody`] of `NV ≥ nv()` coordinates: the extra ones move
    /// nothing (every algorithm reads only the model's own; their rows and columns are zero).
    /// For the padded wheeled robots, which checked `NV ≥ nv()` at construction.
    pub(crate) fn with_dof_at_least<const NV: usize>(&self) -> super::Multibody<'_, NV> {
        debug_assert!(
            NV >= self.nv(),
            "size checked by the caller at construction"
        );
        super::Multibody { model: self }
    }

    /// The model as a [`super::Multibody`] with `NV` coordinates (the const-generic handle the
    /// algorithms run on); [`MultibodyError::DofMismatch`] unless `NV == self.nv()`.
    pub fn with_dof<const NV: usize>(&self) -> Result<super::Multibody<'_, NV>, MultibodyError> {
        if NV == self.nv() {
            Ok(super::Multibody { model: self })
        } else {
            Err(MultibodyError::DofMismatch {
                nv: self.nv(),
                requested: NV,
            })
        }
    }
}
