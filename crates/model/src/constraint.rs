//! Constraint forces `λ` and the constrained acceleration `q̈` of eq. (1).
//!
//! Eq. (1) as printed, with the known forces `G` of [`PfaffianSystem::generalized_forces`]:
//!
//! ```text
//! M(q) q̈ + C(q, q̇) q̇ + G(q, q̇) + d = B(q) τ − Aᵀ(q) λ,        A(q) q̇ = 0        (1), (2)
//! ```
//!
//! Differentiating (2) along the motion gives `A q̈ + Ȧ q̇ = 0`. With `F = B τ − C q̇ − G − d`,
//! `q̈ = M⁻¹ (F − Aᵀ λ)`, so
//!
//! ```text
//! λ  = (A M⁻¹ Aᵀ)⁻¹ (A M⁻¹ F + Ȧ q̇)
//! q̈  = M⁻¹ (F − Aᵀ λ)
//! ```
//!
//! `Ȧ q̇ = Σ_k ∂(A q̇)/∂q_k q̇_k` (with `q̇` held fixed) is one forward-mode pass of
//! [`PfaffianSystem::constraint_matrix`] on `q + ε q̇` (`num_dual::Dual<f64>`).
//!
//! **Sign convention: eq. (1) as printed**, `−Aᵀ λ` on the right. `λ` is the force the
//! constraints exert along `−Aᵀ`; for the paper's WMR (`A = [−sin φ, cos φ, 0]`, eq. 47) the
//! ground pushes the wheels sideways with the force `−λ` along the body's left normal
//! `[−sin φ, cos φ]`, i.e. `λ > 0` is a push to the robot's right.
//!
//! Everything is `f64` and statically sized: no heap allocation.

use nalgebra::{Cholesky, SMatrix, SVector};
use num_dual::Dual;

use crate::{ModelError, PfaffianSystem};

/// The smallest `min Lᵢᵢ² / max Lᵢᵢ²` accepted of the Cholesky factors of `M` and `A M⁻¹ Aᵀ`
/// (a condition-number estimate of `1e14`): below it the solve is reported as
/// [`ModelError::NotPositiveDefinite`] instead of returning meaningless forces.
pub const PIVOT_RATIO_TOLERANCE: f64 = 1e-14;

/// `λ` of eq. (1): the constraint forces that keep `A(q) q̇ = 0` (eq. 2) under the torques
/// `τ` and the disturbance `d`.
///
/// ```text
/// λ = (A M⁻¹ Aᵀ)⁻¹ (A M⁻¹ (B τ − C q̇ − G − d) + Ȧ q̇)
/// ```
///
/// Sign convention: eq. (1) as printed, `M q̈ + C q̇ + G + d = B τ − Aᵀ λ`. `τ` are the actuator
/// torques (after the actuator model, e.g. `τ = k₁ u_a − k₂ X v` of eq. 6), `d` the known
/// `q`-space disturbance and friction forces, added on the left of eq. (1) like `G`.
/// `Ȧ q̇` comes from one forward-mode AD pass of `A(q)` along `q̇`.
///
/// `q̇` need not satisfy `A q̇ = 0`: `λ` is the force that makes `A q̈ + Ȧ q̇ = 0` at this state.
///
/// # Errors
///
/// [`ModelError::NonFinite`] naming the input (`q`, `q_dot`, `tau`, `d`) or the model matrix
/// (`M(q)`, `C(q, q_dot)`, `B(q)`, `A(q)`, `G(q, q_dot)`, `dA/dt`) with a non-finite entry;
/// [`ModelError::NotPositiveDefinite`] if `A M⁻¹ Aᵀ` (i.e. `A(q)` rank deficient) is singular
/// (see [`PIVOT_RATIO_TOLERANCE`]). A singular `M(q)` (massless wheels or links) is no error
/// by itself: `q̈` and `λ` then come from the null-space form (`M₂ = Sᵀ M S` and `A Aᵀ`, the
/// same values wherever both forms exist), and the error names `S^T M S` when a motion the
/// constraints allow has no mass, `A A^T` when `A` is rank deficient, or `M(q)` when `S(q)`
/// is not finite.
pub fn constraint_forces<Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
    tau: &SVector<f64, K>,
    d: &SVector<f64, N>,
) -> Result<SVector<f64, M>, ModelError>
where
    Sys: PfaffianSystem<N, M, K>,
{
    constrained_acceleration_stabilized(sys, q, q_dot, tau, d, 0.0).map(|(_, lambda)| lambda)
}

