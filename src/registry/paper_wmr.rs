//! `paper-wmr`: the paper's differential-drive WMR (eqs. 47–52) — its part of the robot
//! interface. What is its own: the θ-parametrized controller model `WmrTheta` (P = 6,
//! eq. 50) with the AD or the hand-written regressor (spec S-5), the true plant of spec S-4/S-6
//! with wheel friction and disturbance torques, `λ` in closed form, the built-in scenarios
//! `paper-text` and `paper-figure`, the evaluation with the keys of the spec's reference file,
//! and the export with `θ̂` and the whole control step.

use std::path::PathBuf;

use nalgebra::{SVector, Vector2, Vector5, Vector6};
use pfaff_control::{Lissajous, SparseAdRegressor};
use pfaff_model::{
    Actuator, DcMotor, ModelError, OnConfiguration, PfaffianSystem, constraint_forces,
};
use pfaff_robots::wmr::{LookAhead, Wmr, WmrParams, WmrRegressor, WmrTheta};
use serde::{Deserialize, Serialize};

use super::{OptionInfo, Robot, RobotTable, check_table_keys, look_ahead, table_value};
use crate::Error;
use crate::eval::{EvalRequest, Evaluation};
use crate::export::{DirectValue, ExportWhat, RobotTrace};
use crate::paper;
use crate::runner::{ClosedLoop, ConstraintForces, Names, NoExtras, Plant, Run, run_closed_loop};
use crate::scenario::{
    ControllerKind, ControllerSpec, ErrorKind, NoiseSpec, PerEntry, ReferenceSpec, RegressorKind,
    Scenario, ScenarioError, SlipSpec,
};

/// The built-in scenarios: the text's reference and the figure-consistent one (spec S-6).
pub const SCENARIOS: [&str; 2] = ["paper-text", "paper-figure"];

/// Per-wheel shaft friction `F_i = c_v ω_i + c_c tanh(ω_i / ε_s)` (spec S-6), N m, with shaft
/// speeds `ω = X v`. It satisfies the paper's bound `|F_i| ≤ 0.9 |ω_i| + 0.75`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Viscous coefficient `c_v`, N m s / rad (spec S-6: 0.9).
    pub viscous: f64,
    /// Coulomb level `c_c`, N m (spec S-6: 0.75).
    pub coulomb: f64,
    /// Smoothing speed `ε_s`, rad/s (spec S-6: 0.1; Euler at dt = 0.02 needs `ε_s > 0.035`).
    pub smoothing: f64,
}

impl Friction {
    /// The spec's law (S-6): `0.9 ω + 0.75 tanh(ω / 0.1)`.
    pub const SPEC: Self = Self {
        viscous: 0.9,
        coulomb: 0.75,
        smoothing: 0.1,
    };

    /// `F(ω)` for one shaft.
    #[inline(always)]
    pub fn torque(&self, shaft_speed: f64) -> f64 {
        self.viscous * shaft_speed + self.coulomb * (shaft_speed / self.smoothing).tanh()
    }
}

/// Wheel disturbance torques `τ_d = [A sin(ω_d t), A sin(ω_d t)]`, N m (spec S-6: A = 10,
/// ω_d = 3 rad/s), entering as `d = B(q) τ_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelDisturbance {
    /// Amplitude `A`, N m.
    pub amplitude: f64,
    /// Angular frequency `ω_d`, rad/s.
    pub frequency: f64,
}

impl WheelDisturbance {
    /// The spec's `10 sin 3t` on both wheels.
    pub const SPEC: Self = Self {
        amplitude: 10.0,
        frequency: 3.0,
    };
}

/// The WMR plant of spec S-4, with the true `θ`:
///
/// ```text
/// ẋ₀ = v cos φ,  ẏ₀ = v sin φ,  φ̇ = ω
/// v̇ = k₁ θ₁ (u_R + u_L) + θ₂ ω² − 2 k₂ θ₄ v − θ₁ (q_R + q_L)
/// ω̇ = k₁ θ₃ (u_R − u_L) − 2 k₂ θ₅ ω − θ₆ v ω − θ₃ (q_R − q_L)
/// q = F(X v) + τ_d
/// ```
///
/// and the lateral constraint force `λ` of eq. (1) (A of eq. 47: the force at the axle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrPlant {
    params: WmrParams,
    theta: Vector6<f64>,
    /// Shaft friction, or none.
    pub friction: Option<Friction>,
    /// Wheel disturbance torques, or none.
    pub disturbance: Option<WheelDisturbance>,
}

