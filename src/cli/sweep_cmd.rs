//! `pfaff sweep`: Monte Carlo over noise seeds, in parallel, with per-seed rows and aggregates
//! (see [`crate::sweep`]); `pfaff sweep-merge`: one sweep from shards.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::cli::args::{RobotArgs, ScenarioArgs};
use crate::cli::sim_cmd::interrupted_error;
use crate::progress::ProgressMode;
use crate::registry::Registry;
use crate::sweep::{MAX_SEED_COUNT, SweepResult, sweep};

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
    /// Number of seeds (at most 1000000; shard larger sweeps and merge them).
    #[arg(long, default_value_t = 100)]
    pub seed_count: u64,
    /// Output folder (default `out/sweep/<scenario>/<controller>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Report progress as lines on stderr when stderr is not a terminal (on a terminal a bar
    /// is shown anyway).
    #[arg(long)]
    pub progress: bool,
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
        if a.count == 0 {
            // No seed has a value (an empty window): say so rather than print NaN.
            crate::outln!(
                "{:<22} {:>14} {:>12} {:>14} {:>14}",
                a.metric,
                "n/a",
                "n/a",
                "n/a",
                "n/a"
            );
            continue;
        }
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
    if args.seed_count > MAX_SEED_COUNT {
        return Err(Error::InvalidArgument {
            what: "--seed-count".into(),
            reason: format!(
                "{} is more than {MAX_SEED_COUNT}, the most one sweep runs; run a larger sweep \
                 as shards (--seed-start, --seed-count) and join them with `pfaff sweep-merge`",
                args.seed_count
            ),
        });
    }
    let (robot, base) = args.scenario.load(registry, &args.robot)?;
    let kind = args.scenario.controller;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/sweep")
            .join(&base.name)
            .join(kind.name())
    });
    crate::progress::install_interrupt_handler();
    let mode = if args.progress {
        ProgressMode::Lines
    } else {
        ProgressMode::Terminal
    };
    let started = std::time::Instant::now();
    let result = sweep(&*robot, &base, kind, args.seed_start, args.seed_count, mode);
    if crate::progress::interrupted() {
        return Err(interrupted_error("the sweep was", &dir));
    }
    let mut result = result?;
    if let Some(s) = result.settings.take() {
        result.settings = Some(
            s.with_inputs(
                args.scenario.scenario.as_deref(),
                args.robot.urdf.as_deref(),
                args.robot.look_ahead,
            )?
            .with_table(&args.robot.table()?),
        );
    }
    let wall = started.elapsed().as_secs_f64();
    let (csv_path, agg_path) = result.write(&dir)?;
    let (a, b) = result.range().unwrap_or_default();
    crate::outln!(
        "{} / {}: {} seeds [{a}, {b}] in {wall:.2} s",
        base.name,
        kind.name(),
        result.seeds.len(),
    );
    print_table(&result)?;
    for w in result.warnings(Some(base.t_end)) {
        eprintln!("pfaff: warning: {w}");
    }
    crate::outln!(
        "wrote {}, {} and {}",
        csv_path.display(),
        agg_path.display(),
        SweepResult::manifest_path(&dir, a, b).display()
    );
    Ok(())
}

/// Arguments of `pfaff sweep-merge`.
#[derive(Debug, Args)]
pub struct SweepMergeArgs {
    /// Shards: `seeds_<a>_<b>.csv` files (each with its `aggregate_<a>_<b>.json` and
    /// `shard_<a>_<b>.json` beside it), or folders holding them. Their seed ranges must tile
    /// one range, and they must have been run with the same settings.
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
        .map(|f| Ok((f.display().to_string(), SweepResult::read(f)?)))
        .collect::<Result<Vec<_>, Error>>()?;
    let n = parts.len();
    let merged = SweepResult::merge_labelled(parts)?;
    let (csv_path, agg_path) = merged.write(&args.out)?;
    let (a, b) = merged.range().unwrap_or_default();
    crate::outln!("merged {n} shards: {} seeds [{a}, {b}]", merged.seeds.len());
    print_table(&merged)?;
    let t_end = merged
        .settings
        .as_ref()
        .and_then(|s| s.scenario_settings.get("t_end"))
        .and_then(serde_json::Value::as_f64);
    for w in merged.warnings(t_end) {
        eprintln!("pfaff: warning: {w}");
    }
    crate::outln!(
        "wrote {}, {} and {}",
        csv_path.display(),
        agg_path.display(),
        SweepResult::manifest_path(&args.out, a, b).display()
    );
    Ok(())
}
