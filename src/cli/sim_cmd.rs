//! `pfaff simulate`: one closed-loop run of any registered robot.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::cli::args::{RobotArgs, ScenarioArgs};
use crate::progress::{Progress, ProgressMode};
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
    /// Output folder (default `out/simulate/<scenario>/<controller>`), written whole: it ends
    /// up holding this run's files only, or (after a failure or an interrupt) the previous
    /// run's as they were.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Report progress as lines on stderr when stderr is not a terminal (on a terminal a bar
    /// is shown anyway).
    #[arg(long)]
    pub progress: bool,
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

/// Prints the warnings of a run's summary ([`crate::runner::Summary::warnings`]) on stderr.
pub fn warn_summary(run: &Run, t_end: f64) {
    for w in run
        .summary
        .warnings(run.column_at(0).last().copied(), t_end)
    {
        eprintln!("pfaff: warning: {w}");
    }
}

/// The error of a command whose work an interrupt stopped: nothing was written to `dir`.
pub fn interrupted_error(what: &str, dir: &std::path::Path) -> Error {
    let kept = if dir.exists() {
        "it holds the previous run as it was"
    } else {
        "nothing was written there"
    };
    Error::Io {
        path: dir.display().to_string(),
        message: format!("{what} interrupted before it was written; {kept}"),
    }
}

/// Runs `pfaff simulate`.
pub fn run(args: &SimulateArgs, registry: &Registry) -> Result<(), Error> {
    let (robot, s) = args.scenario.load(registry, &args.robot)?;
    let kind = args.scenario.controller;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/simulate")
            .join(&s.name)
            .join(kind.name())
    });
    crate::progress::install_interrupt_handler();
    let mode = if args.progress {
        ProgressMode::Lines
    } else {
        ProgressMode::Terminal
    };
    let steps = (s.t_end / s.dt).round().max(0.0) as u64;
    let progress = std::rc::Rc::new(Progress::scaled(
        &format!("simulate {} / {}: t", s.name, kind.name()),
        steps,
        "s",
        s.dt,
        mode,
    ));
    let p = progress.clone();
    let dt = s.dt;
    let result = crate::progress::with_run_report(
        move |t| p.set((t / dt).round() as u64),
        || robot.simulate(&s, kind),
    );
    if let Ok(r) = &result
        && r.failure.is_none()
    {
        progress.set(steps);
    }
    if let Ok(p) = std::rc::Rc::try_unwrap(progress) {
        p.finish();
    }
    let result = result?;
    if crate::progress::interrupted() {
        return Err(interrupted_error("the run was", &dir));
    }
    write_run(&dir, &result)?;
    crate::outln!("{}", summary_line(&s.name, kind.name(), &result));
    warn_slip(result.summary.min_slip_margin, result.summary.mu);
    warn_summary(&result, s.t_end);
    if let Some(f) = &result.failure {
        crate::outln!("stopped early: {f}");
    }
    crate::outln!("wrote {}", dir.display());
    Ok(())
}
