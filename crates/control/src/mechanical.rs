//! The reduced dynamics of a [`PfaffianSystem`] with an [`Actuator`], eqs. (5)–(8), as a
//! [`ControlAffine`] system on `x = [q; v]`; `Ṡ` along `q̇ = S v` by forward-mode AD.

use nalgebra::{SMatrix, SVector};
use num_dual::Dual;
use pfaff_model::{
    Actuator, ControlAffine, PfaffianSystem, ReducedMatrices, Scalar, join_state, linalg, reduce,
    split_state,
};

/// `Ṡ = Σ_k ∂S/∂q_k q̇_k` with `q̇ = S(q) v`: one dual pass seeding `q + ε S(q) v`.
#[inline(always)]
pub fn null_space_basis_dot<T, Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<T, N>,
    v: &SVector<T, K>,
) -> (SMatrix<T, N, K>, SMatrix<T, N, K>)
where
    T: Scalar,
    Sys: PfaffianSystem<N, M, K>,
{
    let s = sys.null_space_basis(q);
    let q_dot = s * v;
    let qd = SVector::<Dual<T>, N>::from_fn(|i, _| Dual::new(q[i], q_dot[i]));
    let sd = sys.null_space_basis(&qd);
    (s, sd.map(|d| d.eps))
}

/// The reduced matrices `M₂`, `C₂`, `B₂`, `B̄₁` and the reduced known forces `G₂ = Sᵀ G` of
/// eq. (7) at `(q, v)`, with `Ṡ` by AD.
#[inline(always)]
pub fn reduced_matrices<T, Sys, Act, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    actuator: &Act,
    q: &SVector<T, N>,
    v: &SVector<T, K>,
) -> ReducedMatrices<T, K>
where
    T: Scalar,
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    const { assert!(N == M + K, "K = N - M") };
    let (s, s_dot) = null_space_basis_dot::<T, Sys, N, M, K>(sys, q, v);
    let q_dot = s * v;
    let m = sys.inertia_matrix(q);
    let c = sys.coriolis_matrix(q, &q_dot);
    let b = sys.input_matrix(q);
    let g = sys.generalized_forces(q, &q_dot);
    reduce(&m, &c, &b, &s, &s_dot, &g, actuator)
}

/// `M₂` (eq. 7) and the reduced bias `C₂ v + G₂` (eq. 8's drift is `−M₂⁻¹` times it) at
/// `(q, v)`, from the product `C(q, q̇) q̇ + G` ([`PfaffianSystem::bias_forces`]) rather than
/// the matrix: `C₂ v = Sᵀ (M Ṡ v + C(q, q̇) q̇) + B̄₁ K_v v` with `q̇ = S v`. The same values
/// as [`reduced_matrices`] (up to rounding), for one `C q̇` instead of `C`.
///
/// For a robot whose `C` is the Christoffel matrix of `M`
/// ([`PfaffianSystem::CORIOLIS_IS_CHRISTOFFEL`]) `C q̇` is not asked for at all:
/// `Sᵀ (M Ṡ v + C q̇) = Sᵀ (Ṁ q̇ + M Ṡ v) − ½ [∂(q̇ᵀ M q̇)/∂q · S_j]_j`. One dual pass of `M`
/// along each column `S_j` gives `M` and `∂M/∂S_j`, hence `Ṁ = Σ_j v_j ∂M/∂S_j` (`q̇ = S v`)
/// and the second term; one dual pass of `S` along `q̇` gives `Ṡ v`: `K` passes over `M`,
/// `O(K N²)` in all.
#[inline(always)]
pub fn reduced_inertia_and_bias<T, Sys, Act, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    actuator: &Act,
    q: &SVector<T, N>,
    v: &SVector<T, K>,
) -> (SMatrix<T, K, K>, SVector<T, K>)
where
    T: Scalar,
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    let parts = reduced_velocity_inertia_bias::<T, Sys, Act, N, M, K>(sys, actuator, q, v);
    (parts.m2, parts.bias)
}

/// What [`reduced_velocity_inertia_bias`] computes: `M₂`, `C₂ v + G₂`, and the `q̇ = S v` and
/// `B̄₁ = Sᵀ B` it needs on the way (callers reuse them rather than recompute them).
pub(crate) struct ReducedParts<T: Scalar, const N: usize, const K: usize> {
    pub(crate) q_dot: SVector<T, N>,
    pub(crate) b1: SMatrix<T, K, K>,
    pub(crate) m2: SMatrix<T, K, K>,
    pub(crate) bias: SVector<T, K>,
}

