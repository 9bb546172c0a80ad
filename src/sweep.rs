//! Monte Carlo over noise seeds (`pfaff sweep`): per-seed metrics, aggregates that merge
//! exactly across shards, and the `seeds_<a>_<b>.csv` / `aggregate_<a>_<b>.json` files.
//!
//! A sweep over seeds `a..=b` can be run in shards (a batch array, a Dask cluster) and merged:
//! every [`Aggregate`] carries `count`, `sum`, `sum_sq`, `m2` (the sum of squared deviations
//! from the mean), `min` and `max`, from which [`merge_aggregates`] rebuilds the mean and the
//! sample standard deviation of the union (Chan et al.'s pairwise update for `m2`), equal to a
//! single sweep's up to rounding.

use std::path::{Path, PathBuf};

use indicatif::ParallelProgressIterator;
use rayon::prelude::*;
use serde::{Deserialize, Deserializer, Serialize};

use crate::Error;
use crate::registry::RobotInstance;
use crate::runner::{Summary, write_file_atomically};
use crate::scenario::{ControllerKind, Scenario};

/// Statistics of one metric over the seeds (NaN values, e.g. empty windows of a diverged run,
/// are left out and counted). Non-finite statistics (the mean, min and max of an empty set)
/// are written to JSON as `null` and read back as NaN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Aggregate {
    /// The metric.
    pub metric: String,
    /// Mean, `sum / count`.
    #[serde(deserialize_with = "nullable")]
    pub mean: f64,
    /// Sample standard deviation, `sqrt(m2 / (count − 1))` (0 for one seed).
    #[serde(deserialize_with = "nullable")]
    pub std: f64,
    /// Minimum.
    #[serde(deserialize_with = "nullable")]
    pub min: f64,
    /// Maximum.
    #[serde(deserialize_with = "nullable")]
    pub max: f64,
    /// Seeds with a finite value.
    pub count: usize,
    /// `Σ v` over those seeds.
    #[serde(default, deserialize_with = "nullable")]
    pub sum: f64,
    /// `Σ v²`.
    #[serde(default, deserialize_with = "nullable")]
    pub sum_sq: f64,
    /// `Σ (v − mean)²` (what the merge uses: it does not cancel like `sum_sq − sum²/n`).
    #[serde(default, deserialize_with = "nullable")]
    pub m2: f64,
}

fn nullable<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl Aggregate {
    /// The statistics of `values` (non-finite ones left out).
    pub fn of(metric: &str, values: impl Iterator<Item = f64>) -> Self {
        let vals: Vec<f64> = values.filter(|v| v.is_finite()).collect();
        let n = vals.len();
        let sum = vals.iter().sum::<f64>();
        let mean = sum / n as f64;
        let m2 = if n > 0 {
            vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>()
        } else {
            0.0
        };
        Self::from_sums(
            metric,
            n,
            sum,
            vals.iter().map(|v| v * v).sum(),
            m2,
            vals.iter().copied().fold(f64::INFINITY, f64::min),
            vals.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }

    fn from_sums(
        metric: &str,
        count: usize,
        sum: f64,
        sum_sq: f64,
        m2: f64,
        min: f64,
        max: f64,
    ) -> Self {
        let std = if count > 1 {
            (m2 / (count - 1) as f64).sqrt()
        } else {
            0.0
        };
        Self {
            metric: metric.to_string(),
            mean: sum / count as f64,
            std,
            min,
            max,
            count,
            sum,
            sum_sq,
            m2,
        }
    }

    /// The statistics of the union of two disjoint sets of seeds.
    pub fn merge(&self, other: &Self) -> Result<Self, Error> {
        if self.metric != other.metric {
            return Err(Error::InvalidArgument {
                what: "aggregates".into(),
                reason: format!("cannot merge {} with {}", self.metric, other.metric),
            });
        }
        if other.count == 0 {
            return Ok(self.clone());
        }
        if self.count == 0 {
            return Ok(other.clone());
        }
        let (na, nb) = (self.count as f64, other.count as f64);
        let n = self.count + other.count;
        let delta = other.sum / nb - self.sum / na;
        let m2 = self.m2 + other.m2 + delta * delta * na * nb / n as f64;
        Ok(Self::from_sums(
            &self.metric,
            n,
            self.sum + other.sum,
            self.sum_sq + other.sum_sq,
            m2,
            self.min.min(other.min),
            self.max.max(other.max),
        ))
    }
}

fn aggregate_table(names: &[String], table: &[Vec<f64>]) -> Vec<Aggregate> {
    if table.is_empty() {
        return Vec::new();
    }
    names
        .iter()
        .enumerate()
        .map(|(i, name)| Aggregate::of(name, table.iter().map(|r| r[i])))
        .collect()
}

/// Merges the aggregates of disjoint seed sets, metric by metric.
pub fn merge_aggregates(parts: &[Vec<Aggregate>]) -> Result<Vec<Aggregate>, Error> {
    let mut it = parts.iter();
    let Some(first) = it.next() else {
        return Ok(Vec::new());
    };
    let mut acc = first.clone();
    for p in it {
        if p.len() != acc.len() {
            return Err(Error::InvalidArgument {
                what: "aggregates".into(),
                reason: format!("{} metrics vs {}", p.len(), acc.len()),
            });
        }
        acc = acc
            .iter()
            .zip(p)
            .map(|(a, b)| a.merge(b))
            .collect::<Result<_, _>>()?;
    }
    Ok(acc)
}

/// The outcome of a sweep over a contiguous seed range.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The seeds, ascending and contiguous.
    pub seeds: Vec<u64>,
    /// The metric names ([`metric_names`](crate::runner::Summary::metric_names)).
    pub names: Vec<String>,
    /// Per seed, the metrics in `names` order.
    pub values: Vec<Vec<f64>>,
    /// Per metric, the statistics over the seeds.
    pub aggregate: Vec<Aggregate>,
}

