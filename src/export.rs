//! `pfaff export`: a robot's model (eq. 7) and Lie-derivative quantities (eqs. 8, 11–12) as
//! expressions, traced from the robot's own trait impls with [`pfaff_symbolic::Traced`] through
//! the same library calls `pfaff eval` makes, and printed for SymPy, LaTeX or Rust.
//!
//! Keys (the conventions of `tests/data/wmr_reference.json`, matrices row-major): `M2`, `C2`,
//! `B2` (eq. 7; `G2` too when the robot's known forces do not vanish), `f_x`, `g_x` (eq. 8),
//! `h` (eq. 9), `Lf_h`, `Lf2_h` (eq. 11), `D` (eq. 12); for the paper's WMR with `θ̂`,
//! `Lf2_h_hat`, `D_hat` (eq. 15). All are functions of the state only (true `θ` = the robot's
//! parameters).

use std::path::PathBuf;

use nalgebra::{SMatrix, SVector};
use pfaff_control::{Reduced, lie_derivatives, lie_derivatives_generic, reduced_matrices};
use pfaff_model::{
    Actuator, AtTheta, ControlAffine, DirectTorque, OnConfiguration, Output, PfaffianSystem,
    Scalar, split_state,
};
use pfaff_robots::car::{Car, SteeredLookAhead};
use pfaff_robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator, MobileManipulatorOptions,
};
use pfaff_robots::trailers::NTrailer;
use pfaff_robots::wmr::{LookAhead, Wmr, WmrTheta};
use pfaff_symbolic::{Export, Matrix, Op, Traced, Tracer, emit_latex, emit_rust, emit_sympy};

use crate::Error;

/// The robots `pfaff export` knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportRobot {
    /// The paper's WMR (eq. 52), output the look-ahead point `L = 0.1` (eq. 49).
    PaperWmr,
    /// The front-steered car (`Car::typical()`, `SteeredLookAhead`, the DC drives of
    /// `pfaff eval` / `simulate`).
    Car,
    /// A tractor with `N` trailers, `N` = 1..=10 (`NTrailerN::typical()`, the DC drives of
    /// `pfaff eval` / `simulate`).
    Trailers(usize),
    /// The mobile manipulator (embedded TurtleBot3 manipulator or `--urdf`), direct torques.
    MobileManipulator,
}

impl ExportRobot {
    /// Parses `paper-wmr`, `car`, `trailers-N` (N = 1..=10), `mobile-manipulator`.
    pub fn parse(s: &str) -> Result<ExportRobot, Error> {
        let bad = |reason: String| Error::InvalidArgument {
            what: "--robot".into(),
            reason,
        };
        match s {
            "paper-wmr" => Ok(ExportRobot::PaperWmr),
            "car" => Ok(ExportRobot::Car),
            "mobile-manipulator" => Ok(ExportRobot::MobileManipulator),
            _ => match s.strip_prefix("trailers-") {
                Some(n) => match n.parse::<usize>() {
                    Ok(n) if (1..=10).contains(&n) => Ok(ExportRobot::Trailers(n)),
                    _ => Err(bad(format!(
                        "{s:?}: the number of trailers must be 1..=10 (trailers-1 … trailers-10)"
                    ))),
                },
                None => Err(bad(format!(
                    "unknown robot {s:?} (paper-wmr, car, trailers-N with N = 1..=10, mobile-manipulator)"
                ))),
            },
        }
    }

    /// The default look-ahead distance of the robot's output, m.
    pub fn default_look_ahead(self) -> f64 {
        match self {
            ExportRobot::PaperWmr => LookAhead::PAPER.l,
            ExportRobot::Car => 0.3,
            ExportRobot::Trailers(_) => 0.3,
            ExportRobot::MobileManipulator => BaseAndJoints::DEFAULT_LOOK_AHEAD,
        }
    }
}

/// Which quantities to export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExportWhat {
    /// Model and Lie derivatives (the default; the nine keys of the paper-wmr contract).
    #[default]
    All,
    /// `M2`, `C2`, `B2` (and `G2` if non-zero), eq. 7.
    Model,
    /// `f_x`, `g_x`, `h`, `Lf_h`, `Lf2_h`, `D`, eqs. 8–12.
    Lie,
    /// The whole control step of the paper's WMR (`pfaff::generated`): inputs state, `θ̂`,
    /// `ζ`, `ζ̇`, reference sample, `dt`; outputs `ua_cmd`, `ua_sat`, `theta_hat_dot`,
    /// `theta_hat_next`, `zeta_next`, `zeta_dot_next`.
    Control,
}

