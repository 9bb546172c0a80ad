//! The spec's settings for the paper's experiment (S-6): gains, `Γ`, `σ`, `θ̂(0)`, safeguards.

use nalgebra::{SVector, Vector2, Vector6};
use pfaff_control::{
    AdaptationError, AdaptiveLaw, BoxProjection, ControlError, ControllerConfig, Modification,
    TrackingGains,
};
use pfaff_robots::wmr::WmrParams;

/// `Γ = diag(2e-4, 0.05, 0.01, 0.02, 0.05, 0.05)` (spec S-6).
pub const GAMMA_DIAG: [f64; 6] = [2e-4, 0.05, 0.01, 0.02, 0.05, 0.05];
/// `σ = 0.1` of the robust law (spec S-6).
pub const SIGMA: f64 = 0.1;
/// `θ̂(0) = factors ∘ θ` (spec S-6, the printed `2 θ₄` read as `2 θ₅`; `θ̂₆(0) = 0.05 θ₆`).
pub const THETA_HAT0_FACTORS: [f64; 6] = [0.1, 0.05, 0.3, 2.0, 2.0, 0.05];
/// Input limit `|u_a,i| ≤ 24` V (spec S-6).
pub const U_MAX: f64 = 24.0;
/// Projection floors `θ̂₁, θ̂₃ ≥ 0.01` (spec S-7.1).
pub const THETA_FLOORS: [(usize, f64); 2] = [(0, 0.01), (2, 0.01)];
/// `σ` of the `recommended` controller's leakage towards the prior `θ₀ = θ̂(0)`: the paper's
/// `σ`, with the centre of the leakage moved from 0 to `θ₀` (docs/paper-results.md, "Long runs").
pub const PRIOR_SIGMA: f64 = 0.1;
/// Floors `θ̂₄, θ̂₅ ≥ 0.01` of the `recommended` controller: `θ₄ = 1/(m r²)` and
/// `θ₅ = b²/(I r²)` (eq. 50) are positive for every physical robot, as `θ₁`, `θ₃` are.
pub const THETA_FLOORS_45: [f64; 2] = [0.01, 0.01];
/// Largest accepted condition estimate of `D̂`.
pub const MAX_CONDITION: f64 = 1e12;

/// `θ̂(0)` for a robot (spec S-6).
pub fn theta_hat0(params: &WmrParams) -> Vector6<f64> {
    params
        .theta()
        .component_mul(&Vector6::from(THETA_HAT0_FACTORS))
}

/// The controller settings of spec S-6 with leakage `sigma` (0: the paper's comparison law),
/// the adaptation `error` and the projection of S-7.1 on or off.
pub fn controller_config(
    sigma: f64,
    error: AdaptationError,
    projection: bool,
) -> Result<ControllerConfig<2, 6>, ControlError> {
    let spec = crate::scenario::ControllerSpec {
        projection,
        ..Default::default()
    };
    config_from_spec(&spec, sigma, error)
}

/// Controller settings from a scenario's `[controller]` table (gains, `Γ`, floors, `u_max`)
/// with leakage `sigma` (`0`: no modification) and the adaptation `error`. The table's own
/// `sigma` and `error` are not read: the caller chooses them (per controller kind).
pub fn config_from_spec(
    c: &crate::scenario::ControllerSpec,
    sigma: f64,
    error: AdaptationError,
) -> Result<ControllerConfig<2, 6>, ControlError> {
    let modification = if sigma == 0.0 {
        Modification::None
    } else {
        Modification::sigma(sigma)
    };
    let mut law = AdaptiveLaw::diagonal(SVector::from(c.gamma), modification)?;
    if c.projection {
        law = law.with_projection(BoxProjection::floors(&[
            (0, c.theta_floors[0]),
            (2, c.theta_floors[1]),
        ])?);
    }
    Ok(ControllerConfig {
        gains: TrackingGains::uniform(c.beta1, c.beta2, c.alpha)?,
        law,
        u_max: Some(Vector2::repeat(c.u_max)),
        error,
        max_condition: MAX_CONDITION,
    })
}

/// The `recommended` controller (beyond the paper): eq. (13) with the σ-term's centre moved
/// from 0 to the prior `θ₀` (`θ̂̇ = Γ Wᵀ E₁ − Γ σ (θ̂ − θ₀)`, `σ = c.prior_sigma`,
/// [`Modification::LeakageToPrior`]) and, while `c.projection` is on, the projection of
/// `θ̂₁, θ̂₃, θ̂₄, θ̂₅` onto their floors (`c.theta_floors`, `c.theta_floors_45`): the signs of
/// these four parameters are known from eq. (50). Gains, `Γ`, `u_max` as for the other two
/// controllers. The simulator passes `prior = θ̂(0)`.
pub fn recommended_config(
    c: &crate::scenario::ControllerSpec,
    prior: Vector6<f64>,
    error: AdaptationError,
) -> Result<ControllerConfig<2, 6>, ControlError> {
    let modification = Modification::sigma_to_prior(c.prior_sigma, prior);
    let mut law = AdaptiveLaw::diagonal(SVector::from(c.gamma), modification)?;
    if c.projection {
        law = law.with_projection(BoxProjection::floors(&[
            (0, c.theta_floors[0]),
            (2, c.theta_floors[1]),
            (3, c.theta_floors_45[0]),
            (4, c.theta_floors_45[1]),
        ])?);
    }
    Ok(ControllerConfig {
        gains: TrackingGains::uniform(c.beta1, c.beta2, c.alpha)?,
        law,
        u_max: Some(Vector2::repeat(c.u_max)),
        error,
        max_condition: MAX_CONDITION,
    })
}

/// The paper-literal configuration: eq. (13) exactly as printed (`ε = ė + α e`, no
/// projection), with saturation at ±24 V as in the paper's simulation.
pub fn paper_literal(sigma: f64) -> Result<ControllerConfig<2, 6>, ControlError> {
    controller_config(sigma, AdaptationError::Paper, false)
}

/// The spec S-6 settings for the hand-written closed-form control step (benchmarks only):
/// the same gains, `Γ`, `u_max` and floors as [`controller_config`], leakage `sigma`, period `dt`.
pub fn closed_form_settings(sigma: f64, dt: f64) -> pfaff_robots::wmr::closed_form::StepSettings {
    let c = crate::scenario::ControllerSpec::default();
    pfaff_robots::wmr::closed_form::StepSettings {
        beta1: c.beta1,
        beta2: c.beta2,
        alpha: c.alpha,
        gamma: nalgebra::Vector6::from(c.gamma),
        sigma,
        u_max: c.u_max,
        floors: c.theta_floors,
        dt,
    }
}
