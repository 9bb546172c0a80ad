//! Generated code in the product: the paper WMR's whole control step — Lie derivatives at `θ̂`
//! (eq. 15), the control law (eqs. 14, 20), saturation, `W` (eq. 19), the adaptation error
//! (eq. 22 / spec S-7.2), the adaptive law (eq. 13) with Euler update and projection (S-6
//! step 5, S-7.1) and the `ζ` filter (S-7.2) — as straight-line Rust.
//!
//! The code in `src/generated/wmr_control_step.rs` is not written by hand: it is the trace of
//! [`pfaff_control::control_step_generic`] (the generic controller, run with
//! `T = pfaff_symbolic::Traced` on the paper's `WmrTheta` and look-ahead output) after common
//! subexpression elimination, printed by [`pfaff_symbolic::emit_rust`]. [`wmr_control_module`]
//! produces the file's text; a test fails when the committed file differs from it
//! (regenerate with `PFAFF_REGENERATE=1 cargo test --test it generated_step`).
//!
//! The gains, `Γ`, `σ`, `u_max`, the projection floors, the look-ahead `L` and the robot's
//! parameters are constants of the generated code (the paper's, spec S-6); the state, `θ̂`,
//! `ζ`, `ζ̇`, the reference sample and `dt` are its inputs. [`GeneratedWmrController`] is the
//! controller around it, with the checks the generic controller makes.

use nalgebra::{Vector2, Vector5, Vector6};
use pfaff_control::{
    AdaptationError, AdaptiveController, ControlError, ControllerConfig, Reference,
    SparseAdRegressor, StepInput, StepOutput, control_step_generic,
};
use pfaff_robots::wmr::{LookAhead, WmrParams, WmrTheta};
use pfaff_symbolic::{Export, Matrix, Traced, Tracer, emit_rust};

use crate::Error;

/// The generated functions (see the module documentation).
pub mod wmr {
    include!("generated/wmr_control_step.rs");
}

/// The generated step's inputs, in order (`x[0..22]` of the generated functions).
pub const CONTROL_INPUTS: [&str; 22] = [
    "x0",
    "y0",
    "phi",
    "v",
    "omega",
    "theta_hat1",
    "theta_hat2",
    "theta_hat3",
    "theta_hat4",
    "theta_hat5",
    "theta_hat6",
    "zeta1",
    "zeta2",
    "zeta_dot1",
    "zeta_dot2",
    "y_r1",
    "y_r2",
    "y_r_dot1",
    "y_r_dot2",
    "y_r_ddot1",
    "y_r_ddot2",
    "dt",
];

/// The generated step's output keys, in order, each with its length: `out[0..2]` `ua_cmd`,
/// `[2..4]` `ua_sat`, `[4..10]` `theta_hat_dot`, `[10..16]` `theta_hat_next`, `[16..18]`
/// `zeta_next`, `[18..20]` `zeta_dot_next`.
pub const CONTROL_OUTPUTS: [(&str, usize); 6] = [
    ("ua_cmd", 2),
    ("ua_sat", 2),
    ("theta_hat_dot", 6),
    ("theta_hat_next", 6),
    ("zeta_next", 2),
    ("zeta_dot_next", 2),
];

/// The controller settings the generated code is made for: spec S-6 (`σ` = [`crate::paper::SIGMA`],
/// projection of S-7.1 on), with the adaptation error `error`.
pub fn paper_config(error: AdaptationError) -> Result<ControllerConfig<2, 6>, Error> {
    Ok(controller_settings(error)?)
}

/// [`paper_config`] with the controller's own error type (for the controllers below).
fn controller_settings(error: AdaptationError) -> Result<ControllerConfig<2, 6>, ControlError> {
    crate::paper::controller_config(crate::paper::SIGMA, error, true)
}

/// The function name generated for each adaptation error.
pub fn function_name(error: AdaptationError) -> &'static str {
    match error {
        AdaptationError::SaturationAware => "paper_wmr_control_step",
        AdaptationError::Paper => "paper_wmr_control_step_paper_error",
    }
}

