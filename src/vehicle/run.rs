//! One closed-loop run of a car or a tractor-trailer chain: the paper's adaptive controller
//! (eqs. 13–22, spec S-6 per-step algorithm) with unknown input gains, on the true reduced
//! plant (eqs. 5–8) with seeded measurement noise and saturation; the constraint forces λ of
//! eq. (1) and the no-slip margin at every step.

use nalgebra::{SVector, Vector2};
use pfaff_control::{
    AdRegressor, AdaptationError, AdaptiveController, AdaptiveLaw, BoxProjection, ControllerConfig,
    Lissajous, Modification, Reduced, TrackingGains, UnknownInputGains,
};
use pfaff_model::{Actuator, DcMotor, OutputMap, constraint_forces};
use serde::Serialize;

use super::robots::Vehicle;
use super::scenario::VehicleScenario;
use crate::Error;
use crate::scenario::ErrorKind;
use crate::sim::summary::rms;
use crate::sim::{AffinePlant, ControllerKind, LAST_WINDOW, MeasurementNoise, STEADY_FROM};

/// Runs diverge past this many metres from the origin (or when non-finite).
pub const DIVERGENCE_LIMIT: f64 = 1e3;

/// The per-run summary written as `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleSummary {
    /// The robot (`car`, `trailers-N`).
    pub robot: String,
    /// The output names, in the order of `rms_e` and `max_e`.
    pub outputs: Vec<String>,
    /// RMS tracking error per output over `t ≥ 20 s`, m.
    pub rms_e: Vec<f64>,
    /// Largest `|e|` per output over `t ≥ 20 s`, m.
    pub max_e: Vec<f64>,
    /// RMS of `‖e‖` over the last 40 s, m.
    pub rms_e_last40: f64,
    /// Fraction of control steps with at least one input saturated.
    pub saturation_fraction: f64,
    /// Whether the run stopped early (non-finite, unbounded, or a controller error).
    pub diverged: bool,
    /// `θ̂` at the end.
    pub theta_hat_final: Vec<f64>,
    /// Largest `|λ_j|` over the run and the constraints, N.
    pub max_abs_lambda: f64,
    /// The static normal load carried by each constraint's wheels, N.
    pub wheel_loads: Vec<f64>,
    /// `min_{t, j} (1 − |λ_j| / (μ N_j))`: negative where a wheel would have to carry more
    /// lateral force than friction gives, i.e. where the no-slip assumption fails.
    pub min_slip_margin: f64,
    /// The friction coefficient μ used.
    pub mu: f64,
}

/// One run: rows of the trajectory and the summary.
#[derive(Debug, Clone)]
pub struct VehicleRun {
    /// CSV header: `t`, state, `yr_px, yr_py`, `e_px, e_py`, inputs, `theta_hat1..2`,
    /// `lambda1..lambdaM`.
    pub header: Vec<String>,
    /// One row per control step.
    pub rows: Vec<Vec<f64>>,
    /// Summary.
    pub summary: VehicleSummary,
    /// Why the run stopped early.
    pub failure: Option<String>,
}

/// `1 − |λ_j| / (μ N_j)`, the smallest over the constraints.
pub fn slip_margin<const M: usize>(
    lambda: &SVector<f64, M>,
    loads: &SVector<f64, M>,
    mu: f64,
) -> f64 {
    lambda
        .iter()
        .zip(loads.iter())
        .map(|(l, n)| 1.0 - l.abs() / (mu * n))
        .fold(f64::INFINITY, f64::min)
}

/// The controller settings of a scenario for one of the controllers.
pub fn vehicle_controller_config(
    s: &VehicleScenario,
    kind: ControllerKind,
) -> Result<ControllerConfig<2, 2>, Error> {
    let c = &s.controller;
    // `recommended`: the σ-term pulls towards the prior θ̂(0) instead of 0 (as for the WMR).
    let modification = match kind {
        ControllerKind::Afl => Modification::sigma(0.0),
        ControllerKind::RobustAfl => Modification::sigma(c.sigma),
        ControllerKind::Recommended => {
            Modification::sigma_to_prior(c.sigma, Vector2::from(c.theta_hat0))
        }
    };
    let law = AdaptiveLaw::diagonal(Vector2::from(c.gamma), modification)?.with_projection(
        BoxProjection::floors(&[(0, c.theta_floors[0]), (1, c.theta_floors[1])])?,
    );
    Ok(ControllerConfig {
        gains: TrackingGains::uniform(c.beta1, c.beta2, c.alpha)?,
        law,
        u_max: Some(Vector2::from(c.u_max)),
        error: match c.error {
            ErrorKind::Paper => AdaptationError::Paper,
            ErrorKind::SatAware => AdaptationError::SaturationAware,
        },
        max_condition: 1e10,
    })
}

