//! The column layout of a run and its summary (`summary.json`), the same for every robot.

use serde::{Deserialize, Serialize};

use crate::runner::Names;

/// Start of the steady-state window of the error metrics, s.
pub const STEADY_FROM: f64 = 20.0;
/// Length of the final window of `rms_e_last40`, s.
pub const LAST_WINDOW: f64 = 40.0;

/// How many columns each group of a run's trajectory has, in their order: `t`, the state,
/// `yr_<output>`, `e_<output>`, the inputs, `theta_hat<i>`, the extra columns, `lambda<j>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// State entries `x = [q; v]`.
    pub state: usize,
    /// Outputs (each has a `yr_` and an `e_` column).
    pub outputs: usize,
    /// Inputs.
    pub inputs: usize,
    /// Parameters `θ̂`.
    pub parameters: usize,
    /// The robot's extra columns.
    pub extras: usize,
    /// Constraint forces `λ` (eq. 1).
    pub lambda: usize,
}

impl Layout {
    /// The first column of each group: `(state, yr, e, inputs, theta_hat, extras, lambda)`.
    pub fn starts(&self) -> [usize; 7] {
        let state = 1;
        let yr = state + self.state;
        let e = yr + self.outputs;
        let inputs = e + self.outputs;
        let theta = inputs + self.inputs;
        let extras = theta + self.parameters;
        let lambda = extras + self.extras;
        [state, yr, e, inputs, theta, extras, lambda]
    }

    /// The number of columns.
    pub fn width(&self) -> usize {
        self.starts()[6] + self.lambda
    }

    /// The column names.
    pub fn columns(&self, names: &Names, extras: &[String]) -> Vec<String> {
        let mut c = vec!["t".to_string()];
        c.extend(names.state.iter().cloned());
        c.extend(names.output.iter().map(|o| format!("yr_{o}")));
        c.extend(names.output.iter().map(|o| format!("e_{o}")));
        c.extend(names.input.iter().cloned());
        c.extend((1..=self.parameters).map(|i| format!("theta_hat{i}")));
        c.extend(extras.iter().cloned());
        c.extend((1..=self.lambda).map(|j| format!("lambda{j}")));
        c
    }
}

/// Metrics of one run (`summary.json`), the same keys for every robot. Error metrics use the
/// true output error `e = h(q) − y_r`; windows that hold no sample (a run shorter than 20 s, or
/// one that diverged early) and quantities that are not known give `null`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The robot.
    pub robot: String,
    /// The output names, in the order of `rms_e` and `max_e`.
    pub outputs: Vec<String>,
    /// RMS of each output's error over `t ≥ 20 s` (m, or rad for angles).
    #[serde(deserialize_with = "nullable_vec")]
    pub rms_e: Vec<f64>,
    /// Largest `|e|` of each output over `t ≥ 20 s`.
    #[serde(deserialize_with = "nullable_vec")]
    pub max_e: Vec<f64>,
    /// RMS of `‖e‖` (all outputs) over the last 40 s.
    #[serde(deserialize_with = "nullable")]
    pub rms_e_last40: f64,
    /// Fraction of controller steps whose command saturated.
    #[serde(deserialize_with = "nullable")]
    pub saturation_fraction: f64,
    /// The run stopped early: a non-finite or exploding state, or a controller or plant error.
    pub diverged: bool,
    /// `θ̂` at the end of the run.
    #[serde(deserialize_with = "nullable_vec")]
    pub theta_hat_final: Vec<f64>,
    /// `‖θ̂‖` at the end of the run.
    #[serde(deserialize_with = "nullable")]
    pub theta_hat_norm_final: f64,
    /// Largest `|λ_j|` (eq. 1) over the run and the constraints, N.
    #[serde(deserialize_with = "nullable")]
    pub max_abs_lambda: f64,
    /// The static normal load carried by each constraint's wheels, N, where the robot knows
    /// them.
    pub wheel_loads: Option<Vec<f64>>,
    /// `min_{t, j} (1 − |λ_j| / (μ N_j))`: negative where a wheel would need more lateral
    /// force than friction gives (the no-slip assumption fails); `null` without wheel loads.
    #[serde(deserialize_with = "nullable")]
    pub min_slip_margin: f64,
    /// The friction coefficient μ of the check.
    pub mu: f64,
}

fn nullable<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn nullable_vec<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

/// The root mean square of `values`; NaN for none.
pub(crate) fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values {
        sum += v * v;
        n += 1;
    }
    if n == 0 {
        f64::NAN
    } else {
        (sum / n as f64).sqrt()
    }
}

/// What [`Summary::of`] reads.
#[derive(Debug)]
pub(crate) struct SummaryInput<'a> {
    pub(crate) robot: &'a str,
    pub(crate) outputs: &'a [String],
    pub(crate) layout: &'a Layout,
    /// The rows, flattened.
    pub(crate) data: &'a [f64],
    pub(crate) t_end: f64,
    pub(crate) saturated: usize,
    pub(crate) theta_hat_final: &'a [f64],
    pub(crate) diverged: bool,
    pub(crate) wheel_loads: Option<&'a [f64]>,
    pub(crate) mu: f64,
}