/// The acceleration `q̈` of eq. (1) together with `λ` ([`constraint_forces`], same inputs and
/// sign convention), for simulating eq. (1) itself in `q`-space (index-reduced DAE):
/// `q̈ = M⁻¹ (B τ − C q̇ − G − d − Aᵀ λ)`, which satisfies `A q̈ + Ȧ q̇ = 0`.
///
/// # Errors
///
/// As [`constraint_forces`].
pub fn constrained_acceleration<Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
    tau: &SVector<f64, K>,
    d: &SVector<f64, N>,
) -> Result<(SVector<f64, N>, SVector<f64, M>), ModelError>
where
    Sys: PfaffianSystem<N, M, K>,
{
    constrained_acceleration_stabilized(sys, q, q_dot, tau, d, 0.0)
}

/// [`constrained_acceleration`] with Baumgarte stabilization of the velocity constraint:
/// `q̈` and `λ` satisfy `A q̈ + Ȧ q̇ + 2α A q̇ = 0`, so a constraint violation `A q̇` (from
/// integration error) decays like `e^{−2α t}` instead of drifting:
///
/// ```text
/// λ = (A M⁻¹ Aᵀ)⁻¹ (A M⁻¹ (B τ − C q̇ − G − d) + Ȧ q̇ + 2α A q̇)
/// ```
///
/// `alpha = 0` is [`constrained_acceleration`]. On the constraint manifold (`A q̇ = 0`) the
/// result does not depend on `alpha`.
///
/// # Errors
///
/// As [`constraint_forces`], and [`ModelError::InvalidParameter`] (`alpha`) unless `alpha`
/// is finite and `≥ 0`.
pub fn constrained_acceleration_stabilized<Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
    tau: &SVector<f64, K>,
    d: &SVector<f64, N>,
    alpha: f64,
) -> Result<(SVector<f64, N>, SVector<f64, M>), ModelError>
where
    Sys: PfaffianSystem<N, M, K>,
{
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(ModelError::InvalidParameter {
            name: "alpha",
            value: alpha,
            requirement: "finite and >= 0",
        });
    }
    finite("q", q)?;
    finite("q_dot", q_dot)?;
    finite("tau", tau)?;
    finite("d", d)?;

    let m = sys.inertia_matrix(q);
    finite("M(q)", &m)?;
    let c = sys.coriolis_matrix(q, q_dot);
    finite("C(q, q_dot)", &c)?;
    let b = sys.input_matrix(q);
    finite("B(q)", &b)?;
    let a = sys.constraint_matrix(q);
    finite("A(q)", &a)?;
    let g = sys.generalized_forces(q, q_dot);
    finite("G(q, q_dot)", &g)?;

    // Ȧ q̇: A along q + ε q̇, one dual pass.
    let q_eps = SVector::<Dual<f64>, N>::from_fn(|i, _| Dual::new(q[i], q_dot[i]));
    let a_dot = sys.constraint_matrix(&q_eps).map(|x| x.eps);
    finite("dA/dt", &a_dot)?;

    let force = b * tau - c * q_dot - g - d;
    let rhs_a = -(a_dot * q_dot) - a * q_dot * (2.0 * alpha);
    let chol_m = match spd("M(q)", m) {
        Ok(chol) => chol,
        // M(q) singular (massless wheels or links) but positive definite on the motions the
        // constraints allow: the null-space route.
        Err(singular_m) => {
            return null_space_acceleration(sys, q, &m, &a, &force, &rhs_a, singular_m);
        }
    };
    let m_inv_force = chol_m.solve(&force);
    let m_inv_at = chol_m.solve(&a.transpose());
    let schur = a * m_inv_at;
    // Symmetrize against round-off before factorizing: A M⁻¹ Aᵀ is symmetric in exact arithmetic.
    let schur = (schur + schur.transpose()) * 0.5;
    let rhs = a * m_inv_force - rhs_a;
    let lambda = spd("A M^-1 A^T", schur)?.solve(&rhs);
    let q_ddot = m_inv_force - m_inv_at * lambda;
    finite("lambda", &lambda)?;
    finite("q_ddot", &q_ddot)?;
    Ok((q_ddot, lambda))
}

