//! One closed-loop run of the paper's experiment, with the per-step algorithm of spec S-6:
//! measure → control → `W` at the applied input → error → `θ̂` update and projection → plant.

use nalgebra::{SVector, Vector2, Vector5, Vector6};
use pfaff_control::{
    AdaptationError, AdaptiveController, ControllerConfig, Lissajous, SparseAdRegressor,
};
use pfaff_model::{Actuator, DcMotor, OutputMap, PfaffianSystem, Regressor, constraint_forces};
use pfaff_robots::wmr::{LookAhead, Wmr, WmrParams, WmrRegressor, WmrTheta};
use serde::Serialize;

use crate::Error;
use crate::scenario::{ErrorKind, RegressorKind, Scenario};
use crate::sim::{Friction, MeasurementNoise, Summary, Trajectory, WheelDisturbance, WmrPlant};

/// A state error this large (m) counts as divergence.
pub const DIVERGENCE_LIMIT: f64 = 1e4;

/// The two controllers of the paper's comparison, and a third for long runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The unmodified law, `σ = 0` (the paper's ref. \[11\]).
    Afl,
    /// The σ-modified law of eq. (13), `σ` from the scenario (0.1).
    RobustAfl,
    /// Beyond the paper, for long runs: leakage towards the prior `θ₀ = θ̂(0)` instead of 0
    /// (`σ` = `controller.prior_sigma`, 0.1) and floors on `θ̂₁, θ̂₃, θ̂₄, θ̂₅`
    /// ([`crate::paper::recommended_config`]).
    Recommended,
}

impl ControllerKind {
    /// The folder and label name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Afl => "afl",
            Self::RobustAfl => "robust-afl",
            Self::Recommended => "recommended",
        }
    }
}

/// The outcome of one run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The recorded trajectory.
    pub trajectory: Trajectory,
    /// Its metrics.
    pub summary: Summary,
    /// Why the run stopped early, if it did.
    pub failure: Option<String>,
    /// The axle's static normal load `N` of the slip check, N.
    pub axle_load: f64,
    /// The friction coefficient μ of the slip check.
    pub mu: f64,
}

/// The robot parameters of a scenario (its `robot` table, or the URDF's geometry with the
/// table's motor constants).
pub fn scenario_params(s: &Scenario) -> Result<WmrParams, Error> {
    match &s.urdf {
        None => Ok(s.robot),
        Some(path) => crate::urdf_params(path, s.robot.k1, s.robot.k2, s.robot.wheel_spin),
    }
}

/// The controller settings of a scenario for one of the controllers.
pub fn controller_config(
    s: &Scenario,
    kind: ControllerKind,
) -> Result<ControllerConfig<2, 6>, Error> {
    let c = &s.controller;
    let error = match c.error {
        ErrorKind::Paper => AdaptationError::Paper,
        ErrorKind::SatAware => AdaptationError::SaturationAware,
    };
    let sigma = match kind {
        ControllerKind::Afl => 0.0,
        ControllerKind::RobustAfl => c.sigma,
        ControllerKind::Recommended => {
            let prior = scenario_params(s)?
                .theta()
                .component_mul(&Vector6::from(c.theta_hat0_factors));
            return Ok(crate::paper::recommended_config(c, prior, error)?);
        }
    };
    Ok(crate::paper::config_from_spec(c, sigma, error)?)
}

/// Runs one scenario with one controller.
pub fn simulate(s: &Scenario, kind: ControllerKind) -> Result<RunResult, Error> {
    s.validate().map_err(Error::Scenario)?;
    let params = scenario_params(s)?;
    let model = WmrTheta::new(&params);
    let output = LookAhead { l: s.look_ahead };
    match s.controller.regressor {
        RegressorKind::Ad => run_with(
            s,
            kind,
            &params,
            &model,
            &output,
            SparseAdRegressor::<_, _, 3>::new(&model, &output),
        ),
        RegressorKind::ClosedForm => run_with(
            s,
            kind,
            &params,
            &model,
            &output,
            WmrRegressor::new(&params, &output),
        ),
    }
}

