//! The whole control step of [`crate::AdaptiveController`] — Lie derivatives at `θ̂`
//! (eq. 15), the control law (eqs. 14, 20), saturation, the regressor `W` (eq. 19) at the
//! applied input, the adaptation error (eq. 22 or spec S-7.2), the adaptive law (eq. 13) with
//! its Euler update and projection (spec S-6 step 5, S-7.1), and the `ζ` filter (S-7.2) — as
//! one function generic over the scalar.
//!
//! With `T = f64` it computes what [`crate::AdaptiveController::step`] with an
//! [`crate::AdRegressor`] computes (the tests check it to 1e-12); with a tracing scalar
//! (`pfaff_symbolic::Traced`) it records the step as one expression graph, from which pfaff
//! generates straight-line code (`pfaff export --what control`). Saturation and projection are
//! [`MinMax`] operations, not branches, so the trace holds for every state; the comparisons
//! that remain (the condition test on `D̂`, and the dead-zone, normalization or switching-σ
//! options where configured) are branches a trace records as conditions.
//!
//! No finiteness checks and no typed errors here (a generated function cannot return them):
//! the callers check the inputs and outputs, as the controller does.

use std::convert::Infallible;

use nalgebra::{SMatrix, SVector};
use pfaff_model::{MinMax, OutputMap, ParameterizedModel, Scalar, linalg, split_state};

use crate::controller::{step_equations, zeta_step};
use crate::{
    AdaptationError, ControllerConfig, ReferenceSample, acceleration_jacobian,
    lie_derivatives_mechanical,
};

/// The inputs of one control step: the measured state, the controller's state and the
/// reference sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInput<T: Scalar, const NX: usize, const K: usize, const P: usize> {
    /// Measured `x = [q; v]`.
    pub x: SVector<T, NX>,
    /// `θ̂` before the step.
    pub theta_hat: SVector<T, P>,
    /// `ζ` (spec S-7.2) before the step.
    pub zeta: SVector<T, K>,
    /// `ζ̇` before the step.
    pub zeta_dot: SVector<T, K>,
    /// `y_r`, `ẏ_r`, `ÿ_r` at this step.
    pub reference: [SVector<T, K>; 3],
    /// The controller period `dt`.
    pub dt: T,
}

/// The results of one control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput<T: Scalar, const K: usize, const P: usize> {
    /// `u_cmd = D̂⁻¹ (η − L_f²ĥ)` (eq. 14).
    pub ua_cmd: SVector<T, K>,
    /// The applied input `clip(u_cmd, ±u_max)`.
    pub ua_sat: SVector<T, K>,
    /// `θ̂̇` (eq. 13).
    pub theta_hat_dot: SVector<T, P>,
    /// `θ̂` after the Euler update and the projection.
    pub theta_hat_next: SVector<T, P>,
    /// `ζ` after the step (unchanged with [`AdaptationError::Paper`]).
    pub zeta_next: SVector<T, K>,
    /// `ζ̇` after the step (unchanged with [`AdaptationError::Paper`]).
    pub zeta_dot_next: SVector<T, K>,
    /// Whether `D̂` passed the controller's condition test (`‖D̂‖_F ‖D̂⁻¹‖_F ≤ max_condition`);
    /// when `false` the other fields are not to be used (the controller reports
    /// [`crate::ControlError::SingularDecoupling`] there).
    pub well_conditioned: bool,
}

/// One control step of [`crate::AdaptiveController`] with the AD regressor, generic over the
/// scalar (see the module documentation): the controller's own equations (the one
/// implementation they share), with `D̂⁻¹` (by the adjugate for `K ≤ 2`, by elimination above;
/// no typed error: the Frobenius condition test's outcome is returned as `well_conditioned`),
/// `W = J S ∂v̇/∂θ` by
/// [`crate::acceleration_jacobian`] in the step's scalar (eq. 19), the law's
/// [`crate::AdaptiveLaw::rate_generic`] and [`crate::AdaptiveLaw::update_generic`], and the `ζ`
/// filter (spec S-7.2). `model` is evaluated at `θ̂` for the Lie derivatives (eq. 15) and
/// differentiated in `θ` for `W`.
#[inline(always)]
pub fn control_step_generic<
    T,
    Mdl,
    H,
    const N: usize,
    const K: usize,
    const P: usize,
    const NX: usize,