/// The output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// Python source for SymPy.
    Sympy,
    /// LaTeX `aligned` blocks.
    Latex,
    /// A straight-line Rust function.
    Rust,
}

/// What to export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportRequest {
    /// The robot.
    pub robot: ExportRobot,
    /// A URDF file (paper-wmr: geometry and inertia; mobile-manipulator: the robot).
    pub urdf: Option<PathBuf>,
    /// Which quantities.
    pub what: ExportWhat,
    /// `θ̂` (paper-wmr only, 6 entries): adds `Lf2_h_hat`, `D_hat`.
    pub theta_hat: Option<Vec<f64>>,
    /// The output's look-ahead distance (default [`ExportRobot::default_look_ahead`]).
    pub look_ahead: Option<f64>,
}

impl ExportRequest {
    /// The request for `robot` with every default.
    pub fn new(robot: ExportRobot) -> ExportRequest {
        ExportRequest {
            robot,
            urdf: None,
            what: ExportWhat::All,
            theta_hat: None,
            look_ahead: None,
        }
    }
}

/// One exported quantity evaluated directly in `f64` (row-major).
#[derive(Debug, Clone, PartialEq)]
pub struct DirectValue {
    /// The key.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries, row-major.
    pub values: Vec<f64>,
}

/// A traced robot: its state names (the export's inputs, in order) and the export.
#[derive(Debug, Clone)]
pub struct RobotTrace {
    /// `x = [q; v]` names.
    pub state_names: Vec<String>,
    /// The export (outputs in key order).
    pub export: Export,
    /// The sample state the trace was taken at.
    pub sample: Vec<f64>,
}

fn invalid(what: &str, reason: impl Into<String>) -> Error {
    Error::InvalidArgument {
        what: what.into(),
        reason: reason.into(),
    }
}

fn symbolic_error(e: pfaff_symbolic::SymbolicError) -> Error {
    invalid("export", e.to_string())
}

/// A state of `n` entries away from special values (no zero angles or speeds), where the
/// traces are taken: `0.3 + 0.1 k`, alternating sign from the fourth entry.
pub fn sample_state(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let s = if k >= 3 && k % 2 == 1 { -1.0 } else { 1.0 };
            s * (0.3 + 0.1 * k as f64)
        })
        .collect()
}

fn check_request(req: &ExportRequest) -> Result<(), Error> {
    if req.what == ExportWhat::Control {
        if req.robot != ExportRobot::PaperWmr {
            return Err(invalid(
                "--what",
                "control: the control step is exported for paper-wmr only (its θ-parametrized \
                 model and regressor of eqs. 15, 19)",
            ));
        }
        if req.theta_hat.is_some() {
            return Err(invalid(
                "--theta-hat",
                "with --what control θ̂ is an input of the exported step, not a constant",
            ));
        }
    }
    if let Some(th) = &req.theta_hat {
        if req.robot != ExportRobot::PaperWmr {
            return Err(invalid(
                "--theta-hat",
                "only paper-wmr has a θ-parametrized model (eq. 15)",
            ));
        }
        if th.len() != 6 {
            return Err(invalid(
                "--theta-hat",
                format!("{} values given, θ̂ of the paper's WMR has 6", th.len()),
            ));
        }
        if let Some(v) = th.iter().find(|v| !v.is_finite()) {
            return Err(invalid("--theta-hat", format!("{v} is not finite")));
        }
    }
    if let Some(l) = req.look_ahead
        && !(l.is_finite() && l > 0.0)
    {
        return Err(invalid(
            "--look-ahead",
            format!("{l} is not a positive distance"),
        ));
    }
    if req.urdf.is_some()
        && !matches!(
            req.robot,
            ExportRobot::PaperWmr | ExportRobot::MobileManipulator
        )
    {
        return Err(invalid(
            "--urdf",
            "only paper-wmr and mobile-manipulator are read from a URDF",
        ));
    }
    Ok(())
}

