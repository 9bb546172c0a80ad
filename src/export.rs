//! `pfaff export`: a robot's model (eq. 7) and Lie-derivative quantities (eqs. 8, 11–12) as
//! expressions, traced from the robot's own trait impls with [`pfaff_symbolic::Traced`] through
//! the same library calls `pfaff eval` makes, and printed for SymPy, LaTeX or Rust. Every
//! registered robot exports through [`crate::registry::RobotInstance::trace`]; the functions
//! here are the generic parts its default uses.
//!
//! Keys (the conventions of `tests/data/wmr_reference.json`, matrices row-major): `M2`, `C2`,
//! `B2` (eq. 7; `G2` too when the robot's known forces do not vanish), `f_x`, `g_x` (eq. 8),
//! `h` (eq. 9), `Lf_h`, `Lf2_h` (eq. 11), `D` (eq. 12); for the paper's WMR with `θ̂`,
//! `Lf2_h_hat`, `D_hat` (eq. 15). All are functions of the state only (true `θ` = the robot's
//! parameters).

use nalgebra::{SMatrix, SVector};
use pfaff_control::{Reduced, lie_derivatives, lie_derivatives_generic, reduced_matrices};
use pfaff_model::{
    Actuator, AtTheta, ControlAffine, Output, ParameterizedModel, PfaffianSystem, Scalar,
    split_state,
};
use pfaff_symbolic::{Export, Matrix, Op, Traced, Tracer, emit_latex, emit_rust, emit_sympy};

use crate::Error;

pub use crate::generated::sample_state;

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

impl ExportWhat {
    /// The name in generated function names (`paper_wmr_lie`).
    pub fn name(self) -> &'static str {
        match self {
            ExportWhat::All => "all",
            ExportWhat::Model => "model",
            ExportWhat::Lie => "lie",
            ExportWhat::Control => "control_step",
        }
    }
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

/// Refuses what only the paper's WMR exports (`--what control`, `--theta-hat`), for `robot`.
pub fn refuse_wmr_options(
    robot: &str,
    what: ExportWhat,
    theta_hat: Option<&[f64]>,
) -> Result<(), Error> {
    if what == ExportWhat::Control {
        return Err(invalid(
            "what",
            format!(
                "control: the control step is exported for paper-wmr only (its θ-parametrized \
                 model and regressor of eqs. 15, 19), not for {robot}"
            ),
        ));
    }
    if theta_hat.is_some() {
        return Err(invalid(
            "theta_hat",
            format!("{robot} has no θ-parametrized model to export at θ̂ (eq. 15)"),
        ));
    }
    Ok(())
}

/// Checks a `θ̂` for an export of a robot with `p` parameters (none with `--what control`,
/// where `θ̂` is an input).
pub fn check_theta_hat(what: ExportWhat, theta_hat: Option<&[f64]>, p: usize) -> Result<(), Error> {
    let Some(th) = theta_hat else { return Ok(()) };
    if what == ExportWhat::Control {
        return Err(invalid(
            "theta_hat",
            "with what = control θ̂ is an input of the exported step, not a constant",
        ));
    }
    if th.len() != p {
        return Err(invalid(
            "theta_hat",
            format!("{} values given, θ̂ has {p}", th.len()),
        ));
    }
    if let Some(v) = th.iter().find(|v| !v.is_finite()) {
        return Err(invalid("theta_hat", format!("{v} is not finite")));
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
        v.push(("f_x", NX, 1, row_major(&f)));
        v.push(("g_x", NX, K, row_major(&g)));
        v.push(("h", K, 1, row_major(&lie.h)));
        v.push(("Lf_h", K, 1, row_major(&lie.lie_f_h)));
        v.push(("Lf2_h", K, 1, row_major(&lie.lie_f2_h)));
        v.push(("D", K, K, row_major(&lie.decoupling)));
    }
    v
}

fn row_major<T: Scalar, const R: usize, const C: usize>(m: &SMatrix<T, R, C>) -> Vec<T> {
    (0..R)
        .flat_map(|i| (0..C).map(move |j| m[(i, j)]))
        .collect()
}

fn check_state<const NX: usize>(names: &[String], x: &[f64]) -> Result<(), Error> {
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
}

/// The export's keys evaluated by the existing `f64` library paths (what `pfaff eval`
/// computes): [`reduced_matrices`] in `f64`, [`Reduced`]'s `f`, `g`, and the `f64` engine
/// [`lie_derivatives`]; `G2` always included.
pub fn direct_reduced<
    Sys,
    Act,
    O,
    const N: usize,
    const M: usize,
    const K: usize,
    const NX: usize,