>(
    model: &Mdl,
    output: &H,
    config: &ControllerConfig<K, P>,
    input: &StepInput<T, NX, K, P>,
) -> StepOutput<T, K, P>
where
    T: MinMax,
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, K>,
{
    let (q, v) = split_state::<T, N, K, NX>(&input.x);
    let th = &input.theta_hat;
    let [y, y_dot, y_ddot] = input.reference;
    let reference = ReferenceSample { y, y_dot, y_ddot };
    let mut well_conditioned = false;
    let mech = lie_derivatives_mechanical::<T, Mdl, H, N, K, P, K>(model, th, output, &q, &v);
    let eq = step_equations::<T, Infallible, K, P>(
        mech,
        config,
        th,
        (&input.zeta, &input.zeta_dot),
        &reference,
        |d| {
            let (inv, ok) = inverse_with_condition(d, config.max_condition);
            well_conditioned = ok;
            Ok(inv)
        },
        // W = J S Y at u_sat (eq. 19), Y = ∂v̇/∂θ at θ = 0 (v̇ is affine in θ).
        |ua_sat, js| js * acceleration_jacobian(model, &q, &v, ua_sat, &SVector::zeros()).1,
        |w, eps, theta_hat| config.law.rate_generic(w, eps, theta_hat),
    );
    let eq = match eq {
        Ok(eq) => eq,
        Err(never) => match never {},
    };
    let theta_hat_next = config.law.update_generic(th, &eq.theta_hat_dot, input.dt);
    let (zeta_next, zeta_dot_next) = match config.error {
        AdaptationError::Paper => (input.zeta, input.zeta_dot),
        AdaptationError::SaturationAware => zeta_step(
            &config.gains,
            &eq.lie_hat.decoupling,
            (&eq.ua_sat, &eq.ua_cmd),
            (&input.zeta, &input.zeta_dot),
            input.dt,
        ),
    };
    StepOutput {
        ua_cmd: eq.ua_cmd,
        ua_sat: eq.ua_sat,
        theta_hat_dot: eq.theta_hat_dot,
        theta_hat_next,
        zeta_next,
        zeta_dot_next,
        well_conditioned,
    }
}

/// `D⁻¹` and whether `‖D‖²_F ‖D⁻¹‖²_F ≤ max_condition²` (the controller's acceptance test).
/// `K = 1, 2` by the adjugate (no branch), larger `K` by [`linalg::solve`] (its pivot choices
/// are branches a trace records).
pub(crate) fn inverse_with_condition<T: MinMax, const K: usize>(
    d: &SMatrix<T, K, K>,
    max_condition: f64,
) -> (SMatrix<T, K, K>, bool) {
    let inv = match K {
        1 => SMatrix::from_fn(|_, _| d[(0, 0)].recip()),
        2 => {
            let r = (d[(0, 0)] * d[(1, 1)] - d[(0, 1)] * d[(1, 0)]).recip();
            let adj = [[d[(1, 1)], -d[(0, 1)]], [-d[(1, 0)], d[(0, 0)]]];
            SMatrix::from_fn(|i, j| adj[i][j] * r)
        }
        _ => match linalg::solve(d, &SMatrix::<T, K, K>::identity()) {
            Some(inv) => inv,
            None => return (SMatrix::zeros(), false),
        },
    };
    let sq = |m: &SMatrix<T, K, K>| m.iter().fold(T::zero(), |s, v| s + *v * *v);
    let cond_sq = sq(d) * sq(&inv);
    (inv, cond_sq <= T::from(max_condition * max_condition))
}
