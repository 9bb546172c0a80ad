//! The mobile-manipulator scenario (TOML; built in: `mobile-manipulator`): every table rejects
//! unknown keys by name, absent keys take the defaults documented on each field.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::scenario::ScenarioError;

/// The base reference: the figure-eight of eq. (51), `y_r = [x_g + R sin 2ω_r t, y_g + R sin ω_r t]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MmReference {
    /// `x_g`, m (default 0).
    pub xg: f64,
    /// `y_g`, m (default 0).
    pub yg: f64,
    /// `R`, m (default 1.0: a figure-eight a TurtleBot3 can drive, peak speed 0.22 m/s).
    pub r: f64,
    /// `ω_r`, rad/s (default 0.1).
    pub wr: f64,
    /// Arm joint references `q_ri(t) = offset_i + amplitude_i sin(frequency_i t)`: offsets,
    /// rad (default `0, −0.3, 0.3, 0.6, 0 …`).
    pub arm_offset: Option<Vec<f64>>,
    /// Amplitudes, rad (default `0.5, 0.3, 0.3, 0.3, 0.2 …`).
    pub arm_amplitude: Option<Vec<f64>>,
    /// Angular frequencies, rad/s (default `0.3, 0.4, 0.5, 0.6, 0.7 …`).
    pub arm_frequency: Option<Vec<f64>>,
}

impl Default for MmReference {
    fn default() -> Self {
        Self {
            xg: 0.0,
            yg: 0.0,
            r: 1.0,
            wr: 0.1,
            arm_offset: None,
            arm_amplitude: None,
            arm_frequency: None,
        }
    }
}

/// The controller: the paper's law (eqs. 13–22) with per-channel input gains `θ` unknown.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MmController {
    /// Base channels' `β₁, β₂, α` (default the paper's 6, 9, 3).
    pub base_gains: [f64; 3],
    /// Arm channels' `β₁, β₂, α` (default 20, 100, 10: a stiffer joint loop, light links).
    pub arm_gains: [f64; 3],
    /// Adaptation gain `Γ = γ I` (default 0.05: the arm's regressor entries are accelerations
    /// of light links, ~10–100 rad/s² per N m, so larger `γ` adapts faster than the loop settles).
    pub gamma: f64,
    /// σ-modification of `robust-afl` (default 0.1; `afl` uses 0).
    pub sigma: f64,
    /// `θ̂(0)` for every channel (default 1: the nominal model).
    pub theta_hat0: f64,
    /// Projection box for every `θ̂_i` (default `[0.2, 5]`).
    pub theta_bounds: [f64; 2],
    /// Wheel torque limit, N m (default 1.0).
    pub u_max_wheel: f64,
    /// Arm joint torque limit, N m (default 1.5, the OpenMANIPULATOR-X's XM430 near its rating).
    pub u_max_arm: f64,
    /// `sat-aware` (default) or `paper` adaptation error (spec S-7).
    pub error: crate::scenario::ErrorKind,
}

impl Default for MmController {
    fn default() -> Self {
        Self {
            base_gains: [6.0, 9.0, 3.0],
            arm_gains: [20.0, 100.0, 10.0],
            gamma: 0.05,
            sigma: 0.1,
            theta_hat0: 1.0,
            theta_bounds: [0.2, 5.0],
            u_max_wheel: 1.0,
            u_max_arm: 1.5,
            error: crate::scenario::ErrorKind::SatAware,
        }
    }
}

/// The true plant beyond the model: input effectiveness and joint friction
/// `F = c_v ω + c_c tanh(ω / ε)` on every wheel and arm joint (unknown to the controller).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MmPlant {
    /// True per-channel input gains `θ` (default 0.8: drives 20 % weaker than modelled).
    pub input_gain: f64,
    /// Wheel `c_v`, N m s/rad (default 0.001).
    pub wheel_viscous: f64,
    /// Wheel `c_c`, N m (default 0.001).
    pub wheel_coulomb: f64,
    /// Arm joint `c_v`, N m s/rad (default 0.002).
    pub joint_viscous: f64,
    /// Arm joint `c_c`, N m (default 0.001).
    pub joint_coulomb: f64,
    /// Smoothing speed `ε`, rad/s (default 0.1).
    pub smoothing: f64,
}

