//! `pfaff sweep`: Monte Carlo over noise seeds, in parallel, with per-seed rows and aggregates
//! (see [`crate::sweep`]); `pfaff sweep-merge`: one sweep from shards.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::cli::args::{RobotArgs, ScenarioArgs};
use crate::registry::Registry;
use crate::sweep::{SweepResult, sweep};

/// Arguments of `pfaff sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The robot and its options.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Scenario and overrides (the seeds are --seed-start and --seed-count; --seed is refused).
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
pub fn run(args: &SweepArgs, registry: &Registry) -> Result<(), Error> {
    if args.seed_count == 0 {
        return Err(Error::InvalidArgument {
            what: "--seed-count".into(),
            reason: "must be >= 1".into(),
        });
    }
    if args.scenario.seed.is_some() {
        return Err(Error::InvalidArgument {
            what: "--seed".into(),
            reason: "a sweep runs the seeds --seed-start .. --seed-start + --seed-count - 1".into(),
        });
    }
    if args.scenario.no_noise {
        return Err(Error::InvalidArgument {
            what: "--no-noise".into(),
            reason: "a sweep over noise seeds needs noise on".into(),
        });
    }
    let (robot, base) = args.scenario.load(registry, &args.robot)?;
    let kind = args.scenario.controller;
    let started = std::time::Instant::now();
    let result = sweep(&*robot, &base, kind, args.seed_start, args.seed_count, true)?;
    let wall = started.elapsed().as_secs_f64();
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/sweep")
            .join(&base.name)
            .join(kind.name())
    });
    let (csv_path, agg_path) = result.write(&dir)?;
    let (a, b) = result.range().unwrap_or_default();
    crate::outln!(
        "{} / {}: {} seeds [{a}, {b}] in {wall:.2} s",
        base.name,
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
