//! `pfaff sweep`: Monte Carlo over noise seeds, in parallel, with per-seed rows and aggregates.

use std::path::PathBuf;

use clap::Args;
use indicatif::ParallelProgressIterator;
use rayon::prelude::*;
use serde::Serialize;

use crate::Error;
use crate::cli::sim_cmd::ScenarioArgs;
use crate::sim::{Summary, simulate};

/// Arguments of `pfaff sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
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

/// Mean ± std [min, max] of one metric over the seeds (NaN values, e.g. empty windows of a
/// diverged run, are left out and counted).
#[derive(Debug, Clone, Serialize)]
pub struct Aggregate {
    /// The metric.
    pub metric: String,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Seeds with a finite value.
    pub count: usize,
}

/// The metrics of a summary as (name, value), in `summary.json` order.
pub fn metrics(s: &Summary) -> Vec<(String, f64)> {
    let mut m = vec![
        ("rms_e1".to_string(), s.rms_e1),
        ("rms_e2".into(), s.rms_e2),
        ("max_e1".into(), s.max_e1),
        ("max_e2".into(), s.max_e2),
        ("rms_e_last40".into(), s.rms_e_last40),
    ];
    m.extend(
        s.theta_hat_final
            .iter()
            .enumerate()
            .map(|(i, v)| (format!("theta_hat_final{}", i + 1), *v)),
    );
    m.push(("theta_hat_norm_final".into(), s.theta_hat_norm_final));
    m.push(("saturation_fraction".into(), s.saturation_fraction));
    m.push(("diverged".into(), if s.diverged { 1.0 } else { 0.0 }));
    m
}

/// Aggregates per-seed summaries metric by metric.
pub fn aggregate(rows: &[(u64, Summary)]) -> Vec<Aggregate> {
    let Some((_, first)) = rows.first() else {
        return Vec::new();
    };
    let names: Vec<String> = metrics(first).into_iter().map(|(n, _)| n).collect();
    names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let vals: Vec<f64> = rows
                .iter()
                .map(|(_, s)| metrics(s)[i].1)
                .filter(|v| v.is_finite())
                .collect();
            let n = vals.len();
            let mean = vals.iter().sum::<f64>() / n as f64;
            let var = if n > 1 {
                vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
            } else {
                0.0
            };
            Aggregate {
                metric: name.clone(),
                mean,
                std: var.sqrt(),
                min: vals.iter().copied().fold(f64::INFINITY, f64::min),
                max: vals.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                count: n,
            }
        })
        .collect()
}

/// Runs `pfaff sweep`.
pub fn run(args: &SweepArgs) -> Result<(), Error> {
    if args.seed_count == 0 {
        return Err(Error::InvalidArgument {
            what: "--seed-count".into(),
            reason: "must be >= 1".into(),
        });
    }
    let end = args
        .seed_start
        .checked_add(args.seed_count)
        .ok_or_else(|| Error::InvalidArgument {
            what: "--seed-start/--seed-count".into(),
            reason: "the seed range overflows u64".into(),
        })?;
    let base = args.scenario.scenario()?;
    if !base.noise.enabled {
        return Err(Error::InvalidArgument {
            what: "--no-noise".into(),
            reason: "a sweep over noise seeds needs noise on".into(),
        });
    }
    let kind = args.scenario.controller;
    let started = std::time::Instant::now();
    let rows: Result<Vec<(u64, Summary)>, Error> = (args.seed_start..end)
        .into_par_iter()
        .progress_count(args.seed_count)
        .map(|seed| {
            let mut s = base.clone();
            s.noise.seed = seed;
            Ok((seed, simulate(&s, kind)?.summary))
        })
        .collect();
    let rows = rows?;
    let wall = started.elapsed().as_secs_f64();
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/sweep")
            .join(&base.name)
            .join(kind.name())
    });
    std::fs::create_dir_all(&dir).map_err(|e| Error::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let csv_path = dir.join(format!("seeds_{}_{}.csv", args.seed_start, end - 1));
    let io = |p: &std::path::Path, e: &dyn std::fmt::Display| Error::Io {
        path: p.display().to_string(),
        message: e.to_string(),
    };
    let mut w = csv::Writer::from_path(&csv_path).map_err(|e| io(&csv_path, &e))?;
    let mut header = vec!["seed".to_string()];
    header.extend(metrics(&rows[0].1).into_iter().map(|(n, _)| n));
    w.write_record(&header).map_err(|e| io(&csv_path, &e))?;
    for (seed, s) in &rows {
        let mut rec = vec![seed.to_string()];
        rec.extend(metrics(s).into_iter().map(|(_, v)| v.to_string()));
        w.write_record(&rec).map_err(|e| io(&csv_path, &e))?;
    }
    w.flush().map_err(|e| io(&csv_path, &e))?;
    let agg = aggregate(&rows);
    let agg_path = dir.join(format!("aggregate_{}_{}.json", args.seed_start, end - 1));
    let text = serde_json::to_string_pretty(&agg).map_err(|e| io(&agg_path, &e))?;
    std::fs::write(&agg_path, text).map_err(|e| io(&agg_path, &e))?;
    crate::outln!(
        "{} / {}: {} seeds [{}, {}] in {:.2} s",
        base.name,
        kind.name(),
        rows.len(),
        args.seed_start,
        end - 1,
        wall
    );
    crate::outln!(
        "{:<22} {:>14} {:>12} {:>14} {:>14}",
        "metric",
        "mean",
        "std",
        "min",
        "max"
    );
    for a in &agg {
        crate::outln!(
            "{:<22} {:>14.6} {:>12.6} {:>14.6} {:>14.6}",
            a.metric,
            a.mean,
            a.std,
            a.min,
            a.max
        );
    }
    crate::outln!("wrote {} and {}", csv_path.display(), agg_path.display());
    Ok(())
}
