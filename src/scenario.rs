//! Simulation scenarios as TOML (spec S-6), two built in: `paper-text` and `paper-figure`.
//!
//! Every table rejects unknown keys with a message naming them; absent keys take the spec's
//! values (spec S-6, `docs/model.md` §8). A scenario file need only say what differs, e.g.
//!
//! ```toml
//! name = "slow"
//! t_end = 60.0
//! [reference]
//! wr = 0.03
//! ```

use std::path::{Path, PathBuf};

use pfaff_robots::wmr::WmrParams;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::sim::Integrator;

/// What is wrong with a scenario.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// Not valid TOML, an unknown key, or a value of the wrong type (the message names the key
    /// and the line).
    #[error("{source_name}: {message}")]
    Toml {
        /// The file (or built-in) name.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// A value out of range.
    #[error("scenario field `{field}`: {reason}")]
    Invalid {
        /// The dotted key, e.g. `noise.std[2]`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// Neither a built-in scenario nor a `.toml` file.
    #[error("unknown scenario {name:?}: built-in scenarios are {known:?}, or give a .toml file")]
    Unknown {
        /// The name given.
        name: String,
        /// The built-in names.
        known: Vec<&'static str>,
    },
}

/// The reference of eq. (51).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceSpec {
    /// `x_g`, m.
    pub xg: f64,
    /// `y_g`, m.
    pub yg: f64,
    /// `R`, m.
    pub r: f64,
    /// `ω_r`, rad/s.
    pub wr: f64,
}

impl Default for ReferenceSpec {
    fn default() -> Self {
        Self {
            xg: 10.0,
            yg: 25.0,
            r: 7.5,
            wr: 0.05,
        }
    }
}

/// Wheel friction (spec S-6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionSpec {
    /// On or off.
    pub enabled: bool,
    /// `c_v`, N m s / rad.
    pub viscous: f64,
    /// `c_c`, N m.
    pub coulomb: f64,
    /// `ε_s`, rad/s.
    pub smoothing: f64,
}

impl Default for FrictionSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            viscous: 0.9,
            coulomb: 0.75,
            smoothing: 0.1,
        }
    }
}

/// Wheel disturbance torques `A sin(ω_d t)` (spec S-6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceSpec {
    /// On or off.
    pub enabled: bool,
    /// `A`, N m.
    pub amplitude: f64,
    /// `ω_d`, rad/s.
    pub frequency: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            amplitude: 10.0,
            frequency: 3.0,
        }
    }
}

/// Measurement noise (spec S-6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseSpec {
    /// On or off.
    pub enabled: bool,
    /// Standard deviations for `[x₀, y₀, φ, v, ω]`.
    pub std: [f64; 5],
    /// RNG seed.
    pub seed: u64,
}

impl Default for NoiseSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            std: [0.01, 0.01, 0.005, 0.01, 0.01],
            seed: 1,
        }
    }
}

/// Which error drives adaptation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorKind {
    /// `ε = ė + α e` (eq. 22).
    Paper,
    /// The ζ-filtered error of spec S-7.2.
    #[default]
    SatAware,
}

/// Which regressor the controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RegressorKind {
    /// `W = J S ∂v̇/∂θ` by AD (the generic route).
    #[default]
    Ad,
    /// The hand-written `W` of spec S-5.
    ClosedForm,
}

/// The controller (spec S-6 gains; S-7 safeguards).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSpec {
    /// `β₁` (both channels).
    pub beta1: f64,
    /// `β₂`.
    pub beta2: f64,
    /// `α`.
    pub alpha: f64,
    /// `diag(Γ)`.
    pub gamma: [f64; 6],
    /// `σ` of the `robust-afl` controller (the `afl` controller uses 0).
    pub sigma: f64,
    /// `|u_a,i| ≤ u_max`, V.
    pub u_max: f64,
    /// `θ̂(0) = factors ∘ θ`.
    pub theta_hat0_factors: [f64; 6],
    /// The adaptation error.
    pub error: ErrorKind,
    /// Box projection `θ̂₁ ≥ floors[0]`, `θ̂₃ ≥ floors[1]` (spec S-7.1).
    pub projection: bool,
    /// The projection floors for `θ̂₁`, `θ̂₃`.
    pub theta_floors: [f64; 2],
    /// Adaptation on (off: `θ̂` stays at `θ̂(0)`).
    pub adaptation: bool,
    /// The regressor.
    pub regressor: RegressorKind,
    /// `σ` of the `recommended` controller's leakage towards the prior `θ₀ = θ̂(0)`,
    /// `− Γ σ (θ̂ − θ₀)` (the `afl` and `robust-afl` controllers do not read it).
    pub prior_sigma: f64,
    /// Floors of `θ̂₄`, `θ̂₅` in the `recommended` controller's projection (`θ̂₁`, `θ̂₃` take
    /// `theta_floors`); like those, applied only while `projection` is on.
    pub theta_floors_45: [f64; 2],
}