/// `q̈` and `λ` of eq. (1) with `A q̈ = rhs_a` where `M(q)` is singular: `q̈ = S a + q̈_p`
/// with the particular `q̈_p = Aᵀ (A Aᵀ)⁻¹ rhs_a`, `M₂ a = Sᵀ (F − M q̈_p)` (eq. 5's
/// reduction, `M₂ = Sᵀ M S`), and `λ = (A Aᵀ)⁻¹ A (F − M q̈)` from `M q̈ = F − Aᵀ λ`. The same
/// `q̈` and `λ` as the Schur-complement route wherever both exist; this one needs only `M₂`
/// positive definite, i.e. every motion the constraints allow has mass. If `M₂` is not,
/// the error names it; if `S` is not finite, `M(q)`'s own error is returned.
fn null_space_acceleration<Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    m: &SMatrix<f64, N, N>,
    a: &SMatrix<f64, M, N>,
    force: &SVector<f64, N>,
    rhs_a: &SVector<f64, M>,
    singular_m: ModelError,
) -> Result<(SVector<f64, N>, SVector<f64, M>), ModelError>
where
    Sys: PfaffianSystem<N, M, K>,
{
    let s = sys.null_space_basis(q);
    if !s.iter().all(|v| v.is_finite()) {
        return Err(singular_m);
    }
    let aat = a * a.transpose();
    let chol_aat = spd("A A^T", (aat + aat.transpose()) * 0.5)?;
    let q_ddot_p = a.transpose() * chol_aat.solve(rhs_a);
    let m2 = s.transpose() * m * s;
    let acc = spd("S^T M S", (m2 + m2.transpose()) * 0.5)?
        .solve(&(s.transpose() * (force - m * q_ddot_p)));
    let q_ddot = s * acc + q_ddot_p;
    let lambda = chol_aat.solve(&(a * (force - m * q_ddot)));
    finite("lambda", &lambda)?;
    finite("q_ddot", &q_ddot)?;
    Ok((q_ddot, lambda))
}

/// The velocity on the constraint manifold closest to `q̇` in the kinetic-energy metric:
///
/// ```text
/// q̇⁺ = q̇ − M⁻¹ Aᵀ (A M⁻¹ Aᵀ)⁻¹ A q̇,        A q̇⁺ = 0   (eq. 2)
/// ```
///
/// It is the velocity after an impulsive constraint force `−Aᵀ Λ` (eq. 1 integrated over an
/// impact), and minimizes `(q̇⁺ − q̇)ᵀ M (q̇⁺ − q̇)` subject to `A q̇⁺ = 0`. Used after each
/// integration step of the full model to remove the constraint drift.
///
/// # Errors
///
/// [`ModelError::NonFinite`] (`q`, `q_dot`, `M(q)`, `A(q)`), [`ModelError::NotPositiveDefinite`]
/// as [`constraint_forces`].
pub fn project_velocity<Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
) -> Result<SVector<f64, N>, ModelError>
where
    Sys: PfaffianSystem<N, M, K>,
{
    finite("q", q)?;
    finite("q_dot", q_dot)?;
    let m = sys.inertia_matrix(q);
    finite("M(q)", &m)?;
    let a = sys.constraint_matrix(q);
    finite("A(q)", &a)?;
    let chol_m = match spd("M(q)", m) {
        Ok(chol) => chol,
        Err(singular_m) => {
            // M(q) singular: the same projection in the null-space form,
            // q̇⁺ = S (Sᵀ M S)⁻¹ Sᵀ M q̇, which needs only Sᵀ M S positive definite.
            let s = sys.null_space_basis(q);
            if !s.iter().all(|v| v.is_finite()) {
                return Err(singular_m);
            }
            let m2 = s.transpose() * m * s;
            let coef =
                spd("S^T M S", (m2 + m2.transpose()) * 0.5)?.solve(&(s.transpose() * (m * q_dot)));
            return Ok(s * coef);
        }
    };
    let m_inv_at = chol_m.solve(&a.transpose());
    let schur = a * m_inv_at;
    let schur = (schur + schur.transpose()) * 0.5;
    let impulse = spd("A M^-1 A^T", schur)?.solve(&(a * q_dot));
    Ok(q_dot - m_inv_at * impulse)
}

/// `Err(NonFinite { what })` if any entry of `x` is not finite.
fn finite<const R: usize, const C: usize>(
    what: &'static str,
    x: &SMatrix<f64, R, C>,
) -> Result<(), ModelError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFinite { what })
    }
}

/// The Cholesky factorization of a matrix that must be symmetric positive definite, with the
/// pivot-ratio check of [`PIVOT_RATIO_TOLERANCE`].
fn spd<const D: usize>(
    matrix: &'static str,
    x: SMatrix<f64, D, D>,
) -> Result<Cholesky<f64, nalgebra::Const<D>>, ModelError> {
    let not_pd = |pivot_ratio| ModelError::NotPositiveDefinite {
        matrix,
        pivot_ratio,
        tolerance: PIVOT_RATIO_TOLERANCE,
    };
    let chol = Cholesky::new(x).ok_or(not_pd(0.0))?;
    let l = chol.l_dirty();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for i in 0..D {
        let p = l[(i, i)] * l[(i, i)];
        lo = lo.min(p);
        hi = hi.max(p);
    }
    // Written so that a NaN ratio also fails.
    let well_conditioned = lo > PIVOT_RATIO_TOLERANCE * hi;
    if D > 0 && !well_conditioned {
        return Err(not_pd(if hi > 0.0 { lo / hi } else { 0.0 }));
    }
    Ok(chol)
}
