//! One closed-loop mobile-manipulator run: the paper's adaptive controller (eqs. 13–22, spec
//! S-6 per-step algorithm) with unknown input gains, on the true plant with noise, friction
//! and saturation.

use nalgebra::SVector;
use pfaff_control::{
    AdaptationError, AdaptiveController, AdaptiveLaw, BoxProjection, ControllerConfig, Lissajous,
    Modification, Reference, ReferenceSample, TrackingGains,
};
use pfaff_model::OutputMap;
use pfaff_robots::mobile_manipulator::{BaseAndJoints, InputGainRegressor, MobileManipulator};
use serde::Serialize;

use super::plant::MmPlantModel;
use super::scenario::MmScenario;
use crate::Error;
use crate::scenario::ErrorKind;
use crate::sim::{ControllerKind, Integrator, MeasurementNoise};

/// Runs diverge past this many metres from the origin (or when non-finite).
pub const DIVERGENCE_LIMIT: f64 = 1e3;
/// Metrics are taken over `t >= STEADY_FROM` s.
pub const STEADY_FROM: f64 = 20.0;

/// The references: the base figure-eight of eq. (51) and `q_ri = o_i + a_i sin(w_i t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct MmReferenceTrajectory<const K: usize> {
    /// The base's figure-eight.
    pub base: Lissajous,
    /// Per arm joint `(offset, amplitude, frequency)`.
    pub arm: Vec<[f64; 3]>,
}

impl<const K: usize> Reference<K> for MmReferenceTrajectory<K> {
    fn sample(&self, t: f64) -> ReferenceSample<K> {
        let b = self.base.sample(t);
        let mut s = ReferenceSample {
            y: SVector::zeros(),
            y_dot: SVector::zeros(),
            y_ddot: SVector::zeros(),
        };
        for i in 0..2 {
            s.y[i] = b.y[i];
            s.y_dot[i] = b.y_dot[i];
            s.y_ddot[i] = b.y_ddot[i];
        }
        for (i, [o, a, w]) in self.arm.iter().enumerate() {
            let (sn, cs) = (w * t).sin_cos();
            s.y[2 + i] = o + a * sn;
            s.y_dot[2 + i] = a * w * cs;
            s.y_ddot[2 + i] = -a * w * w * sn;
        }
        s
    }
}

/// The per-run summary written as `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MmSummary {
    /// The output names, in the order of `rms_e` and `max_e`.
    pub outputs: Vec<String>,
    /// RMS tracking error per output over `t >= 20 s` (m for the base point, rad for joints).
    pub rms_e: Vec<f64>,
    /// Largest `|e|` per output over `t >= 20 s`.
    pub max_e: Vec<f64>,
    /// Fraction of control steps with at least one input saturated.
    pub saturation_fraction: f64,
    /// Whether the run stopped early (non-finite, unbounded, or a controller error).
    pub diverged: bool,
    /// `θ̂` at the end.
    pub theta_hat_final: Vec<f64>,
    /// Largest `|λ_j|` (eq. 1: the axle's lateral force, the wheels' longitudinal forces)
    /// over the run, N.
    pub max_abs_lambda: f64,
}

/// One run: rows of the trajectory and the summary.
#[derive(Debug, Clone)]
pub struct MmRun {
    /// CSV header.
    pub header: Vec<String>,
    /// One row per control step: `t`, state, references, errors, inputs, `θ̂`, end effector,
    /// `λ₁…λ₃` (eq. 1).
    pub rows: Vec<Vec<f64>>,
    /// Summary.
    pub summary: MmSummary,
    /// Why the run stopped early.
    pub failure: Option<String>,
    /// The end effector's link name.
    pub end_effector: String,
}

fn rms_max(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let ms = values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64;
    (
        ms.sqrt(),
        values.iter().map(|v| v.abs()).fold(0.0, f64::max),
    )
}

