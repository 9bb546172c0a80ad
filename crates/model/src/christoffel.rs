//! The Christoffel-symbol Coriolis matrix, from `M(q)` and its derivatives.

use nalgebra::{SMatrix, SVector};
use num_dual::Dual;

use crate::Scalar;

/// `C(q, q̇)` of eq. (1) in Christoffel form, from the inertia matrix alone:
/// `C_ij = Σ_k Γ_ijk q̇_k`, `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`.
///
/// With this factorization `Ṁ − 2C` is skew-symmetric. `inertia` must be the robot's `M(q)`
/// evaluated at one more dual level (pass `|q| self.inertia_matrix(q)`); its partial
/// derivatives `∂M/∂q_k` are taken by forward-mode AD, `N` passes.
pub fn christoffel_coriolis<T: Scalar, const N: usize>(
    inertia: impl Fn(&SVector<Dual<T>, N>) -> SMatrix<Dual<T>, N, N>,
    q: &SVector<T, N>,
    q_dot: &SVector<T, N>,
) -> SMatrix<T, N, N> {
    // dm[k] = ∂M/∂q_k
    let dm: [SMatrix<T, N, N>; N] = core::array::from_fn(|k| {
        let qd = SVector::<Dual<T>, N>::from_fn(|i, _| {
            Dual::new(q[i], if i == k { T::one() } else { T::zero() })
        });
        inertia(&qd).map(|x| x.eps)
    });
    let half = T::from(0.5);
    SMatrix::<T, N, N>::from_fn(|i, j| {
        let mut acc = T::zero();
        for (k, dmk) in dm.iter().enumerate() {
            let gamma = (dmk[(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * half;
            acc += gamma * q_dot[k];
        }
        acc
    })
}

/// The Coriolis/centripetal forces `C(q, q̇) q̇` of eq. (1) for the Christoffel `C` of
/// [`christoffel_coriolis`], without forming `C`: from the kinetic energy `T = ½ q̇ᵀ M q̇`,
/// `C q̇ = Ṁ q̇ − ∂T/∂q`, i.e. `(C q̇)_i = Σ_jk Γ_ijk q̇_j q̇_k` with
/// `Σ_jk ½ (∂_k M_ij + ∂_j M_ik) q̇_j q̇_k = (Ṁ q̇)_i` and `Σ_jk ½ ∂_i M_jk q̇_j q̇_k = ∂T/∂q_i`.
///
/// `N + 1` forward-mode passes over `M` (one along `q̇` for `Ṁ`, one per coordinate for
/// `∂M/∂q_i`), and `O(N²)` arithmetic per pass: no `N³` sum over Christoffel symbols.
/// `inertia` is the robot's `M(q)` one dual level up, as for [`christoffel_coriolis`].
pub fn christoffel_coriolis_forces<T: Scalar, const N: usize>(
    inertia: impl Fn(&SVector<Dual<T>, N>) -> SMatrix<Dual<T>, N, N>,
    q: &SVector<T, N>,
    q_dot: &SVector<T, N>,
) -> SVector<T, N> {
    let along = q.zip_map(q_dot, Dual::new);
    let m_dot = inertia(&along).map(|x| x.eps);
    let half = T::from(0.5);
    let mut forces = m_dot * q_dot;
    for i in 0..N {
        let qd = SVector::<Dual<T>, N>::from_fn(|k, _| {
            Dual::new(q[k], if k == i { T::one() } else { T::zero() })
        });
        let dm = inertia(&qd).map(|x| x.eps);
        forces[i] -= q_dot.dot(&(dm * q_dot)) * half;
    }
    forces
}