/// Keys, shapes and values of the quantities of one mechanical robot at `x`, generic over the
/// scalar: the reduction (eq. 7) by [`reduced_matrices`], `f`, `g` (eq. 8) by [`Reduced`],
/// and the Lie derivatives by [`lie_derivatives_generic`] (with `T = Traced` for the trace).
fn quantities<T, Sys, Act, O, const N: usize, const M: usize, const K: usize, const NX: usize>(
    sys: &Sys,
    act: &Act,
    out: &O,
    x: &SVector<T, NX>,
    what: ExportWhat,
) -> Vec<(&'static str, usize, usize, Vec<T>)>
where
    T: Scalar,
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    let mut v = Vec::new();
    if matches!(what, ExportWhat::All | ExportWhat::Model) {
        let (q, vel) = split_state::<T, N, K, NX>(x);
        let rm = reduced_matrices::<T, Sys, Act, N, M, K>(sys, act, &q, &vel);
        v.push(("M2", K, K, row_major(&rm.m2)));
        v.push(("C2", K, K, row_major(&rm.c2)));
        v.push(("B2", K, K, row_major(&rm.b2)));
        v.push(("G2", K, 1, row_major(&rm.g2)));
    }
    if matches!(what, ExportWhat::All | ExportWhat::Lie) {
        let reduced = Reduced::new(sys, act);
        let f: SVector<T, NX> = reduced.drift(x);
        let g = ControlAffine::<NX, K>::input_fields(&reduced, x);
        let lie = lie_derivatives_generic::<T, _, O, NX, K, K>(&reduced, out, x);
        let (h, lf_h, lf2_h, d) = (lie.h, lie.lie_f_h, lie.lie_f2_h, lie.decoupling);
        v.push(("f_x", NX, 1, row_major(&f)));
        v.push(("g_x", NX, K, row_major(&g)));
        v.push(("h", K, 1, row_major(&h)));
        v.push(("Lf_h", K, 1, row_major(&lf_h)));
        v.push(("Lf2_h", K, 1, row_major(&lf2_h)));
        v.push(("D", K, K, row_major(&d)));
    }
    v
}

fn row_major<T: Scalar, const R: usize, const C: usize>(m: &SMatrix<T, R, C>) -> Vec<T> {
    (0..R)
        .flat_map(|i| (0..C).map(move |j| m[(i, j)]))
        .collect()
}

/// The same keys evaluated by the existing `f64` library paths (what `pfaff eval` computes):
/// [`reduced_matrices`] in `f64`, [`Reduced`]'s `f`, `g`, and the `f64` engine
/// [`lie_derivatives`].
fn direct<Sys, Act, O, const N: usize, const M: usize, const K: usize, const NX: usize>(
    sys: &Sys,
    act: &Act,
    out: &O,
    x: &SVector<f64, NX>,
    what: ExportWhat,
) -> Result<Vec<DirectValue>, Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    let mut v = Vec::new();
    let mut push = |name: &str, rows: usize, cols: usize, values: Vec<f64>| {
        v.push(DirectValue {
            name: name.into(),
            rows,
            cols,
            values,
        })
    };
    if matches!(what, ExportWhat::All | ExportWhat::Model) {
        let (q, vel) = split_state::<f64, N, K, NX>(x);
        let rm = reduced_matrices::<f64, Sys, Act, N, M, K>(sys, act, &q, &vel);
        push("M2", K, K, row_major(&rm.m2));
        push("C2", K, K, row_major(&rm.c2));
        push("B2", K, K, row_major(&rm.b2));
        push("G2", K, 1, row_major(&rm.g2));
    }
    if matches!(what, ExportWhat::All | ExportWhat::Lie) {
        let reduced = Reduced::new(sys, act);
        let f: SVector<f64, NX> = reduced.drift(x);
        let g = ControlAffine::<NX, K>::input_fields(&reduced, x);
        let lie = lie_derivatives::<_, O, NX, K, K>(&reduced, out, x)?;
        push("f_x", NX, 1, row_major(&f));
        push("g_x", NX, K, row_major(&g));
        push("h", K, 1, row_major(&lie.h));
        push("Lf_h", K, 1, row_major(&lie.lie_f_h));
        push("Lf2_h", K, 1, row_major(&lie.lie_f2_h));
        push("D", K, K, row_major(&lie.decoupling));
    }
    Ok(v)
}

