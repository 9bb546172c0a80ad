//! The scenario of a car or tractor-trailer run (TOML; built in: `car`, `trailers`): every
//! table rejects unknown keys by name, absent keys take the defaults documented on each field.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::scenario::{ErrorKind, ScenarioError};
use crate::sim::Integrator;

/// The reference: the figure-eight of eq. (51), `y_r = [x_g + R sin 2ω_r t, y_g + R sin ω_r t]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleReference {
    /// `x_g`, m (default 0).
    pub xg: f64,
    /// `y_g`, m (default 0).
    pub yg: f64,
    /// `R`, m (default 3).
    pub r: f64,
    /// `ω_r`, rad/s (default 0.1).
    pub wr: f64,
}

impl Default for VehicleReference {
    fn default() -> Self {
        Self {
            xg: 0.0,
            yg: 0.0,
            r: 3.0,
            wr: 0.1,
        }
    }
}

/// The two DC drives (eq. 6): `τ = k₁ u − k₂ X v`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleMotor {
    /// `k₁` (torque or force per unit input, default 1).
    pub k1: f64,
    /// `k₂` (back-EMF damping, default 4).
    pub k2: f64,
    /// `diag(X)`, the shaft map from `v` (default `[1, 0.05]`).
    pub shaft: [f64; 2],
}

impl Default for VehicleMotor {
    fn default() -> Self {
        Self {
            k1: 1.0,
            k2: 4.0,
            shaft: [1.0, 0.05],
        }
    }
}

/// The controller: the paper's law (eqs. 13–22) with the two input gains unknown
/// (`pfaff::control::UnknownInputGains`, true value 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleController {
    /// `β₁` (both channels, default 4).
    pub beta1: f64,
    /// `β₂` (default 4).
    pub beta2: f64,
    /// `α` (default 2; `0 < α < β₁`).
    pub alpha: f64,
    /// `diag(Γ)` (default `[40, 2]`).
    pub gamma: [f64; 2],
    /// σ of `robust-afl` (default 0.001; `afl` uses 0).
    pub sigma: f64,
    /// Input limits `|u_i| ≤ u_max_i` (default `[200, 20]`).
    pub u_max: [f64; 2],
    /// `θ̂(0)` (default `[0.5, 0.5]`: half the true gains).
    pub theta_hat0: [f64; 2],
    /// Projection floors `θ̂_i ≥ floor_i` (default `[0.1, 0.1]`).
    pub theta_floors: [f64; 2],
    /// The adaptation error (default sat-aware).
    pub error: ErrorKind,
}

impl Default for VehicleController {
    fn default() -> Self {
        Self {
            beta1: 4.0,
            beta2: 4.0,
            alpha: 2.0,
            gamma: [40.0, 2.0],
            sigma: 0.001,
            u_max: [200.0, 20.0],
            theta_hat0: [0.5, 0.5],
            theta_floors: [0.1, 0.1],
            error: ErrorKind::SatAware,
        }
    }
}

/// Measurement noise, per kind of state entry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleNoise {
    /// On or off (default on).
    pub enabled: bool,
    /// `x`, `y`, m (default 0.01).
    pub position: f64,
    /// Every angle of `q` (headings, steering), rad (default 0.005).
    pub angle: f64,
    /// The first pseudo-velocity (speed), m/s (default 0.01).
    pub speed: f64,
    /// The second pseudo-velocity (steering or turn rate), rad/s (default 0.01).
    pub rate: f64,
    /// RNG seed (default 1).
    pub seed: u64,
}

impl Default for VehicleNoise {
    fn default() -> Self {
        Self {
            enabled: true,
            position: 0.01,
            angle: 0.005,
            speed: 0.01,
            rate: 0.01,
            seed: 1,
        }
    }
}

/// The no-slip check: friction coefficient and static wheel loads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SlipSpec {
    /// Tyre–ground friction coefficient μ (default 0.8).
    pub mu: f64,
    /// Gravity, m/s² (default 9.81).
    pub gravity: f64,
    /// Distance of the support caster ahead of a differential-drive axle, m (default: twice
    /// the centre-of-mass offset, i.e. half the weight on the driven axle). Unused by the car.
    pub caster_offset: Option<f64>,
}