/// The point the trace is taken at: the sample state of `pfaff export`, `θ̂(0)` of spec S-6,
/// a small `ζ`, a reference sample and `dt = 0.02`. (Nothing in the step branches on it but
/// the condition test on `D̂`, which holds there.)
pub fn sample_inputs(params: &WmrParams) -> [f64; 22] {
    let x = sample_state(5);
    let th = crate::paper::theta_hat0(params);
    let mut s = [0.0; 22];
    s[..5].copy_from_slice(&x);
    s[5..11].copy_from_slice(th.as_slice());
    s[11..21].copy_from_slice(&[0.01, -0.02, 0.03, -0.01, 0.4, 0.5, 0.1, -0.2, 0.05, 0.02]);
    s[21] = 0.02;
    s
}

/// A state of `n` entries away from special values (no zero angles or speeds), where the
/// exports are traced: `0.3 + 0.1 k`, alternating sign from the fourth entry.
pub fn sample_state(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let s = if k >= 3 && k % 2 == 1 { -1.0 } else { 1.0 };
            s * (0.3 + 0.1 * k as f64)
        })
        .collect()
}

/// The control step's outputs ([`CONTROL_OUTPUTS`]) at the inputs `x` ([`CONTROL_INPUTS`],
/// 22 values) by the generic step in `f64` (what the export of the step must equal).
pub fn direct_control_values(
    params: &WmrParams,
    l: f64,
    x: &[f64],
) -> Result<Vec<(&'static str, Vec<f64>)>, Error> {
    let inputs: [f64; 22] = x.try_into().map_err(|_| Error::InvalidArgument {
        what: "state".into(),
        reason: format!(
            "{} values given, the control step has 22 inputs ({})",
            x.len(),
            CONTROL_INPUTS.join(",")
        ),
    })?;
    let step = control_step_generic::<f64, _, _, 3, 2, 6, 5>(
        &WmrTheta::new(params),
        &LookAhead { l },
        &paper_config(AdaptationError::SaturationAware)?,
        &step_input(&inputs),
    );
    let entries = output_entries(&step);
    let mut at = 0;
    let mut v = Vec::new();
    for (name, n) in CONTROL_OUTPUTS {
        v.push((name, entries[at..at + n].to_vec()));
        at += n;
    }
    Ok(v)
}

/// [`StepInput`] from the generated functions' input layout ([`CONTROL_INPUTS`]).
pub fn step_input<T: pfaff_model::Scalar>(x: &[T; 22]) -> StepInput<T, 5, 2, 6> {
    let v2 = |i: usize| Vector2::new(x[i], x[i + 1]);
    StepInput {
        x: Vector5::from_column_slice(&x[..5]),
        theta_hat: Vector6::from_column_slice(&x[5..11]),
        zeta: v2(11),
        zeta_dot: v2(13),
        reference: [v2(15), v2(17), v2(19)],
        dt: x[21],
    }
}

/// A [`StepOutput`] in the generated functions' output layout ([`CONTROL_OUTPUTS`]).
pub fn output_entries<T: pfaff_model::Scalar>(o: &StepOutput<T, 2, 6>) -> Vec<T> {
    let mut v = Vec::with_capacity(20);
    v.extend(o.ua_cmd.iter());
    v.extend(o.ua_sat.iter());
    v.extend(o.theta_hat_dot.iter());
    v.extend(o.theta_hat_next.iter());
    v.extend(o.zeta_next.iter());
    v.extend(o.zeta_dot_next.iter());
    v
}