/// `q̇ = S v`, `B̄₁`, `M₂` and `C₂ v + G₂`: [`reduced_inertia_and_bias`] with what it computes
/// on the way.
#[inline(always)]
pub(crate) fn reduced_velocity_inertia_bias<
    T,
    Sys,
    Act,
    const N: usize,
    const M: usize,
    const K: usize,
>(
    sys: &Sys,
    actuator: &Act,
    q: &SVector<T, N>,
    v: &SVector<T, K>,
) -> ReducedParts<T, N, K>
where
    T: Scalar,
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    const { assert!(N == M + K, "K = N - M") };
    // B̄₁ = Sᵀ B (eq. 5) and its velocity term B̄₁ K_v v (eq. 7).
    let input_terms = |s: &SMatrix<T, N, K>| {
        let b1 = pfaff_model::reduction::reduced_input(s, &sys.input_matrix(q));
        let velocity = b1 * (pfaff_model::lift::<T, K, K>(&actuator.velocity_gain()) * v);
        (b1, velocity)
    };
    if Sys::CORIOLIS_IS_CHRISTOFFEL && K > 0 {
        let s = sys.null_space_basis(q);
        let q_dot = s * v;
        // Ṡ v: one dual pass of S along q̇.
        let along = q.zip_map(&q_dot, Dual::new);
        let s_along = sys.null_space_basis(&along);
        let sdot_v = SVector::<T, N>::from_fn(|i, _| {
            let mut acc = T::zero();
            for k in 0..K {
                acc += s_along[(i, k)].eps * v[k];
            }
            acc
        });
        // ∂M/∂S_j (one dual pass of M along each column of S; the first also gives M), and
        // r_j = (∂M/∂S_j) q̇. Since q̇ = Σ_j v_j S_j, Ṁ q̇ = Σ_j v_j r_j: no pass along q̇.
        let mut m = SMatrix::<T, N, N>::zeros();
        let mut r = [SVector::<T, N>::zeros(); K];
        for (j, rj) in r.iter_mut().enumerate() {
            let qj = SVector::<Dual<T>, N>::from_fn(|i, _| Dual::new(q[i], s[(i, j)]));
            let dm = sys.inertia_matrix(&qj);
            if j == 0 {
                m = SMatrix::from_fn(|a, b| dm[(a, b)].re);
            }
            *rj = SVector::from_fn(|a, _| {
                let mut acc = T::zero();
                for b in 0..N {
                    acc += dm[(a, b)].eps * q_dot[b];
                }
                acc
            });
        }
        // Ṁ q̇ + M Ṡ v + G: d/dt (M S v) with v held, plus the known forces.
        let g = sys.generalized_forces(q, &q_dot);
        let forces = SVector::<T, N>::from_fn(|a, _| {
            let mut acc = g[a];
            for (j, rj) in r.iter().enumerate() {
                acc += rj[a] * v[j];
            }
            for b in 0..N {
                acc += m[(a, b)] * sdot_v[b];
            }
            acc
        });
        // Sᵀ (Ṁ q̇ + M Ṡ v + G) − ½ ∂(q̇ᵀ M q̇)/∂q · S_j, with ½ q̇ᵀ (∂M/∂S_j) q̇ = ½ q̇ · r_j.
        let half = T::from(0.5);
        let (b1, mut bias) = input_terms(&s);
        for (j, rj) in r.iter().enumerate() {
            bias[j] += s.column(j).dot(&forces) - q_dot.dot(rj) * half;
        }
        // M₂ = Sᵀ M S (eq. 7).
        let ms = m * s;
        let m2 = s.transpose() * ms;
        return ReducedParts {
            q_dot,
            b1,
            m2,
            bias,
        };
    }
    let (s, s_dot) = null_space_basis_dot::<T, Sys, N, M, K>(sys, q, v);
    let q_dot = s * v;
    let m = sys.inertia_matrix(q);
    let m2 = pfaff_model::reduction::reduced_inertia(&m, &s);
    let forces = m * (s_dot * v) + sys.bias_forces(q, &q_dot);
    let reduced_forces = s.transpose() * forces;
    let (b1, velocity) = input_terms(&s);
    let bias = reduced_forces + velocity;
    ReducedParts {
        q_dot,
        b1,
        m2,
        bias,
    }
}