impl WmrPlant {
    /// The plant of a robot, with optional friction and disturbance.
    pub fn new(
        params: &WmrParams,
        friction: Option<Friction>,
        disturbance: Option<WheelDisturbance>,
    ) -> Self {
        Self {
            params: *params,
            theta: params.theta(),
            friction,
            disturbance,
        }
    }

    /// The wheel-level torques `q = F(X v) + τ_d` (N m) at time `t`.
    #[inline(always)]
    pub fn wheel_loads(&self, t: f64, v: f64, w: f64) -> Vector2<f64> {
        let p = &self.params;
        let mut q = Vector2::zeros();
        if let Some(f) = &self.friction {
            // X v = (1/r) [v + b ω, v − b ω]
            q += Vector2::new(f.torque((v + p.b * w) / p.r), f.torque((v - p.b * w) / p.r));
        }
        if let Some(d) = &self.disturbance {
            q += Vector2::repeat(d.amplitude * (d.frequency * t).sin());
        }
        q
    }
}

impl Plant<5, 2> for WmrPlant {
    #[inline(always)]
    fn derivative(&self, t: f64, x: &Vector5<f64>, u: &Vector2<f64>) -> Vector5<f64> {
        let (s, c) = x[2].sin_cos();
        let (v, w) = (x[3], x[4]);
        let th = &self.theta;
        let (k1, k2) = (self.params.k1, self.params.k2);
        let q = self.wheel_loads(t, v, w);
        let v_dot = k1 * th[0] * (u[0] + u[1]) + th[1] * w * w
            - 2.0 * k2 * th[3] * v
            - th[0] * (q[0] + q[1]);
        let w_dot = k1 * th[2] * (u[0] - u[1])
            - 2.0 * k2 * th[4] * w
            - th[5] * v * w
            - th[2] * (q[0] - q[1]);
        Vector5::new(v * c, v * s, w, v_dot, w_dot)
    }
}

impl ConstraintForces<5, 2> for WmrPlant {
    fn count(&self) -> usize {
        1
    }

    #[inline(always)]
    fn forces(
        &self,
        t: f64,
        x: &Vector5<f64>,
        x_dot: &Vector5<f64>,
        u: &Vector2<f64>,
        out: &mut Vec<f64>,
    ) -> Result<(), ModelError> {
        let p = &self.params;
        let lambda = if p.wheel_spin.kappa() == 0.0 {
            // κ = 0: the lateral projection of eq. (1) (B's columns and C q̇ have no lateral
            // part, n · p̈ = v ω) gives λ = −(m v ω + m_C d ω̇), ω̇ from the plant; the same
            // value as `constraint_forces` (tests/it/robots_cli.rs) at a fraction of the cost.
            -(p.total_mass() * x[3] * x[4] + p.m_c * p.d * x_dot[4])
        } else {
            general_lambda(self, t, x, u)
        };
        out.push(lambda);
        Ok(())
    }
}

/// `λ` of eq. (1) at `(t, x)` under the applied input `ua` by the general route
/// ([`constraint_forces`]: Cholesky of `M` and `A M⁻¹ Aᵀ`, `Ȧ q̇` by a dual pass), for wheels
/// that spin (`κ ≠ 0`); NaN where the model is singular.
///
/// Kept out of line and cold: the paper's robot has `κ = 0`, and this branch inlined into the
/// run loop cost the paper run ~0.59 M instructions per run (callgrind) through worse code in
/// the hot loop although it is never taken.
#[cold]
#[inline(never)]
fn general_lambda(plant: &WmrPlant, t: f64, x: &Vector5<f64>, ua: &Vector2<f64>) -> f64 {
    let (Ok(system), Ok(motor)) = (Wmr::new(plant.params), plant.params.motor()) else {
        return f64::NAN;
    };
    let q = x.fixed_rows::<3>(0).into_owned();
    let v = x.fixed_rows::<2>(3).into_owned();
    let wheel = plant.wheel_loads(t, v[0], v[1]);
    constraint_forces(
        &system,
        &q,
        &(system.null_space_basis(&q) * v),
        &motor.torque(ua, &v),
        &(system.input_matrix(&q) * wheel),
    )
    .map_or(f64::NAN, |l| l[0])
}

