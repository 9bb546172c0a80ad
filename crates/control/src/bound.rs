//! The ultimate bound of eq. (46), with the corrected constants of spec S-3 (41)–(46).

use nalgebra::{DMatrix, SMatrix};

use crate::{ControlError, TrackingGains};

/// Inputs and results of the UUB analysis (eqs. 34–46).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UltimateBound {
    /// `μ_Q = λ_min(Q)` (eq. 34).
    pub mu_q: f64,
    /// `ν₁ = μ_Q / 4` (eq. 39).
    pub nu1: f64,
    /// `ν₂ = σ (1 − 1/(2κ²))` (eq. 39).
    pub nu2: f64,
    /// `ρ = δ̄² ‖C‖² / μ_Q + ½ σ κ² ‖θ‖²` (eq. 39).
    pub rho: f64,
    /// `k = min{2ν₁/λ_max(P), 2ν₂ λ_min(Γ)}` (eq. 42, corrected).
    pub k: f64,
    /// Ultimate bound on `‖X‖`: `√(2ρ / (k λ_min(P)))` (eq. 46, corrected).
    pub x_bound: f64,
    /// Ultimate bound on `‖θ̃‖`: `√(2ρ λ_max(Γ) / k)` (eq. 46, corrected).
    pub theta_tilde_bound: f64,
}

fn sym_eigen_range<const P: usize>(m: &SMatrix<f64, P, P>) -> (f64, f64) {
    let e = DMatrix::from_column_slice(P, P, m.as_slice()).symmetric_eigenvalues();
    (e.min(), e.max())
}

/// The bound of eq. (46) for gains, `Γ`, `σ > 0` (`Σ = σ I`), disturbance bound `δ̄ ≥ 0`,
/// `‖θ‖` and Young's constant `κ² > ½` (eq. 36). `σ = 0` gives no bound on `θ̃` (parameter
/// drift): [`ControlError::InvalidGain`].
pub fn ultimate_bound<const NY: usize, const P: usize>(
    gains: &TrackingGains<NY>,
    gamma: &SMatrix<f64, P, P>,
    sigma: f64,
    delta_bar: f64,
    theta_norm: f64,
    kappa: f64,
) -> Result<UltimateBound, ControlError> {
    let bad = |name: &str, reason: &str| ControlError::InvalidGain {
        name: name.into(),
        reason: reason.into(),
    };
    if !(sigma > 0.0 && sigma.is_finite()) {
        return Err(bad(
            "sigma",
            "the UUB of eq. (46) needs sigma > 0; with sigma = 0 theta_tilde is not bounded",
        ));
    }
    if !(kappa * kappa > 0.5 && kappa.is_finite()) {
        return Err(bad(
            "kappa",
            "Young's constant needs kappa^2 > 1/2 (eq. 39)",
        ));
    }
    if !(delta_bar >= 0.0 && theta_norm >= 0.0 && delta_bar.is_finite() && theta_norm.is_finite()) {
        return Err(bad("delta_bar/theta_norm", "must be finite and >= 0"));
    }
    if gamma.iter().any(|g| !g.is_finite()) {
        return Err(bad("Gamma", "has a non-finite entry"));
    }
    let (g_min, g_max) = sym_eigen_range(gamma);
    if g_min.is_nan() || g_min <= 0.0 {
        return Err(bad("Gamma", "must be positive definite"));
    }
    let (mut mu_q, mut p_min, mut p_max, mut c_norm) =
        (f64::INFINITY, f64::INFINITY, 0.0_f64, 0.0_f64);
    for j in 0..NY {
        let kyp = gains.kyp_closed_form(j);
        let (q_lo, _) = sym_eigen_range(&kyp.q);
        let (lo, hi) = sym_eigen_range(&kyp.p);
        mu_q = mu_q.min(q_lo);
        p_min = p_min.min(lo);
        p_max = p_max.max(hi);
        // ‖C_j‖ = ‖[α_j, 1]‖; ‖blockdiag(C_j)‖ = max_j.
        c_norm = c_norm.max((gains.alpha()[j].powi(2) + 1.0).sqrt());
    }
    let nu1 = mu_q / 4.0;
    let nu2 = sigma * (1.0 - 1.0 / (2.0 * kappa * kappa));
    let rho = delta_bar.powi(2) * c_norm.powi(2) / mu_q
        + 0.5 * sigma * kappa * kappa * theta_norm.powi(2);
    let k = (2.0 * nu1 / p_max).min(2.0 * nu2 * g_min);
    Ok(UltimateBound {
        mu_q,
        nu1,
        nu2,
        rho,
        k,
        x_bound: (2.0 * rho / (k * p_min)).sqrt(),
        theta_tilde_bound: (2.0 * rho * g_max / k).sqrt(),
    })
}