impl Default for ControllerSpec {
    fn default() -> Self {
        Self {
            beta1: 6.0,
            beta2: 9.0,
            alpha: 3.0,
            gamma: crate::paper::GAMMA_DIAG,
            sigma: crate::paper::SIGMA,
            u_max: crate::paper::U_MAX,
            theta_hat0_factors: crate::paper::THETA_HAT0_FACTORS,
            error: ErrorKind::SatAware,
            projection: true,
            theta_floors: [0.01, 0.01],
            adaptation: true,
            regressor: RegressorKind::Ad,
            prior_sigma: crate::paper::PRIOR_SIGMA,
            theta_floors_45: crate::paper::THETA_FLOORS_45,
        }
    }
}

/// A simulation scenario (spec S-6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name (used for output folders).
    pub name: String,
    /// End time, s.
    pub t_end: f64,
    /// Controller period (zero-order hold), s.
    pub dt: f64,
    /// Integration steps per controller period.
    pub substeps: usize,
    /// The integrator.
    pub integrator: Integrator,
    /// `x(0) = [x₀, y₀, φ, v, ω]`.
    pub initial_state: [f64; 5],
    /// Look-ahead `L`, m.
    pub look_ahead: f64,
    /// Robot parameters (absent fields: eq. 52); or the robot's name, `robot = "paper-wmr"`.
    #[serde(deserialize_with = "wmr_robot")]
    pub robot: WmrParams,
    /// Take geometry and inertia from this URDF (motor constants from `robot`).
    pub urdf: Option<PathBuf>,
    /// The reference.
    pub reference: ReferenceSpec,
    /// Friction.
    pub friction: FrictionSpec,
    /// Disturbance.
    pub disturbance: DisturbanceSpec,
    /// Noise.
    pub noise: NoiseSpec,
    /// Controller.
    pub controller: ControllerSpec,
    /// The no-slip check (friction coefficient μ, default 0.8).
    pub slip: crate::vehicle::SlipSpec,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "paper-text".into(),
            t_end: 140.0,
            dt: 0.02,
            substeps: 1,
            integrator: Integrator::Euler,
            // −π/6 as tests/data/wmr_reference.json writes it: −0.5235987755982988 (π rounded,
            // then /6), one ulp from the correctly rounded −FRAC_PI_6 (docs/model.md §8).
            initial_state: [2.5, 6.0, -std::f64::consts::PI / 6.0, 0.0, 0.0],
            look_ahead: 0.1,
            robot: WmrParams::PAPER,
            urdf: None,
            reference: ReferenceSpec::default(),
            friction: FrictionSpec::default(),
            disturbance: DisturbanceSpec::default(),
            noise: NoiseSpec::default(),
            controller: ControllerSpec::default(),
            slip: crate::vehicle::SlipSpec::default(),
        }
    }
}

/// The `robot` key of a WMR scenario: the name `"paper-wmr"` (the paper's parameters) or a
/// table of parameters.
fn wmr_robot<'de, D: serde::Deserializer<'de>>(d: D) -> Result<WmrParams, D::Error> {
    use serde::de::Error as _;
    match toml::Value::deserialize(d)? {
        toml::Value::String(s) if s == "paper-wmr" => Ok(WmrParams::PAPER),
        toml::Value::String(s) => Err(D::Error::custom(format!(
            "robot = {s:?}: a paper-wmr scenario takes robot = \"paper-wmr\" or a [robot] table \
             of WMR parameters (car, trailers-N and mobile-manipulator scenarios are read by \
             `pfaff simulate --robot ...`)"
        ))),
        other => WmrParams::deserialize(other).map_err(D::Error::custom),
    }
}

/// The built-in scenario names.
pub const BUILT_IN: [&str; 2] = ["paper-text", "paper-figure"];