fn bad(what: &str, reason: impl Into<String>) -> Error {
    Error::InvalidArgument {
        what: what.into(),
        reason: reason.into(),
    }
}

impl SweepResult {
    /// The first and last seed.
    pub fn range(&self) -> Option<(u64, u64)> {
        Some((*self.seeds.first()?, *self.seeds.last()?))
    }

    /// Merges sweeps over adjacent seed ranges (in any order) into one: rows by seed, the
    /// aggregates by [`merge_aggregates`]. The ranges must tile one contiguous range.
    pub fn merge(mut parts: Vec<SweepResult>) -> Result<SweepResult, Error> {
        parts.retain(|p| !p.seeds.is_empty());
        parts.sort_by_key(|p| p.seeds[0]);
        let Some(first) = parts.first() else {
            return Err(bad("sweeps", "nothing to merge"));
        };
        let names = first.names.clone();
        let mut out = SweepResult {
            seeds: Vec::new(),
            names: names.clone(),
            values: Vec::new(),
            aggregate: Vec::new(),
        };
        for p in &parts {
            if p.names != names {
                return Err(bad("sweeps", "the parts have different metrics"));
            }
            if p.values.len() != p.seeds.len() || p.values.iter().any(|r| r.len() != names.len()) {
                return Err(bad("sweeps", "a part has rows of the wrong length"));
            }
            if let (Some(last), Some(next)) = (out.seeds.last(), p.seeds.first())
                && *next != last + 1
            {
                return Err(bad(
                    "sweeps",
                    format!("seed ranges do not tile: {last} is followed by {next}"),
                ));
            }
            out.seeds.extend(&p.seeds);
            out.values.extend(p.values.iter().cloned());
        }
        let aggs: Vec<Vec<Aggregate>> = parts.iter().map(|p| p.aggregate.clone()).collect();
        out.aggregate = merge_aggregates(&aggs)?;
        Ok(out)
    }

