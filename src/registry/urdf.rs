//! `urdf`: any wheeled URDF on a planar root ([`pfaff_robots::wheeled`], `docs/wheels.md`) as a
//! registered robot. The rows of `A(q)` come from the tree, `S(q)` by elimination, the inputs
//! are the actuated joints' torques about their own axes (`τ = u`, no motor model), and the
//! output is the point `look_ahead` m ahead of the drive axle, then the arm joints. The closed
//! loop is the registry's default: the paper's controller with the `K` input gains unknown.

use std::path::PathBuf;

use pfaff_model::{DirectTorque, PfaffianSystem};
use pfaff_robots::urdf::UrdfDocument;
use pfaff_robots::wheeled::{
    Linkage, LinkageKind, MAX_COORDINATES, WheelOptions, WheeledModel, WheeledOutput, WheeledSystem,
};

use super::{
    OptionInfo, Robot, RobotEntry, RobotInstance, RobotTable, check_table_keys, instance,
    look_ahead, table_value,
};
use crate::Error;
use crate::eval::{EvalRequest, EvalValue, Evaluation};
use crate::runner::{Integrator, Names};
use crate::scenario::{
    ControllerSpec, ErrorKind, NoiseSpec, PerEntry, ReferenceSpec, RegressorKind, Scenario,
    SlipSpec,
};

/// The file `--robot urdf` reads without `--urdf`: the TurtleBot3 Burger.
pub const TURTLEBOT3_BURGER_URDF: &str = include_str!("../../data/urdf/turtlebot3_burger.urdf");

/// The table keys of `urdf`.
const KEYS: [&str; 9] = [
    "urdf",
    "wheels",
    "wheel_radius",
    "locked",
    "actuated",
    "ackermann",
    "parallel",
    "output",
    "look_ahead",
];

/// The default look-ahead distance, m.
const LOOK_AHEAD: f64 = 0.1;

/// A wheeled URDF robot at its sizes.
#[derive(Debug, Clone)]
///
/// `PADDED`: run at a larger compiled size ([`WheeledModel::sized`]); such a robot does not
/// export (its generated code would carry the padding), so its export path is not compiled.
pub struct UrdfRobot<const N: usize, const M: usize, const K: usize, const PADDED: bool> {
    system: WheeledSystem<N, M, K>,
    output: WheeledOutput<N, K>,
    names: Names,
    look_ahead: f64,
    warnings: Vec<String>,
    description: String,
}

/// The robot interface of [`UrdfRobot`]; the padded one refuses export.
macro_rules! urdf_robot {
    ($padded:literal, $($export:tt)*) => {
        impl<const N: usize, const M: usize, const K: usize, const NX: usize> Robot<N, M, K, NX>
            for UrdfRobot<N, M, K, $padded>
        {
    type System = WheeledSystem<N, M, K>;
    type Actuator = DirectTorque;
    type Output = WheeledOutput<N, K>;

    fn name(&self) -> String {
        "urdf".into()
    }
    fn description(&self) -> String {
        self.description.clone()
    }
    fn singular_set(&self) -> String {
        "L = 0, or where the actuated joints' velocities stop being independent; pick another \
         output with --output (robot.output: LINK@X:Y:Z points and JOINT names), e.g. a point \
         ahead of a steered wheel, or other joints"
            .into()
    }
    fn system(&self) -> &Self::System {
        &self.system
    }
    fn actuator(&self) -> &DirectTorque {
        &DirectTorque
    }
    fn output(&self) -> &Self::Output {
        &self.output
    }
    fn look_ahead(&self) -> Option<f64> {
        Some(self.look_ahead)
    }
    fn names(&self) -> Names {
        self.names.clone()
    }
    fn scenarios(&self) -> Vec<Scenario> {
        vec![urdf_scenario(N, K)]
    }
    fn options(&self) -> Vec<OptionInfo> {
        options()
    }
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    /// The registry's evaluation, then `A(q)` and `S(q)` (so that a checker can map physical
    /// velocities to `v`).
    fn eval(&self, state: &[f64], request: &EvalRequest) -> Result<Evaluation, Error> {
        request.refuse_wmr_options("urdf")?;
        let names = <Self as Robot<N, M, K, NX>>::names(self);
        let mut e = crate::eval::eval_reduced::<_, _, _, N, M, K, NX>(
            "urdf",
            &self.system,
            &DirectTorque,
            &self.output,
            &names,
            Some(self.look_ahead),
            state,
        )?;
        let q = nalgebra::SVector::<f64, N>::from_column_slice(&state[..N]);
        let rows = |m: &dyn Fn(usize, usize) -> f64, r: usize, c: usize| -> Vec<Vec<f64>> {
            (0..r).map(|i| (0..c).map(|j| m(i, j)).collect()).collect()
        };
        let a = self.system.constraint_matrix(&q);
        let s = self.system.null_space_basis(&q);
        e.push("A", EvalValue::Matrix(rows(&|i, j| a[(i, j)], M, N)));
        e.push("S", EvalValue::Matrix(rows(&|i, j| s[(i, j)], N, K)));
        Ok(e)
    }
            $($export)*
        }
    };
}

