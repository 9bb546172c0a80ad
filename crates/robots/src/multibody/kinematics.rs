//! Forward kinematics: every body's pose in the root (world) frame (Featherstone §4.1),
//! generic over the scalar and allocation-free.

use arrayvec::ArrayVec;
use nalgebra::{Matrix3, SVector, Vector3};
use pfaff_model::Scalar;

use super::model::{Body, JointCoord, JointKind, MultibodyModel, PoseShape};
use super::spatial::{Motion, lift_v, lift3};
use super::{MAX_BODIES, Multibody, MultibodyError};

/// A body's pose in the world frame: `p_world = rot · p_body + pos`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BodyPose<T: Scalar> {
    pub(crate) rot: Matrix3<T>,
    pub(crate) pos: Vector3<T>,
}

/// A link frame's placement in the root frame (world frame for a planar or floating root),
/// `p_root = rotation · p_link + translation` ([`Multibody::frame_placements`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FramePlacement<T: Scalar> {
    /// The frame's orientation `ᵂR_link`.
    pub rotation: Matrix3<T>,
    /// The frame's origin `ᵂp_link`, m.
    pub translation: Vector3<T>,
}

impl<T: Scalar> FramePlacement<T> {
    /// The identity placement (to fill a buffer for [`Multibody::frame_placements`]).
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }
}

/// Per-body poses, on the stack.
pub(crate) type Poses<T> = ArrayVec<BodyPose<T>, MAX_BODIES>;

/// The body's joint value from `q`.
pub(crate) fn joint_value<T: Scalar, const NV: usize>(body: &Body, q: &SVector<T, NV>) -> T {
    match body.coord {
        JointCoord::None => T::zero(),
        JointCoord::Free(k) => q[k],
        JointCoord::Mimic {
            leader,
            multiplier,
            offset,
        } => q[leader] * multiplier + offset,
        JointCoord::Ackermann { leader, law } => law.eval(q[leader]).0,
    }
}

/// The body's joint rate from `q̇` at `q`: `q̇_f = multiplier · q̇_leader` for a mimic
/// follower, `φ'(q_l) q̇_l` for an Ackermann one.
pub(crate) fn joint_rate<T: Scalar, const NV: usize>(
    body: &Body,
    q: &SVector<T, NV>,
    q_dot: &SVector<T, NV>,
) -> T {
    match body.coord.rate_column(q) {
        Some((k, w)) => q_dot[k] * w,
        None => T::zero(),
    }
}

/// Every body's world pose at `q` (parents before children).
#[inline(always)]
pub(crate) fn body_poses<T: Scalar, const NV: usize>(
    model: &MultibodyModel,
    q: &SVector<T, NV>,
) -> Poses<T> {
    let mut poses = Poses::new();
    for body in &model.bodies {
        let pose = body_pose(body, q, body.parent.map(|p| &poses[p]));
        poses.push(pose);
    }
    poses
}

/// One body's world pose at `q`, from its parent's (`None` for the root).
#[inline(always)]
pub(crate) fn body_pose<T: Scalar, const NV: usize>(
    body: &Body,
    q: &SVector<T, NV>,
    parent: Option<&BodyPose<T>>,
) -> BodyPose<T> {
    let q_j = joint_value(body, q);
    match (body.shape, parent) {
        (PoseShape::Unrotated, Some(parent)) => {
            let mut local = lift_v::<T>(&body.placement.translation.vector);
            if let JointKind::Prismatic(a) = body.kind {
                local += lift_v::<T>(&a) * q_j;
            }
            return BodyPose {
                rot: parent.rot,
                pos: parent.pos + parent.rot * local,
            };
        }
        (PoseShape::AxisAligned { axis, sign }, Some(parent)) => {
            // R(e_i, θ) keeps column i; with (j, k) = (i + 1, i + 2) mod 3 the new columns
            // are c R_j + s R_k and c R_k − s R_j (s = sin θ = sign · sin q). The cosine is
            // Rodrigues' diagonal entry `1 − (1 − cos q)`, as the general form rounds it.
            let (s, c) = q_j.sin_cos();
            let s = s * sign;
            let c = T::one() - (T::one() - c);
            let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut rot = parent.rot;
            let (cj, ck) = (parent.rot.column(j), parent.rot.column(k));
            rot.set_column(j, &(cj * c + ck * s));
            rot.set_column(k, &(ck * c - cj * s));
            return BodyPose {
                rot,
                pos: parent.pos + parent.rot * lift_v::<T>(&body.placement.translation.vector),
            };
        }
        _ => {}
    }
    let place_rot = lift3::<T>(&body.placement_rot);
    let place_pos = lift_v::<T>(&body.placement.translation.vector);
    // Joint frame in the parent body, then the joint motion.
    let (rot, pos) = match body.kind {
        JointKind::Rigid => (place_rot, place_pos),
        // Rodrigues' formula premultiplied by the placement `P`:
        // `P R(a, q) = P + sin q · P [a]× + (1 − cos q) · P [a]×²`, with `P [a]×` and
        // `P [a]×²` from load time (`Body::rot_k`, `Body::rot_k2`).
        JointKind::Revolute(_) => {
            let (s, c) = q_j.sin_cos();
            let r =
                place_rot + lift3::<T>(&body.rot_k) * s + lift3::<T>(&body.rot_k2) * (T::one() - c);
            (r, place_pos)
        }
        JointKind::Prismatic(a) => (place_rot, place_pos + place_rot * lift_v::<T>(&a) * q_j),
    };
    match parent {
        Some(parent) => BodyPose {
            rot: parent.rot * rot,
            pos: parent.pos + parent.rot * pos,
        },
        None => BodyPose { rot, pos },
    }
}

