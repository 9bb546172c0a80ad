//! [`PfaffianSystem`] for the mobile manipulator: `M = Tᵀ M_f T`, `C` by Christoffel symbols
//! of `M`, `G = Tᵀ G_f`, `B = Tᵀ E`, `A = [−sin φ, cos φ, 0 …]` (eqs. 1–4, 47).

use nalgebra::{SMatrix, SVector};
use pfaff_model::{PfaffianSystem, Scalar, christoffel_coriolis, lift};

use super::MobileManipulator;

impl<const N: usize, const K: usize, const NF: usize> PfaffianSystem<N, 1, K>
    for MobileManipulator<N, K, NF>
{
    /// `M(q) = Tᵀ M_f(q_f) T` (eq. 1): the kinetic energy of every link, wheels spinning at
    /// the rolling rates.
    #[inline(always)]
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        let t = self.rolling_map(q);
        let mf = self.tree().mass_matrix(&self.full_configuration(q));
        t.transpose() * (mf * t)
    }

    /// `C(q, q̇)` in Christoffel form from `M(q)` by AD (`N` dual passes).
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        q_dot: &SVector<T, N>,
    ) -> SMatrix<T, N, N> {
        christoffel_coriolis(|qd| self.inertia_matrix(qd), q, q_dot)
    }

    /// `B(q) = Tᵀ E`: wheel torques through the rolling map, arm torques on their joints.
    #[inline(always)]
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        self.rolling_map(q).transpose() * lift::<T, NF, K>(&self.input_placement())
    }

    /// `A(q) = [−sin φ, cos φ, 0, …]` (eq. 47): no lateral slip of the axle midpoint.
    #[inline(always)]
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, 1, N> {
        let (s, c) = q[2].sin_cos();
        let mut a = SMatrix::<T, 1, N>::zeros();
        a[(0, 0)] = -s;
        a[(0, 1)] = c;
        a
    }

    /// `S(q)`: `[cos φ, 0; sin φ, 0; 0, 1]` for the base (eq. 47), the identity for the arm.
    #[inline(always)]
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        let (s, c) = q[2].sin_cos();
        let mut sm = SMatrix::<T, N, K>::zeros();
        sm[(0, 0)] = c;
        sm[(1, 0)] = s;
        sm[(2, 1)] = T::one();
        for a in 0..N - 3 {
            sm[(3 + a, 2 + a)] = T::one();
        }
        sm
    }

    /// `G(q) = Tᵀ G_f(q_f)`: gravity (`g = 9.81 m/s²` along `−z`) on every link.
    #[inline(always)]
    fn generalized_forces<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        _q_dot: &SVector<T, N>,
    ) -> SVector<T, N> {
        let g = self.tree().gravity(&self.full_configuration(q));
        self.rolling_map(q).transpose() * g
    }
}