/// Traces `quantities` at `sample`; drops `G2` if it is identically zero.
fn trace<Sys, Act, O, const N: usize, const M: usize, const K: usize, const NX: usize>(
    sys: &Sys,
    act: &Act,
    out: &O,
    names: &[String],
    sample: &[f64],
    what: ExportWhat,
    extra: impl FnOnce(&SVector<Traced, NX>) -> Vec<Matrix>,
) -> Result<RobotTrace, Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    let tracer = Tracer::begin().map_err(symbolic_error)?;
    let x = SVector::<Traced, NX>::from_fn(|i, _| tracer.var(&names[i], sample[i]));
    let q = quantities::<Traced, Sys, Act, O, N, M, K, NX>(sys, act, out, &x, what);
    let more = extra(&x);
    let graph = tracer.finish();
    let is_zero = |t: &Traced| {
        t.node()
            .is_none_or(|id| graph.ops().get(id as usize) == Some(&Op::Const(0.0)))
            && t.value() == 0.0
    };
    let mut outputs = Vec::new();
    for (name, rows, cols, entries) in q {
        if name == "G2" && entries.iter().all(is_zero) {
            continue;
        }
        outputs.push(Matrix::new(name, rows, cols, entries).map_err(symbolic_error)?);
    }
    outputs.extend(more);
    let export = Export::new(graph, outputs).map_err(symbolic_error)?;
    Ok(RobotTrace {
        state_names: names.to_vec(),
        export,
        sample: sample.to_vec(),
    })
}

fn wmr_of(req: &ExportRequest) -> Result<Wmr, Error> {
    match &req.urdf {
        Some(p) => crate::urdf_robot(p),
        None => Ok(Wmr::paper()),
    }
}

fn wmr_names() -> Vec<String> {
    ["x0", "y0", "phi", "v", "omega"].map(String::from).to_vec()
}

fn car_names() -> Vec<String> {
    ["x", "y", "theta", "phi", "v_r", "phi_dot"]
        .map(String::from)
        .to_vec()
}

fn trailer_names(nt: usize) -> Vec<String> {
    let mut s: Vec<String> = ["x", "y", "theta0"].map(String::from).to_vec();
    s.extend((1..=nt).map(|i| format!("theta{i}")));
    s.extend(["v0", "omega0"].map(String::from));
    s
}

/// The car's and the trailers' drives, as `pfaff eval` and `pfaff simulate` use them
/// (`pfaff::vehicle::VehicleMotor::default()`: `τ = u − 4 diag(1, 0.05) v`).
fn vehicle_motor() -> Result<pfaff_model::DcMotor<2>, Error> {
    let m = crate::vehicle::VehicleMotor::default();
    Ok(pfaff_model::DcMotor::new(
        m.k1,
        m.k2,
        nalgebra::Matrix2::new(m.shaft[0], 0.0, 0.0, m.shaft[1]),
    )?)
}