impl Default for SlipSpec {
    fn default() -> Self {
        Self {
            mu: 0.8,
            gravity: 9.81,
            caster_offset: None,
        }
    }
}

impl SlipSpec {
    /// Checks μ, g and the caster offset (finite, > 0).
    pub fn validate(&self, prefix: &str) -> Result<(), ScenarioError> {
        for (name, v) in [("mu", self.mu), ("gravity", self.gravity)]
            .into_iter()
            .chain(self.caster_offset.map(|c| ("caster_offset", c)))
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    &format!("{prefix}{name}"),
                    format!("{v} must be finite and > 0"),
                ));
            }
        }
        Ok(())
    }
}

/// One car or tractor-trailer run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleScenario {
    /// Name (default the robot's name).
    pub name: String,
    /// The robot: `car` or `trailers-N`, N = 1…10 (default `car`).
    pub robot: String,
    /// End time, s (default 60).
    pub t_end: f64,
    /// Controller period, s (default 0.01).
    pub dt: f64,
    /// Integration steps per controller period (default 1).
    pub substeps: usize,
    /// The integrator (default RK4).
    pub integrator: Integrator,
    /// Look-ahead distance `L` of the tracked point, m (default 0.3).
    pub look_ahead: f64,
    /// `q(0)` (default: `[−0.6, −0.3, 0.4, 0]` for the car; `[−0.6, −0.3, 0.4, 0.4, …]` for
    /// the trailers, every trailer aligned with the tractor).
    pub initial_q: Option<Vec<f64>>,
    /// `v(0)` (default 0).
    pub initial_v: [f64; 2],
    /// The reference.
    pub reference: VehicleReference,
    /// The drives.
    pub motor: VehicleMotor,
    /// The controller.
    pub controller: VehicleController,
    /// Measurement noise.
    pub noise: VehicleNoise,
    /// The no-slip check.
    pub slip: SlipSpec,
}

impl Default for VehicleScenario {
    fn default() -> Self {
        Self {
            name: "car".into(),
            robot: "car".into(),
            t_end: 60.0,
            dt: 0.01,
            substeps: 1,
            integrator: Integrator::Rk4,
            look_ahead: 0.3,
            initial_q: None,
            initial_v: [0.0, 0.0],
            reference: VehicleReference::default(),
            motor: VehicleMotor::default(),
            controller: VehicleController::default(),
            noise: VehicleNoise::default(),
            slip: SlipSpec::default(),
        }
    }
}

