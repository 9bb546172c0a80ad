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

use nalgebra::{SMatrix, SVector, Vector2, Vector5, Vector6};
use pfaff_control::{
    AdLie, AdaptationError, AdaptiveController, ControlError, ControllerConfig, LieDerivatives,
    LieSource, MechanicalLie, Reference, SparseAdRegressor, StepInput, StepOutput,
    control_step_generic, lie_derivatives_mechanical,
};
use pfaff_robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator4, MobileManipulatorOptions,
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

// ---------------------------------------------------------------------------------------------
// The mobile manipulator's Lie derivatives at θ̂ as generated code (issue 22, item 4).

/// The generated Lie derivatives of the embedded TurtleBot3 Waffle Pi + OpenMANIPULATOR-X
/// (`src/generated/mm_controller_lie.rs`, see [`GeneratedMmLie`]).
pub mod mobile_manipulator {
    include!("generated/mm_controller_lie.rs");
}

/// The name of the generated function of [`mobile_manipulator`].
pub const MM_LIE_FUNCTION: &str = "mobile_manipulator_controller_lie";

/// The generated mobile-manipulator Lie derivatives' outputs, in order, each with its shape
/// (row-major): `h` (eq. 9), `L_f h` (eq. 11), `L_f²ĥ` and `D̂` at `θ̂` (eqs. 11, 12, 15), and
/// `J S` (the regressor's `W = J S Y`, eq. 19).
pub const MM_LIE_OUTPUTS: [(&str, usize, usize); 5] = [
    ("h", 6, 1),
    ("Lf_h", 6, 1),
    ("Lf2_h_hat", 6, 1),
    ("D_hat", 6, 6),
    ("JS", 6, 6),
];

/// The generated function's inputs: the robot's state names ([`MobileManipulator4::state_names`])
/// and then `theta_hat1 … theta_hat6`.
pub fn mm_lie_inputs(robot: &MobileManipulator4) -> Vec<String> {
    let mut names = robot.state_names();
    names.extend((1..=6).map(|i| format!("theta_hat{i}")));
    names
}

/// The point the mobile manipulator's trace is taken at: [`sample_state`] for `x`, `θ̂ = 1`
/// (the nominal input gains). Nothing in the traced code branches on `θ̂`, and its only
/// recorded conditions are the positive pivots of `M₂ = L D Lᵀ`.
pub fn mm_lie_sample() -> [f64; 19] {
    let mut s = [1.0; 19];
    s[..13].copy_from_slice(&sample_state(13));
    s
}

/// Traces [`pfaff_control::lie_derivatives_mechanical`] — what [`AdaptiveController`] runs for
/// its Lie derivatives at `θ̂` (eq. 15) — for `robot` and `output`, with `x` and `θ̂` as
/// inputs ([`mm_lie_inputs`]) and [`MM_LIE_OUTPUTS`] as outputs.
pub fn trace_mm_lie(robot: &MobileManipulator4, output: &BaseAndJoints) -> Result<Export, Error> {
    let sym = |e: pfaff_symbolic::SymbolicError| Error::InvalidArgument {
        what: "export".into(),
        reason: e.to_string(),
    };
    let names = mm_lie_inputs(robot);
    let sample = mm_lie_sample();
    let tracer = Tracer::begin().map_err(sym)?;
    let x: [Traced; 19] = std::array::from_fn(|i| tracer.var(&names[i], sample[i]));
    let q = SVector::<Traced, 7>::from_column_slice(&x[..7]);
    let v = SVector::<Traced, 6>::from_column_slice(&x[7..13]);
    let theta_hat = SVector::<Traced, 6>::from_column_slice(&x[13..]);
    let m =
        lie_derivatives_mechanical::<Traced, _, _, 7, 6, 6, 6>(robot, &theta_hat, output, &q, &v);
    let graph = tracer.finish();
    let outputs = vec![
        Matrix::from_smatrix(MM_LIE_OUTPUTS[0].0, &m.lie.h),
        Matrix::from_smatrix(MM_LIE_OUTPUTS[1].0, &m.lie.lie_f_h),
        Matrix::from_smatrix(MM_LIE_OUTPUTS[2].0, &m.lie.lie_f2_h),
        Matrix::from_smatrix(MM_LIE_OUTPUTS[3].0, &m.lie.decoupling),
        Matrix::from_smatrix(MM_LIE_OUTPUTS[4].0, &m.js),
    ];
    Export::new(graph, outputs).map_err(sym)
}

/// The text of `src/generated/mm_controller_lie.rs`: [`trace_mm_lie`] for the embedded robot
/// ([`crate::registry::TURTLEBOT3_MANIPULATION_URDF`], default options) and the default
/// output ([`BaseAndJoints::default`], `L = 0.1 m`).
pub fn mm_lie_module() -> Result<String, Error> {
    let robot = embedded_mobile_manipulator()?;
    let export = trace_mm_lie(&robot, &BaseAndJoints::default())?;
    let code = emit_rust(&export, MM_LIE_FUNCTION).map_err(|e| Error::InvalidArgument {
        what: "export".into(),
        reason: e.to_string(),
    })?;
    Ok(format!(
        "// @generated by pfaff (src/generated.rs, `mm_lie_module`): the embedded TurtleBot3 Waffle Pi\n\
         // + OpenMANIPULATOR-X's Lie derivatives at θ̂, traced from\n\
         // `pfaff_control::lie_derivatives_mechanical`. Do not edit; regenerate with\n\
         // `PFAFF_REGENERATE=1 cargo test --test it generated_mm`.\n\n{code}"
    ))
}

/// The embedded mobile manipulator with default options, the robot the generated code is for.
pub fn embedded_mobile_manipulator() -> Result<MobileManipulator4, Error> {
    Ok(MobileManipulator4::from_urdf_str(
        crate::registry::TURTLEBOT3_MANIPULATION_URDF,
        &MobileManipulatorOptions::default(),
    )?)
}