/// A differential-drive axle with the centre of mass `a` ahead of it and a caster at `c`
/// (default `2a`, half the weight on the axle): the axle carries `m g (1 − a / c)` (the
/// static load of the no-slip check; used by every differential-drive robot).
pub fn differential_drive_load(mass: f64, com_offset: f64, slip: &SlipSpec) -> f64 {
    if com_offset == 0.0 && slip.caster_offset.is_none() {
        return mass * slip.gravity;
    }
    let c = slip.caster_offset.unwrap_or(2.0 * com_offset);
    mass * slip.gravity * (1.0 - com_offset / c)
}

/// `[robot.friction]`: wheel friction (spec S-6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct FrictionSpec {
    enabled: bool,
    viscous: f64,
    coulomb: f64,
    smoothing: f64,
}

impl Default for FrictionSpec {
    fn default() -> Self {
        let f = Friction::SPEC;
        Self {
            enabled: true,
            viscous: f.viscous,
            coulomb: f.coulomb,
            smoothing: f.smoothing,
        }
    }
}

/// `[robot.disturbance]`: wheel disturbance torques `A sin(ω_d t)` (spec S-6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct DisturbanceSpec {
    enabled: bool,
    amplitude: f64,
    frequency: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        let d = WheelDisturbance::SPEC;
        Self {
            enabled: true,
            amplitude: d.amplitude,
            frequency: d.frequency,
        }
    }
}

/// The WMR parameter keys of the table (eq. 52), with the URDF-derived ones.
const PARAM_KEYS: [&str; 11] = [
    "r",
    "b",
    "d",
    "m_w",
    "m_c",
    "i_w",
    "i_m",
    "i_c",
    "k1",
    "k2",
    "wheel_spin",
];
/// The parameters a URDF gives (the others: `k1`, `k2`, `wheel_spin`).
const GEOMETRY_KEYS: [&str; 8] = ["r", "b", "d", "m_w", "m_c", "i_w", "i_m", "i_c"];

/// The paper's WMR as a registered robot.
#[derive(Debug, Clone)]
pub struct PaperWmr {
    params: WmrParams,
    wmr: Wmr,
    motor: DcMotor<2>,
    model: WmrTheta,
    output: LookAhead,
    friction: Option<Friction>,
    disturbance: Option<WheelDisturbance>,
    warnings: Vec<String>,
}

impl PaperWmr {
    /// The robot of eq. (52) with the spec's friction and disturbance (`paper-wmr` with an
    /// empty table).
    pub fn paper() -> Result<Self, Error> {
        Self::from_table(&RobotTable::new())
    }

