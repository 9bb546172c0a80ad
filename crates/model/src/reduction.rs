//! The reduced dynamics, eqs. (5) and (7), as pure formulas.
//!
//! `Ṡ` is an input here: `pfaff-control` computes it by AD along `q̇ = S v` and calls these.

use nalgebra::{SMatrix, SVector};

use crate::{Actuator, Scalar, lift};

/// The reduced matrices of eq. (7), with the known forces of eq. (1) extended:
/// `M₂ v̇ + C₂ v + G₂ + d₂ = B₂ u_a` (the paper's form has `G₂ = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedMatrices<T: Scalar, const K: usize> {
    /// `M₂ = M̄₁ = Sᵀ M S` (eqs. 5, 7).
    pub m2: SMatrix<T, K, K>,
    /// `C₂ = Sᵀ (M Ṡ + C S) + Sᵀ B K_v` (eq. 7; `K_v = k₂ X` for the DC motor).
    pub c2: SMatrix<T, K, K>,
    /// `B₂ = Sᵀ B K_u` (eq. 7; `K_u = k₁ I` for the DC motor).
    pub b2: SMatrix<T, K, K>,
    /// `B̄₁ = Sᵀ B` (eq. 5), kept because `d₂ = B̄₁ (…)` for wheel-level disturbances.
    pub b1: SMatrix<T, K, K>,
    /// `G₂ = Sᵀ G(q, q̇)`: the known generalized forces (gravity, springs, known friction)
    /// reduced like `d` in eq. (5). Zero for the paper's robots.
    pub g2: SVector<T, K>,
}

impl<T: Scalar, const K: usize> ReducedMatrices<T, K> {
    /// The drift acceleration of eq. (8), `−M₂⁻¹ (C₂ v + G₂)`; `None` if `M₂` is singular.
    #[inline(always)]
    pub fn drift_acceleration(&self, v: &SVector<T, K>) -> Option<SVector<T, K>> {
        crate::linalg::solve(&self.m2, &(self.c2 * v + self.g2)).map(|a| -a)
    }
}

/// Reduced inertia `M̄₁ = Sᵀ M S` (eq. 5).
#[inline(always)]
pub fn reduced_inertia<T: Scalar, const N: usize, const K: usize>(
    m: &SMatrix<T, N, N>,
    s: &SMatrix<T, N, K>,
) -> SMatrix<T, K, K> {
    s.transpose() * (m * s)
}

/// Reduced Coriolis matrix `C̄₁ = Sᵀ (M Ṡ + C S)` (eq. 5).
#[inline(always)]
pub fn reduced_coriolis<T: Scalar, const N: usize, const K: usize>(
    m: &SMatrix<T, N, N>,
    c: &SMatrix<T, N, N>,
    s: &SMatrix<T, N, K>,
    s_dot: &SMatrix<T, N, K>,
) -> SMatrix<T, K, K> {
    s.transpose() * (m * s_dot + c * s)
}

/// Reduced input matrix `B̄₁ = Sᵀ B` (eq. 5).
#[inline(always)]
pub fn reduced_input<T: Scalar, const N: usize, const K: usize>(
    s: &SMatrix<T, N, K>,
    b: &SMatrix<T, N, K>,
) -> SMatrix<T, K, K> {
    s.transpose() * b
}

/// Reduced disturbance `d̄₁ = Sᵀ d` (eq. 5; `d₂ = d̄₁`, eq. 7).
#[inline(always)]
pub fn reduced_disturbance<const N: usize, const K: usize>(
    s: &SMatrix<f64, N, K>,
    d: &SVector<f64, N>,
) -> SVector<f64, K> {
    s.transpose() * d
}

/// Reduced known forces `G₂ = Sᵀ G` (eq. 5 applied to the `G` of eq. 1 extended).
#[inline(always)]
pub fn reduced_generalized_forces<T: Scalar, const N: usize, const K: usize>(
    s: &SMatrix<T, N, K>,
    g: &SVector<T, N>,
) -> SVector<T, K> {
    s.transpose() * g
}

/// Eq. (7): `M₂ = Sᵀ M S`, `C₂ = Sᵀ(M Ṡ + C S) + B̄₁ K_v`, `B₂ = B̄₁ K_u`, `G₂ = Sᵀ G`, given
/// `M, C, B, S, Ṡ, G` at one state and the actuator of eq. (6). `G = 0` is the paper's form.
#[inline(always)]
pub fn reduce<T: Scalar, A: Actuator<K>, const N: usize, const K: usize>(
    m: &SMatrix<T, N, N>,
    c: &SMatrix<T, N, N>,
    b: &SMatrix<T, N, K>,
    s: &SMatrix<T, N, K>,
    s_dot: &SMatrix<T, N, K>,
    g: &SVector<T, N>,
    actuator: &A,
) -> ReducedMatrices<T, K> {
    let b1 = reduced_input(s, b);
    let m2 = reduced_inertia(m, s);
    let c2 = reduced_coriolis(m, c, s, s_dot) + b1 * lift::<T, K, K>(&actuator.velocity_gain());
    let b2 = b1 * lift::<T, K, K>(&actuator.input_gain());
    let g2 = reduced_generalized_forces(s, g);
    ReducedMatrices { m2, c2, b2, b1, g2 }
}