impl Default for MmPlant {
    fn default() -> Self {
        Self {
            input_gain: 0.8,
            wheel_viscous: 0.001,
            wheel_coulomb: 0.001,
            joint_viscous: 0.002,
            joint_coulomb: 0.001,
            smoothing: 0.1,
        }
    }
}

/// Seeded Gaussian measurement noise on the state (standard deviations).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MmNoise {
    /// On (default) or off.
    pub enabled: bool,
    /// Seed (default 1).
    pub seed: u64,
    /// `x₀, y₀`, m (default 0.002).
    pub position: f64,
    /// `φ`, rad (default 0.005).
    pub heading: f64,
    /// Arm joint angles, rad (default 0.001).
    pub joint: f64,
    /// `v`, m/s (default 0.005).
    pub speed: f64,
    /// `ω`, rad/s (default 0.01).
    pub turn_rate: f64,
    /// Arm joint rates, rad/s (default 0.01).
    pub joint_rate: f64,
}

impl Default for MmNoise {
    fn default() -> Self {
        Self {
            enabled: true,
            seed: 1,
            position: 0.002,
            heading: 0.005,
            joint: 0.001,
            speed: 0.005,
            turn_rate: 0.01,
            joint_rate: 0.01,
        }
    }
}

/// One mobile-manipulator run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MmScenario {
    /// Name (default `mobile-manipulator`).
    pub name: String,
    /// The robot: `mobile-manipulator` (optional; any other name is an error here).
    pub robot: Option<String>,
    /// The URDF (default: the embedded TurtleBot3 Waffle Pi + OpenMANIPULATOR-X). A relative
    /// path in a file is relative to the file.
    pub urdf: Option<PathBuf>,
    /// Arm joints by name (default: every movable non-wheel, non-gripper, non-mimic joint).
    pub arm_joints: Option<Vec<String>>,
    /// Look-ahead distance `L`, m (default 0.1).
    pub look_ahead: f64,
    /// End time, s (default 60).
    pub t_end: f64,
    /// Controller period, s (default 0.01); the plant is integrated by RK4 in `substeps`.
    pub dt: f64,
    /// RK4 steps per controller period (default 4).
    pub substeps: usize,
    /// `[x₀, y₀, φ]` at t = 0 (default `[−0.2, −0.2, 0.3]`: off the reference's start).
    pub initial_base: [f64; 3],
    /// Arm joint angles at t = 0, rad (default 0).
    pub initial_arm: Option<Vec<f64>>,
    /// References.
    pub reference: MmReference,
    /// Controller.
    pub controller: MmController,
    /// True plant.
    pub plant: MmPlant,
    /// Measurement noise.
    pub noise: MmNoise,
}

impl Default for MmScenario {
    fn default() -> Self {
        Self {
            name: "mobile-manipulator".into(),
            robot: None,
            urdf: None,
            arm_joints: None,
            look_ahead: 0.1,
            t_end: 60.0,
            dt: 0.01,
            substeps: 4,
            initial_base: [-0.2, -0.2, 0.3],
            initial_arm: None,
            reference: MmReference::default(),
            controller: MmController::default(),
            plant: MmPlant::default(),
            noise: MmNoise::default(),
        }
    }
}

/// The built-in scenario names.
pub const BUILT_IN: [&str; 1] = ["mobile-manipulator"];

fn invalid(field: &str, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

fn per_joint(
    field: &str,
    given: &Option<Vec<f64>>,
    n: usize,
    default: impl Fn(usize) -> f64,
) -> Result<Vec<f64>, ScenarioError> {
    match given {
        None => Ok((0..n).map(default).collect()),
        Some(v) if v.len() != n => Err(invalid(
            field,
            format!("has {} entries, the robot has {n} arm joints", v.len()),
        )),
        Some(v) => match v.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(invalid(field, format!("entry {i} is not finite"))),
            None => Ok(v.clone()),
        },
    }
}