>(
    sys: &Sys,
    act: &Act,
    out: &O,
    names: &[String],
    x: &[f64],
    what: ExportWhat,
) -> Result<Vec<DirectValue>, Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    check_state::<NX>(names, x)?;
    let x = SVector::<f64, NX>::from_column_slice(x);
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
        let (q, vel) = split_state::<f64, N, K, NX>(&x);
        let rm = reduced_matrices::<f64, Sys, Act, N, M, K>(sys, act, &q, &vel);
        push("M2", K, K, row_major(&rm.m2));
        push("C2", K, K, row_major(&rm.c2));
        push("B2", K, K, row_major(&rm.b2));
        push("G2", K, 1, row_major(&rm.g2));
    }
    if matches!(what, ExportWhat::All | ExportWhat::Lie) {
        let reduced = Reduced::new(sys, act);
        let f: SVector<f64, NX> = reduced.drift(&x);
        let g = ControlAffine::<NX, K>::input_fields(&reduced, &x);
        let lie = lie_derivatives::<_, O, NX, K, K>(&reduced, out, &x)?;
        push("f_x", NX, 1, row_major(&f));
        push("g_x", NX, K, row_major(&g));
        push("h", K, 1, row_major(&lie.h));
        push("Lf_h", K, 1, row_major(&lie.lie_f_h));
        push("Lf2_h", K, 1, row_major(&lie.lie_f2_h));
        push("D", K, K, row_major(&lie.decoupling));
    }
    Ok(v)
}

/// Traces the reduction and the Lie derivatives of a robot at `sample` (default
/// [`sample_state`]); drops `G2` if it is identically zero.
pub fn trace_reduced<Sys, Act, O, const N: usize, const M: usize, const K: usize, const NX: usize>(
    sys: &Sys,
    act: &Act,
    out: &O,
    names: &[String],
    sample: Option<&[f64]>,
    what: ExportWhat,
) -> Result<RobotTrace, Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    trace_reduced_with::<Sys, Act, O, N, M, K, NX>(sys, act, out, names, sample, what, |_| {
        Vec::new()
    })
}

/// [`trace_reduced`] with more outputs traced from the same state (`extra`).
pub fn trace_reduced_with<
    Sys,
    Act,
    O,
    const N: usize,
    const M: usize,
    const K: usize,
    const NX: usize,
>(
    sys: &Sys,
    act: &Act,
    out: &O,
    names: &[String],
    sample: Option<&[f64]>,
    what: ExportWhat,
    extra: impl FnOnce(&SVector<Traced, NX>) -> Vec<Matrix>,
) -> Result<RobotTrace, Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    O: Output<NX, K>,
{
    if names.len() != NX {
        return Err(invalid(
            "state names",
            format!("{} given for a state of {NX}", names.len()),
        ));
    }
    let sample = match sample {
        Some(s) => {
            check_state::<NX>(names, s)?;
            s.to_vec()
        }
        None => sample_state(NX),
    };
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
        sample,
    })
}

/// `Lf2_h_hat` and `D_hat` (eq. 15) of a θ-parametrized model at `θ̂`, traced at `x`.
pub fn at_theta_matrices<Mdl, O, const N: usize, const K: usize, const P: usize, const NX: usize>(
    model: &Mdl,
    theta_hat: SVector<f64, P>,
    out: &O,
    x: &SVector<Traced, NX>,
) -> Vec<Matrix>
where
    Mdl: ParameterizedModel<N, K, P>,
    O: Output<NX, K>,
{
    let at_hat = AtTheta::<_, N, P>::new(model, theta_hat);
    let lie = lie_derivatives_generic::<Traced, _, _, NX, K, K>(&at_hat, out, x);
    vec![
        Matrix::from_smatrix("Lf2_h_hat", &lie.lie_f2_h),
        Matrix::from_smatrix("D_hat", &lie.decoupling),
    ]
}

/// [`at_theta_matrices`] evaluated directly in `f64`.
pub fn at_theta_values<Mdl, O, const N: usize, const K: usize, const P: usize, const NX: usize>(
    model: &Mdl,
    theta_hat: SVector<f64, P>,
    out: &O,
    x: &SVector<f64, NX>,
) -> Result<Vec<DirectValue>, Error>
where
    Mdl: ParameterizedModel<N, K, P>,
    O: Output<NX, K>,
{
    let at_hat = AtTheta::<_, N, P>::new(model, theta_hat);
    let lie = lie_derivatives(&at_hat, out, x)?;
    Ok(vec![
        DirectValue {
            name: "Lf2_h_hat".into(),
            rows: K,
            cols: 1,
            values: row_major(&lie.lie_f2_h),
        },
        DirectValue {
            name: "D_hat".into(),
            rows: K,
            cols: K,
            values: row_major(&lie.decoupling),
        },
    ])
}

/// A robot's trace as text in `format` (Rust: a function named `fn_name`,
/// [`rust_fn_name`] for a robot's). [`crate::registry::RobotInstance::export_text`] traces
/// and renders in one call.
pub fn render(trace: &RobotTrace, fn_name: &str, format: ExportFormat) -> Result<String, Error> {
    Ok(match format {
        ExportFormat::Sympy => emit_sympy(&trace.export),
        ExportFormat::Latex => emit_latex(&trace.export),
        ExportFormat::Rust => emit_rust(&trace.export, fn_name).map_err(symbolic_error)?,
    })
}

/// The Rust function name of an export: robot and what, snake case (`paper_wmr_lie`).
pub fn rust_fn_name(robot: &str, what: ExportWhat) -> String {
    let robot: String = robot
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("{robot}_{}", what.name())
}
