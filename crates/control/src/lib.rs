//! # pfaff-control
//!
//! Forward-mode AD over the model traits of `pfaff-model`, and the tracking controller of
//! Shojaei, Tarakameh & Mohammad Shahri (ISME2010):
//!
//! * [`Reduced`]: any [`pfaff_model::PfaffianSystem`] with an actuator as the companion form
//!   `ẋ = f(x) + g(x) u` (eqs. 5–8), `Ṡ` by AD;
//! * [`lie_derivatives`]: `L_f h`, `L_f²h` and the decoupling matrix `D = L_g L_f h`
//!   (eqs. 11–12) for any control-affine system, by nested forward-mode AD; [`relative_degree`],
//!   [`decoupling_diagnostic`], [`invert_decoupling`];
//! * [`AdaptiveController`]: `u_a = D̂⁻¹(η − L_f²ĥ)` (eqs. 13–14, 20) with the adaptive law
//!   [`AdaptiveLaw`] (eq. 13 and robust modifications), gains validated by the SPR condition
//!   of eq. (23) ([`TrackingGains`]), KYP matrices (eq. 24);
//! * [`control_step_generic`]: the whole controller step (eqs. 13–15, 19, 20, 22, spec S-6/S-7)
//!   generic over the scalar, for tracing into generated code (`pfaff export --what control`);
//! * [`AdRegressor`], [`SparseAdRegressor`]: `W = J S ∂v̇/∂θ` by AD (eq. 19, two seedings),
//!   [`check_regressor`],
//!   [`check_affine_in_theta`]; [`ultimate_bound`] (eq. 46, corrected);
//! * [`compare_full_and_reduced`]: eq. (1) simulated in `q`-space with the constraint forces
//!   `λ` ([`simulate_full_model`]) against the reduced model (8) ([`simulate_reduced`]), a
//!   numerical check of the reduction (5)–(8).
//!
//! Equation numbers "eq. (N)" are the paper's; "spec S-k" is section S-k of the reconstructed
//! specification, `docs/model.md` in the pfaff repository (its first table maps each S-k to a
//! section there).

mod adapt;
mod bound;
mod controller;
mod error;
mod full_model;
mod gains;
mod generic_step;
mod input_gains;
mod lie;
mod linearize;
mod mechanical;
mod mechanical_lie;
mod reference;
mod regressor;
mod structure;

pub use adapt::{AdaptiveLaw, BoxProjection, Modification};
pub use bound::{UltimateBound, ultimate_bound};
pub use controller::{
    AdaptationError, AdaptiveController, ControlStep, ControllerConfig, certainty_equivalence,
};
pub use error::ControlError;
pub use full_model::{
    Comparison, FullModelConfig, FullModelRun, ReducedRun, Stabilization, compare_full_and_reduced,
    simulate_full_model, simulate_reduced,
};
pub use gains::{Kyp, TrackingGains, solve_lyapunov};
pub use generic_step::{StepInput, StepOutput, control_step_generic};
pub use input_gains::UnknownInputGains;
pub use lie::{
    DecouplingDiagnostic, LieDerivatives, MAX_CONDITION, check_finite, decoupling_diagnostic,
    invert_decoupling, lie_derivatives, lie_derivatives_generic, lie_f_h_generic, lie_g_h,
    relative_degree,
};
pub use linearize::{
    Linearization, LinearizeError, NoHolonomic, linearize, linearize_nonholonomic,
    project_onto_holonomic, sorted_eigenvalues,
};
pub use mechanical::{
    Reduced, null_space_basis_dot, reduced_inertia_and_bias, reduced_input_acceleration,
    reduced_matrices,
};
pub use mechanical_lie::{AdLie, LieSource, MechanicalLie, lie_derivatives_mechanical};
pub use reference::{Circle, FromFn, Lissajous, Reference, ReferenceSample, StraightLine};
pub use regressor::{
    AdRegressor, RegressorSample, SparseAdRegressor, acceleration_jacobian,
    acceleration_jacobian_sparse, check_affine_in_theta, check_regressor, output_velocity_jacobian,
};

/// The README example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
