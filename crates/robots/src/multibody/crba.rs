//! The joint-space inertia matrix `M(q)` by the composite-rigid-body algorithm (Featherstone,
//! *Rigid Body Dynamics Algorithms*, §6.2, in ground coordinates, §6.3 for the branch-induced
//! sparsity).

use arrayvec::ArrayVec;
use nalgebra::{SMatrix, SVector};
use pfaff_model::Scalar;

use super::kinematics::{body_poses, motion_subspace};
use super::spatial::{Inertia, lift_v};
use super::{MAX_BODIES, Multibody};

impl<const NV: usize> Multibody<'_, NV> {
    /// The body spatial inertias `I_i` about the world origin at the given poses.
    pub(crate) fn world_inertias<T: Scalar>(
        &self,
        poses: &super::kinematics::Poses<T>,
    ) -> ArrayVec<Inertia<T>, MAX_BODIES> {
        self.model
            .bodies
            .iter()
            .zip(poses)
            .map(|(b, p)| {
                // A body of mass 0 keeps its rotational inertia (a tensor without mass, as the
                // file gives it and Pinocchio uses it); with a zero tensor it is massless.
                if b.mass == 0.0 && b.inertia == nalgebra::Matrix3::zeros() {
                    return Inertia::zero();
                }
                let c = p.pos + p.rot * lift_v::<T>(&b.com);
                let i_c = p.rot * super::spatial::lift3::<T>(&b.inertia) * p.rot.transpose();
                Inertia::from_body(b.mass, &c, &i_c)
            })
            .collect()
    }

    /// The joint-space inertia matrix `M(q)` (full, symmetric) by the composite-rigid-body
    /// algorithm (Featherstone §6.2): composite inertias `I^c_i = I_i + Σ_children I^c_j`, then
    /// `M_ij = S_jᵀ I^c_i S_i` for every ancestor-or-self `j` of `i`.
    ///
    /// Mimic followers have no coordinate: their columns are accumulated into the leader's,
    /// weighted by the multiplier, so the result is `Jᵀ M_bodies J` with `q̇_bodies = J q̇`.
    /// Allocation-free.
    pub fn mass_matrix<T: Scalar>(&self, q: &SVector<T, NV>) -> SMatrix<T, NV, NV> {
        let bodies = &self.model.bodies;
        let poses = body_poses(self.model, q);
        let mut composite = self.world_inertias(&poses);
        for i in (0..bodies.len()).rev() {
            if let Some(p) = bodies[i].parent {
                let ci = composite[i];
                composite[p] = composite[p].add(&ci);
            }
        }
        let subspace: ArrayVec<_, MAX_BODIES> = bodies
            .iter()
            .zip(&poses)
            .map(|(b, p)| motion_subspace(b, p))
            .collect();
        let mut m = SMatrix::<T, NV, NV>::zeros();
        for i in 0..bodies.len() {
            let Some((ki, wi)) = bodies[i].coord.rate_column(q) else {
                continue;
            };
            let f = composite[i].apply(&subspace[i]);
            let mut j = Some(i);
            while let Some(jj) = j {
                if let Some((kj, wj)) = bodies[jj].coord.rate_column(q) {
                    let v = subspace[jj].dot(&f) * (wi * wj);
                    m[(ki, kj)] += v;
                    if jj != i {
                        m[(kj, ki)] += v;
                    }
                }
                j = bodies[jj].parent;
            }
        }
        m
    }
}

/// `q̇` as a statically sized vector of zeros (used by the RNEA-based terms).
pub(crate) fn zeros<T: Scalar, const NV: usize>() -> SVector<T, NV> {
    SVector::zeros()
}
