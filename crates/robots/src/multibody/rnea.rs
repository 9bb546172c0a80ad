//! Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)` by the recursive Newton–Euler algorithm
//! (Featherstone, *Rigid Body Dynamics Algorithms*, §5.3, in ground coordinates).

use arrayvec::ArrayVec;
use nalgebra::{SVector, Vector3};
use pfaff_model::Scalar;

use super::crba::{world_inertia, zeros};
use super::kinematics::{Poses, body_pose, joint_rate, motion_subspace};
use super::spatial::{Force, Motion, lift_v};
use super::{MAX_BODIES, Multibody};

impl<const NV: usize> Multibody<'_, NV> {
    /// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)` (`G` only if `gravity`) by the
    /// recursive Newton–Euler algorithm (Featherstone §5.3): forward pass
    /// `v_i = v_λ + S_i q̇_i`, `a_i = a_λ + S_i q̈_i + v_i × S_i q̇_i` (gravity as the fictitious
    /// base acceleration `a_0 = (0, g ẑ)`), body forces `f_i = I_i a_i + v_i ×* I_i v_i`;
    /// backward pass `τ_i = S_iᵀ f_i`, `f_λ += f_i`. A mimic follower's torque is added to its
    /// leader's coordinate times the multiplier (`Jᵀ τ_bodies`). Allocation-free.
    pub fn inverse_dynamics<T: Scalar>(
        &self,
        q: &SVector<T, NV>,
        q_dot: &SVector<T, NV>,
        q_ddot: &SVector<T, NV>,
        gravity: bool,
    ) -> SVector<T, NV> {
        let bodies = &self.model.bodies;
        let base_acc = Motion {
            w: Vector3::zeros(),
            v: Vector3::new(
                T::zero(),
                T::zero(),
                T::from(if gravity { self.model.gravity } else { 0.0 }),
            ),
        };
        let mut vel: ArrayVec<Motion<T>, MAX_BODIES> = ArrayVec::new();
        let mut acc: ArrayVec<Motion<T>, MAX_BODIES> = ArrayVec::new();
        let mut force: ArrayVec<Force<T>, MAX_BODIES> = ArrayVec::new();
        let mut subspace: ArrayVec<Motion<T>, MAX_BODIES> = ArrayVec::new();
        let mut poses: Poses<T> = ArrayVec::new();
        for body in bodies {
            let pose = body_pose(body, q, body.parent.map(|p| &poses[p]));
            let s = motion_subspace(body, &pose);
            let (v_parent, a_parent) = match body.parent {
                Some(p) => (vel[p], acc[p]),
                None => (Motion::zero(), base_acc),
            };
            let vj = s.scale(joint_rate(body, q, q_dot));
            let v = v_parent.add(&vj);
            let a = a_parent
                .add(&s.scale(body.coord.joint_acceleration(q, q_dot, q_ddot)))
                .add(&v.cross_motion(&vj));
            let inertia = world_inertia(body, &pose);
            let h = inertia.apply(&v);
            force.push(inertia.apply(&a).add(&v.cross_force(&h)));
            poses.push(pose);
            vel.push(v);
            acc.push(a);
            subspace.push(s);
        }
        let mut tau = zeros::<T, NV>();
        for i in (0..bodies.len()).rev() {
            if let Some((k, w)) = bodies[i].coord.rate_column(q) {
                tau[k] += subspace[i].dot(&force[i]) * w;
            }
            if let Some(p) = bodies[i].parent {
                let fi = force[i];
                force[p] = force[p].add(&fi);
            }
        }
        tau
    }

    /// The generalized gravity `G(q) = ∂V/∂q` (the RNEA with `q̇ = q̈ = 0`); gravity
    /// [`super::MultibodyModel::gravity`] (9.81 m/s² by default) along −z of the root frame
    /// (world frame for a planar or floating root).
    ///
    /// The RNEA specialised to rest (as Pinocchio's `computeGeneralizedGravity`): every body's
    /// acceleration is the fictitious `a_0 = (0, g ẑ)`, so its force is
    /// `I_i a_0 = (h_i × g ẑ, m_i g ẑ) = (g h_y, −g h_x, 0; 0, 0, g m_i)`, which needs only the
    /// mass `m_i` and the first moment `h_i = m_i c_i` about the world origin; the backward
    /// pass sums those three nonzero components over each subtree and `τ_i = S_iᵀ f_sub`.
    /// The same sums of the same products as the full RNEA (whose other terms are exact
    /// zeros here), so the same result. Allocation-free.
    pub fn gravity<T: Scalar>(&self, q: &SVector<T, NV>) -> SVector<T, NV> {
        let bodies = &self.model.bodies;
        let g = T::from(self.model.gravity);
        let mut poses: Poses<T> = ArrayVec::new();
        let mut subspace: ArrayVec<Motion<T>, MAX_BODIES> = ArrayVec::new();
        // (n_x, n_y, f_z) of each body's (then subtree's) gravity force.
        let mut force: ArrayVec<[T; 3], MAX_BODIES> = ArrayVec::new();
        for body in bodies {
            let pose = body_pose(body, q, body.parent.map(|p| &poses[p]));
            subspace.push(motion_subspace(body, &pose));
            force.push(if body.mass == 0.0 {
                [T::zero(); 3]
            } else {
                let m = T::from(body.mass);
                let h = (pose.pos + pose.rot * lift_v::<T>(&body.com)) * m;
                [h.y * g, -(h.x * g), g * m]
            });
            poses.push(pose);
        }
        let mut tau = zeros::<T, NV>();
        for i in (0..bodies.len()).rev() {
            let [nx, ny, fz] = force[i];
            if let Some((k, w)) = bodies[i].coord.rate_column(q) {
                let s = &subspace[i];
                tau[k] += (s.w.x * nx + s.w.y * ny + s.v.z * fz) * w;
            }
            if let Some(p) = bodies[i].parent {
                let [px, py, pz] = force[p];
                force[p] = [px + nx, py + ny, pz + fz];
            }
        }
        tau
    }

    /// The Coriolis and centrifugal term `C(q, q̇) q̇` (RNEA with `q̈ = 0`, no gravity).
    pub fn coriolis<T: Scalar>(
        &self,
        q: &SVector<T, NV>,
        q_dot: &SVector<T, NV>,
    ) -> SVector<T, NV> {
        self.inverse_dynamics(q, q_dot, &zeros::<T, NV>(), false)
    }
}