/// Traces [`control_step_generic`] for the robot `params` with look-ahead `l` and settings
/// `config`: the export whose outputs are [`CONTROL_OUTPUTS`], inputs [`CONTROL_INPUTS`].
pub fn trace_wmr_control_step(
    params: &WmrParams,
    l: f64,
    config: &ControllerConfig<2, 6>,
) -> Result<Export, Error> {
    let sym = |e: pfaff_symbolic::SymbolicError| Error::InvalidArgument {
        what: "export".into(),
        reason: e.to_string(),
    };
    let model = WmrTheta::new(params);
    let output = LookAhead { l };
    let sample = sample_inputs(params);
    let tracer = Tracer::begin().map_err(sym)?;
    let vars: [Traced; 22] = std::array::from_fn(|i| tracer.var(CONTROL_INPUTS[i], sample[i]));
    let step = control_step_generic::<Traced, _, _, 3, 2, 6, 5>(
        &model,
        &output,
        config,
        &step_input(&vars),
    );
    let graph = tracer.finish();
    if !step.well_conditioned {
        return Err(Error::InvalidArgument {
            what: "export".into(),
            reason: "D_hat is ill-conditioned at the trace's sample point".into(),
        });
    }
    let entries = output_entries(&step);
    let mut outputs = Vec::new();
    let mut at = 0;
    for (name, n) in CONTROL_OUTPUTS {
        outputs.push(Matrix::column(name, &entries[at..at + n]));
        at += n;
    }
    Export::new(graph, outputs).map_err(sym)
}

/// The text of `src/generated/wmr_control_step.rs`: the paper WMR's control step for both
/// adaptation errors ([`function_name`]), generated from the trace of the generic controller.
pub fn wmr_control_module() -> Result<String, Error> {
    let params = WmrParams::PAPER;
    let mut s = String::from(
        "// @generated by pfaff (src/generated.rs, `wmr_control_module`): the paper WMR's control\n\
         // step traced from `pfaff_control::control_step_generic` with the spec S-6 settings.\n\
         // Do not edit; regenerate with `PFAFF_REGENERATE=1 cargo test --test it generated_step`.\n",
    );
    for error in [AdaptationError::SaturationAware, AdaptationError::Paper] {
        let export = trace_wmr_control_step(&params, LookAhead::PAPER.l, &paper_config(error)?)?;
        let code =
            emit_rust(&export, function_name(error)).map_err(|e| Error::InvalidArgument {
                what: "export".into(),
                reason: e.to_string(),
            })?;
        s.push('\n');
        s.push_str(&code);
    }
    Ok(s)
}

/// One step of [`GeneratedWmrController`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratedStep {
    /// `u_cmd` (eq. 14).
    pub ua_cmd: Vector2<f64>,
    /// The applied input `clip(u_cmd, ±24 V)`.
    pub ua_sat: Vector2<f64>,
    /// `θ̂̇` (eq. 13).
    pub theta_hat_dot: Vector6<f64>,
}

/// The paper WMR's adaptive controller on the generated step: the same results as
/// [`AdaptiveController`] with the AD regressor and [`paper_config`] (tested to 1e-12), for
/// the paper's robot and look-ahead only.
///
/// Checks as the generic controller: a non-finite measured state is
/// [`ControlError::NonFiniteInput`]; where `D̂` fails the condition test (the generated code's
/// one recorded branch) the step is handed to [`AdaptiveController`], which reports
/// [`ControlError::SingularDecoupling`]; non-finite results are [`ControlError::NonFinite`].
#[derive(Debug, Clone)]
pub struct GeneratedWmrController {
    error: AdaptationError,
    theta_hat: Vector6<f64>,
    zeta: Vector2<f64>,
    zeta_dot: Vector2<f64>,
}

