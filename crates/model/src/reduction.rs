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

/// The structure of a null-space basis `S(q)` (eqs. 3–4) known when the robot is built: which
/// columns are a constant unit vector `e_r` (a coordinate that is its own pseudo-velocity, as
/// the joints of an arm, whose velocity no constraint involves).
///
/// It turns the `N × N × K` product `M₂ = Sᵀ M S` of eqs. (5) and (7) into `M S_j` for the
/// other columns only, the unit columns' entries being entries of `M` and `M S` themselves
/// ([`Self::reduced_inertia`]); `Sᵀ f` likewise ([`Self::reduced_forces`]). The other columns
/// stay dense products over all `N` rows: at these sizes the vectorised dense loop is cheaper
/// than one indexed by their few non-zero rows. The factors left out are exact ones and the
/// terms left out exact zeros, so the values are the dense products' up to the order of the
/// sums (rounding).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NullSpacePattern<const K: usize> {
    /// `Some(r)` where column `k` is the constant `e_r`.
    unit: [Option<usize>; K],
}

impl<const K: usize> NullSpacePattern<K> {
    /// The pattern whose column `k` is the constant `e_r` where `unit[k] = Some(r)` (`r < N`
    /// of the basis it is used with, else [`Self::reduced_inertia`] and
    /// [`Self::reduced_forces`] read the column densely).
    pub fn new(unit: [Option<usize>; K]) -> Self {
        Self { unit }
    }

    /// Column `k`'s row if it is a constant unit vector.
    pub fn unit_column(&self, k: usize) -> Option<usize> {
        self.unit.get(k).copied().flatten()
    }

    /// `Sᵀ f` (eqs. 5, 7: the reduced forces `Sᵀ (M Ṡ v + C q̇ + G)`, `d₂ = Sᵀ d`): `f_r` for a
    /// unit column `e_r`, the dense dot product otherwise.
    #[inline(always)]
    pub fn reduced_forces<T: Scalar, const N: usize>(
        &self,
        s: &SMatrix<T, N, K>,
        f: &SVector<T, N>,
    ) -> SVector<T, K> {
        SVector::from_fn(|k, _| match self.unit[k].filter(|&r| r < N) {
            Some(r) => f[r],
            None => s.column(k).dot(f),
        })
    }

    /// `M₂ = Sᵀ M S` (eqs. 5, 7): `U_j = M S_j` for the columns that are not unit vectors, then
    /// the lower triangle of `Sᵀ U` with `(e_a, e_b) ↦ M_ab`, `(e_a, S_j) ↦ U_aj`, mirrored (the
    /// dense product is symmetric up to rounding; [`crate::linalg::Ldlt`] reads the lower
    /// triangle).
    #[inline(always)]
    pub fn reduced_inertia<T: Scalar, const N: usize>(
        &self,
        m: &SMatrix<T, N, N>,
        s: &SMatrix<T, N, K>,
    ) -> SMatrix<T, K, K> {
        let unit: [Option<usize>; K] = core::array::from_fn(|k| self.unit[k].filter(|&r| r < N));
        let mut u = SMatrix::<T, N, K>::zeros();
        for (j, uj) in unit.iter().enumerate() {
            if uj.is_none() {
                u.set_column(j, &(m * s.column(j)));
            }
        }
        let mut m2 = SMatrix::<T, K, K>::zeros();
        for (i, &ui) in unit.iter().enumerate() {
            for (j, &uj) in unit.iter().enumerate().take(i + 1) {
                let value = match (ui, uj) {
                    (Some(a), Some(b)) => m[(a, b)],
                    (Some(a), None) => u[(a, j)],
                    (None, Some(b)) => u[(b, i)],
                    (None, None) => s.column(i).dot(&u.column(j)),
                };
                m2[(i, j)] = value;
                m2[(j, i)] = value;
            }
        }
        m2
    }
}

/// What a robot that knows the structure of its `S(q)` hands the reduction at `(q, v)`
/// ([`crate::PfaffianSystem::structured_reduction`]): eq. (7)'s `M₂ = Sᵀ M S`, the reduced
/// forces `Sᵀ (M Ṡ v + C(q, q̇) q̇ + G)` with `q̇ = S v` (the bias `C₂ v + G₂` without the
/// actuator's `B̄₁ K_v v`) and `B̄₁ = Sᵀ B` (eq. 5). `forces` is zero where only `q` was given
/// ([`crate::PfaffianSystem::structured_inertia_input`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructuredReduction<T: Scalar, const K: usize> {
    /// `M₂ = Sᵀ M S` (eqs. 5, 7).
    pub m2: SMatrix<T, K, K>,
    /// `Sᵀ (M Ṡ v + C(q, q̇) q̇ + G(q, q̇))` (eqs. 5, 7).
    pub forces: SVector<T, K>,
    /// `B̄₁ = Sᵀ B` (eq. 5).
    pub b1: SMatrix<T, K, K>,
}
