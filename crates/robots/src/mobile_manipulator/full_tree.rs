//! The mobile manipulator with its wheel joints kept as coordinates and the two rolling
//! constraints added: `NF = N + 2` coordinates, three constraints, the same `K`. It exists to
//! check that [`super::MobileManipulator`]'s `M = Tᵀ M_f T` is the whole kinetic energy: both
//! reduce (eqs. 5–8) to the same `M₂`, `C₂ v + G₂` and `B₂`.

use nalgebra::{SMatrix, SVector};
use pfaff_model::{PfaffianSystem, Scalar, christoffel_coriolis, lift};

use super::MobileManipulator;

/// `q_f = [x₀, y₀, φ, …tree coordinates…]` with the rolling constraints
/// `θ̇_R = s_R (cos φ ẋ₀ + sin φ ẏ₀ + b φ̇)/r`, `θ̇_L = s_L (cos φ ẋ₀ + sin φ ẏ₀ − b φ̇)/r`
/// and no lateral slip (eq. 47).
#[derive(Debug, Clone, Copy)]
pub struct FullTree<'a, const N: usize, const K: usize, const NF: usize> {
    /// The robot whose tree this is.
    pub robot: &'a MobileManipulator<N, K, NF>,
}

impl<const N: usize, const K: usize, const NF: usize> FullTree<'_, N, K, NF> {
    /// The reduced configuration `q` of a full one (wheel angles dropped).
    pub fn reduced_configuration<T: Scalar>(&self, qf: &SVector<T, NF>) -> SVector<T, N> {
        let mut q = SVector::<T, N>::zeros();
        for i in 0..3 {
            q[i] = qf[i];
        }
        for (a, &i) in self.robot.arm_index.iter().enumerate() {
            q[3 + a] = qf[i];
        }
        q
    }
}

impl<const N: usize, const K: usize, const NF: usize> PfaffianSystem<NF, 3, K>
    for FullTree<'_, N, K, NF>
{
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, NF>) -> SMatrix<T, NF, NF> {
        self.robot.tree().mass_matrix(q)
    }

    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, NF>,
        q_dot: &SVector<T, NF>,
    ) -> SMatrix<T, NF, NF> {
        christoffel_coriolis(|qd| self.robot.tree().mass_matrix(qd), q, q_dot)
    }

    fn input_matrix<T: Scalar>(&self, _q: &SVector<T, NF>) -> SMatrix<T, NF, K> {
        lift(&self.robot.input_placement())
    }

    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, NF>) -> SMatrix<T, 3, NF> {
        let (s, c) = q[2].sin_cos();
        let mut a = SMatrix::<T, 3, NF>::zeros();
        a[(0, 0)] = -s;
        a[(0, 1)] = c;
        let (r, b) = (self.robot.r, self.robot.b);
        // Each rolling row is scaled to `s r θ̇ − (cos φ ẋ₀ + sin φ ẏ₀ ± b φ̇) = 0` (s = ±1 the
        // wheel axis' sign), the contact point's longitudinal slip velocity, so that its
        // multiplier λ is the longitudinal ground force on that wheel in N.
        for (w, turn) in [(0, b), (1, -b)] {
            a[(1 + w, self.robot.wheel_index[w])] = T::from(self.robot.sign[w] * r);
            a[(1 + w, 0)] = -c;
            a[(1 + w, 1)] = -s;
            a[(1 + w, 2)] = T::from(-turn);
        }
        a
    }

    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, NF>) -> SMatrix<T, NF, K> {
        self.robot.full_null_space(&self.reduced_configuration(q))
    }

    fn generalized_forces<T: Scalar>(
        &self,
        q: &SVector<T, NF>,
        _q_dot: &SVector<T, NF>,
    ) -> SVector<T, NF> {
        self.robot.tree().gravity(q)
    }
}