urdf_robot!(false,);
#[rustfmt::skip]
urdf_robot!(
    true,
    fn trace(
        &self,
        _what: crate::export::ExportWhat,
        _theta_hat: Option<&[f64]>,
    ) -> Result<crate::export::RobotTrace, Error> {
        Err(no_export(self.system.n(), M - (N - self.system.n()), K))
    }
    fn direct_values(
        &self,
        _what: crate::export::ExportWhat,
        _theta_hat: Option<&[f64]>,
        _x: &[f64],
    ) -> Result<Vec<crate::export::DirectValue>, Error> {
        Err(no_export(self.system.n(), M - (N - self.system.n()), K))
    }
);

/// The table's options.
fn options() -> Vec<OptionInfo> {
    vec![
        OptionInfo::new(
            "urdf",
            serde_json::json!(null),
            "the URDF file (default: the embedded TurtleBot3 Burger)",
        ),
        OptionInfo::new(
            "wheels",
            serde_json::json!([]),
            "the wheel joints (default: found in the tree)",
        ),
        OptionInfo::new(
            "wheel_radius",
            serde_json::json!({}),
            "radii by wheel joint, m (for wheels with only meshes)",
        ),
        OptionInfo::new("locked", serde_json::json!([]), "joints held at 0"),
        OptionInfo::new(
            "actuated",
            serde_json::json!([]),
            "the actuated joints (default: every wheel that is not a castor, every other \
             movable joint but castor swivels)",
        ),
        OptionInfo::new(
            "ackermann",
            serde_json::json!([]),
            "[LEADER, FOLLOWER] steering hinges: the follower turns by the exact Ackermann \
             relation for the file's wheelbase and track (no coordinate of its own)",
        ),
        OptionInfo::new(
            "parallel",
            serde_json::json!([]),
            "[LEADER, FOLLOWER] steering hinges turning by the same angle",
        ),
        OptionInfo::new(
            "output",
            serde_json::json!(null),
            "the tracked output, K values: LINK@X:Y:Z points (x, y of a point of a link) and \
             JOINT names, comma-separated (default: the point L ahead of the drive axle or the \
             steered wheel, then the arm joints)",
        ),
        OptionInfo::new(
            "look_ahead",
            serde_json::json!(LOOK_AHEAD),
            "distance L of the tracked point ahead of the drive axle, m (default output only)",
        ),
    ]
}