/// `M₂⁻¹ B₂` (eqs. 7, 8: the input fields' lower block) at `q`, from `M`, `B` and `S` only;
/// `None` if `M₂` is not positive definite (`L D Lᵀ` with positive pivots).
#[inline(always)]
pub fn reduced_input_acceleration<T, Sys, Act, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    actuator: &Act,
    q: &SVector<T, N>,
) -> Option<SMatrix<T, K, K>>
where
    T: Scalar,
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    let s = sys.null_space_basis(q);
    let m2 = pfaff_model::reduction::reduced_inertia(&sys.inertia_matrix(q), &s);
    let b2 = pfaff_model::reduction::reduced_input(&s, &sys.input_matrix(q))
        * pfaff_model::lift::<T, K, K>(&actuator.input_gain());
    linalg::solve_spd(&m2, &b2)
}

/// A mechanical system reduced to the companion form (8):
/// `f(x) = [S v; −M₂⁻¹ (C₂ v + G₂)]`, `g(x) = [0; M₂⁻¹ B₂]`, `x = [q; v]` (`G₂ = Sᵀ G`, zero
/// in the paper's form).
///
/// `NX = N + K` is checked at compile time. An `M₂` that is not positive definite (singular)
/// yields non-finite values, which the engine reports as [`crate::ControlError::NonFinite`].
#[derive(Debug, Clone, Copy)]
pub struct Reduced<'a, Sys, Act, const N: usize, const M: usize, const K: usize> {
    /// The mechanical system (eqs. 1–4).
    pub system: &'a Sys,
    /// Its actuators (eq. 6).
    pub actuator: &'a Act,
}

impl<'a, Sys, Act, const N: usize, const M: usize, const K: usize> Reduced<'a, Sys, Act, N, M, K>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    /// The reduction of `system` driven by `actuator`.
    pub fn new(system: &'a Sys, actuator: &'a Act) -> Self {
        Self { system, actuator }
    }
}

impl<Sys, Act, const N: usize, const M: usize, const K: usize> Reduced<'_, Sys, Act, N, M, K>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    /// The unstructured term of eq. (8), `ξ(x, t) = [0; −M₂⁻¹ d₂]` with `d₂ = Sᵀ d` (eqs. 5, 7),
    /// for a disturbance `d` given as generalized forces (eq. 1). `None` if `M₂` is singular.
    pub fn disturbance_field<const NX: usize>(
        &self,
        x: &SVector<f64, NX>,
        d: &SVector<f64, N>,
    ) -> Option<SVector<f64, NX>> {
        let (q, _v) = split_state::<f64, N, K, NX>(x);
        let s = self.system.null_space_basis(&q);
        let m2 = pfaff_model::reduction::reduced_inertia(&self.system.inertia_matrix(&q), &s);
        let d2 = pfaff_model::reduction::reduced_disturbance(&s, d);
        let a = linalg::solve(&m2, &d2)?;
        Some(join_state(&SVector::<f64, N>::zeros(), &(-a)))
    }
}

impl<Sys, Act, const N: usize, const M: usize, const K: usize, const NX: usize> ControlAffine<NX, K>
    for Reduced<'_, Sys, Act, N, M, K>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    #[inline(always)]
    fn drift<T: Scalar>(&self, x: &SVector<T, NX>) -> SVector<T, NX> {
        let (q, v) = split_state::<T, N, K, NX>(x);
        // eq. (8) from `C₂ v + G₂` directly (`C₂` itself is never formed: see
        // [`reduced_inertia_and_bias`]), solved with the `L D Lᵀ` factorization of the SPD
        // `M₂`, whose only decisions are its positive pivots.
        let ReducedParts {
            q_dot, m2, bias, ..
        } = reduced_velocity_inertia_bias::<T, Sys, Act, N, M, K>(
            self.system,
            self.actuator,
            &q,
            &v,
        );
        let v_dot = linalg::solve_spd(&m2, &bias)
            .map(|a| -a)
            .unwrap_or_else(|| SVector::from_element(T::from(f64::NAN)));
        join_state(&q_dot, &v_dot)
    }

    #[inline(always)]
    fn input_fields<T: Scalar>(&self, x: &SVector<T, NX>) -> SMatrix<T, NX, K> {
        let (q, _v) = split_state::<T, N, K, NX>(x);
        let s = self.system.null_space_basis(&q);
        let m2 = pfaff_model::reduction::reduced_inertia(&self.system.inertia_matrix(&q), &s);
        let b1 = pfaff_model::reduction::reduced_input(&s, &self.system.input_matrix(&q));
        let b2 = b1 * pfaff_model::lift::<T, K, K>(&self.actuator.input_gain());
        let g =
            linalg::solve_spd(&m2, &b2).unwrap_or_else(|| SMatrix::from_element(T::from(f64::NAN)));
        let mut out = SMatrix::<T, NX, K>::zeros();
        out.fixed_rows_mut::<K>(N).copy_from(&g);
        out
    }
}