fn invalid(field: &str, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

/// The number of trailers of a `trailers-N` robot name, or `None` for another name.
pub fn trailer_count(robot: &str) -> Option<usize> {
    robot.strip_prefix("trailers-")?.parse().ok()
}

impl VehicleScenario {
    /// The built-in scenario of a robot name: `car`, or `trailers-N`.
    pub fn for_robot(robot: &str) -> Result<Self, ScenarioError> {
        let s = Self {
            name: robot.into(),
            robot: robot.into(),
            ..Self::default()
        };
        s.validate()?;
        Ok(s)
    }

    /// Parses and validates TOML text (`source_name` names it in errors). A text without
    /// `robot` is for `default_robot`; one without `name` is named after its robot.
    pub fn from_toml(
        text: &str,
        source_name: &str,
        default_robot: &str,
    ) -> Result<Self, ScenarioError> {
        let mut s: Self = toml::from_str(text).map_err(|e| ScenarioError::Toml {
            source_name: source_name.into(),
            message: e.to_string(),
        })?;
        let table = toml::from_str::<toml::Table>(text).unwrap_or_default();
        if !table.contains_key("robot") {
            s.robot = default_robot.into();
        }
        if !table.contains_key("name") {
            s.name = s.robot.clone();
        }
        s.validate()?;
        Ok(s)
    }

    /// Reads a TOML file ([`Self::from_toml`]).
    pub fn from_file(path: &Path, default_robot: &str) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, &path.display().to_string(), default_robot)
    }

    /// The configuration size `N` of the robot (4 for the car, `NT + 3` for `NT` trailers).
    pub fn configuration_size(&self) -> Result<usize, ScenarioError> {
        match self.robot.as_str() {
            "car" => Ok(4),
            r => match trailer_count(r) {
                Some(n @ 1..=10) => Ok(n + 3),
                _ => Err(invalid(
                    "robot",
                    format!("{r:?}: this scenario kind is for `car` or `trailers-N` (N = 1..=10)"),
                )),
            },
        }
    }

    /// `q(0)`, checked against the robot's size.
    pub fn initial_configuration(&self) -> Result<Vec<f64>, ScenarioError> {
        let n = self.configuration_size()?;
        match &self.initial_q {
            None if self.robot == "car" => Ok(vec![-0.6, -0.3, 0.4, 0.0]),
            None => Ok([-0.6, -0.3].into_iter().chain([0.4; 11]).take(n).collect()),
            Some(q) if q.len() != n => Err(invalid(
                "initial_q",
                format!(
                    "has {} entries, {} has {n} coordinates",
                    q.len(),
                    self.robot
                ),
            )),
            Some(q) => match q.iter().position(|v| !v.is_finite()) {
                Some(i) => Err(invalid(
                    &format!("initial_q[{i}]"),
                    format!("{} is not finite", q[i]),
                )),
                None => Ok(q.clone()),
            },
        }
    }

    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(field, format!("{v} must be finite and > 0")))
            }
        };
        let fin = |field: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(invalid(field, format!("{v} is not finite")))
            }
        };
        crate::scenario::check_name(&self.name)?;
        self.initial_configuration()?;
        crate::scenario::check_time(self.t_end, self.dt, self.substeps)?;
        pos("look_ahead", self.look_ahead)?;
        for (i, v) in self.initial_v.iter().enumerate() {
            fin(&format!("initial_v[{i}]"), *v)?;
        }
        let r = &self.reference;
        fin("reference.xg", r.xg)?;
        fin("reference.yg", r.yg)?;
        pos("reference.r", r.r)?;
        pos("reference.wr", r.wr)?;
        let m = &self.motor;
        pos("motor.k1", m.k1)?;
        if !(m.k2.is_finite() && m.k2 >= 0.0) {
            return Err(invalid(
                "motor.k2",
                format!("{} must be finite and >= 0", m.k2),
            ));
        }
        for (i, v) in m.shaft.iter().enumerate() {
            fin(&format!("motor.shaft[{i}]"), *v)?;
        }
        let c = &self.controller;
        pos("controller.beta1", c.beta1)?;
        pos("controller.beta2", c.beta2)?;
        if !(c.alpha > 0.0 && c.alpha < c.beta1) {
            return Err(invalid(
                "controller.alpha",
                format!(
                    "{}: T(s) is SPR iff 0 < alpha < beta1 = {}",
                    c.alpha, c.beta1
                ),
            ));
        }
        for i in 0..2 {
            pos(&format!("controller.gamma[{i}]"), c.gamma[i])?;
            pos(&format!("controller.u_max[{i}]"), c.u_max[i])?;
            pos(&format!("controller.theta_floors[{i}]"), c.theta_floors[i])?;
            fin(&format!("controller.theta_hat0[{i}]"), c.theta_hat0[i])?;
            if c.theta_hat0[i] < c.theta_floors[i] {
                return Err(invalid(
                    &format!("controller.theta_hat0[{i}]"),
                    format!(
                        "{} lies below the projection floor {}",
                        c.theta_hat0[i], c.theta_floors[i]
                    ),
                ));
            }
        }
        if !(c.sigma.is_finite() && c.sigma >= 0.0) {
            return Err(invalid(
                "controller.sigma",
                format!("{} must be finite and >= 0", c.sigma),
            ));
        }
        let n = &self.noise;
        for (f, v) in [
            ("noise.position", n.position),
            ("noise.angle", n.angle),
            ("noise.speed", n.speed),
            ("noise.rate", n.rate),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(f, format!("{v} must be finite and >= 0")));
            }
        }
        self.slip.validate("slip.")
    }
}