/// The most controller periods `round(t_end / dt)` a scenario may ask for (10⁷: 55 hours at the
/// paper's `dt = 0.02` s). The trajectory is stored in memory; beyond this the step count
/// overflows or the allocation fails.
pub const MAX_STEPS: f64 = 1e7;

/// The most integration steps per controller period (`substeps`).
pub const MAX_SUBSTEPS: usize = 10_000;

/// `name` non-empty and free of path separators (it names the output folder).
pub(crate) fn check_name(name: &str) -> Result<(), ScenarioError> {
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(ScenarioError::Invalid {
            field: "name".into(),
            reason: format!(
                "{name:?} must be non-empty, not . or .., and contain no path separators"
            ),
        });
    }
    Ok(())
}

/// `t_end`, `dt` finite and positive, `dt <= t_end`, at most [`MAX_STEPS`] periods and
/// `1..=`[`MAX_SUBSTEPS`] substeps.
pub(crate) fn check_time(t_end: f64, dt: f64, substeps: usize) -> Result<(), ScenarioError> {
    let bad = |field: &str, reason: String| {
        Err(ScenarioError::Invalid {
            field: field.into(),
            reason,
        })
    };
    for (field, v) in [("t_end", t_end), ("dt", dt)] {
        if !(v.is_finite() && v > 0.0) {
            return bad(field, format!("{v} must be finite and > 0"));
        }
    }
    if dt > t_end {
        return bad("dt", format!("{dt} exceeds t_end = {t_end}"));
    }
    let steps = (t_end / dt).round();
    // Finite, positive t_end and dt: the ratio is positive, at worst +inf (never NaN).
    if steps > MAX_STEPS {
        return bad(
            "dt",
            format!("t_end / dt = {steps:e} controller periods, at most {MAX_STEPS:e}"),
        );
    }
    if !(1..=MAX_SUBSTEPS).contains(&substeps) {
        return bad(
            "substeps",
            format!("{substeps} must be 1 to {MAX_SUBSTEPS}"),
        );
    }
    Ok(())
}

impl Scenario {
    /// `paper-text`: the text's reference `(x_g, y_g, R) = (10, 25, 7.5)`, everything per S-6.
    pub fn paper_text() -> Self {
        Self::default()
    }

    /// `paper-figure`: the figure-consistent `(2.5, 5.5, 2.5)`.
    pub fn paper_figure() -> Self {
        Self {
            name: "paper-figure".into(),
            reference: ReferenceSpec {
                xg: 2.5,
                yg: 5.5,
                r: 2.5,
                wr: 0.05,
            },
            ..Self::default()
        }
    }

    /// A built-in name or a path to a `.toml` file.
    pub fn load(name_or_path: &str) -> Result<Self, ScenarioError> {
        match name_or_path {
            "paper-text" => Ok(Self::paper_text()),
            "paper-figure" => Ok(Self::paper_figure()),
            other if other.ends_with(".toml") || Path::new(other).exists() => {
                Self::from_file(Path::new(other))
            }
            other => Err(ScenarioError::Unknown {
                name: other.into(),
                known: BUILT_IN.to_vec(),
            }),
        }
    }