impl GeneratedWmrController {
    /// A controller from `θ̂(0)` (finite, inside the projection box `θ̂₁, θ̂₃ ≥ 0.01`).
    pub fn new(error: AdaptationError, theta_hat0: Vector6<f64>) -> Result<Self, ControlError> {
        // The generic controller's own checks of θ̂(0) against the same settings.
        let config = controller_settings(error)?;
        let model = WmrTheta::new(&WmrParams::PAPER);
        AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &LookAhead::PAPER,
            SparseAdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER),
            config,
            theta_hat0,
        )?;
        Ok(Self {
            error,
            theta_hat: theta_hat0,
            zeta: Vector2::zeros(),
            zeta_dot: Vector2::zeros(),
        })
    }

    /// `θ̂`.
    pub fn theta_hat(&self) -> &Vector6<f64> {
        &self.theta_hat
    }

    /// `(ζ, ζ̇)`.
    pub fn zeta(&self) -> (&Vector2<f64>, &Vector2<f64>) {
        (&self.zeta, &self.zeta_dot)
    }

    /// One controller period: the generated step at `(t, xm)`, then `θ̂`, `ζ`, `ζ̇` advance.
    #[inline]
    pub fn step<R: Reference<2>>(
        &mut self,
        t: f64,
        xm: &Vector5<f64>,
        reference: &R,
        dt: f64,
    ) -> Result<GeneratedStep, ControlError> {
        if !(dt.is_finite() && dt > 0.0) {
            // The generic controller's error for it.
            return self.cold_step(t, xm, reference, dt);
        }
        let r = reference.sample(t);
        let mut x = [0.0; 22];
        x[..5].copy_from_slice(xm.as_slice());
        x[5..11].copy_from_slice(self.theta_hat.as_slice());
        x[11..13].copy_from_slice(self.zeta.as_slice());
        x[13..15].copy_from_slice(self.zeta_dot.as_slice());
        x[15..17].copy_from_slice(r.y.as_slice());
        x[17..19].copy_from_slice(r.y_dot.as_slice());
        x[19..21].copy_from_slice(r.y_ddot.as_slice());
        x[21] = dt;
        let mut out = [0.0; 20];
        let accepted = match self.error {
            AdaptationError::SaturationAware => wmr::paper_wmr_control_step(&x, &mut out),
            AdaptationError::Paper => wmr::paper_wmr_control_step_paper_error(&x, &mut out),
        };
        // Every input reaches an output that is not clamped (u_cmd, θ̂̇, or passes through), so
        // a non-finite input gives a non-finite output: checking the 20 outputs covers the 22
        // inputs, and the cold path then reports the generic controller's exact error.
        let finite = out.iter().fold(true, |ok, v| ok & v.is_finite());
        if !(accepted && finite) {
            return self.cold_step(t, xm, reference, dt);
        }
        let v2 = |i: usize| Vector2::new(out[i], out[i + 1]);
        self.theta_hat = Vector6::from_column_slice(&out[10..16]);
        self.zeta = v2(16);
        self.zeta_dot = v2(18);
        Ok(GeneratedStep {
            ua_cmd: v2(0),
            ua_sat: v2(2),
            theta_hat_dot: Vector6::from_column_slice(&out[4..10]),
        })
    }

    /// Everything the generated code does not decide (non-finite input or output, `D̂` failing
    /// the condition test, a `dt` that is not finite and positive): the generic controller's
    /// step, with its typed errors.
    #[cold]
    #[inline(never)]
    fn cold_step<R: Reference<2>>(
        &mut self,
        t: f64,
        xm: &Vector5<f64>,
        reference: &R,
        dt: f64,
    ) -> Result<GeneratedStep, ControlError> {
        let config = controller_settings(self.error)?;
        let model = WmrTheta::new(&WmrParams::PAPER);
        let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::with_state(
            &model,
            &LookAhead::PAPER,
            SparseAdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER),
            config,
            self.theta_hat,
            self.zeta,
            self.zeta_dot,
        )?;
        let s = ctl.step(t, xm, reference, dt)?;
        self.theta_hat = *ctl.theta_hat();
        let (z, zd) = ctl.zeta();
        (self.zeta, self.zeta_dot) = (*z, *zd);
        Ok(GeneratedStep {
            ua_cmd: s.ua_cmd,
            ua_sat: s.ua_sat,
            theta_hat_dot: s.theta_hat_dot,
        })
    }
}