/// Traces the request's robot at `sample` (default [`sample_state`]).
pub fn trace_robot(req: &ExportRequest, sample: Option<&[f64]>) -> Result<RobotTrace, Error> {
    check_request(req)?;
    let l = req.look_ahead.unwrap_or(req.robot.default_look_ahead());
    let pick = |n: usize| -> Result<Vec<f64>, Error> {
        match sample {
            None => Ok(sample_state(n)),
            Some(s) if s.len() == n && s.iter().all(|v| v.is_finite()) => Ok(s.to_vec()),
            Some(s) => Err(invalid(
                "sample state",
                format!("{} values given, {n} finite ones needed", s.len()),
            )),
        }
    };
    if req.what == ExportWhat::Control {
        if sample.is_some() {
            return Err(invalid(
                "sample state",
                "the control step is traced at its own sample point",
            ));
        }
        let wmr = wmr_of(req)?;
        let export = crate::generated::trace_wmr_control_step(wmr.params(), l, &control_config()?)?;
        let sample = crate::generated::sample_inputs(wmr.params()).to_vec();
        return Ok(RobotTrace {
            state_names: crate::generated::CONTROL_INPUTS.map(String::from).to_vec(),
            export,
            sample,
        });
    }
    match req.robot {
        ExportRobot::PaperWmr => {
            let wmr = wmr_of(req)?;
            let motor = wmr.params().motor()?;
            let output = LookAhead { l };
            let out = OnConfiguration(&output);
            let s = pick(5)?;
            let model = WmrTheta::new(wmr.params());
            let theta_hat = req.theta_hat.clone();
            trace::<_, _, _, 3, 1, 2, 5>(&wmr, &motor, &out, &wmr_names(), &s, req.what, |x| {
                let Some(th) = theta_hat else {
                    return Vec::new();
                };
                if req.what == ExportWhat::Model {
                    return Vec::new();
                }
                let th = nalgebra::Vector6::from_column_slice(&th);
                let at_hat = AtTheta::<_, 3, 6>::new(&model, th);
                let lie = lie_derivatives_generic::<Traced, _, _, 5, 2, 2>(&at_hat, &out, x);
                let (lf2, d) = (lie.lie_f2_h, lie.decoupling);
                vec![
                    Matrix::from_smatrix("Lf2_h_hat", &lf2),
                    Matrix::from_smatrix("D_hat", &d),
                ]
            })
        }
        ExportRobot::Car => {
            let car = Car::typical();
            let output = SteeredLookAhead::new(&car, l)?;
            let out = OnConfiguration(&output);
            let s = pick(6)?;
            trace::<_, _, _, 4, 2, 2, 6>(
                &car,
                &vehicle_motor()?,
                &out,
                &car_names(),
                &s,
                req.what,
                |_| Vec::new(),
            )
        }
        ExportRobot::Trailers(n) => trailers_dispatch(n, req.what, l, Mode::Trace(sample))
            .and_then(|r| match r {
                Dispatched::Trace(t) => Ok(t),
                Dispatched::Direct(_) => Err(mode_mismatch()),
            }),
        ExportRobot::MobileManipulator => {
            let xml = crate::mm::urdf_text(req.urdf.as_deref())?;
            let opts = MobileManipulatorOptions::default();
            let n = crate::mm::arm_size(&xml, &opts)?;
            let what = req.what;
            let r: Result<Dispatched, Error> =
                crate::with_arm_size!(n, mm_n(&xml, &opts, l, what, Mode::Trace(sample)));
            r.and_then(|d| match d {
                Dispatched::Trace(t) => Ok(t),
                Dispatched::Direct(_) => Err(mode_mismatch()),
            })
        }
    }
}

/// The request's quantities at `x` by the existing `f64` paths (same keys as the export, `G2`
/// always included; `Lf2_h_hat`, `D_hat` by [`lie_derivatives`] on the `θ`-model).
pub fn direct_values(req: &ExportRequest, x: &[f64]) -> Result<Vec<DirectValue>, Error> {
    check_request(req)?;
    let l = req.look_ahead.unwrap_or(req.robot.default_look_ahead());
    let vec_of = |n: usize| -> Result<Vec<f64>, Error> {
        if x.len() == n {
            Ok(x.to_vec())
        } else {
            Err(invalid(
                "state",
                format!("{} values given, the robot's state has {n}", x.len()),
            ))
        }
    };
    if req.what == ExportWhat::Control {
        let wmr = wmr_of(req)?;
        let model = WmrTheta::new(wmr.params());
        let inputs: [f64; 22] = vec_of(22)?
            .try_into()
            .map_err(|_| invalid("state", "22 values needed"))?;
        let step = pfaff_control::control_step_generic::<f64, _, _, 3, 2, 6, 5>(
            &model,
            &LookAhead { l },
            &control_config()?,
            &crate::generated::step_input(&inputs),
        );
        let entries = crate::generated::output_entries(&step);
        let mut at = 0;
        let mut v = Vec::new();
        for (name, n) in crate::generated::CONTROL_OUTPUTS {
            v.push(DirectValue {
                name: name.into(),
                rows: n,
                cols: 1,
                values: entries[at..at + n].to_vec(),
            });
            at += n;
        }
        return Ok(v);
    }
    match req.robot {
        ExportRobot::PaperWmr => {
            let wmr = wmr_of(req)?;
            let motor = wmr.params().motor()?;
            let output = LookAhead { l };
            let out = OnConfiguration(&output);
            let xs = SVector::<f64, 5>::from_column_slice(&vec_of(5)?);
            let mut v = direct::<_, _, _, 3, 1, 2, 5>(&wmr, &motor, &out, &xs, req.what)?;
            if let (Some(th), false) = (&req.theta_hat, req.what == ExportWhat::Model) {
                let model = WmrTheta::new(wmr.params());
                let at_hat =
                    AtTheta::<_, 3, 6>::new(&model, nalgebra::Vector6::from_column_slice(th));
                let lie = lie_derivatives(&at_hat, &out, &xs)?;
                v.push(DirectValue {
                    name: "Lf2_h_hat".into(),
                    rows: 2,
                    cols: 1,
                    values: row_major(&lie.lie_f2_h),
                });
                v.push(DirectValue {
                    name: "D_hat".into(),
                    rows: 2,
                    cols: 2,
                    values: row_major(&lie.decoupling),
                });
            }
            Ok(v)
        }
        ExportRobot::Car => {
            let car = Car::typical();
            let output = SteeredLookAhead::new(&car, l)?;
            let out = OnConfiguration(&output);
            let xs = SVector::<f64, 6>::from_column_slice(&vec_of(6)?);
            direct::<_, _, _, 4, 2, 2, 6>(&car, &vehicle_motor()?, &out, &xs, req.what)
        }
        ExportRobot::Trailers(n) => {
            trailers_dispatch(n, req.what, l, Mode::Direct(x)).and_then(|r| match r {
                Dispatched::Direct(d) => Ok(d),
                Dispatched::Trace(_) => Err(mode_mismatch()),
            })
        }
        ExportRobot::MobileManipulator => {
            let xml = crate::mm::urdf_text(req.urdf.as_deref())?;
            let opts = MobileManipulatorOptions::default();
            let n = crate::mm::arm_size(&xml, &opts)?;
            let what = req.what;
            let r: Result<Dispatched, Error> =
                crate::with_arm_size!(n, mm_n(&xml, &opts, l, what, Mode::Direct(x)));
            r.and_then(|d| match d {
                Dispatched::Direct(d) => Ok(d),
                Dispatched::Trace(_) => Err(mode_mismatch()),
            })
        }
    }
}