    /// Writes `dir/seeds_<a>_<b>.csv` (a `seed` column, then the metrics) and
    /// `dir/aggregate_<a>_<b>.json`, returning the two paths.
    pub fn write(&self, dir: &Path) -> Result<(PathBuf, PathBuf), Error> {
        let (a, b) = self.range().ok_or_else(|| bad("sweep", "no seeds"))?;
        let io = |p: &Path, e: &dyn std::fmt::Display| Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, &e))?;
        let csv_path = dir.join(format!("seeds_{a}_{b}.csv"));
        write_file_atomically(&csv_path, |w| {
            let mut c = csv::Writer::from_writer(w);
            let mut header = vec!["seed".to_string()];
            header.extend(self.names.iter().cloned());
            c.write_record(&header)?;
            for (seed, row) in self.seeds.iter().zip(&self.values) {
                let mut rec = vec![seed.to_string()];
                rec.extend(row.iter().map(f64::to_string));
                c.write_record(&rec)?;
            }
            c.flush()
        })?;
        let agg_path = dir.join(format!("aggregate_{a}_{b}.json"));
        let text = serde_json::to_string_pretty(&self.aggregate).map_err(|e| io(&agg_path, &e))?;
        write_file_atomically(&agg_path, |w| std::io::Write::write_all(w, text.as_bytes()))?;
        Ok((csv_path, agg_path))
    }

    /// Reads a shard written by [`SweepResult::write`]: `seeds_<a>_<b>.csv` and the
    /// `aggregate_<a>_<b>.json` beside it.
    pub fn read(csv_path: &Path) -> Result<SweepResult, Error> {
        let io = |p: &Path, e: &dyn std::fmt::Display| Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        };
        let file = csv_path
            .file_name()
            .and_then(|f| f.to_str())
            .unwrap_or_default();
        let Some(range) = file
            .strip_prefix("seeds_")
            .and_then(|f| f.strip_suffix(".csv"))
        else {
            return Err(bad(
                "sweep file",
                format!("{} is not named seeds_<a>_<b>.csv", csv_path.display()),
            ));
        };
        let agg_path = csv_path.with_file_name(format!("aggregate_{range}.json"));
        let mut r = csv::Reader::from_path(csv_path).map_err(|e| io(csv_path, &e))?;
        let header: Vec<String> = r
            .headers()
            .map_err(|e| io(csv_path, &e))?
            .iter()
            .map(str::to_string)
            .collect();
        if header.first().map(String::as_str) != Some("seed") {
            return Err(bad("sweep file", "the first column is not `seed`"));
        }
        let names = header[1..].to_vec();
        let (mut seeds, mut values) = (Vec::new(), Vec::new());
        for rec in r.records() {
            let rec = rec.map_err(|e| io(csv_path, &e))?;
            let parse_err = |f: &str| io(csv_path, &format!("{f:?} is not a number"));
            seeds.push(rec[0].parse::<u64>().map_err(|_| parse_err(&rec[0]))?);
            values.push(
                rec.iter()
                    .skip(1)
                    .map(|f| f.parse::<f64>().map_err(|_| parse_err(f)))
                    .collect::<Result<Vec<f64>, _>>()?,
            );
        }
        let text = std::fs::read_to_string(&agg_path).map_err(|e| io(&agg_path, &e))?;
        let aggregate: Vec<Aggregate> =
            serde_json::from_str(&text).map_err(|e| io(&agg_path, &e))?;
        if aggregate.iter().any(|a| a.count > 0 && a.m2.is_nan()) || aggregate.len() != names.len()
        {
            return Err(bad(
                "sweep file",
                format!("{} does not match its CSV", agg_path.display()),
            ));
        }
        Ok(SweepResult {
            seeds,
            names,
            values,
            aggregate,
        })
    }
}

/// Runs `seed_count` seeds from `seed_start` of scenario `base` (noise on) on `robot` with
/// controller `kind`, in parallel (rayon); `progress` draws a progress bar on stderr. The
/// metrics are the run summary's ([`crate::runner::Summary::metrics`]).
pub fn sweep(
    robot: &dyn RobotInstance,
    base: &Scenario,
    kind: ControllerKind,
    seed_start: u64,
    seed_count: u64,
    progress: bool,
) -> Result<SweepResult, Error> {
    if !base.noise.enabled {
        return Err(bad("noise", "a sweep over noise seeds needs noise on"));
    }
    let info = robot.info();
    let names = Summary::metric_names(&info.output_names, info.p);
    sweep_with(names, seed_start, seed_count, progress, |seed| {
        let mut s = base.clone();
        s.noise.seed = seed;
        Ok(robot
            .simulate(&s, kind)?
            .summary
            .metrics()
            .into_iter()
            .map(|(_, v)| v)
            .collect())
    })
}

