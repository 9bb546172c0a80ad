//! The spec's settings for the paper's experiment (S-6): gains, `Γ`, `σ`, `θ̂(0)`, safeguards.

use nalgebra::{SVector, Vector2, Vector6};
use pfaff_control::{
    AdaptationError, AdaptiveLaw, BoxProjection, ControlError, ControllerConfig, Modification,
    TrackingGains,
};
use pfaff_robots::wmr::WmrParams;

/// `β₁ = 6` on both channels (spec S-6).
pub const BETA1: f64 = 6.0;
/// `β₂ = 9` (spec S-6).
pub const BETA2: f64 = 9.0;
/// `α = 3` (spec S-6; `0 < α < β₁`, eq. 23).
pub const ALPHA: f64 = 3.0;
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
/// Largest accepted condition estimate of `D̂`: the one rule of every robot.
pub use pfaff_control::MAX_CONDITION;
/// End time of the experiment, s (spec S-6).
pub const T_END: f64 = 140.0;
/// Controller period and Euler step, s (spec S-6).
pub const DT: f64 = 0.02;
/// `x(0) = [x₀, y₀, φ, v, ω] = [2.5, 6, −π/6, 0, 0]` (spec S-6). `−π/6` as
/// `tests/data/wmr_reference.json` writes it, −0.5235987755982988 (π rounded, then /6), one
/// ulp from the correctly rounded `−FRAC_PI_6` (docs/model.md §8).
pub const INITIAL_STATE: [f64; 5] = [2.5, 6.0, -std::f64::consts::PI / 6.0, 0.0, 0.0];
/// Measurement noise standard deviations of `[x₀, y₀, φ, v, ω]` (spec S-6).
pub const NOISE_STD: [f64; 5] = [0.01, 0.01, 0.005, 0.01, 0.01];

/// `θ̂(0)` for a robot (spec S-6).
pub fn theta_hat0(params: &WmrParams) -> Vector6<f64> {
    params
        .theta()
        .component_mul(&Vector6::from(THETA_HAT0_FACTORS))
}

/// The controller settings of spec S-6 with leakage `sigma` (0: the paper's comparison law),
/// the adaptation `error` and the projection of S-7.1 (`θ̂₁, θ̂₃ ≥ 0.01`) on or off: gains
/// `β₁ = 6, β₂ = 9, α = 3`, `Γ` = [`GAMMA_DIAG`], `|u_a,i| ≤` [`U_MAX`].
pub fn controller_config(
    sigma: f64,
    error: AdaptationError,
    projection: bool,
) -> Result<ControllerConfig<2, 6>, ControlError> {
    let modification = if sigma == 0.0 {
        Modification::None
    } else {
        Modification::sigma(sigma)
    };
    let mut law = AdaptiveLaw::diagonal(SVector::from(GAMMA_DIAG), modification)?;
    if projection {
        law = law.with_projection(BoxProjection::floors(&THETA_FLOORS)?);
    }
    Ok(ControllerConfig {
        gains: TrackingGains::uniform(BETA1, BETA2, ALPHA)?,
        law,
        u_max: Some(Vector2::repeat(U_MAX)),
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
    pfaff_robots::wmr::closed_form::StepSettings {
        beta1: BETA1,
        beta2: BETA2,
        alpha: ALPHA,
        gamma: nalgebra::Vector6::from(GAMMA_DIAG),
        sigma,
        u_max: U_MAX,
        floors: [THETA_FLOORS[0].1, THETA_FLOORS[1].1],
        dt,
    }
}