/// The settings of `--what control`: the paper's robust AFL as `pfaff paper` runs it (spec S-6,
/// `σ = 0.1`, the saturation-aware error of S-7.2, the projection of S-7.1).
fn control_config() -> Result<pfaff_control::ControllerConfig<2, 6>, Error> {
    crate::generated::paper_config(pfaff_control::AdaptationError::SaturationAware)
}

/// The robot's state names (the export's inputs), without tracing.
pub fn state_names(req: &ExportRequest) -> Result<Vec<String>, Error> {
    if req.what == ExportWhat::Control {
        check_request(req)?;
        return Ok(crate::generated::CONTROL_INPUTS.map(String::from).to_vec());
    }
    match req.robot {
        ExportRobot::PaperWmr => Ok(wmr_names()),
        ExportRobot::Car => Ok(car_names()),
        ExportRobot::Trailers(n) => Ok(trailer_names(n)),
        ExportRobot::MobileManipulator => {
            let xml = crate::mm::urdf_text(req.urdf.as_deref())?;
            let opts = MobileManipulatorOptions::default();
            let arm = pfaff_robots::mobile_manipulator::arm_joint_names(&xml, &opts)?;
            let mut s: Vec<String> = ["x0", "y0", "phi"].map(String::from).to_vec();
            s.extend(arm.iter().cloned());
            s.extend(["v", "omega"].map(String::from));
            s.extend(arm.iter().map(|n| format!("{n}_dot")));
            Ok(s)
        }
    }
}

/// A dispatcher returned the other mode's result (cannot happen: kept typed, not a panic).
fn mode_mismatch() -> Error {
    invalid(
        "export",
        "internal error: the robot dispatcher answered in the wrong mode",
    )
}

