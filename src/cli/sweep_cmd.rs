//! `pfaff sweep`: Monte Carlo over noise seeds, in parallel, with per-seed rows and aggregates
//! (see [`crate::sweep`]); `pfaff sweep-merge`: one sweep from shards.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::cli::robot::{RobotArg, resolve_robot};
use crate::cli::sim_cmd::ScenarioArgs;
pub use crate::sweep::{Aggregate, aggregate, metrics};
use crate::sweep::{SweepResult, sweep};

/// Arguments of `pfaff sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The robot: paper-wmr, car, trailers-N (N = 1..=10), mobile-manipulator [default: the
    /// scenario's `robot`, else paper-wmr].
    #[arg(long, value_parser = crate::cli::sim_cmd::parse_robot)]
    pub robot: Option<RobotArg>,
    /// Scenario and overrides (`--seed` is ignored: use --seed-start/--seed-count).
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// First noise seed (to shard a sweep over a batch scheduler).
    #[arg(long, default_value_t = 0)]
    pub seed_start: u64,
    /// Number of seeds.
    #[arg(long, default_value_t = 100)]
    pub seed_count: u64,
    /// Output folder (default `out/sweep/<scenario>/<controller>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn print_table(result: &SweepResult) -> Result<(), Error> {
    crate::outln!(
        "{:<22} {:>14} {:>12} {:>14} {:>14}",
        "metric",
        "mean",
        "std",
        "min",
        "max"
    );
    for a in &result.aggregate {
        crate::outln!(
            "{:<22} {:>14.6} {:>12.6} {:>14.6} {:>14.6}",
            a.metric,
            a.mean,
            a.std,
            a.min,
            a.max
        );
    }
    Ok(())
}

/// Runs `pfaff sweep`.
pub fn run(args: &SweepArgs) -> Result<(), Error> {
    if args.seed_count == 0 {
        return Err(Error::InvalidArgument {
            what: "--seed-count".into(),
            reason: "must be >= 1".into(),
        });
    }
    let no_noise = || Error::InvalidArgument {
        what: "--no-noise".into(),
        reason: "a sweep over noise seeds needs noise on".into(),
    };
    let robot = resolve_robot(args.robot, args.scenario.scenario.as_deref())?;
    let kind = args.scenario.controller;
    let started = std::time::Instant::now();
    let (name, result) = match robot {
        RobotArg::PaperWmr => {
            let base = args.scenario.scenario()?;
            if !base.noise.enabled {
                return Err(no_noise());
            }
            let r = sweep(&base, kind, args.seed_start, args.seed_count, true)?;
            (base.name, r)
        }
        RobotArg::Car | RobotArg::Trailers(_) => {
            let base = crate::cli::sim_cmd::vehicle_scenario(robot, &args.scenario)?;
            if !base.noise.enabled {
                return Err(no_noise());
            }
            let run = |seed: u64| {
                let mut s = base.clone();
                s.noise.seed = seed;
                let m = crate::vehicle::vehicle_metrics(
                    &crate::vehicle::simulate_named(&s, kind)?.summary,
                );
                Ok::<_, Error>(m)
            };
            let names = run(args.seed_start)?.into_iter().map(|(n, _)| n).collect();
            let r =
                crate::sweep::sweep_with(names, args.seed_start, args.seed_count, true, |seed| {
                    Ok(run(seed)?.into_iter().map(|(_, v)| v).collect())
                })?;
            (base.name, r)
        }
        RobotArg::MobileManipulator => {
            let base = crate::cli::mm_cmd::scenario_of(&args.scenario)?;
            if !base.noise.enabled {
                return Err(no_noise());
            }
            let run = |seed: u64| {
                let mut s = base.clone();
                s.noise.seed = seed;
                let m = crate::mm::mm_metrics(
                    &crate::mm::simulate_mobile_manipulator(&s, kind)?.summary,
                );
                Ok::<_, Error>(m)
            };
            let names = {
                let mut s = base.clone();
                s.t_end = s.dt;
                crate::mm::mm_metrics(&crate::mm::simulate_mobile_manipulator(&s, kind)?.summary)
                    .into_iter()
                    .map(|(n, _)| n)
                    .collect()
            };
            let r =
                crate::sweep::sweep_with(names, args.seed_start, args.seed_count, true, |seed| {
                    Ok(run(seed)?.into_iter().map(|(_, v)| v).collect())
                })?;
            (base.name, r)
        }
    };
    let wall = started.elapsed().as_secs_f64();
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/sweep").join(&name).join(kind.name()));
    let (csv_path, agg_path) = result.write(&dir)?;
    let (a, b) = result.range().unwrap_or_default();
    crate::outln!(
        "{} / {}: {} seeds [{a}, {b}] in {wall:.2} s",
        name,
        kind.name(),
        result.seeds.len(),
    );
    print_table(&result)?;
    crate::outln!("wrote {} and {}", csv_path.display(), agg_path.display());
    Ok(())
}

/// Arguments of `pfaff sweep-merge`.
#[derive(Debug, Args)]
pub struct SweepMergeArgs {
    /// Shards: `seeds_<a>_<b>.csv` files (each with its `aggregate_<a>_<b>.json` beside it), or
    /// folders holding them. Their seed ranges must tile one range.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder for `seeds_<first>_<last>.csv` and `aggregate_<first>_<last>.json`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `pfaff sweep-merge`.
pub fn run_merge(args: &SweepMergeArgs) -> Result<(), Error> {
    let mut files = Vec::new();
    for p in &args.shards {
        if p.is_dir() {
            let entries = std::fs::read_dir(p).map_err(|e| Error::Io {
                path: p.display().to_string(),
                message: e.to_string(),
            })?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|f| {
                    f.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("seeds_") && n.ends_with(".csv"))
                })
                .collect();
            found.sort();
            files.extend(found);
        } else {
            files.push(p.clone());
        }
    }
    let parts = files
        .iter()
        .map(|f| SweepResult::read(f))
        .collect::<Result<Vec<_>, _>>()?;
    let n = parts.len();
    let merged = SweepResult::merge(parts)?;
    let (csv_path, agg_path) = merged.write(&args.out)?;
    let (a, b) = merged.range().unwrap_or_default();
    crate::outln!("merged {n} shards: {} seeds [{a}, {b}]", merged.seeds.len());
    print_table(&merged)?;
    crate::outln!("wrote {} and {}", csv_path.display(), agg_path.display());
    Ok(())
}