    /// The robot of a `[robot]` table: `urdf` (geometry and inertia from a URDF file; the
    /// motor constants `k1`, `k2` and `wheel_spin` from the table), `look_ahead` (m, default
    /// 0.1), the parameters of eq. (52) (`r`, `b`, `d`, `m_w`, `m_c`, `i_w`, `i_m`, `i_c`,
    /// `k1`, `k2`, `wheel_spin`; absent ones take the paper's values; with `urdf` only `k1`,
    /// `k2`, `wheel_spin` may be given), `[robot.friction]` (`enabled`, `viscous`, `coulomb`,
    /// `smoothing`) and `[robot.disturbance]` (`enabled`, `amplitude`, `frequency`).
    pub fn from_table(table: &RobotTable) -> Result<Self, Error> {
        let mut known: Vec<&str> = vec!["urdf", "look_ahead", "friction", "disturbance"];
        known.extend(PARAM_KEYS);
        check_table_keys("paper-wmr", table, &known)?;
        let urdf: Option<PathBuf> = table_value(table, "urdf", None)?;
        let l = look_ahead(table, LookAhead::PAPER.l)?;
        let friction: FrictionSpec = table_value(table, "friction", FrictionSpec::default())?;
        let disturbance: DisturbanceSpec =
            table_value(table, "disturbance", DisturbanceSpec::default())?;
        let mut params_table = toml::Table::new();
        for k in PARAM_KEYS {
            if let Some(v) = table.get(k) {
                params_table.insert(k.into(), v.clone());
            }
        }
        let invalid = |field: &str, reason: String| {
            Error::Scenario(ScenarioError::Invalid {
                field: format!("robot.{field}"),
                reason,
            })
        };
        let mut warnings = Vec::new();
        let mut params: WmrParams = toml::Value::Table(params_table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| invalid("params", e.message().trim().into()))?;
        if let Some(path) = &urdf {
            if let Some(k) = GEOMETRY_KEYS
                .iter()
                .find(|k| params_table.contains_key(**k))
            {
                return Err(invalid(
                    k,
                    format!(
                        "is given twice: by the table and by urdf = {:?} (geometry and \
                         inertia come from the URDF; the table may set k1, k2, wheel_spin)",
                        path.display()
                    ),
                ));
            }
            // Read and parsed once; its warnings are the robot's.
            let doc = pfaff_robots::urdf::UrdfDocument::load(path)?;
            let urdf = doc.wmr(&pfaff_robots::urdf::UrdfOptions::default())?;
            warnings = urdf.warnings.iter().map(ToString::to_string).collect();
            params = urdf.to_params(params.k1, params.k2, params.wheel_spin)?;
        }
        params
            .validate()
            .map_err(|e| invalid("params", e.to_string()))?;
        let friction = friction.enabled.then_some(Friction {
            viscous: friction.viscous,
            coulomb: friction.coulomb,
            smoothing: friction.smoothing,
        });
        if let Some(f) = &friction {
            for (k, v) in [("viscous", f.viscous), ("coulomb", f.coulomb)] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(invalid(
                        &format!("friction.{k}"),
                        format!("{v} must be finite and >= 0"),
                    ));
                }
            }
            if !(f.smoothing.is_finite() && f.smoothing > 0.0) {
                return Err(invalid(
                    "friction.smoothing",
                    format!("{} must be finite and > 0", f.smoothing),
                ));
            }
        }
        let disturbance = disturbance.enabled.then_some(WheelDisturbance {
            amplitude: disturbance.amplitude,
            frequency: disturbance.frequency,
        });
        if let Some(d) = &disturbance
            && !(d.amplitude.is_finite() && d.frequency.is_finite())
        {
            return Err(invalid(
                "disturbance",
                "amplitude and frequency must be finite".into(),
            ));
        }
        Ok(Self {
            params,
            wmr: Wmr::new(params)?,
            motor: params.motor()?,
            model: WmrTheta::new(&params),
            output: LookAhead { l },
            friction,
            disturbance,
            warnings,
        })
    }

    /// The parameters (eq. 52, or the URDF's).
    pub fn params(&self) -> &WmrParams {
        &self.params
    }

    /// The true plant of spec S-4/S-6.
    pub fn plant(&self) -> WmrPlant {
        WmrPlant::new(&self.params, self.friction, self.disturbance)
    }

    /// A built-in scenario of spec S-6 with the reference `(x_g, y_g, R, ω_r)`.
    fn paper_scenario(name: &str, reference: Lissajous) -> Scenario {
        let inf = f64::INFINITY;
        Scenario {
            name: name.into(),
            t_end: paper::T_END,
            dt: paper::DT,
            substeps: 1,
            integrator: crate::runner::Integrator::Euler,
            initial_state: paper::INITIAL_STATE.to_vec(),
            reference: ReferenceSpec::figure_eight(
                reference.xg,
                reference.yg,
                reference.r,
                reference.wr,
            ),
            controller: ControllerSpec {
                beta1: paper::BETA1.into(),
                beta2: paper::BETA2.into(),
                alpha: paper::ALPHA.into(),
                gamma: paper::GAMMA_DIAG.into(),
                sigma: paper::SIGMA,
                prior_sigma: paper::PRIOR_SIGMA,
                u_max: paper::U_MAX.into(),
                theta_hat0: None,
                theta_hat0_factors: Some(paper::THETA_HAT0_FACTORS.into()),
                projection: true,
                theta_min: PerEntry::Each(floors(&paper::THETA_FLOORS)),
                theta_max: inf.into(),
                recommended_theta_min: PerEntry::Each(floors(&[
                    paper::THETA_FLOORS[0],
                    paper::THETA_FLOORS[1],
                    (3, paper::THETA_FLOORS_45[0]),
                    (4, paper::THETA_FLOORS_45[1]),
                ])),
                error: ErrorKind::SatAware,
                adaptation: true,
                regressor: RegressorKind::Ad,
                max_condition: paper::MAX_CONDITION,
            },
            noise: NoiseSpec {
                enabled: true,
                seed: 1,
                std: paper::NOISE_STD.into(),
            },
            slip: SlipSpec::default(),
        }
    }
}

/// Lower bounds of the six parameters: `-inf` but at the listed entries.
fn floors(f: &[(usize, f64)]) -> Vec<f64> {
    let mut v = vec![f64::NEG_INFINITY; 6];
    for &(i, x) in f {
        v[i] = x;
    }
    v
}