/// Runs `scenario` on `robot` with the controller `kind` (`afl`: σ = 0; `robust-afl`: σ).
pub fn simulate_mm<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    s: &MmScenario,
    robot: &MobileManipulator<N, K, NF>,
    kind: ControllerKind,
) -> Result<MmRun, Error> {
    s.validate()?;
    let n = N - 3;
    let [off, amp, freq] = s.arm_reference(n)?;
    let reference = MmReferenceTrajectory::<K> {
        base: Lissajous {
            xg: s.reference.xg,
            yg: s.reference.yg,
            r: s.reference.r,
            wr: s.reference.wr,
        },
        arm: (0..n).map(|i| [off[i], amp[i], freq[i]]).collect(),
    };
    let output = BaseAndJoints::new(s.look_ahead).map_err(robot_err)?;
    let config = mm_controller_config::<K>(s, kind)?;
    let c = &s.controller;
    let regressor = InputGainRegressor {
        robot,
        output: &output,
    };
    let mut ctl = AdaptiveController::<_, _, _, N, K, K, NX>::new(
        robot,
        &output,
        regressor,
        config,
        SVector::from_element(c.theta_hat0),
    )?;
    let p = &s.plant;
    let mut friction = [SVector::<f64, NF>::zeros(), SVector::<f64, NF>::zeros()];
    let sf = robot.full_null_space(&SVector::<f64, N>::zeros());
    for i in 3..NF {
        // Wheel coordinates move with v, ω; arm coordinates with their own rate.
        let wheel = sf[(i, 0)] != 0.0;
        friction[0][i] = if wheel {
            p.wheel_viscous
        } else {
            p.joint_viscous
        };
        friction[1][i] = if wheel {
            p.wheel_coulomb
        } else {
            p.joint_coulomb
        };
    }
    let plant = MmPlantModel {
        robot,
        theta: SVector::from_element(p.input_gain),
        friction,
        smoothing: p.smoothing,
    };
    let nz = &s.noise;
    let std = SVector::<f64, NX>::from_fn(|i, _| match i {
        0 | 1 => nz.position,
        2 => nz.heading,
        i if i < N => nz.joint,
        i if i == N => nz.speed,
        i if i == N + 1 => nz.turn_rate,
        _ => nz.joint_rate,
    });
    let mut noise = nz.enabled.then(|| MeasurementNoise::new(std, nz.seed));
    let ee_link = robot.end_effector_link(None).map_err(robot_err)?;
    let ee_name = robot.tree_model().link_names()[ee_link].to_owned();
    let tree = robot
        .tree_model()
        .with_dof::<NF>()
        .map_err(|e| robot_err(e.into()))?;

    let mut x = SVector::<f64, NX>::zeros();
    for i in 0..3 {
        x[i] = s.initial_base[i];
    }
    for (i, a) in s.initial_arm(n)?.into_iter().enumerate() {
        x[3 + i] = a;
    }
    let out_names: Vec<String> = ["px", "py"]
        .map(String::from)
        .into_iter()
        .chain(robot.arm_joints().iter().cloned())
        .collect();
    let mut header = vec!["t".to_owned()];
    header.extend(robot.state_names());
    header.extend(out_names.iter().map(|o| format!("yr_{o}")));
    header.extend(out_names.iter().map(|o| format!("e_{o}")));
    header.extend(robot.input_names());
    header.extend((1..=K).map(|i| format!("theta_hat{i}")));
    header.extend(["ee_x", "ee_y", "ee_z"].map(String::from));
    header.extend(["lambda1", "lambda2", "lambda3"].map(String::from));
    let mut max_lambda = 0.0_f64;

    let steps = (s.t_end / s.dt).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    let mut errors: Vec<Vec<f64>> = vec![Vec::new(); K];
    let (mut saturated, mut failure) = (0usize, None);
    for k in 0..=steps {
        let t = k as f64 * s.dt;
        let xm = match noise.as_mut() {
            Some(nz) => nz.measure(&x),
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
        let e = OutputMap::<N, K>::output(&output, &q) - step.reference.y;
        let ee = tree.link_position(&robot.full_configuration(&q), ee_link);
        let mut row = Vec::with_capacity(header.len());
        row.push(t);
        row.extend(x.iter());
        row.extend(step.reference.y.iter());
        row.extend(e.iter());
        row.extend(step.ua_sat.iter());
        row.extend(theta_used.iter());
        row.extend(ee.iter());
        let v = x.fixed_rows::<K>(N).into_owned();
        let lambda = match plant.constraint_force(&q, &v, &step.ua_sat) {
            Ok(l) => l,
            Err(e) => {
                failure = Some(format!("t = {t:.2} s: constraint force: {e}"));
                break;
            }
        };
        max_lambda = max_lambda.max(lambda.amax());
        row.extend(lambda.iter());
        rows.push(row);
        if step.ua_sat != step.ua_cmd {
            saturated += 1;
        }
        if t >= STEADY_FROM - 1e-9 {
            for (i, ei) in e.iter().enumerate() {
                errors[i].push(*ei);
            }
        }
        if k == steps {
            break;
        }
        x = Integrator::Rk4.advance(&plant, t, &x, &step.ua_sat, s.dt, s.substeps);
        if !x.iter().all(|v| v.is_finite()) || x[0].abs() + x[1].abs() > DIVERGENCE_LIMIT {
            failure = Some(format!(
                "t = {:.2} s: the state left every bound (non-finite or > {DIVERGENCE_LIMIT} m)",
                t + s.dt
            ));
            break;
        }
    }
    let (rms_e, max_e) = errors.iter().map(|e| rms_max(e)).unzip();
    let summary = MmSummary {
        outputs: out_names,
        rms_e,
        max_e,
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
    };
    Ok(MmRun {
        header,
        rows,
        summary,
        failure,
        end_effector: ee_name,
    })
}

/// The controller settings of a mobile-manipulator scenario for `K` channels: per-channel
/// gains (base, arm), `Γ = γ I`, σ (`afl`: 0), the projection box, the torque limits.
pub fn mm_controller_config<const K: usize>(
    s: &MmScenario,
    kind: ControllerKind,
) -> Result<ControllerConfig<K, K>, Error> {
    let c = &s.controller;
    let gains = |f: fn(&[f64; 3]) -> f64| {
        SVector::<f64, K>::from_fn(|i, _| {
            if i < 2 {
                f(&c.base_gains)
            } else {
                f(&c.arm_gains)
            }
        })
    };
    let tracking = TrackingGains::new(gains(|g| g[0]), gains(|g| g[1]), gains(|g| g[2]))?;
    let sigma = match kind {
        ControllerKind::Afl => 0.0,
        ControllerKind::RobustAfl => c.sigma,
        ControllerKind::Recommended => {
            return Err(Error::InvalidArgument {
                what: "--controller recommended".into(),
                reason: "is defined for the paper's WMR only (use afl or robust-afl)".into(),
            });
        }
    };
    let projection = BoxProjection::new(
        SVector::from_element(c.theta_bounds[0]),
        SVector::from_element(c.theta_bounds[1]),
    )?;
    let law = AdaptiveLaw::diagonal(SVector::from_element(c.gamma), Modification::sigma(sigma))?
        .with_projection(projection);
    let u_max = SVector::<f64, K>::from_fn(|i, _| if i < 2 { c.u_max_wheel } else { c.u_max_arm });
    Ok(ControllerConfig {
        gains: tracking,
        law,
        u_max: Some(u_max),
        error: match c.error {
            ErrorKind::Paper => AdaptationError::Paper,
            ErrorKind::SatAware => AdaptationError::SaturationAware,
        },
        max_condition: 1e12,
    })
}

fn robot_err(e: pfaff_robots::mobile_manipulator::MobileManipulatorError) -> Error {
    Error::MobileManipulator(e)
}
