//! The joint-space inertia matrix `M(q)` by the composite-rigid-body algorithm (Featherstone,
//! *Rigid Body Dynamics Algorithms*, §6.2, in ground coordinates, §6.3 for the branch-induced
//! sparsity).

use arrayvec::ArrayVec;
use nalgebra::{Matrix3, SMatrix, SVector};
use pfaff_model::Scalar;

use super::kinematics::{BodyPose, Poses, body_pose, motion_subspace};
use super::model::Body;
use super::spatial::{Inertia, Motion, lift_v, lift3};
use super::{MAX_BODIES, Multibody};

/// Body `b`'s spatial inertia about the world origin at pose `p` (Featherstone eq. 2.63 in
/// ground coordinates): centre of mass `c = p + R c_b`, rotational inertia about it
/// `R I_b Rᵀ`.
#[inline(always)]
pub(crate) fn world_inertia<T: Scalar>(b: &Body, p: &BodyPose<T>) -> Inertia<T> {
    // A body of mass 0 keeps its rotational inertia (a tensor without mass, as the file
    // gives it and Pinocchio uses it); with a zero tensor it is massless.
    if b.is_massless() {
        return Inertia::zero();
    }
    let c = p.pos + p.rot * lift_v::<T>(&b.com);
    // `R I_b Rᵀ + m (|c|² E − c cᵀ)` is symmetric: its upper triangle, mirrored.
    let a = p.rot * lift3::<T>(&b.inertia);
    let (m, cc) = (T::from(b.mass), c.dot(&c));
    let mut i = Matrix3::zeros();
    for r in 0..3 {
        for s in r..3 {
            let rot =
                a[(r, 0)] * p.rot[(s, 0)] + a[(r, 1)] * p.rot[(s, 1)] + a[(r, 2)] * p.rot[(s, 2)];
            let steiner = if r == s {
                cc - c[r] * c[s]
            } else {
                -(c[r] * c[s])
            };
            i[(r, s)] = rot + steiner * m;
            i[(s, r)] = i[(r, s)];
        }
    }
    Inertia { m, h: c * m, i }
}

impl<const NV: usize> Multibody<'_, NV> {
    /// The body spatial inertias `I_i` about the world origin at the given poses.
    pub(crate) fn world_inertias<T: Scalar>(
        &self,
        poses: &super::kinematics::Poses<T>,
    ) -> ArrayVec<Inertia<T>, MAX_BODIES> {
        let mut out = ArrayVec::new();
        for (b, p) in self.model.bodies.iter().zip(poses) {
            out.push(world_inertia(b, p));
        }
        out
    }

    /// The joint-space inertia matrix `M(q)` (full, symmetric) by the composite-rigid-body
    /// algorithm (Featherstone §6.2): composite inertias `I^c_i = I_i + Σ_children I^c_j`, then
    /// `M_ij = S_jᵀ I^c_i S_i` for every ancestor-or-self `j` of `i`.
    ///
    /// Mimic followers have no coordinate: their columns are accumulated into the leader's,
    /// weighted by the multiplier, so the result is `Jᵀ M_bodies J` with `q̇_bodies = J q̇`.
    /// Allocation-free: one forward pass (pose, world inertia, motion subspace per body, into
    /// stack buffers filled in place), one backward pass.
    pub fn mass_matrix<T: Scalar>(&self, q: &SVector<T, NV>) -> SMatrix<T, NV, NV> {
        let bodies = &self.model.bodies;
        let mut poses: Poses<T> = ArrayVec::new();
        let mut composite: ArrayVec<Inertia<T>, MAX_BODIES> = ArrayVec::new();
        let mut subspace: ArrayVec<Motion<T>, MAX_BODIES> = ArrayVec::new();
        let mut column: ArrayVec<Option<(usize, T)>, MAX_BODIES> = ArrayVec::new();
        for body in bodies {
            let pose = body_pose(body, q, body.parent.map(|p| &poses[p]));
            composite.push(world_inertia(body, &pose));
            subspace.push(motion_subspace(body, &pose));
            column.push(body.coord.rate_column(q));
            poses.push(pose);
        }
        // One backward pass: bodies come parents first, so when body `i` is reached every
        // descendant has been added into `composite[i]`, which is then final; it is added into
        // its parent's afterwards (the same sums in the same order as a separate pass).
        let mut m = SMatrix::<T, NV, NV>::zeros();
        for i in (0..bodies.len()).rev() {
            if let Some((ki, wi)) = column[i] {
                let f = composite[i].apply(&subspace[i]);
                let mut j = Some(i);
                while let Some(jj) = j {
                    if let Some((kj, wj)) = column[jj] {
                        let v = subspace[jj].dot(&f) * (wi * wj);
                        m[(ki, kj)] += v;
                        if jj != i {
                            m[(kj, ki)] += v;
                        }
                    }
                    j = bodies[jj].parent;
                }
            }
            if let Some(p) = bodies[i].parent {
                let ci = composite[i];
                composite[p] = composite[p].add(&ci);
            }
        }
        m
    }
}

/// `q̇` as a statically sized vector of zeros (used by the RNEA-based terms).
pub(crate) fn zeros<T: Scalar, const NV: usize>() -> SVector<T, NV> {
    SVector::zeros()
}
