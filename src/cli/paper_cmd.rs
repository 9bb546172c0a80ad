//! `pfaff paper`: the paper's experiment — both set-ups × both controllers, Fig. 2 and Fig. 3.

use std::path::{Path, PathBuf};

use clap::Args;
use rayon::prelude::*;

use crate::Error;
use crate::progress::DelayedProgress;
use crate::scenario::{ErrorKind, Scenario};
use crate::sim::{ControllerKind, RunResult, simulate, write_run};

/// Arguments of `pfaff paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output folder.
    #[arg(long, default_value = "out/paper")]
    pub out: PathBuf,
    /// Paper-literal adaptation: `ε = ė + α e` (eq. 22) and no projection (spec S-7 safeguards off).
    #[arg(long)]
    pub paper_literal: bool,
}

/// One finished run of the experiment.
#[derive(Debug)]
pub struct PaperRun {
    /// The scenario.
    pub scenario: Scenario,
    /// The controller.
    pub controller: ControllerKind,
    /// The result.
    pub result: RunResult,
}

/// The four runs (both set-ups × both controllers), in parallel.
pub fn run_experiment(paper_literal: bool) -> Result<Vec<PaperRun>, Error> {
    let mut jobs = Vec::new();
    for mut s in [Scenario::paper_text(), Scenario::paper_figure()] {
        if paper_literal {
            s.controller.error = ErrorKind::Paper;
            s.controller.projection = false;
        }
        for c in [ControllerKind::Afl, ControllerKind::RobustAfl] {
            jobs.push((s.clone(), c));
        }
    }
    let progress = DelayedProgress::new(jobs.len() as u64, "paper runs");
    let runs: Result<Vec<PaperRun>, Error> = jobs
        .into_par_iter()
        .map(|(scenario, controller)| {
            let result = simulate(&scenario, controller);
            progress.bar().inc(1);
            Ok(PaperRun {
                scenario,
                controller,
                result: result?,
            })
        })
        .collect();
    progress.finish();
    runs
}

/// Writes every run's folder and the figures into `out`.
pub fn write_experiment(out: &Path, runs: &[PaperRun]) -> Result<(), Error> {
    for r in runs {
        write_run(
            &out.join(&r.scenario.name).join(r.controller.name()),
            &r.result,
        )?;
    }
    let theta = runs
        .first()
        .map(|r| crate::sim::scenario_params(&r.scenario))
        .transpose()?
        .map(|p| p.theta());
    for name in ["paper-text", "paper-figure"] {
        let group: Vec<&PaperRun> = runs.iter().filter(|r| r.scenario.name == name).collect();
        let Some(first) = group.first() else { continue };
        let labelled: Vec<(&str, &crate::sim::Trajectory)> = group
            .iter()
            .map(|r| (r.controller.name(), &r.result.trajectory))
            .collect();
        // The reference from the longest run (a run that stopped early holds only part of it).
        let longest = group
            .iter()
            .max_by_key(|r| r.result.trajectory.len())
            .unwrap_or(first);
        let reference: Vec<[f64; 2]> = longest.result.trajectory.yr.clone();
        let title = format!(
            "{name}: (xg, yg, R) = ({}, {}, {})",
            first.scenario.reference.xg, first.scenario.reference.yg, first.scenario.reference.r
        );
        crate::plot::plot_paths(
            &out.join(format!("fig2_{name}")),
            &format!("Fig. 2 — {title}"),
            &reference,
            &labelled,
        )?;
        crate::plot::plot_errors(
            &out.join(format!("fig3_{name}")),
            &format!("Fig. 3 — {title}"),
            &labelled,
        )?;
        if let Some(th) = &theta {
            let th: [f64; 6] = (*th).into();
            crate::plot::plot_theta_hat(
                &out.join(format!("theta_hat_{name}")),
                &format!("theta_hat(t) / theta — {title}"),
                &labelled,
                &th,
            )?;
        }
    }
    Ok(())
}

/// The comparison table, one row per run.
pub fn comparison_table(runs: &[PaperRun]) -> String {
    let mut s = String::from(
        "scenario      controller   rms_e1 [m]  rms_e2 [m]  max_e1 [m]  max_e2 [m]  rms_e_last40 [m]  |theta_hat|  saturated  diverged\n",
    );
    for r in runs {
        let m = &r.result.summary;
        s.push_str(&format!(
            "{:<13} {:<12} {:>10.4}  {:>10.4}  {:>10.4}  {:>10.4}  {:>16.4}  {:>11.4}  {:>8.1} %  {}\n",
            r.scenario.name,
            r.controller.name(),
            m.rms_e1,
            m.rms_e2,
            m.max_e1,
            m.max_e2,
            m.rms_e_last40,
            m.theta_hat_norm_final,
            100.0 * m.saturation_fraction,
            if m.diverged { "yes" } else { "no" }
        ));
    }
    s
}

/// Runs `pfaff paper`.
pub fn run(args: &PaperArgs) -> Result<(), Error> {
    let runs = run_experiment(args.paper_literal)?;
    write_experiment(&args.out, &runs)?;
    crate::out!("{}", comparison_table(&runs));
    for r in &runs {
        if let Some(f) = &r.result.failure {
            crate::outln!(
                "{} / {} stopped early: {f}",
                r.scenario.name,
                r.controller.name()
            );
        }
    }
    crate::outln!(
        "wrote {} (per-run folders, fig2_*, fig3_*, theta_hat_* as PNG and SVG)",
        args.out.display()
    );
    Ok(())
}