/// The built-in scenario `urdf` for `n` coordinates and `k` inputs: 60 s at 0.01 s (RK4,
/// 4 substeps), the figure-eight `(0, 0, 1, 0.1)` for the base point and sinusoids for the
/// joints, the base starting 0.2 m off; input gains unknown (`θ̂(0) = 1`), inputs limited to
/// 1 N m (base) and 1.5 N m (joints).
pub fn urdf_scenario(n: usize, k: usize) -> Scenario {
    let joints = k.saturating_sub(2);
    let channels = |base: f64, arm: f64| {
        PerEntry::Each((0..k).map(|i| if i < 2 { base } else { arm }).collect())
    };
    let mut x0 = vec![-0.2, -0.2, 0.3];
    x0.extend(std::iter::repeat_n(0.0, n - 3));
    x0.extend(std::iter::repeat_n(0.0, k));
    let mut std = vec![0.002, 0.002, 0.005];
    std.extend(std::iter::repeat_n(0.001, n - 3));
    std.extend(std::iter::repeat_n(0.01, k));
    Scenario {
        name: "urdf".into(),
        t_end: 60.0,
        dt: 0.01,
        substeps: 4,
        integrator: Integrator::Rk4,
        initial_state: x0,
        reference: ReferenceSpec {
            offset: PerEntry::Each(vec![0.0; joints]),
            amplitude: PerEntry::Each(vec![0.3; joints]),
            frequency: PerEntry::Each((0..joints).map(|i| 0.3 + 0.1 * i as f64).collect()),
            ..ReferenceSpec::figure_eight(0.0, 0.0, 1.0, 0.1)
        },
        controller: ControllerSpec {
            beta1: channels(6.0, 20.0),
            beta2: channels(9.0, 100.0),
            alpha: channels(3.0, 10.0),
            gamma: 0.05.into(),
            sigma: 0.1,
            prior_sigma: 0.1,
            u_max: channels(1.0, 1.5),
            theta_hat0: Some(1.0.into()),
            theta_hat0_factors: None,
            projection: true,
            theta_min: 0.2.into(),
            theta_max: 5.0.into(),
            recommended_theta_min: 0.2.into(),
            error: ErrorKind::SatAware,
            adaptation: true,
            regressor: RegressorKind::Ad,
            max_condition: pfaff_control::MAX_CONDITION,
        },
        noise: NoiseSpec {
            enabled: true,
            seed: 1,
            std: PerEntry::Each(std),
        },
        slip: SlipSpec::default(),
    }
}

/// The `urdf` entry: reads the file once, finds the wheels and maps the sizes onto the
/// compiled ones ([`SIZES`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct UrdfEntry;

/// The sizes `(N, M, K)` the registry compiles the `urdf` robot for.
pub const SIZES: [(usize, usize, usize); 3] = [(5, 3, 2), (9, 7, 2), (10, 3, 7)];

/// The wheel options of a table.
fn wheel_options(table: &RobotTable) -> Result<WheelOptions, Error> {
    let radii: toml::Table = table_value(table, "wheel_radius", toml::Table::new())?;
    let mut wheel_radius = Vec::new();
    for (joint, r) in radii {
        let r: f64 = r.clone().try_into().map_err(|e: toml::de::Error| {
            Error::Scenario(crate::scenario::ScenarioError::Invalid {
                field: format!("robot.wheel_radius.{joint}"),
                reason: e.message().trim().replace('\n', " "),
            })
        })?;
        wheel_radius.push((joint, r));
    }
    let mut linkages = Vec::new();
    for (key, kind) in [
        ("ackermann", LinkageKind::Ackermann),
        ("parallel", LinkageKind::Parallel),
    ] {
        let pair: Vec<String> = table_value(table, key, Vec::new())?;
        let linkage = Linkage::from_names(kind, &pair).map_err(|reason| {
            Error::Scenario(crate::scenario::ScenarioError::Invalid {
                field: format!("robot.{key}"),
                reason,
            })
        })?;
        linkages.extend(linkage);
    }
    Ok(WheelOptions {
        wheels: table_value(table, "wheels", Vec::new())?,
        wheel_radius,
        locked: table_value(table, "locked", Vec::new())?,
        actuated: table_value(table, "actuated", Vec::new())?,
        linkages,
        ..WheelOptions::default()
    })
}

/// The wheeled model of a table (its `urdf`, or the embedded Burger) and the document.
pub fn wheeled_model(table: &RobotTable) -> Result<(WheeledModel, UrdfDocument), Error> {
    let urdf: Option<PathBuf> = table_value(table, "urdf", None)?;
    let doc = match &urdf {
        None => UrdfDocument::parse(TURTLEBOT3_BURGER_URDF, "turtlebot3_burger.urdf (embedded)")?,
        Some(p) => UrdfDocument::load(p)?,
    };
    let model = WheeledModel::from_document(&doc, &wheel_options(table)?)?;
    Ok((model, doc))
}