/// A sweep of any run: `run(seed)` gives the metrics named by `names` for one seed; seeds
/// `seed_start..seed_start + seed_count` run in parallel (rayon).
pub fn sweep_with<F>(
    names: Vec<String>,
    seed_start: u64,
    seed_count: u64,
    progress: bool,
    run: F,
) -> Result<SweepResult, Error>
where
    F: Fn(u64) -> Result<Vec<f64>, Error> + Sync,
{
    if seed_count == 0 {
        return Err(bad("seed count", "must be >= 1"));
    }
    let end = seed_start
        .checked_add(seed_count)
        .ok_or_else(|| bad("seed range", "the seed range overflows u64"))?;
    let one = |seed: u64| -> Result<(u64, Vec<f64>), Error> {
        let row = run(seed)?;
        if row.len() != names.len() {
            return Err(bad(
                "sweep",
                format!("{} metrics for {} names", row.len(), names.len()),
            ));
        }
        Ok((seed, row))
    };
    let rows: Vec<(u64, Vec<f64>)> = if progress {
        (seed_start..end)
            .into_par_iter()
            .progress_count(seed_count)
            .map(one)
            .collect::<Result<_, _>>()?
    } else {
        (seed_start..end)
            .into_par_iter()
            .map(one)
            .collect::<Result<_, _>>()?
    };
    let values: Vec<Vec<f64>> = rows.iter().map(|(_, r)| r.clone()).collect();
    Ok(SweepResult {
        seeds: rows.iter().map(|(s, _)| *s).collect(),
        aggregate: aggregate_table(&names, &values),
        names,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(seeds: std::ops::Range<u64>, f: impl Fn(u64) -> Vec<f64>) -> SweepResult {
        let names = vec!["a".to_string(), "b".to_string()];
        let values: Vec<Vec<f64>> = seeds.clone().map(&f).collect();
        SweepResult {
            seeds: seeds.collect(),
            aggregate: aggregate_table(&names, &values),
            names,
            values,
        }
    }

    #[test]
    fn merged_shards_equal_one_sweep() {
        let f = |s: u64| {
            let x = s as f64;
            vec![1e3 + (x * 0.7).sin(), if s == 4 { f64::NAN } else { x * x }]
        };
        let whole = part(0..11, f);
        let merged = SweepResult::merge(vec![
            part(6..9, f),
            part(0..3, f),
            part(3..6, f),
            part(9..11, f),
        ])
        .unwrap();
        assert_eq!(merged.seeds, whole.seeds);
        assert_eq!(
            format!("{:?}", merged.values),
            format!("{:?}", whole.values)
        );
        for (m, w) in merged.aggregate.iter().zip(&whole.aggregate) {
            assert_eq!((m.count, m.min, m.max), (w.count, w.min, w.max));
            for (x, y) in [
                (m.mean, w.mean),
                (m.std, w.std),
                (m.sum, w.sum),
                (m.m2, w.m2),
            ] {
                assert!((x - y).abs() <= 1e-12 * y.abs(), "{} {x} {y}", m.metric);
            }
        }
        assert_eq!(whole.aggregate[1].count, 10);
        let gap = SweepResult::merge(vec![part(0..3, f), part(4..6, f)]).unwrap_err();
        assert!(gap.to_string().contains("do not tile"), "{gap}");
    }

    #[test]
    fn written_shards_read_back() {
        let dir = std::env::temp_dir().join(format!("pfaff-sweep-rw-{}", std::process::id()));
        let p = part(5..9, |s| vec![s as f64 / 3.0, f64::NAN]);
        let (csv, _) = p.write(&dir).unwrap();
        assert!(csv.ends_with("seeds_5_8.csv"));
        let back = SweepResult::read(&csv).unwrap();
        assert_eq!(back.seeds, p.seeds);
        assert_eq!(back.values[1][0], p.values[1][0]);
        assert!(back.values[1][1].is_nan());
        assert_eq!(back.aggregate[0], p.aggregate[0]);
        assert_eq!(back.aggregate[1].count, 0);
        assert!(back.aggregate[1].mean.is_nan() && back.aggregate[1].min.is_nan());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
