//! `pfaff simulate`: one closed-loop run of any registered robot.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::cli::args::{RobotArgs, ScenarioArgs};
use crate::registry::Registry;
use crate::runner::{Run, write_run};

/// Arguments of `pfaff simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The robot and its options.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Scenario and overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output folder (default `out/simulate/<scenario>/<controller>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Prints the no-slip warning on stderr when the margin went negative.
pub fn warn_slip(min_slip_margin: f64, mu: f64) {
    if min_slip_margin < 0.0 {
        eprintln!(
            "pfaff: warning: min_slip_margin = {min_slip_margin:.3} < 0: a wheel needs more \
             lateral force than friction gives (mu = {mu}); the no-slip constraint of eq. (2) \
             does not hold along this run"
        );
    }
}

/// One line on a run: the scenario, controller, error metrics, `λ` and saturation.
pub fn summary_line(scenario: &str, controller: &str, run: &Run) -> String {
    let m = &run.summary;
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "{scenario} / {controller}: rms_e = ({}), max_e = ({}) (t >= 20 s), |theta_hat| = {:.4}, max |lambda| = {:.3} N, min slip margin {:.3}, saturated {:.1} %{}",
        list(&m.rms_e),
        list(&m.max_e),
        m.theta_hat_norm_final,
        m.max_abs_lambda,
        m.min_slip_margin,
        100.0 * m.saturation_fraction,
        if m.diverged { "  DIVERGED" } else { "" }
    )
}

/// Runs `pfaff simulate`.
pub fn run(args: &SimulateArgs, registry: &Registry) -> Result<(), Error> {
    let (robot, s) = args.scenario.load(registry, &args.robot)?;
    let kind = args.scenario.controller;
    let result = robot.simulate(&s, kind)?;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/simulate")
            .join(&s.name)
            .join(kind.name())
    });
    write_run(&dir, &result)?;
    crate::outln!("{}", summary_line(&s.name, kind.name(), &result));
    warn_slip(result.summary.min_slip_margin, result.summary.mu);
    if let Some(f) = &result.failure {
        crate::outln!("stopped early: {f}");
    }
    crate::outln!("wrote {}", dir.display());
    Ok(())
}
