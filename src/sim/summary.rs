//! The per-run summary written as `summary.json`.

use serde::Serialize;

use crate::sim::Trajectory;

/// Start of the steady-state window of the error metrics, s.
pub const STEADY_FROM: f64 = 20.0;
/// Length of the final window of `rms_e_last40`, s.
pub const LAST_WINDOW: f64 = 40.0;

/// Metrics of one run (`summary.json`). Error metrics use the true output error; windows that
/// hold no sample (a run shorter than 20 s, or one that diverged early) give `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// RMS of `e₁` over `t ≥ 20 s`, m.
    pub rms_e1: f64,
    /// RMS of `e₂` over `t ≥ 20 s`, m.
    pub rms_e2: f64,
    /// Max `|e₁|` over `t ≥ 20 s`, m.
    pub max_e1: f64,
    /// Max `|e₂|` over `t ≥ 20 s`, m.
    pub max_e2: f64,
    /// RMS of `‖e‖` over the last 40 s, m.
    pub rms_e_last40: f64,
    /// `θ̂` at the end of the run.
    pub theta_hat_final: [f64; 6],
    /// `‖θ̂‖` at the end of the run.
    pub theta_hat_norm_final: f64,
    /// Fraction of controller steps whose command saturated.
    pub saturation_fraction: f64,
    /// The run stopped early: a non-finite or exploding state, or a controller error.
    pub diverged: bool,
    /// Largest `|λ|` (eq. 1, the lateral force at the axle) over the run, N.
    pub max_abs_lambda: f64,
    /// Smallest no-slip margin `1 − |λ| / (μ N)` over the run: negative where the wheels
    /// would need more lateral force than friction gives (the no-slip assumption fails).
    pub min_slip_margin: f64,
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

fn max_abs(values: impl Iterator<Item = f64>) -> f64 {
    values.map(f64::abs).fold(f64::NAN, f64::max)
}

impl Summary {
    /// The metrics of a trajectory of a run that ended at `t_end` (planned) with final `θ̂`.
    pub fn of(traj: &Trajectory, t_end: f64, theta_hat_final: [f64; 6], diverged: bool) -> Self {
        let steady = || {
            traj.t
                .iter()
                .zip(&traj.e)
                .filter(|(t, _)| **t >= STEADY_FROM - 1e-9)
                .map(|(_, e)| *e)
        };
        let last = traj
            .t
            .iter()
            .zip(&traj.e)
            .filter(|(t, _)| **t >= t_end - LAST_WINDOW - 1e-9)
            .map(|(_, e)| (e[0] * e[0] + e[1] * e[1]).sqrt());
        let sat = traj.saturated.iter().filter(|s| **s).count();
        Self {
            rms_e1: rms(steady().map(|e| e[0])),
            rms_e2: rms(steady().map(|e| e[1])),
            max_e1: max_abs(steady().map(|e| e[0])),
            max_e2: max_abs(steady().map(|e| e[1])),
            rms_e_last40: rms(last),
            theta_hat_final,
            theta_hat_norm_final: theta_hat_final.iter().map(|v| v * v).sum::<f64>().sqrt(),
            saturation_fraction: if traj.is_empty() {
                f64::NAN
            } else {
                sat as f64 / traj.len() as f64
            },
            diverged,
            max_abs_lambda: if traj.lambda.is_empty() {
                f64::NAN
            } else {
                traj.lambda.iter().map(|l| l[0].abs()).fold(0.0, f64::max)
            },
            min_slip_margin: traj.slip_margin.iter().copied().fold(f64::NAN, f64::min),
        }
    }
}
