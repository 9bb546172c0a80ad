//! `pfaff paper`: the paper's experiment — both set-ups × both controllers, Fig. 2 and Fig. 3.

use std::path::{Path, PathBuf};

use clap::Args;
use rayon::prelude::*;

use crate::Error;
use crate::plot::Trace;
use crate::progress::DelayedProgress;
use crate::registry::{Registry, RobotTable};
use crate::runner::{Run, is_run_file, write_dir_atomically, write_run_files};
use crate::scenario::{ControllerKind, ErrorKind, Scenario};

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
    pub result: Run,
}

/// The four runs (both set-ups × both controllers) of the registry's `paper-wmr`, in parallel.
pub fn run_experiment(registry: &Registry, paper_literal: bool) -> Result<Vec<PaperRun>, Error> {
    let robot = registry.build("paper-wmr", &RobotTable::new())?;
    let mut jobs = Vec::new();
    for name in ["paper-text", "paper-figure"] {
        let mut s = robot.scenario(Some(name))?;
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
            let result = robot.simulate(&scenario, controller);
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

/// Whether `rel` (a path inside the experiment's folder) is something
/// [`write_experiment`] writes: the figures, the scenario folders, the controller folders in
/// them and the run files in those.
fn is_experiment_entry(rel: &Path, is_dir: bool) -> bool {
    let parts: Vec<&str> = rel.iter().filter_map(|c| c.to_str()).collect();
    let scenario = |s: &str| s == "paper-text" || s == "paper-figure";
    let controller = |c: &str| c == "afl" || c == "robust-afl";
    match parts.as_slice() {
        [f] if !is_dir => {
            (is_run_file(f) && f.starts_with('.'))
                || ["fig2_", "fig3_", "theta_hat_"].iter().any(|p| {
                    f.strip_prefix(p).is_some_and(|rest| {
                        rest.strip_suffix(".png")
                            .or_else(|| rest.strip_suffix(".svg"))
                            .is_some_and(scenario)
                    })
                })
        }
        [s] => is_dir && scenario(s),
        [s, c] => is_dir && scenario(s) && controller(c),
        [s, c, f] => !is_dir && scenario(s) && controller(c) && is_run_file(f),
        _ => false,
    }
}

/// Writes every run's folder and the figures into `out`, whole: into a fresh folder that
/// then replaces `out` ([`crate::runner::write_dir_atomically`]; a failure or an interrupt
/// leaves `out` as it was, and a folder holding anything else is refused); `theta` is the
/// robot's true `θ` (eq. 50), for the `θ̂/θ` figure.
pub fn write_experiment(out: &Path, runs: &[PaperRun], theta: &[f64; 6]) -> Result<(), Error> {
    write_dir_atomically(out, &is_experiment_entry, |stage| {
        write_experiment_files(stage, runs, theta)
    })
}

fn write_experiment_files(out: &Path, runs: &[PaperRun], theta: &[f64; 6]) -> Result<(), Error> {
    runs.par_iter().try_for_each(|r| {
        let dir = out.join(&r.scenario.name).join(r.controller.name());
        std::fs::create_dir_all(&dir).map_err(|e| Error::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        write_run_files(&dir, &r.result)
    })?;
    let traces: Vec<Trace> = runs.iter().map(|r| Trace::of(&r.result)).collect();
    for name in ["paper-text", "paper-figure"] {
        let group: Vec<(&PaperRun, &Trace)> = runs
            .iter()
            .zip(&traces)
            .filter(|(r, _)| r.scenario.name == name)
            .collect();
        let Some((first, _)) = group.first() else {
            continue;
        };
        let labelled: Vec<(&str, &Trace)> = group
            .iter()
            .map(|(r, t)| (r.controller.name(), *t))
            .collect();
        // The reference from the longest run (a run that stopped early holds only part of it).
        let longest = group
            .iter()
            .max_by_key(|(_, t)| t.len())
            .map(|(_, t)| *t)
            .unwrap_or(group[0].1);
        let reference: Vec<[f64; 2]> = longest.yr.clone();
        let r = &first.scenario.reference;
        let title = format!("{name}: (xg, yg, R) = ({}, {}, {})", r.xg, r.yg, r.r);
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
        crate::plot::plot_theta_hat(
            &out.join(format!("theta_hat_{name}")),
            &format!("theta_hat(t) / theta — {title}"),
            &labelled,
            theta,
        )?;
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
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        s.push_str(&format!(
            "{:<13} {:<12} {:>10.4}  {:>10.4}  {:>10.4}  {:>10.4}  {:>16.4}  {:>11.4}  {:>8.1} %  {}\n",
            r.scenario.name,
            r.controller.name(),
            at(&m.rms_e, 0),
            at(&m.rms_e, 1),
            at(&m.max_e, 0),
            at(&m.max_e, 1),
            m.rms_e_last40,
            m.theta_hat_norm_final,
            100.0 * m.saturation_fraction,
            if m.diverged { "yes" } else { "no" }
        ));
    }
    s
}

/// Runs `pfaff paper`.
pub fn run(args: &PaperArgs, registry: &Registry) -> Result<(), Error> {
    crate::progress::install_interrupt_handler();
    let runs = run_experiment(registry, args.paper_literal);
    if crate::progress::interrupted() {
        return Err(crate::cli::sim_cmd::interrupted_error(
            "the experiment was",
            &args.out,
        ));
    }
    let runs = runs?;
    let theta: [f64; 6] = crate::registry::PaperWmr::paper()?.params().theta().into();
    write_experiment(&args.out, &runs, &theta)?;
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