impl MmScenario {
    /// A built-in name or a `.toml` file.
    pub fn load(name_or_path: &str) -> Result<Self, ScenarioError> {
        match name_or_path {
            "mobile-manipulator" => Ok(Self::default()),
            other if other.ends_with(".toml") || Path::new(other).exists() => {
                let path = Path::new(other);
                let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
                    path: path.display().to_string(),
                    message: e.to_string(),
                })?;
                let mut s = Self::from_toml(&text, &path.display().to_string())?;
                if let Some(u) = &s.urdf
                    && u.is_relative()
                    && let Some(dir) = path.parent()
                {
                    s.urdf = Some(dir.join(u));
                }
                Ok(s)
            }
            other => Err(ScenarioError::Unknown {
                name: other.into(),
                known: BUILT_IN.to_vec(),
            }),
        }
    }

    /// Parses and validates TOML text ([`Self::validate`]); `source_name` names it in errors.
    /// Never panics (fuzzed in `tests/fuzz_inputs.rs`).
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        let s: Self = toml::from_str(text).map_err(|e| ScenarioError::Toml {
            source_name: source_name.into(),
            message: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Checks the values that do not depend on the robot.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        if let Some(r) = &self.robot
            && r != "mobile-manipulator"
        {
            return Err(invalid(
                "robot",
                format!(
                    "{r:?}: a mobile-manipulator scenario is for robot = \"mobile-manipulator\""
                ),
            ));
        }
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(field, format!("{v} must be finite and > 0")))
            }
        };
        let nonneg = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(invalid(field, format!("{v} must be finite and >= 0")))
            }
        };
        crate::scenario::check_name(&self.name)?;
        crate::scenario::check_time(self.t_end, self.dt, self.substeps)?;
        if !(self.look_ahead.is_finite() && self.look_ahead != 0.0) {
            return Err(invalid("look_ahead", "must be finite and non-zero"));
        }
        if self.initial_base.iter().any(|v| !v.is_finite()) {
            return Err(invalid("initial_base", "must be finite"));
        }
        let r = &self.reference;
        for (f, v) in [("reference.xg", r.xg), ("reference.yg", r.yg)] {
            if !v.is_finite() {
                return Err(invalid(f, "must be finite"));
            }
        }
        nonneg("reference.r", r.r)?;
        nonneg("reference.wr", r.wr)?;
        // The per-joint lists' lengths depend on the robot (checked by `arm_reference`,
        // `initial_arm`); their entries must be finite whatever the robot.
        for (field, list) in [
            ("reference.arm_offset", &r.arm_offset),
            ("reference.arm_amplitude", &r.arm_amplitude),
            ("reference.arm_frequency", &r.arm_frequency),
            ("initial_arm", &self.initial_arm),
        ] {
            if let Some(i) = list.iter().flatten().position(|x| !x.is_finite()) {
                return Err(invalid(field, format!("entry {i} is not finite")));
            }
        }
        let c = &self.controller;
        for (field, [beta1, beta2, alpha]) in [
            ("controller.base_gains", c.base_gains),
            ("controller.arm_gains", c.arm_gains),
        ] {
            // T(s) = (s + alpha)/(s² + beta1 s + beta2) strictly positive real (eq. 23).
            if !(beta1.is_finite()
                && beta2.is_finite()
                && beta2 > 0.0
                && 0.0 < alpha
                && alpha < beta1)
            {
                return Err(invalid(
                    field,
                    format!(
                        "[{beta1}, {beta2}, {alpha}]: need finite beta1, beta2 > 0 and 0 < alpha < beta1"
                    ),
                ));
            }
        }
        pos("controller.gamma", c.gamma)?;
        nonneg("controller.sigma", c.sigma)?;
        pos("controller.theta_hat0", c.theta_hat0)?;
        pos("controller.u_max_wheel", c.u_max_wheel)?;
        pos("controller.u_max_arm", c.u_max_arm)?;
        let [lo, hi] = c.theta_bounds;
        if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi) {
            return Err(invalid("controller.theta_bounds", "need 0 < lower < upper"));
        }
        if !(lo..=hi).contains(&c.theta_hat0) {
            return Err(invalid(
                "controller.theta_hat0",
                "outside controller.theta_bounds",
            ));
        }
        let p = &self.plant;
        pos("plant.input_gain", p.input_gain)?;
        nonneg("plant.wheel_viscous", p.wheel_viscous)?;
        nonneg("plant.wheel_coulomb", p.wheel_coulomb)?;
        nonneg("plant.joint_viscous", p.joint_viscous)?;
        nonneg("plant.joint_coulomb", p.joint_coulomb)?;
        pos("plant.smoothing", p.smoothing)?;
        let n = &self.noise;
        for (f, v) in [
            ("noise.position", n.position),
            ("noise.heading", n.heading),
            ("noise.joint", n.joint),
            ("noise.speed", n.speed),
            ("noise.turn_rate", n.turn_rate),
            ("noise.joint_rate", n.joint_rate),
        ] {
            nonneg(f, v)?;
        }
        Ok(())
    }

    /// Loads `name_or_path` ([`Self::load`]) with the command line's overrides applied and
    /// validated. `--no-projection` widens the box to `θ̂ > 0`; `--integrator` is refused (the
    /// mobile manipulator is integrated by RK4, scenario key `substeps`).
    pub fn load_with(
        name_or_path: &str,
        o: &crate::scenario::Overrides,
    ) -> Result<Self, ScenarioError> {
        let mut s = Self::load(name_or_path)?;
        if o.integrator.is_some() {
            return Err(invalid(
                "integrator",
                "the mobile manipulator is integrated by RK4 (scenario key substeps); drop --integrator",
            ));
        }
        if let Some(e) = o.error {
            s.controller.error = e;
        }
        if o.no_projection {
            s.controller.theta_bounds = [1e-9, 1e9];
        }
        if o.no_noise {
            s.noise.enabled = false;
        }
        if let Some(seed) = o.seed {
            s.noise.seed = seed;
        }
        if let Some(dt) = o.dt {
            s.dt = dt;
        }
        if let Some(t) = o.t_end {
            s.t_end = t;
        }
        if let Some(u) = &o.urdf {
            s.urdf = Some(u.clone());
        }
        s.validate()?;
        Ok(s)
    }

    /// The arm references `(offset, amplitude, frequency)` for `n` arm joints.
    pub fn arm_reference(&self, n: usize) -> Result<[Vec<f64>; 3], ScenarioError> {
        const OFFSET: [f64; 4] = [0.0, -0.3, 0.3, 0.6];
        const AMPLITUDE: [f64; 4] = [0.5, 0.3, 0.3, 0.3];
        const FREQUENCY: [f64; 4] = [0.3, 0.4, 0.5, 0.6];
        let r = &self.reference;
        Ok([
            per_joint("reference.arm_offset", &r.arm_offset, n, |i| {
                OFFSET.get(i).copied().unwrap_or(0.0)
            })?,
            per_joint("reference.arm_amplitude", &r.arm_amplitude, n, |i| {
                AMPLITUDE.get(i).copied().unwrap_or(0.2)
            })?,
            per_joint("reference.arm_frequency", &r.arm_frequency, n, |i| {
                FREQUENCY.get(i).copied().unwrap_or(0.3 + 0.1 * i as f64)
            })?,
        ])
    }

    /// The initial arm angles for `n` arm joints.
    pub fn initial_arm(&self, n: usize) -> Result<Vec<f64>, ScenarioError> {
        per_joint("initial_arm", &self.initial_arm, n, |_| 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_file_is_the_built_in_scenario() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/scenarios/mobile-manipulator.toml"
        );
        let mut from_file = MmScenario::load(path).unwrap();
        let mut built_in = MmScenario::load("mobile-manipulator").unwrap();
        // The file writes the four-joint arm's defaults out; the built-in leaves them to the
        // robot's size.
        assert_eq!(
            built_in.arm_reference(4).unwrap(),
            from_file.arm_reference(4).unwrap()
        );
        assert_eq!(
            built_in.initial_arm(4).unwrap(),
            from_file.initial_arm(4).unwrap()
        );
        for s in [&mut from_file, &mut built_in] {
            s.reference.arm_offset = None;
            s.reference.arm_amplitude = None;
            s.reference.arm_frequency = None;
            s.initial_arm = None;
        }
        assert_eq!(from_file, built_in);
    }

    #[test]
    fn unknown_keys_and_bad_values_are_named() {
        let e = toml::from_str::<MmScenario>("[plant]\nfriction = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("friction"), "{e}");
        let s: MmScenario = toml::from_str("[controller]\ngamma = -1.0\n").unwrap();
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("controller.gamma")
        );
        let s: MmScenario = toml::from_str("initial_arm = [0.1]\n").unwrap();
        assert!(
            s.initial_arm(4)
                .unwrap_err()
                .to_string()
                .contains("initial_arm")
        );
        let s: MmScenario = toml::from_str("[controller]\ntheta_bounds = [2.0, 1.0]\n").unwrap();
        assert!(s.validate().is_err());
        assert!(matches!(
            MmScenario::load("no-such-scenario"),
            Err(ScenarioError::Unknown { .. })
        ));
    }
}