/// The robot at sizes `N, M, K` (`N > n()`: padded).
fn robot<const N: usize, const M: usize, const K: usize, const PADDED: bool>(
    model: &WheeledModel,
    l: f64,
    spec: Option<&str>,
    source: &str,
) -> Result<UrdfRobot<N, M, K, PADDED>, Error> {
    let system = model.sized::<N, M, K>()?;
    let parts = match spec {
        Some(s) => model.output_from_spec(s)?,
        None => model.default_output(l)?,
    };
    let output = WheeledOutput::<N, K>::new(&system, parts)?;
    let report = model.report();
    let coordinate = |c: usize| model.coordinate_names()[c].clone();
    // The default output: `px`, `py`, then the joints; a given one: `<link>_x`, `<link>_y` per
    // point (numbered when a link has more than one), and the joints.
    let mut output_names = Vec::new();
    let links = model.multibody().link_names();
    let spec_parts: Vec<&str> = spec
        .map(|s| s.split(',').map(str::trim).collect())
        .unwrap_or_default();
    for (i, p) in output.parts().iter().enumerate() {
        match p {
            pfaff_robots::wheeled::OutputPart::Joint(c) => output_names.push(coordinate(*c)),
            _ if spec.is_none() => {
                output_names.push("px".to_owned());
                output_names.push("py".to_owned());
            }
            _ => {
                let link = spec_parts
                    .get(i)
                    .and_then(|s| s.split_once('@'))
                    .map_or("p", |(l, _)| l.trim());
                let link = if links.contains(&link) { link } else { "p" };
                let mut stem = link.to_owned();
                let mut k = 2;
                while output_names.iter().any(|n| *n == format!("{stem}_x")) {
                    stem = format!("{link}{k}");
                    k += 1;
                }
                output_names.push(format!("{stem}_x"));
                output_names.push(format!("{stem}_y"));
            }
        }
    }
    // Padding coordinates (N > n) are named after the robot's own, then stripped by
    // `Padded`.
    let n = model.n();
    let mut state = report.state_names.clone();
    let pads: Vec<String> = (1..=N - n).map(|i| format!("padding_{i}")).collect();
    state.splice(n..n, pads);
    let names = Names {
        state,
        input: report.input_names.clone(),
        output: output_names,
    };
    let mut warnings = model.warnings().to_vec();
    warnings.extend(report.notes.iter().cloned());
    Ok(UrdfRobot {
        system,
        output,
        names,
        look_ahead: l,
        warnings,
        description: format!(
            "a wheeled robot from a URDF ({source}: {} wheels, N = {}, M = {}, K = {K})",
            model.wheels().len(),
            model.n(),
            model.m()
        ),
    })
}

/// The robot at its exact sizes.
fn exact<const N: usize, const M: usize, const K: usize, const NX: usize>(
    model: &WheeledModel,
    l: f64,
    spec: Option<&str>,
    source: &str,
) -> Result<Box<dyn RobotInstance>, Error> {
    let r = robot::<N, M, K, false>(model, l, spec, source)?;
    Ok(instance::<UrdfRobot<N, M, K, false>, N, M, K, NX>(r))
}

/// The robot padded to `N` coordinates.
fn padded<const N: usize, const M: usize, const K: usize, const NX: usize>(
    model: &WheeledModel,
    l: f64,
    spec: Option<&str>,
    source: &str,
) -> Result<Box<dyn RobotInstance>, Error> {
    let r = robot::<N, M, K, true>(model, l, spec, source)?;
    Ok(Box::new(Padded {
        inner: instance::<UrdfRobot<N, M, K, true>, N, M, K, NX>(r),
        n: model.n(),
        m: model.m(),
        pad: N - model.n(),
        k: K,
    }))
}

/// A wheeled URDF robot run at a larger compiled size: `pad` padding coordinates after its
/// `n` own, each held by one more row ([`WheeledModel::sized`]). Everything a user gives or
/// sees has the robot's own sizes: scenarios and states are padded on the way in, runs and
/// evaluations stripped on the way out.
struct Padded {
    inner: Box<dyn RobotInstance>,
    n: usize,
    m: usize,
    pad: usize,
    k: usize,
}