enum Mode<'a> {
    Trace(Option<&'a [f64]>),
    Direct(&'a [f64]),
}

enum Dispatched {
    Trace(RobotTrace),
    Direct(Vec<DirectValue>),
}

fn run_mode<Sys, Act, O, const N: usize, const M: usize, const K: usize, const NX: usize>(
    sys: &Sys,
    act: &Act,
    out: &O,
    names: &[String],
    what: ExportWhat,
    mode: Mode<'_>,
) -> Result<Dispatched, Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    let check = |x: &[f64]| -> Result<(), Error> {
        if x.len() == NX && x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(invalid(
                "state",
                format!(
                    "{} values given, {NX} finite ones needed ({})",
                    x.len(),
                    names.join(",")
                ),
            ))
        }
    };
    match mode {
        Mode::Trace(sample) => {
            let s = match sample {
                Some(s) => {
                    check(s)?;
                    s.to_vec()
                }
                None => sample_state(NX),
            };
            trace::<Sys, Act, O, N, M, K, NX>(sys, act, out, names, &s, what, |_| Vec::new())
                .map(Dispatched::Trace)
        }
        Mode::Direct(x) => {
            check(x)?;
            let xs = SVector::<f64, NX>::from_column_slice(x);
            direct::<Sys, Act, O, N, M, K, NX>(sys, act, out, &xs, what).map(Dispatched::Direct)
        }
    }
}

fn trailers_n<const NT: usize, const NQ: usize, const M: usize, const NX: usize>(
    what: ExportWhat,
    l: f64,
    mode: Mode<'_>,
) -> Result<Dispatched, Error> {
    let robot = NTrailer::<NT, NQ, M>::typical();
    let output = robot.look_ahead(l);
    let out = OnConfiguration(&output);
    run_mode::<_, _, _, NQ, M, 2, NX>(
        &robot,
        &vehicle_motor()?,
        &out,
        &trailer_names(NT),
        what,
        mode,
    )
}

fn trailers_dispatch(
    n: usize,
    what: ExportWhat,
    l: f64,
    mode: Mode<'_>,
) -> Result<Dispatched, Error> {
    match n {
        1 => trailers_n::<1, 4, 2, 6>(what, l, mode),
        2 => trailers_n::<2, 5, 3, 7>(what, l, mode),
        3 => trailers_n::<3, 6, 4, 8>(what, l, mode),
        4 => trailers_n::<4, 7, 5, 9>(what, l, mode),
        5 => trailers_n::<5, 8, 6, 10>(what, l, mode),
        6 => trailers_n::<6, 9, 7, 11>(what, l, mode),
        7 => trailers_n::<7, 10, 8, 12>(what, l, mode),
        8 => trailers_n::<8, 11, 9, 13>(what, l, mode),
        9 => trailers_n::<9, 12, 10, 14>(what, l, mode),
        10 => trailers_n::<10, 13, 11, 15>(what, l, mode),
        _ => Err(invalid(
            "--robot",
            format!("trailers-{n}: N must be 1..=10"),
        )),
    }
}

fn mm_n<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    xml: &str,
    opts: &MobileManipulatorOptions,
    l: f64,
    what: ExportWhat,
    mode: Mode<'_>,
) -> Result<Dispatched, Error> {
    let robot = MobileManipulator::<N, K, NF>::from_urdf_str(xml, opts)?;
    let output = BaseAndJoints::new(l)?;
    let out = OnConfiguration::<_, N>(&output);
    let names = robot.state_names();
    run_mode::<_, _, _, N, 1, K, NX>(&robot, &DirectTorque, &out, &names, what, mode)
}

/// The export text for `req` in `format` (Rust: a function named after the robot and what,
/// e.g. `paper_wmr_all`).
pub fn export_text(req: &ExportRequest, format: ExportFormat) -> Result<String, Error> {
    let t = trace_robot(req, None)?;
    Ok(match format {
        ExportFormat::Sympy => emit_sympy(&t.export),
        ExportFormat::Latex => emit_latex(&t.export),
        ExportFormat::Rust => emit_rust(&t.export, &rust_fn_name(req)).map_err(symbolic_error)?,
    })
}

/// The Rust function name of an export: robot and what, snake case (`paper_wmr_lie`).
pub fn rust_fn_name(req: &ExportRequest) -> String {
    let robot = match req.robot {
        ExportRobot::PaperWmr => "paper_wmr".to_owned(),
        ExportRobot::Car => "car".to_owned(),
        ExportRobot::Trailers(n) => format!("trailers_{n}"),
        ExportRobot::MobileManipulator => "mobile_manipulator".to_owned(),
    };
    let what = match req.what {
        ExportWhat::All => "all",
        ExportWhat::Model => "model",
        ExportWhat::Lie => "lie",
        ExportWhat::Control => "control_step",
    };
    format!("{robot}_{what}")
}