impl Robot<3, 1, 2, 5> for PaperWmr {
    type System = Wmr;
    type Actuator = DcMotor<2>;
    type Output = LookAhead;

    fn name(&self) -> String {
        "paper-wmr".into()
    }
    fn description(&self) -> String {
        "the paper's differential-drive WMR (eqs. 47-52), DC motors, look-ahead point".into()
    }
    fn singular_set(&self) -> String {
        "L = 0 (the tracked point on the wheel axis), or θ̂₁ θ̂₃ = 0 (a zero input-gain estimate)"
            .into()
    }
    fn system(&self) -> &Wmr {
        &self.wmr
    }
    fn actuator(&self) -> &DcMotor<2> {
        &self.motor
    }
    fn output(&self) -> &LookAhead {
        &self.output
    }
    fn look_ahead(&self) -> Option<f64> {
        Some(self.output.l)
    }
    fn names(&self) -> Names {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect();
        Names {
            state: s(&["x0", "y0", "phi", "v", "omega"]),
            input: s(&["uR", "uL"]),
            output: s(&["px", "py"]),
        }
    }
    fn scenarios(&self) -> Vec<Scenario> {
        vec![
            Self::paper_scenario(SCENARIOS[0], Lissajous::TEXT),
            Self::paper_scenario(SCENARIOS[1], Lissajous::FIGURE),
        ]
    }
    fn options(&self) -> Vec<OptionInfo> {
        let p = WmrParams::PAPER;
        let mut o = vec![
            OptionInfo::new(
                "urdf",
                serde_json::Value::Null,
                "geometry and inertia from a URDF file (spec S-4); k1, k2, wheel_spin from the table",
            ),
            OptionInfo::new(
                "look_ahead",
                serde_json::json!(LookAhead::PAPER.l),
                "look-ahead distance L of the tracked point (eq. 49), m",
            ),
        ];
        let params = serde_json::to_value(p).unwrap_or_default();
        for k in PARAM_KEYS {
            o.push(OptionInfo::new(
                k,
                params.get(k).cloned().unwrap_or_default(),
                "parameter of eq. (52)",
            ));
        }
        o.push(OptionInfo::new(
            "friction",
            serde_json::to_value(FrictionSpec::default()).unwrap_or_default(),
            "wheel friction c_v w + c_c tanh(w / eps_s) of the true plant (spec S-6)",
        ));
        o.push(OptionInfo::new(
            "disturbance",
            serde_json::to_value(DisturbanceSpec::default()).unwrap_or_default(),
            "wheel disturbance torques A sin(w_d t) of the true plant (spec S-6)",
        ));
        o
    }
    fn parameters(&self) -> usize {
        6
    }
    fn wheel_loads(&self, slip: &SlipSpec) -> Result<Option<Vec<f64>>, Error> {
        let p = &self.params;
        let axle = differential_drive_load(p.total_mass(), p.d, slip);
        if !(axle.is_finite() && axle > 0.0) {
            return Err(Error::Scenario(ScenarioError::Invalid {
                field: "slip.caster_offset".into(),
                reason: format!(
                    "the axle's static load is {axle} N: the caster must lie beyond the centre of mass"
                ),
            }));
        }
        Ok(Some(vec![axle]))
    }

    /// The paper's closed loop: `WmrTheta` (P = 6) with the AD or the hand-written regressor
    /// (`controller.regressor`), the plant of spec S-4/S-6, `λ` in closed form.
    fn simulate(&self, scenario: &Scenario, kind: ControllerKind) -> Result<Run, Error> {
        let plant = self.plant();
        let names = self.names();
        let name = self.name();
        let wheel_loads = self.wheel_loads(&scenario.slip)?;
        macro_rules! problem {
            ($regressor:expr) => {
                ClosedLoop {
                    robot: &name,
                    model: &self.model,
                    theta_nominal: self.params.theta(),
                    output: &self.output,
                    regressor: $regressor,
                    plant: &plant,
                    extras: &NoExtras,
                    names: &names,
                    wheel_loads: wheel_loads.clone(),
                }
            };
        }
        match scenario.controller.regressor {
            RegressorKind::Ad => run_closed_loop::<_, _, _, _, _, 3, 2, 6, 5>(
                problem!(SparseAdRegressor::<_, _, 3>::new(&self.model, &self.output)),
                scenario,
                kind,
            ),
            RegressorKind::ClosedForm => run_closed_loop::<_, _, _, _, _, 3, 2, 6, 5>(
                problem!(WmrRegressor::new(&self.params, &self.output)),
                scenario,
                kind,
            ),
        }
    }