fn run_with<Reg: Regressor<5, 2, 2, 6>>(
    s: &Scenario,
    kind: ControllerKind,
    params: &WmrParams,
    model: &WmrTheta,
    output: &LookAhead,
    regressor: Reg,
) -> Result<RunResult, Error> {
    let config = controller_config(s, kind)?;
    let theta = params.theta();
    let theta_hat0 = theta.component_mul(&Vector6::from(s.controller.theta_hat0_factors));
    let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        model, output, regressor, config, theta_hat0,
    )?;
    let friction = s.friction.enabled.then_some(Friction {
        viscous: s.friction.viscous,
        coulomb: s.friction.coulomb,
        smoothing: s.friction.smoothing,
    });
    let disturbance = s.disturbance.enabled.then_some(WheelDisturbance {
        amplitude: s.disturbance.amplitude,
        frequency: s.disturbance.frequency,
    });
    let plant = WmrPlant::new(params, friction, disturbance);
    // The 3-coordinate system of eq. (1) for λ, and the axle's static load for the slip check.
    let system = Wmr::new(*params)?;
    let motor = params.motor()?;
    let closed_form_lambda = params.wheel_spin.kappa() == 0.0;
    let (mass, mc_d) = (params.total_mass(), params.m_c * params.d);
    s.slip.validate("slip.")?;
    let axle_load = crate::vehicle::differential_drive_load(params.total_mass(), params.d, &s.slip);
    if !(axle_load.is_finite() && axle_load > 0.0) {
        return Err(Error::Scenario(crate::scenario::ScenarioError::Invalid {
            field: "slip.caster_offset".into(),
            reason: format!(
                "the axle's static load is {axle_load} N: the caster must lie beyond the centre of mass"
            ),
        }));
    }
    let mut noise = s
        .noise
        .enabled
        .then(|| MeasurementNoise::new(SVector::from(s.noise.std), s.noise.seed));
    let reference = Lissajous {
        xg: s.reference.xg,
        yg: s.reference.yg,
        r: s.reference.r,
        wr: s.reference.wr,
    };
    let n = (s.t_end / s.dt).round() as usize;
    let mut traj = Trajectory::with_capacity(n + 1);
    let mut x = Vector5::from(s.initial_state);
    let mut failure = None;
    for k in 0..=n {
        let t = k as f64 * s.dt;
        let xm = match noise.as_mut() {
            Some(nz) => nz.measure(&x),
            None => x,
        };
        let theta_used = *ctl.theta_hat();
        let step = if s.controller.adaptation {
            ctl.step(t, &xm, &reference, s.dt)
        } else {
            ctl.evaluate(t, &xm, &reference)
        };
        let step = match step {
            Ok(st) => st,
            Err(e) => {
                failure = Some(format!("t = {t:.2} s: {e}"));
                break;
            }
        };
        let y = output.output(&x.fixed_rows::<3>(0).into_owned());
        let e = y - step.reference.y;
        traj.t.push(t);
        traj.x.push(x.into());
        traj.yr.push(step.reference.y.into());
        traj.e.push(e.into());
        traj.ua.push(step.ua_sat.into());
        traj.saturated.push(step.ua_sat != step.ua_cmd);
        traj.theta_hat.push(theta_used.into());
        // ẋ at (t_k, x_k) under the applied input: ω̇ for λ, and the Euler step itself.
        let x_dot = crate::sim::Plant::derivative(&plant, t, &x, &step.ua_sat);
        let lambda = if closed_form_lambda {
            // κ = 0: the lateral projection of eq. (1) (B's columns and C q̇ have no lateral
            // part, n · p̈ = v ω) gives λ = −(m v ω + m_C d ω̇), ω̇ from the plant; the same
            // value as `constraint_forces` (tests/robots_cli.rs) at a fraction of the cost.
            -(mass * x[3] * x[4] + mc_d * x_dot[4])
        } else {
            general_lambda(&system, &motor, &plant, t, &x, &step.ua_sat)
        };
        traj.lambda.push([lambda]);
        traj.slip_margin
            .push(1.0 - lambda.abs() / (s.slip.mu * axle_load));
        if k == n {
            break;
        }
        x = if s.integrator == crate::sim::Integrator::Euler && s.substeps == 1 {
            // `Integrator::step`'s Euler formula, reusing ẋ (bit-identical).
            x + x_dot * s.dt
        } else {
            s.integrator
                .advance(&plant, t, &x, &step.ua_sat, s.dt, s.substeps)
        };
        if !x.iter().all(|v| v.is_finite()) || (x[0].abs() + x[1].abs()) > DIVERGENCE_LIMIT {
            failure = Some(format!(
                "t = {:.2} s: the state left every bound (non-finite or > {DIVERGENCE_LIMIT} m)",
                t + s.dt
            ));
            break;
        }
    }
    let diverged = failure.is_some();
    let summary = Summary::of(&traj, s.t_end, (*ctl.theta_hat()).into(), diverged);
    Ok(RunResult {
        trajectory: traj,
        summary,
        failure,
        axle_load,
        mu: s.slip.mu,
    })
}

/// `λ` of eq. (1) at `(t, x)` under the applied input `ua` by the general route
/// ([`constraint_forces`]: Cholesky of `M` and `A M⁻¹ Aᵀ`, `Ȧ q̇` by a dual pass), for wheels
/// that spin (`κ ≠ 0`); NaN where the model is singular.
///
/// Kept out of line and cold: the paper's robot has `κ = 0`, and this branch inlined into the
/// run loop cost the paper run ~0.59 M instructions (22.84 M → 22.25 M per run, callgrind)
/// through worse code in the hot loop although it is never taken.
#[cold]
#[inline(never)]
fn general_lambda(
    system: &Wmr,
    motor: &DcMotor<2>,
    plant: &WmrPlant,
    t: f64,
    x: &Vector5<f64>,
    ua: &Vector2<f64>,
) -> f64 {
    let q = x.fixed_rows::<3>(0).into_owned();
    let v = x.fixed_rows::<2>(3).into_owned();
    let wheel = plant.wheel_loads(t, v[0], v[1]);
    constraint_forces(
        system,
        &q,
        &(system.null_space_basis(&q) * v),
        &motor.torque(ua, &v),
        &(system.input_matrix(&q) * wheel),
    )
    .map_or(f64::NAN, |l| l[0])
}