    /// Reads and validates a TOML file. A file without `name` is named after its stem.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let mut s = Self::from_toml(&text, &path.display().to_string())?;
        if !text.lines().any(|l| l.trim_start().starts_with("name")) {
            s.name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
        }
        if let Some(u) = &s.urdf
            && u.is_relative()
            && let Some(dir) = path.parent()
        {
            s.urdf = Some(dir.join(u));
        }
        Ok(s)
    }

    /// Parses and validates TOML text; `source_name` names it in errors.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        let s: Self = toml::from_str(text).map_err(|e| ScenarioError::Toml {
            source_name: source_name.into(),
            message: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |field: &str, reason: String| {
            Err(ScenarioError::Invalid {
                field: field.into(),
                reason,
            })
        };
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                bad(field, format!("{v} must be finite and > 0"))
            }
        };
        check_name(&self.name)?;
        check_time(self.t_end, self.dt, self.substeps)?;
        for (i, v) in self.initial_state.iter().enumerate() {
            if !v.is_finite() {
                return bad(&format!("initial_state[{i}]"), format!("{v} is not finite"));
            }
        }
        pos("look_ahead", self.look_ahead)?;
        self.robot.validate().map_err(|e| ScenarioError::Invalid {
            field: "robot".into(),
            reason: e.to_string(),
        })?;
        let r = &self.reference;
        for (f, v) in [("reference.xg", r.xg), ("reference.yg", r.yg)] {
            if !v.is_finite() {
                return bad(f, format!("{v} is not finite"));
            }
        }
        pos("reference.r", r.r)?;
        pos("reference.wr", r.wr)?;
        if self.friction.enabled {
            let f = &self.friction;
            for (name, v) in [
                ("friction.viscous", f.viscous),
                ("friction.coulomb", f.coulomb),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return bad(name, format!("{v} must be finite and >= 0"));
                }
            }
            pos("friction.smoothing", f.smoothing)?;
        }
        if self.disturbance.enabled {
            let d = &self.disturbance;
            if !(d.amplitude.is_finite() && d.frequency.is_finite()) {
                return bad(
                    "disturbance",
                    "amplitude and frequency must be finite".into(),
                );
            }
        }
        for (i, v) in self.noise.std.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return bad(
                    &format!("noise.std[{i}]"),
                    format!("{v} must be finite and >= 0"),
                );
            }
        }
        let c = &self.controller;
        pos("controller.beta1", c.beta1)?;
        pos("controller.beta2", c.beta2)?;
        if !(c.alpha > 0.0 && c.alpha < c.beta1) {
            return bad(
                "controller.alpha",
                format!(
                    "{}: T(s) is SPR iff 0 < alpha < beta1 = {}",
                    c.alpha, c.beta1
                ),
            );
        }
        for (i, g) in c.gamma.iter().enumerate() {
            pos(&format!("controller.gamma[{i}]"), *g)?;
        }
        if !(c.sigma.is_finite() && c.sigma >= 0.0) {
            return bad(
                "controller.sigma",
                format!("{} must be finite and >= 0", c.sigma),
            );
        }
        pos("controller.u_max", c.u_max)?;
        for (i, f) in c.theta_hat0_factors.iter().enumerate() {
            if !f.is_finite() {
                return bad(
                    &format!("controller.theta_hat0_factors[{i}]"),
                    format!("{f} is not finite"),
                );
            }
        }
        for (i, f) in c.theta_floors.iter().enumerate() {
            pos(&format!("controller.theta_floors[{i}]"), *f)?;
        }
        if !(c.prior_sigma.is_finite() && c.prior_sigma >= 0.0) {
            return bad(
                "controller.prior_sigma",
                format!("{} must be finite and >= 0", c.prior_sigma),
            );
        }
        for (i, f) in c.theta_floors_45.iter().enumerate() {
            pos(&format!("controller.theta_floors_45[{i}]"), *f)?;
        }
        self.slip.validate("slip.")
    }
}

/// Changes to a loaded scenario, as the command line and the Python module give them
/// (`None`/`false`: keep the scenario's value).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// The adaptation error.
    pub error: Option<ErrorKind>,
    /// Turn off the projection floors (spec S-7.1).
    pub no_projection: bool,
    /// Turn off measurement noise.
    pub no_noise: bool,
    /// Noise seed.
    pub seed: Option<u64>,
    /// Controller period, s.
    pub dt: Option<f64>,
    /// The integrator.
    pub integrator: Option<Integrator>,
    /// End time, s.
    pub t_end: Option<f64>,
    /// Robot geometry and inertia from a URDF file.
    pub urdf: Option<PathBuf>,
}

impl Overrides {
    /// Loads `name_or_path` ([`Scenario::load`]), applies the overrides and validates the result.
    pub fn load(&self, name_or_path: &str) -> Result<Scenario, ScenarioError> {
        let mut s = Scenario::load(name_or_path)?;
        if let Some(e) = self.error {
            s.controller.error = e;
        }
        if self.no_projection {
            s.controller.projection = false;
        }
        if self.no_noise {
            s.noise.enabled = false;
        }
        if let Some(seed) = self.seed {
            s.noise.seed = seed;
        }
        if let Some(dt) = self.dt {
            s.dt = dt;
        }
        if let Some(i) = self.integrator {
            s.integrator = i;
        }
        if let Some(t) = self.t_end {
            s.t_end = t;
        }
        if let Some(u) = &self.urdf {
            s.urdf = Some(u.clone());
        }
        s.validate()?;
        Ok(s)
    }
}