    /// The keys of the spec's reference file (`tests/data/wmr_reference.json`).
    fn eval(&self, state: &[f64], request: &EvalRequest) -> Result<Evaluation, Error> {
        let x = vector::<5>("state", state)?;
        let theta_hat = match &request.theta_hat {
            Some(t) => {
                crate::eval::check_wmr_theta_hat(t)?;
                Some(SVector::<f64, 6>::from_column_slice(t))
            }
            None => None,
        };
        let report = crate::eval::eval_wmr(
            &self.wmr,
            &self.output,
            &x,
            theta_hat.as_ref(),
            request.t.unwrap_or(0.0),
            &request.reference.unwrap_or(Lissajous::TEXT),
        )?;
        Ok(report.evaluation())
    }

    fn trace(&self, what: ExportWhat, theta_hat: Option<&[f64]>) -> Result<RobotTrace, Error> {
        crate::export::check_theta_hat(what, theta_hat, 6)?;
        theta_hat
            .map(crate::eval::check_wmr_theta_hat)
            .transpose()?;
        if what == ExportWhat::Control {
            let export = crate::generated::trace_wmr_control_step(
                &self.params,
                self.output.l,
                &crate::generated::paper_config(pfaff_control::AdaptationError::SaturationAware)?,
            )?;
            return Ok(RobotTrace {
                state_names: crate::generated::CONTROL_INPUTS.map(String::from).to_vec(),
                export,
                sample: crate::generated::sample_inputs(&self.params).to_vec(),
            });
        }
        let names = self.names().state;
        let out = OnConfiguration::<_, 3>(&self.output);
        let theta_hat = theta_hat.map(Vector6::from_column_slice);
        crate::export::trace_reduced_with::<_, _, _, 3, 1, 2, 5>(
            &self.wmr,
            &self.motor,
            &out,
            &names,
            None,
            what,
            |x| match theta_hat {
                Some(th) if what != ExportWhat::Model => {
                    crate::export::at_theta_matrices::<_, _, 3, 2, 6, 5>(&self.model, th, &out, x)
                }
                _ => Vec::new(),
            },
        )
    }

    fn direct_values(
        &self,
        what: ExportWhat,
        theta_hat: Option<&[f64]>,
        x: &[f64],
    ) -> Result<Vec<DirectValue>, Error> {
        crate::export::check_theta_hat(what, theta_hat, 6)?;
        theta_hat
            .map(crate::eval::check_wmr_theta_hat)
            .transpose()?;
        if what == ExportWhat::Control {
            return Ok(
                crate::generated::direct_control_values(&self.params, self.output.l, x)?
                    .into_iter()
                    .map(|(name, values)| DirectValue {
                        name: name.into(),
                        rows: values.len(),
                        cols: 1,
                        values,
                    })
                    .collect(),
            );
        }
        let out = OnConfiguration::<_, 3>(&self.output);
        let mut v = crate::export::direct_reduced::<_, _, _, 3, 1, 2, 5>(
            &self.wmr,
            &self.motor,
            &out,
            &self.names().state,
            x,
            what,
        )?;
        if let (Some(th), false) = (theta_hat, what == ExportWhat::Model) {
            let xs = Vector5::from_column_slice(x);
            v.extend(crate::export::at_theta_values::<_, _, 3, 2, 6, 5>(
                &self.model,
                Vector6::from_column_slice(th),
                &out,
                &xs,
            )?);
        }
        Ok(v)
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}

/// `v` as a fixed vector of `R` finite entries; the error names `what`.
pub(crate) fn vector<const R: usize>(what: &str, v: &[f64]) -> Result<SVector<f64, R>, Error> {
    Ok(SVector::from_column_slice(&check_len(what, v, R)?))
}

/// `v` with exactly `n` finite entries; the error names `what`.
pub(crate) fn check_len(what: &str, v: &[f64], n: usize) -> Result<Vec<f64>, Error> {
    if v.len() != n {
        return Err(Error::InvalidArgument {
            what: what.into(),
            reason: format!("expected {n} numbers, got {}", v.len()),
        });
    }
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Error::InvalidArgument {
            what: what.into(),
            reason: format!("{what}[{i}] = {x} is not finite"),
        });
    }
    Ok(v.to_vec())
}