impl Summary {
    /// The metrics of a run's rows.
    pub(crate) fn of(i: &SummaryInput<'_>) -> Self {
        let l = i.layout;
        let width = l.width();
        let rows: Vec<&[f64]> = i.data.chunks_exact(width).collect();
        let [_, _, e0, _, _, _, lam0] = l.starts();
        let ny = l.outputs;
        let steady = || rows.iter().filter(|r| r[0] >= STEADY_FROM - 1e-9);
        let rms_e = (0..ny).map(|j| rms(steady().map(|r| r[e0 + j]))).collect();
        let max_e = (0..ny)
            .map(|j| steady().map(|r| r[e0 + j].abs()).fold(f64::NAN, f64::max))
            .collect();
        let rms_e_last40 = rms(rows
            .iter()
            .filter(|r| r[0] >= i.t_end - LAST_WINDOW - 1e-9)
            .map(|r| r[e0..e0 + ny].iter().map(|e| e * e).sum::<f64>().sqrt()));
        let lambda = |r: &&[f64]| r[lam0..lam0 + l.lambda].to_vec();
        let max_abs_lambda = if rows.is_empty() {
            f64::NAN
        } else {
            rows.iter()
                .flat_map(&lambda)
                .map(f64::abs)
                .fold(0.0, f64::max)
        };
        let min_slip_margin = match i.wheel_loads {
            Some(loads) => rows
                .iter()
                .map(|r| {
                    lambda(r)
                        .iter()
                        .zip(loads)
                        .map(|(lam, n)| 1.0 - lam.abs() / (i.mu * n))
                        .fold(f64::NAN, f64::min)
                })
                .fold(f64::NAN, f64::min),
            None => f64::NAN,
        };
        let theta = i.theta_hat_final.to_vec();
        Self {
            robot: i.robot.to_owned(),
            outputs: i.outputs.to_vec(),
            rms_e,
            max_e,
            rms_e_last40,
            saturation_fraction: if rows.is_empty() {
                f64::NAN
            } else {
                i.saturated as f64 / rows.len() as f64
            },
            diverged: i.diverged,
            theta_hat_norm_final: theta.iter().map(|v| v * v).sum::<f64>().sqrt(),
            theta_hat_final: theta,
            max_abs_lambda,
            wheel_loads: i.wheel_loads.map(<[f64]>::to_vec),
            min_slip_margin,
            mu: i.mu,
        }
    }

    /// What a reader of this summary must be told: the metrics whose window held no sample
    /// (`null` in `summary.json`, NaN in a sweep's CSV) and why. `last_t` is the time of the
    /// run's last row (`None`: no row), `t_end` the scenario's end time.
    pub fn warnings(&self, last_t: Option<f64>, t_end: f64) -> Vec<String> {
        let mut w = Vec::new();
        let Some(last) = last_t else {
            w.push("the run has no rows: every metric is null".to_string());
            return w;
        };
        let empty = |v: &[f64]| !v.is_empty() && v.iter().all(|x| x.is_nan());
        if empty(&self.rms_e) && empty(&self.max_e) {
            let why = if t_end < STEADY_FROM {
                format!(
                    "t_end = {t_end} s is shorter than the error window, which starts at \
                     t = {STEADY_FROM} s"
                )
            } else {
                format!(
                    "the run stopped at t = {last:.2} s, before the error window starts \
                     (t = {STEADY_FROM} s)"
                )
            };
            w.push(format!(
                "{why}: rms_e and max_e (rms_e_<output>, max_e_<output>) have no samples and \
                 are null"
            ));
        }
        if self.rms_e_last40.is_nan() {
            w.push(format!(
                "the run stopped at t = {last:.2} s, before the last {LAST_WINDOW} s \
                 (t >= {:.2} s): rms_e_last40 has no samples and is null",
                t_end - LAST_WINDOW
            ));
        }
        w
    }

    /// The names of [`Self::metrics`] for a robot with these outputs and `p` parameters.
    pub fn metric_names(outputs: &[String], p: usize) -> Vec<String> {
        let s = Summary {
            robot: String::new(),
            outputs: outputs.to_vec(),
            rms_e: vec![0.0; outputs.len()],
            max_e: vec![0.0; outputs.len()],
            rms_e_last40: 0.0,
            saturation_fraction: 0.0,
            diverged: false,
            theta_hat_final: vec![0.0; p],
            theta_hat_norm_final: 0.0,
            max_abs_lambda: 0.0,
            wheel_loads: None,
            min_slip_margin: 0.0,
            mu: 0.0,
        };
        s.metrics().into_iter().map(|(n, _)| n).collect()
    }

    /// The metrics as (name, value), for sweeps: `rms_e_<output>`, `max_e_<output>`,
    /// `rms_e_last40`, `theta_hat_final<i>`, `theta_hat_norm_final`, `saturation_fraction`,
    /// `diverged` (0 or 1), `max_abs_lambda`, `min_slip_margin`.
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let mut m = Vec::new();
        for (o, v) in self.outputs.iter().zip(&self.rms_e) {
            m.push((format!("rms_e_{o}"), *v));
        }
        for (o, v) in self.outputs.iter().zip(&self.max_e) {
            m.push((format!("max_e_{o}"), *v));
        }
        m.push(("rms_e_last40".into(), self.rms_e_last40));
        for (i, v) in self.theta_hat_final.iter().enumerate() {
            m.push((format!("theta_hat_final{}", i + 1), *v));
        }
        m.push(("theta_hat_norm_final".into(), self.theta_hat_norm_final));
        m.push(("saturation_fraction".into(), self.saturation_fraction));
        m.push(("diverged".into(), if self.diverged { 1.0 } else { 0.0 }));
        m.push(("max_abs_lambda".into(), self.max_abs_lambda));
        m.push(("min_slip_margin".into(), self.min_slip_margin));
        m
    }
}