/// The joint's motion subspace `S` in world coordinates (Featherstone §3.5, ground
/// coordinates): a revolute axis `u = R a` through the body origin `p` gives `(u, p × u)`, a
/// prismatic one `(0, u)`.
#[inline(always)]
pub(crate) fn motion_subspace<T: Scalar>(body: &Body, pose: &BodyPose<T>) -> Motion<T> {
    match body.kind {
        JointKind::Rigid => Motion::zero(),
        JointKind::Revolute(a) => {
            let u = pose.rot * lift_v::<T>(&a);
            Motion {
                w: u,
                v: pose.pos.cross(&u),
            }
        }
        JointKind::Prismatic(a) => Motion {
            w: Vector3::zeros(),
            v: pose.rot * lift_v::<T>(&a),
        },
    }
}

impl<const NV: usize> Multibody<'_, NV> {
    /// The origin of link `link`'s frame (index as in [`MultibodyModel::link_names`]) in the
    /// root frame (world frame for a planar root), by forward kinematics
    /// `ᵂp = ᵂR_b · ᵇp_link + ᵂp_b`. An index out of range gives NaN.
    pub fn link_position<T: Scalar>(&self, q: &SVector<T, NV>, link: usize) -> Vector3<T> {
        let Some(l) = self.model.links.get(link) else {
            return Vector3::repeat(T::from(f64::NAN));
        };
        let poses = body_poses(self.model, q);
        let b = &poses[l.body];
        b.pos + b.rot * lift_v::<T>(&l.pose.translation.vector)
    }

    /// Forward kinematics of every link frame (Featherstone §4.1, the tree's poses
    /// `ᵂX_b = ᵂX_λ · X_J(q)` parent to child, then the fixed link frame in its body,
    /// `ᵂR_link = ᵂR_b · ᵇR_link`, `ᵂp_link = ᵂR_b · ᵇp_link + ᵂp_b`; Pinocchio's
    /// `framesForwardKinematics`), written into `out` in [`MultibodyModel::link_names`] order:
    /// the placement in the root frame (world frame for a planar or floating root).
    /// Allocation-free: `out` is the caller's, of length [`MultibodyModel::link_names`]`.len()`
    /// ([`FramePlacement::identity`] fills one); any other length is
    /// [`MultibodyError::FrameBufferSize`], with `out` unchanged. Agrees with
    /// [`Self::link_position`] and [`Self::frame_origins`] on the translations.
    pub fn frame_placements<T: Scalar>(
        &self,
        q: &SVector<T, NV>,
        out: &mut [FramePlacement<T>],
    ) -> Result<(), MultibodyError> {
        let links = &self.model.links;
        if out.len() != links.len() {
            return Err(MultibodyError::FrameBufferSize {
                links: links.len(),
                given: out.len(),
            });
        }
        let poses = body_poses(self.model, q);
        for (o, l) in out.iter_mut().zip(links) {
            let b = &poses[l.body];
            *o = if l.pose_is_identity {
                FramePlacement {
                    rotation: b.rot,
                    translation: b.pos,
                }
            } else {
                FramePlacement {
                    rotation: b.rot * lift3::<T>(&l.pose_rot),
                    translation: b.pos + b.rot * lift_v::<T>(&l.pose.translation.vector),
                }
            };
        }
        Ok(())
    }

    /// Every link's frame origin in the root frame, by name (allocates; for reports).
    pub fn frame_origins(&self, q: &SVector<f64, NV>) -> Vec<(String, [f64; 3])> {
        let poses = body_poses(self.model, q);
        self.model
            .links
            .iter()
            .map(|l| {
                let b = &poses[l.body];
                let p = b.pos + b.rot * l.pose.translation.vector;
                (l.name.clone(), [p.x, p.y, p.z])
            })
            .collect()
    }
}