/// The generated code's results at `x = [q; v]` and `θ̂`, unpacked, or `None` where one of its
/// recorded conditions (a pivot of `M₂ = L D Lᵀ` not positive and finite) fails.
#[inline(always)]
fn generated_mm_lie(
    theta_hat: &SVector<f64, 6>,
    q: &SVector<f64, 7>,
    v: &SVector<f64, 6>,
) -> Option<MechanicalLie<6, 6>> {
    let mut x = [0.0; 19];
    x[..7].copy_from_slice(q.as_slice());
    x[7..13].copy_from_slice(v.as_slice());
    x[13..].copy_from_slice(theta_hat.as_slice());
    let mut out = [0.0; 90];
    if !mobile_manipulator::mobile_manipulator_controller_lie(&x, &mut out) {
        return None;
    }
    let col = |at: usize| SVector::<f64, 6>::from_column_slice(&out[at..at + 6]);
    let mat = |at: usize| SMatrix::<f64, 6, 6>::from_row_slice(&out[at..at + 36]);
    Some(MechanicalLie {
        lie: LieDerivatives {
            h: col(0),
            lie_f_h: col(6),
            lie_f2_h: col(12),
            decoupling: mat(18),
        },
        js: mat(54),
    })
}

/// A [`LieSource`] for the embedded mobile manipulator: its `h, L_f h, L_f²ĥ, D̂` at `θ̂`
/// (eqs. 11, 12, 15) and `J S` from generated straight-line code
/// (`src/generated/mm_controller_lie.rs`, [`mm_lie_module`]) instead of forward AD, for
/// [`AdaptiveController::with_lie_source`]. The robot is fixed at build time: it is
/// [`embedded_mobile_manipulator`] with [`BaseAndJoints::default`].
///
/// [`GeneratedMmLie::new`] refuses another robot or output (it compares the generated values
/// with the AD engine's on the robot given). Where the generated code's conditions fail (a
/// pivot of the SPD `M₂` not positive: a singular or non-finite state) the step falls back to
/// the AD engine, so the controller's results and errors are those of [`AdLie`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GeneratedMmLie {
    _checked: (),
}

impl GeneratedMmLie {
    /// The generated source for `robot` with output `output`, after checking that the generated
    /// code computes what the AD engine computes for them (to `1e-9` of each quantity's
    /// scale, at three states and estimates `θ̂`); any other robot, URDF, option or look-ahead
    /// is an [`Error::InvalidArgument`] naming `robot`.
    pub fn new(robot: &MobileManipulator4, output: &BaseAndJoints) -> Result<Self, Error> {
        let sample = mm_lie_sample();
        let points: [[f64; 19]; 3] = [
            sample,
            std::array::from_fn(|i| {
                [0.9, -1.3, 2.1, 0.4, -0.7, 0.5, 1.1, -0.2][i % 8] + 0.05 * i as f64
            }),
            std::array::from_fn(|i| {
                if i < 13 {
                    -0.6 + 0.11 * i as f64
                } else {
                    0.4 + 0.3 * (i - 13) as f64
                }
            }),
        ];
        let mut worst = 0.0_f64;
        for p in &points {
            let q = SVector::<f64, 7>::from_column_slice(&p[..7]);
            let v = SVector::<f64, 6>::from_column_slice(&p[7..13]);
            let th = SVector::<f64, 6>::from_column_slice(&p[13..]);
            let ad = AdLie.mechanical_lie(robot, output, &th, &q, &v);
            let Some(gen_lie) = generated_mm_lie(&th, &q, &v) else {
                worst = f64::INFINITY;
                break;
            };
            let pairs: [(&[f64], &[f64]); 5] = [
                (gen_lie.lie.h.as_slice(), ad.lie.h.as_slice()),
                (gen_lie.lie.lie_f_h.as_slice(), ad.lie.lie_f_h.as_slice()),
                (gen_lie.lie.lie_f2_h.as_slice(), ad.lie.lie_f2_h.as_slice()),
                (
                    gen_lie.lie.decoupling.as_slice(),
                    ad.lie.decoupling.as_slice(),
                ),
                (gen_lie.js.as_slice(), ad.js.as_slice()),
            ];
            for (g, a) in pairs {
                let scale = a.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                for (x, y) in g.iter().zip(a) {
                    let d = (x - y).abs() / scale;
                    // A NaN difference is a mismatch too.
                    worst = if d.is_nan() {
                        f64::INFINITY
                    } else {
                        worst.max(d)
                    };
                }
            }
        }
        if worst > 1e-9 {
            return Err(Error::InvalidArgument {
                what: "robot".into(),
                reason: format!(
                    "the generated Lie derivatives are those of the embedded TurtleBot3 Waffle Pi + \
                     OpenMANIPULATOR-X with default options and look-ahead {} m; this robot or \
                     output differs from them (largest relative difference {worst:e})",
                    BaseAndJoints::DEFAULT_LOOK_AHEAD
                ),
            });
        }
        Ok(Self { _checked: () })
    }
}

impl LieSource<MobileManipulator4, BaseAndJoints, 7, 6, 6> for GeneratedMmLie {
    #[inline]
    fn mechanical_lie(
        &self,
        model: &MobileManipulator4,
        output: &BaseAndJoints,
        theta_hat: &SVector<f64, 6>,
        q: &SVector<f64, 7>,
        v: &SVector<f64, 6>,
    ) -> MechanicalLie<6, 6> {
        match generated_mm_lie(theta_hat, q, v) {
            Some(m) => m,
            None => AdLie.mechanical_lie(model, output, theta_hat, q, v),
        }
    }
}