/// Runs scenario `s` on `robot` with the controller `kind`.
pub fn simulate_vehicle<R, const N: usize, const M: usize, const NX: usize>(
    s: &VehicleScenario,
    robot: &R,
    kind: ControllerKind,
) -> Result<VehicleRun, Error>
where
    R: Vehicle<N, M>,
{
    const { assert!(NX == N + 2, "state size must be N + 2") };
    s.validate()?;
    let output = robot.output(s.look_ahead)?;
    let m = &s.motor;
    let motor = DcMotor::new(
        m.k1,
        m.k2,
        nalgebra::Matrix2::new(m.shaft[0], 0.0, 0.0, m.shaft[1]),
    )?;
    let model = UnknownInputGains::new(robot, &motor);
    let regressor = AdRegressor::<_, _, N>::new(&model, &output);
    let config = vehicle_controller_config(s, kind)?;
    let mut ctl = AdaptiveController::<_, _, _, N, 2, 2, NX>::new(
        &model,
        &output,
        regressor,
        config,
        Vector2::from(s.controller.theta_hat0),
    )?;
    let plant = AffinePlant(Reduced::new(robot, &motor));
    let reference = Lissajous {
        xg: s.reference.xg,
        yg: s.reference.yg,
        r: s.reference.r,
        wr: s.reference.wr,
    };
    let nz = &s.noise;
    let std = SVector::<f64, NX>::from_fn(|i, _| match i {
        0 | 1 => nz.position,
        i if i < N => nz.angle,
        i if i == N => nz.speed,
        _ => nz.rate,
    });
    let mut noise = nz.enabled.then(|| MeasurementNoise::new(std, nz.seed));
    let loads = robot.static_loads(&s.slip)?;
    let mu = s.slip.mu;

    let q0 = s.initial_configuration()?;
    let mut x = SVector::<f64, NX>::zeros();
    for (i, v) in q0.iter().enumerate() {
        x[i] = *v;
    }
    x[N] = s.initial_v[0];
    x[N + 1] = s.initial_v[1];

    let outputs = vec!["px".to_string(), "py".to_string()];
    let mut header = vec!["t".to_string()];
    header.extend(robot.state_names());
    header.extend(outputs.iter().map(|o| format!("yr_{o}")));
    header.extend(outputs.iter().map(|o| format!("e_{o}")));
    header.extend(robot.input_names().map(String::from));
    header.extend((1..=2).map(|i| format!("theta_hat{i}")));
    header.extend((1..=M).map(|i| format!("lambda{i}")));

    let steps = (s.t_end / s.dt).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    let (mut saturated, mut failure) = (0usize, None);
    let (mut max_lambda, mut min_margin) = (0.0_f64, f64::INFINITY);
    let mut errors: Vec<(f64, [f64; 2])> = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = k as f64 * s.dt;
        let xm = match noise.as_mut() {
            Some(n) => n.measure(&x),
            None => x,
        };
        let theta_used = *ctl.theta_hat();
        let step = match ctl.step(t, &xm, &reference, s.dt) {
            Ok(st) => st,
            Err(e) => {
                failure = Some(format!("t = {t:.2} s: {e}"));
                break;
            }
        };
        let q = x.fixed_rows::<N>(0).into_owned();
        let v = x.fixed_rows::<2>(N).into_owned();
        let e = OutputMap::<N, 2>::output(&output, &q) - step.reference.y;
        // λ of eq. (1) at (t_k, x_k) under the input applied in this row (no friction or
        // disturbance in this plant: d = 0).
        let q_dot = robot.null_space_basis(&q) * v;
        let tau = motor.torque(&step.ua_sat, &v);
        let lambda = match constraint_forces(robot, &q, &q_dot, &tau, &SVector::zeros()) {
            Ok(l) => l,
            Err(err) => {
                failure = Some(format!("t = {t:.2} s: constraint forces: {err}"));
                break;
            }
        };
        max_lambda = max_lambda.max(lambda.amax());
        min_margin = min_margin.min(slip_margin(&lambda, &loads, mu));
        let mut row = Vec::with_capacity(header.len());
        row.push(t);
        row.extend(x.iter());
        row.extend(step.reference.y.iter());
        row.extend(e.iter());
        row.extend(step.ua_sat.iter());
        row.extend(theta_used.iter());
        row.extend(lambda.iter());
        rows.push(row);
        errors.push((t, [e[0], e[1]]));
        if step.ua_sat != step.ua_cmd {
            saturated += 1;
        }
        if k == steps {
            break;
        }
        x = s
            .integrator
            .advance(&plant, t, &x, &step.ua_sat, s.dt, s.substeps);
        if !x.iter().all(|v| v.is_finite()) || x[0].abs() + x[1].abs() > DIVERGENCE_LIMIT {
            failure = Some(format!(
                "t = {:.2} s: the state left every bound (non-finite or > {DIVERGENCE_LIMIT} m)",
                t + s.dt
            ));
            break;
        }
    }
    let steady = || errors.iter().filter(|(t, _)| *t >= STEADY_FROM - 1e-9);
    let rms_e = (0..2).map(|i| rms(steady().map(|(_, e)| e[i]))).collect();
    let max_e = (0..2)
        .map(|i| steady().map(|(_, e)| e[i].abs()).fold(f64::NAN, f64::max))
        .collect();
    let rms_e_last40 = rms(errors
        .iter()
        .filter(|(t, _)| *t >= s.t_end - LAST_WINDOW - 1e-9)
        .map(|(_, e)| e[0].hypot(e[1])));
    let summary = VehicleSummary {
        robot: s.robot.clone(),
        outputs,
        rms_e,
        max_e,
        rms_e_last40,
        saturation_fraction: if rows.is_empty() {
            f64::NAN
        } else {
            saturated as f64 / rows.len() as f64
        },
        diverged: failure.is_some(),
        theta_hat_final: ctl.theta_hat().iter().copied().collect(),
        max_abs_lambda: if rows.is_empty() {
            f64::NAN
        } else {
            max_lambda
        },
        wheel_loads: loads.iter().copied().collect(),
        min_slip_margin: if rows.is_empty() {
            f64::NAN
        } else {
            min_margin
        },
        mu,
    };
    Ok(VehicleRun {
        header,
        rows,
        summary,
        failure,
    })
}