impl Padded {
    /// `x` (robot sizes, `n + k`) with zeros at the padding coordinates.
    fn pad_state(&self, x: &[f64]) -> Vec<f64> {
        let mut p = x.to_vec();
        let at = self.n.min(p.len());
        p.splice(at..at, std::iter::repeat_n(0.0, self.pad));
        p
    }

    /// The padded state indices.
    fn padding(&self) -> std::ops::Range<usize> {
        self.n..self.n + self.pad
    }

    fn check_state(&self, what: &str, x: &[f64]) -> Result<(), Error> {
        let nx = self.n + self.k;
        if x.len() != nx {
            return Err(Error::Scenario(crate::scenario::ScenarioError::Invalid {
                field: what.into(),
                reason: format!(
                    "has {} entries, the robot needs {nx} (or one number for all)",
                    x.len()
                ),
            }));
        }
        Ok(())
    }

    fn strip_scenario(&self, mut s: Scenario) -> Scenario {
        let keep = |v: &mut Vec<f64>, n: usize, pad: usize| {
            if v.len() >= n + pad {
                v.drain(n..n + pad);
            }
        };
        keep(&mut s.initial_state, self.n, self.pad);
        if let PerEntry::Each(v) = &mut s.noise.std {
            keep(v, self.n, self.pad);
        }
        s
    }
}

impl RobotInstance for Padded {
    fn info(&self) -> super::RobotInfo {
        let mut info = self.inner.info();
        info.n = self.n;
        info.m = self.m;
        info.state_names.drain(self.padding());
        info
    }
    fn scenario(&self, name: Option<&str>) -> Result<Scenario, Error> {
        self.inner.scenario(name).map(|s| self.strip_scenario(s))
    }
    fn simulate(
        &self,
        scenario: &Scenario,
        kind: crate::scenario::ControllerKind,
    ) -> Result<crate::runner::Run, Error> {
        self.check_state("initial_state", &scenario.initial_state)?;
        let mut padded = scenario.clone();
        padded.initial_state = self.pad_state(&scenario.initial_state);
        if let PerEntry::Each(v) = &scenario.noise.std {
            self.check_state("noise.std", v)?;
            padded.noise.std = PerEntry::Each(self.pad_state(v));
        }
        let run = self.inner.simulate(&padded, kind)?;
        let lambdas: Vec<usize> = (self.m..self.m + self.pad).collect();
        Ok(run.without(&self.padding().collect::<Vec<_>>(), &lambdas))
    }
    fn eval(
        &self,
        state: &[f64],
        request: &crate::eval::EvalRequest,
    ) -> Result<crate::eval::Evaluation, Error> {
        if state.len() != self.n + self.k {
            let names = self.info().state_names.join(",");
            return Err(Error::InvalidArgument {
                what: "state".into(),
                reason: format!(
                    "has {} entries, urdf has {} ({names})",
                    state.len(),
                    self.n + self.k
                ),
            });
        }
        let mut e = self.inner.eval(&self.pad_state(state), request)?;
        strip_evaluation(&mut e, self.n, self.m, self.pad);
        Ok(e)
    }
    fn trace(
        &self,
        _what: crate::export::ExportWhat,
        _theta_hat: Option<&[f64]>,
    ) -> Result<crate::export::RobotTrace, Error> {
        Err(no_export(self.n, self.m, self.k))
    }
    fn direct_values(
        &self,
        _what: crate::export::ExportWhat,
        _theta_hat: Option<&[f64]>,
        _x: &[f64],
    ) -> Result<Vec<crate::export::DirectValue>, Error> {
        Err(no_export(self.n, self.m, self.k))
    }
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings()
    }
}

/// Export of a padded robot: refused, naming the sizes that export.
fn no_export(n: usize, m: usize, k: usize) -> Error {
    Error::InvalidArgument {
        what: "export".into(),
        reason: format!(
            "this wheeled URDF (N = {n}, M = {m}, K = {k}) runs at a padded compiled size; \
             export needs one of the exact sizes {SIZES:?} (N, M, K)"
        ),
    }
}

/// Removes the padding from an evaluation's state-sized entries: `state_names`, `f_x`, the
/// rows of `g_x` and `S`, the rows and columns of `A`.
fn strip_evaluation(e: &mut crate::eval::Evaluation, n: usize, m: usize, pad: usize) {
    use crate::eval::EvalValue;
    for (key, v) in &mut e.fields {
        match (key.as_str(), v) {
            ("state_names", EvalValue::Names(x)) => {
                x.drain(n..n + pad);
            }
            ("f_x", EvalValue::Vector(x)) => {
                x.drain(n..n + pad);
            }
            ("g_x" | "S", EvalValue::Matrix(rows)) => {
                rows.drain(n..n + pad);
            }
            ("A", EvalValue::Matrix(rows)) => {
                rows.truncate(m);
                for r in rows.iter_mut() {
                    r.drain(n..n + pad);
                }
            }
            _ => {}
        }
    }
}

/// The largest `K` the padded sizes cover.
pub(crate) const MAX_INPUTS: usize = 8;

fn too_many_inputs(source: &str, n: usize, k: usize) -> Error {
    Error::InvalidArgument {
        what: "robot urdf".into(),
        reason: format!(
            "{source}: N = {n}, K = {k}: this build of pfaff runs wheeled URDF robots of up to \
             {MAX_COORDINATES} coordinates and {MAX_INPUTS} inputs (lock joints with --locked)"
        ),
    }
}

impl RobotEntry for UrdfEntry {
    fn name(&self) -> String {
        "urdf".into()
    }
    fn accepts(&self, name: &str) -> bool {
        name == "urdf"
    }
    fn build(&self, name: &str, table: &RobotTable) -> Result<Box<dyn RobotInstance>, Error> {
        if !self.accepts(name) {
            return Err(Error::InvalidArgument {
                what: "robot".into(),
                reason: format!("{name:?} is not urdf"),
            });
        }
        check_table_keys(name, table, &KEYS)?;
        let l = look_ahead(table, LOOK_AHEAD)?;
        let spec: Option<String> = table_value(table, "output", None)?;
        if spec.is_some() && table.contains_key("look_ahead") {
            return Err(Error::Scenario(crate::scenario::ScenarioError::Invalid {
                field: "robot.look_ahead".into(),
                reason: "sets the distance of the default output, and robot.output (--output) \
                         is given: the look-ahead would have no effect; give the point in the \
                         output instead"
                    .into(),
            }));
        }
        let spec = spec.as_deref();
        let (model, doc) = wheeled_model(table)?;
        let source = doc.source_name().to_owned();
        match (model.n(), model.m(), model.k()) {
            (5, 3, 2) => exact::<5, 3, 2, 7>(&model, l, spec, &source),
            (9, 7, 2) => exact::<9, 7, 2, 11>(&model, l, spec, &source),
            (10, 3, 7) => exact::<10, 3, 7, 17>(&model, l, spec, &source),
            (n, _, k) if n <= MAX_COORDINATES => match k {
                2 => padded::<24, 22, 2, 26>(&model, l, spec, &source),
                3 => padded::<24, 21, 3, 27>(&model, l, spec, &source),
                4 => padded::<24, 20, 4, 28>(&model, l, spec, &source),
                5 => padded::<24, 19, 5, 29>(&model, l, spec, &source),
                6 => padded::<24, 18, 6, 30>(&model, l, spec, &source),
                7 => padded::<24, 17, 7, 31>(&model, l, spec, &source),
                8 => padded::<24, 16, 8, 32>(&model, l, spec, &source),
                _ => Err(too_many_inputs(&source, n, k)),
            },
            (n, m, k) => Err(Error::InvalidArgument {
                what: "robot urdf".into(),
                reason: format!(
                    "{source}: N, M, K = {n}, {m}, {k}; this build of pfaff runs wheeled URDF \
                     robots of the sizes {SIZES:?} (pfaff urdf FILE --json reports the wheels \
                     and rows of any file up to 24 coordinates)"
                ),
            }),
        }
    }
    fn provides_scenario(&self, scenario: &str) -> bool {
        scenario == "urdf"
    }
}
