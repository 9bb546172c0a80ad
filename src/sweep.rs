//! Monte Carlo over noise seeds (`pfaff sweep`): per-seed metrics, aggregates that merge
//! exactly across shards, and the `seeds_<a>_<b>.csv` / `aggregate_<a>_<b>.json` /
//! `shard_<a>_<b>.json` files.
//!
//! A sweep over seeds `a..=b` can be run in shards (a batch array, a Dask cluster) and merged:
//! every [`Aggregate`] carries `count`, `sum`, `sum_sq`, `m2` (the sum of squared deviations
//! from the mean), `min` and `max`, from which [`merge_aggregates`] rebuilds the mean and the
//! sample standard deviation of the union (Chan et al.'s pairwise update for `m2`), equal to a
//! single sweep's up to rounding.
//!
//! Merges are verified: each shard records what it was run with ([`SweepSettings`]: pfaff's
//! version, robot, controller, the scenario and its digest, the robot's options) in its
//! manifest [`ShardManifest`] (`shard_<a>_<b>.json`), and [`SweepResult::read`] and
//! [`SweepResult::merge_labelled`] refuse, with a [`ShardError`] naming the files, shards run
//! with different settings, overlapping or missing seeds, a CSV that disagrees with its
//! aggregate (or was changed after it was written), and a name that disagrees with the
//! content.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Deserializer, Serialize};

use crate::Error;
use crate::progress::{Progress, ProgressMode};
use crate::registry::RobotInstance;
use crate::runner::{STEADY_FROM, Summary};
use crate::scenario::{ControllerKind, Scenario};

/// The most seeds one sweep runs (its rows are held in memory, and at a second a run it is
/// eleven days of work on one core): larger sweeps are run as shards (`--seed-start`,
/// `--seed-count`) and joined with `pfaff sweep-merge`.
pub const MAX_SEED_COUNT: u64 = 1_000_000;

/// The largest shard CSV `sweep-merge` reads: 1 GiB (a full shard of [`MAX_SEED_COUNT`] seeds
/// with twenty metrics is about 0.4 GiB).
pub const MAX_SHARD_CSV_BYTES: u64 = 1 << 30;

/// The largest shard JSON (aggregate, manifest) `sweep-merge` reads: 16 MiB.
pub const MAX_SHARD_JSON_BYTES: u64 = 16 << 20;

/// The `format` of a [`ShardManifest`].
pub const SHARD_FORMAT: &str = "pfaff-sweep-shard-1";

/// A 64-bit FNV-1a digest of `bytes`, as `fnv1a64:<16 hex digits>` (consistency checks, not
/// security).
pub fn digest(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// What went wrong with sweep shards: each names the files (or, for sweeps in memory, the
/// parts) at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ShardError {
    /// A shard file is not named `seeds_<a>_<b>.csv` with `a <= b`.
    #[error("{file}: is not named seeds_<a>_<b>.csv (a <= b)")]
    BadName {
        /// The file.
        file: String,
    },
    /// A shard has no manifest `shard_<a>_<b>.json` beside it.
    #[error(
        "{file}: no {manifest} beside it (it records the settings and seeds of the shard; \
         written by every pfaff sweep, missing if the sweep was interrupted or is older): run \
         the shard again"
    )]
    NoManifest {
        /// The CSV.
        file: String,
        /// The missing manifest.
        manifest: String,
    },
    /// A file could not be read or parsed.
    #[error("{file}: {message}")]
    Malformed {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A shard's name, manifest and rows disagree on its seeds.
    #[error("{file}: its name says seeds {first}..={last}, but {found}")]
    NameMismatch {
        /// The file.
        file: String,
        /// First seed by the name.
        first: u64,
        /// Last seed by the name.
        last: u64,
        /// What the content says.
        found: String,
    },
    /// A shard's rows disagree with its aggregate.
    #[error(
        "{file}: metric `{metric}`: the rows give {stat} = {rows}, its aggregate says {aggregate}"
    )]
    AggregateMismatch {
        /// The shard (CSV and aggregate).
        file: String,
        /// The metric.
        metric: String,
        /// The statistic (`count`, `mean`, …).
        stat: String,
        /// Its value from the rows.
        rows: String,
        /// Its value in the aggregate.
        aggregate: String,
    },
    /// A file was changed after its manifest was written.
    #[error(
        "{file}: changed after it was written (digest {found}, its manifest {manifest} records {recorded})"
    )]
    Changed {
        /// The file.
        file: String,
        /// The manifest.
        manifest: String,
        /// The digest recorded.
        recorded: String,
        /// The digest of the file now.
        found: String,
    },
    /// Two shards were run with different settings.
    #[error("{a} and {b} were run with different settings: {field}: {left} vs {right}")]
    Settings {
        /// One shard.
        a: String,
        /// The other.
        b: String,
        /// The first setting that differs.
        field: String,
        /// Its value in `a`.
        left: String,
        /// Its value in `b`.
        right: String,
    },
    /// Two shards have different metric columns.
    #[error("{a} and {b} have different metrics: {left} vs {right}")]
    Metrics {
        /// One shard.
        a: String,
        /// The other.
        b: String,
        /// `a`'s metrics.
        left: String,
        /// `b`'s metrics.
        right: String,
    },
    /// Two shards hold the same seeds.
    #[error("{a} and {b} both hold seeds {first}..={last}")]
    Overlap {
        /// One shard.
        a: String,
        /// The other.
        b: String,
        /// First shared seed.
        first: u64,
        /// Last shared seed.
        last: u64,
    },
    /// Seeds are missing between two shards.
    #[error("seeds {first}..={last} are missing: no shard holds them between {a} and {b}")]
    Gap {
        /// The shard before the gap.
        a: String,
        /// The shard after it.
        b: String,
        /// First missing seed.
        first: u64,
        /// Last missing seed.
        last: u64,
    },
    /// Nothing to merge.
    #[error("no sweep to merge")]
    Empty,
}

/// What a sweep was run with, recorded in each shard's manifest and compared by the merge:
/// shards whose settings differ in anything but the scenario's name are not merged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSettings {
    /// The pfaff version that ran it.
    pub pfaff_version: String,
    /// The robot.
    pub robot: String,
    /// The controller (`afl`, `robust-afl`, `recommended`).
    pub controller: String,
    /// The scenario's name (not compared).
    pub scenario: String,
    /// [`digest`] of `scenario_settings` as compact JSON.
    pub scenario_digest: String,
    /// The robot's options as given, as text: `look_ahead`, and the digests of the files
    /// (`urdf`, `scenario_file`, whose `[robot]` table sets the robot).
    pub robot_options: BTreeMap<String, String>,
    /// The scenario as run, with the command line's overrides, without `name` and
    /// `noise.seed` (the sweep sets the seed).
    pub scenario_settings: serde_json::Value,
}

impl SweepSettings {
    /// The settings of a sweep of `robot` on scenario `base` with controller `kind` (no robot
    /// options: see [`Self::with_inputs`]).
    pub fn of(robot: &str, base: &Scenario, kind: ControllerKind) -> Result<Self, Error> {
        let mut value = serde_json::to_value(base).map_err(|e| Error::InvalidArgument {
            what: "scenario".into(),
            reason: e.to_string(),
        })?;
        if let Some(obj) = value.as_object_mut() {
            obj.remove("name");
            if let Some(noise) = obj.get_mut("noise").and_then(|n| n.as_object_mut()) {
                noise.remove("seed");
            }
        }
        Ok(Self {
            pfaff_version: env!("CARGO_PKG_VERSION").to_string(),
            robot: robot.to_string(),
            controller: kind.name().to_string(),
            scenario: base.name.clone(),
            scenario_digest: digest(value.to_string().as_bytes()),
            robot_options: BTreeMap::new(),
            scenario_settings: value,
        })
    }

    /// Adds the robot's options as the command line (or Python) gave them: the digest of a
    /// scenario file's text (its `[robot]` table), of a URDF file, and the look-ahead.
    pub fn with_inputs(
        mut self,
        scenario: Option<&str>,
        urdf: Option<&Path>,
        look_ahead: Option<f64>,
    ) -> Result<Self, Error> {
        let file_digest = |p: &Path| -> Result<String, Error> {
            std::fs::read(p).map(|b| digest(&b)).map_err(|e| Error::Io {
                path: p.display().to_string(),
                message: e.to_string(),
            })
        };
        if let Some(sc) = scenario
            && Path::new(sc).is_file()
        {
            self.robot_options
                .insert("scenario_file".into(), file_digest(Path::new(sc))?);
        }
        if let Some(u) = urdf {
            self.robot_options.insert("urdf".into(), file_digest(u)?);
        }
        if let Some(l) = look_ahead {
            self.robot_options
                .insert("look_ahead".into(), l.to_string());
        }
        Ok(self)
    }

    /// Adds the robot table's other options as given (`wheels`, `wheel_radius`, `locked`,
    /// `actuated`, `ackermann`, `parallel`, `output`: every key but `urdf` and `look_ahead`,
    /// which [`Self::with_inputs`] records), as their TOML text, so that shards run with
    /// different options do not merge.
    pub fn with_table(mut self, table: &crate::registry::RobotTable) -> Self {
        for (k, v) in table {
            if k != "urdf" && k != "look_ahead" {
                self.robot_options.insert(k.clone(), v.to_string());
            }
        }
        self
    }

    /// The first setting in which `self` and `other` differ: (field, value here, value there).
    pub fn difference(&self, other: &Self) -> Option<(String, String, String)> {
        let pair = |f: &str, a: &str, b: &str| Some((f.to_string(), a.to_string(), b.to_string()));
        if self.pfaff_version != other.pfaff_version {
            return pair("pfaff_version", &self.pfaff_version, &other.pfaff_version);
        }
        if self.robot != other.robot {
            return pair("robot", &self.robot, &other.robot);
        }
        if self.controller != other.controller {
            return pair("controller", &self.controller, &other.controller);
        }
        if self.scenario_digest != other.scenario_digest
            || self.scenario_settings != other.scenario_settings
        {
            return Some(
                json_difference(
                    "scenario",
                    &self.scenario_settings,
                    &other.scenario_settings,
                )
                .unwrap_or_else(|| {
                    (
                        "scenario_digest".into(),
                        self.scenario_digest.clone(),
                        other.scenario_digest.clone(),
                    )
                }),
            );
        }
        let keys: std::collections::BTreeSet<&String> = self
            .robot_options
            .keys()
            .chain(other.robot_options.keys())
            .collect();
        for k in keys {
            let (a, b) = (self.robot_options.get(k), other.robot_options.get(k));
            if a != b {
                let show = |v: Option<&String>| v.cloned().unwrap_or_else(|| "(not given)".into());
                return Some((format!("robot option `{k}`"), show(a), show(b)));
            }
        }
        None
    }
}

/// The first place where two JSON values differ, as (`path.to.field`, left, right).
fn json_difference(
    path: &str,
    a: &serde_json::Value,
    b: &serde_json::Value,
) -> Option<(String, String, String)> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| {
                let (va, vb) = (
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                );
                json_difference(&format!("{path}.{k}"), va, vb)
            })
        }
        _ if a == b => None,
        _ => Some((path.to_string(), a.to_string(), b.to_string())),
    }
}

/// The manifest `shard_<a>_<b>.json` written beside a shard's CSV and aggregate: the seeds,
/// the two files and their digests, and the settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// The first seed.
    pub seed_start: u64,
    /// The last seed.
    pub seed_end: u64,
    /// `seed_end - seed_start + 1`.
    pub seed_count: u64,
    /// `seeds_<a>_<b>.csv`.
    pub seeds_file: String,
    /// Its [`digest`].
    pub seeds_digest: String,
    /// `aggregate_<a>_<b>.json`.
    pub aggregate_file: String,
    /// Its [`digest`].
    pub aggregate_digest: String,
    /// What the sweep was run with (`null`: not known, e.g. a custom [`sweep_with`]).
    pub settings: Option<SweepSettings>,
}

/// Statistics of one metric over the seeds/// Statistics of one metric over the seeds (NaN values, e.g. empty windows of a diverged run,
/// are left out and counted). The mean, min and max of an empty set are NaN, written to JSON
/// as `null` and read back as NaN.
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
            vals.iter().copied().fold(f64::NAN, f64::min),
            vals.iter().copied().fold(f64::NAN, f64::max),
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
    /// What the sweep was run with (`None`: not known, e.g. a custom [`sweep_with`]).
    pub settings: Option<SweepSettings>,
}

fn bad(what: &str, reason: impl Into<String>) -> Error {
    Error::InvalidArgument {
        what: what.into(),
        reason: reason.into(),
    }
}

/// Whether two statistics agree: equal (NaN equal to NaN), or within `tol`.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= tol
}

/// The seeds `seeds` should be `first..=last`: the first way they are not.
fn seed_problem(seeds: &[u64], first: u64, last: u64) -> Option<String> {
    let mut expect = first;
    for (i, &s) in seeds.iter().enumerate() {
        if i > 0 && s == seeds[i - 1] {
            return Some(format!("seed {s} appears twice"));
        }
        if s != expect {
            return Some(if s > expect && s <= last {
                format!("seed {expect} is missing")
            } else {
                format!("it holds seed {s}")
            });
        }
        expect = s.saturating_add(1);
    }
    if seeds.is_empty() {
        return Some("it holds no seed".into());
    }
    if expect <= last {
        return Some(format!(
            "it holds seeds {first}..={}",
            seeds[seeds.len() - 1]
        ));
    }
    None
}

impl SweepResult {
    /// The first and last seed.
    pub fn range(&self) -> Option<(u64, u64)> {
        Some((*self.seeds.first()?, *self.seeds.last()?))
    }

    /// Checks that the sweep agrees with itself: rows as long as the metrics, seeds ascending,
    /// contiguous and unique, and the aggregate equal (up to rounding) to the statistics of
    /// the rows. `label` names the sweep in the error.
    pub fn check(&self, label: &str) -> Result<(), ShardError> {
        let (first, last) = self.range().unwrap_or((0, 0));
        if let Some(found) = seed_problem(&self.seeds, first, last) {
            return Err(ShardError::NameMismatch {
                file: label.into(),
                first,
                last,
                found,
            });
        }
        if self.values.len() != self.seeds.len()
            || self.values.iter().any(|r| r.len() != self.names.len())
        {
            return Err(ShardError::Malformed {
                file: label.into(),
                message: format!(
                    "{} rows of metrics for {} seeds and {} metrics",
                    self.values.len(),
                    self.seeds.len(),
                    self.names.len()
                ),
            });
        }
        let agg_names: Vec<&str> = self.aggregate.iter().map(|a| a.metric.as_str()).collect();
        let names: Vec<&str> = self.names.iter().map(String::as_str).collect();
        if agg_names != names {
            return Err(ShardError::Metrics {
                a: format!("{label} (rows)"),
                b: format!("{label} (aggregate)"),
                left: names.join(","),
                right: agg_names.join(","),
            });
        }
        let fresh = aggregate_table(&self.names, &self.values);
        for (want, got) in fresh.iter().zip(&self.aggregate) {
            let n = want.count.max(1) as f64;
            let scale = (n * want.sum_sq).sqrt();
            let mismatch = |stat: &str, rows: String, aggregate: String| {
                Err(ShardError::AggregateMismatch {
                    file: label.into(),
                    metric: want.metric.clone(),
                    stat: stat.into(),
                    rows,
                    aggregate,
                })
            };
            if want.count != got.count {
                return mismatch("count", want.count.to_string(), got.count.to_string());
            }
            let checks = [
                ("min", want.min, got.min, 0.0),
                ("max", want.max, got.max, 0.0),
                ("sum", want.sum, got.sum, 1e-9 * scale),
                ("mean", want.mean, got.mean, 1e-9 * scale / n),
                ("sum_sq", want.sum_sq, got.sum_sq, 1e-9 * want.sum_sq),
                ("m2", want.m2, got.m2, 1e-9 * want.sum_sq),
                (
                    "std",
                    want.std,
                    got.std,
                    1e-6 * (want.sum_sq / n).sqrt() + 1e-4 * want.std,
                ),
            ];
            for (stat, w, g, tol) in checks {
                if !close(w, g, tol) {
                    return mismatch(stat, w.to_string(), g.to_string());
                }
            }
        }
        Ok(())
    }

    /// Merges sweeps over adjacent seed ranges (in any order) into one: rows by seed, the
    /// aggregates by [`merge_aggregates`]; the parts are named `part <i>` in errors. See
    /// [`Self::merge_labelled`].
    pub fn merge(parts: Vec<SweepResult>) -> Result<SweepResult, Error> {
        Self::merge_labelled(
            parts
                .into_iter()
                .enumerate()
                .map(|(i, p)| (format!("part {i}"), p))
                .collect(),
        )
    }

    /// Merges `(label, sweep)` pairs over adjacent seed ranges (in any order) into one. Refused,
    /// naming the labels: parts whose [`SweepSettings`] differ (or that record none while
    /// others do), different metrics, overlapping seeds, missing seeds between two parts, and a
    /// part that disagrees with itself ([`Self::check`]).
    pub fn merge_labelled(parts: Vec<(String, SweepResult)>) -> Result<SweepResult, Error> {
        let mut parts: Vec<(String, SweepResult)> = parts
            .into_iter()
            .filter(|(_, p)| !p.seeds.is_empty())
            .collect();
        for (label, p) in &parts {
            p.check(label)?;
        }
        parts.sort_by_key(|(_, p)| p.seeds[0]);
        let Some((first_label, first)) = parts.first() else {
            return Err(ShardError::Empty.into());
        };
        for (label, p) in &parts[1..] {
            let differs = match (&first.settings, &p.settings) {
                (Some(a), Some(b)) => a.difference(b),
                (None, None) => None,
                (a, b) => {
                    let show = |s: &Option<SweepSettings>| {
                        if s.is_some() {
                            "recorded"
                        } else {
                            "not recorded"
                        }
                        .to_string()
                    };
                    Some(("settings".into(), show(a), show(b)))
                }
            };
            if let Some((field, left, right)) = differs {
                return Err(ShardError::Settings {
                    a: first_label.clone(),
                    b: label.clone(),
                    field,
                    left,
                    right,
                }
                .into());
            }
            if p.names != first.names {
                return Err(ShardError::Metrics {
                    a: first_label.clone(),
                    b: label.clone(),
                    left: first.names.join(","),
                    right: p.names.join(","),
                }
                .into());
            }
        }
        let mut out = SweepResult {
            seeds: Vec::new(),
            names: first.names.clone(),
            values: Vec::new(),
            aggregate: Vec::new(),
            settings: first.settings.clone(),
        };
        for w in parts.windows(2) {
            let ((la, a), (lb, b)) = (&w[0], &w[1]);
            let (a_last, b_first) = (a.seeds[a.seeds.len() - 1], b.seeds[0]);
            if b_first <= a_last {
                return Err(ShardError::Overlap {
                    a: la.clone(),
                    b: lb.clone(),
                    first: b_first,
                    last: a_last.min(b.seeds[b.seeds.len() - 1]),
                }
                .into());
            }
            if b_first > a_last + 1 {
                return Err(ShardError::Gap {
                    a: la.clone(),
                    b: lb.clone(),
                    first: a_last + 1,
                    last: b_first - 1,
                }
                .into());
            }
        }
        for (_, p) in &parts {
            out.seeds.extend(&p.seeds);
            out.values.extend(p.values.iter().cloned());
        }
        let aggs: Vec<Vec<Aggregate>> = parts.iter().map(|(_, p)| p.aggregate.clone()).collect();
        out.aggregate = merge_aggregates(&aggs)?;
        Ok(out)
    }

    /// The bytes of `seeds_<a>_<b>.csv`: a `seed` column, then the metrics.
    fn csv_bytes(&self) -> std::io::Result<Vec<u8>> {
        let mut c = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["seed".to_string()];
        header.extend(self.names.iter().cloned());
        c.write_record(&header)?;
        for (seed, row) in self.seeds.iter().zip(&self.values) {
            let mut rec = vec![seed.to_string()];
            rec.extend(row.iter().map(f64::to_string));
            c.write_record(&rec)?;
        }
        c.into_inner().map_err(|e| e.into_error())
    }

    /// The manifest path beside a shard over seeds `a..=b` in `dir`.
    pub fn manifest_path(dir: &Path, a: u64, b: u64) -> PathBuf {
        dir.join(format!("shard_{a}_{b}.json"))
    }

    /// Writes `dir/seeds_<a>_<b>.csv` (a `seed` column, then the metrics),
    /// `dir/aggregate_<a>_<b>.json` and the manifest `dir/shard_<a>_<b>.json`
    /// ([`ShardManifest`]), returning the first two paths. The three are written under
    /// temporary names first (a full disk leaves the previous shard as it was), then renamed,
    /// the old manifest removed first and the new one last: a shard interrupted while it is
    /// renamed has no manifest, and [`Self::read`] refuses it.
    pub fn write(&self, dir: &Path) -> Result<(PathBuf, PathBuf), Error> {
        let (a, b) = self.range().ok_or_else(|| bad("sweep", "no seeds"))?;
        let io = |p: &Path, e: &dyn std::fmt::Display| Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, &e))?;
        let csv_path = dir.join(format!("seeds_{a}_{b}.csv"));
        let agg_path = dir.join(format!("aggregate_{a}_{b}.json"));
        let manifest_path = Self::manifest_path(dir, a, b);
        let csv = self.csv_bytes().map_err(|e| io(&csv_path, &e))?;
        let agg = serde_json::to_string_pretty(&self.aggregate).map_err(|e| io(&agg_path, &e))?;
        let manifest = ShardManifest {
            format: SHARD_FORMAT.into(),
            seed_start: a,
            seed_end: b,
            seed_count: self.seeds.len() as u64,
            seeds_file: format!("seeds_{a}_{b}.csv"),
            seeds_digest: digest(&csv),
            aggregate_file: format!("aggregate_{a}_{b}.json"),
            aggregate_digest: digest(agg.as_bytes()),
            settings: self.settings.clone(),
        };
        let manifest_text =
            serde_json::to_string_pretty(&manifest).map_err(|e| io(&manifest_path, &e))?;
        // All three are written under temporary names first (where a full disk fails, with
        // the previous shard untouched), then renamed, the manifest last.
        let files = [
            (&csv_path, csv.as_slice()),
            (&agg_path, agg.as_bytes()),
            (&manifest_path, manifest_text.as_bytes()),
        ];
        let mut temps: Vec<PathBuf> = Vec::new();
        let cleanup = |temps: &[PathBuf]| {
            for t in temps {
                let _ = std::fs::remove_file(t);
            }
        };
        for (path, bytes) in files {
            let tmp = crate::runner::temporary_name(path);
            let written = (|| -> std::io::Result<()> {
                let mut f = std::fs::File::create(&tmp)?;
                std::io::Write::write_all(&mut f, bytes)?;
                f.sync_all()
            })();
            temps.push(tmp);
            if let Err(e) = written {
                cleanup(&temps);
                let kept = if manifest_path.exists() {
                    "the shard there was left as it was"
                } else {
                    "nothing was written"
                };
                return Err(io(path, &format!("{e} ({kept})")));
            }
        }
        match std::fs::remove_file(&manifest_path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                cleanup(&temps);
                return Err(io(&manifest_path, &e));
            }
            _ => {}
        }
        for (tmp, (path, _)) in temps.iter().zip(files) {
            if let Err(e) = std::fs::rename(tmp, path) {
                cleanup(&temps);
                return Err(io(
                    path,
                    &format!("{e} (the shard is incomplete: no manifest)"),
                ));
            }
        }
        Ok((csv_path, agg_path))
    }

    /// Reads a shard written by [`SweepResult::write`]: `seeds_<a>_<b>.csv`, the
    /// `aggregate_<a>_<b>.json` and the manifest `shard_<a>_<b>.json` beside it, and checks
    /// that the three agree: the seeds of the name, the manifest and the rows; the digests of
    /// the manifest; the aggregate against the rows ([`Self::check`]).
    pub fn read(csv_path: &Path) -> Result<SweepResult, Error> {
        let shown = csv_path.display().to_string();
        let malformed = |p: &Path, e: &dyn std::fmt::Display| ShardError::Malformed {
            file: p.display().to_string(),
            message: e.to_string(),
        };
        let file = csv_path
            .file_name()
            .and_then(|f| f.to_str())
            .unwrap_or_default();
        let range = file
            .strip_prefix("seeds_")
            .and_then(|f| f.strip_suffix(".csv"))
            .and_then(|r| r.split_once('_'))
            .and_then(|(a, b)| Some((a.parse::<u64>().ok()?, b.parse::<u64>().ok()?)))
            .filter(|(a, b)| a <= b);
        let Some((first, last)) = range else {
            return Err(ShardError::BadName { file: shown }.into());
        };
        let agg_path = csv_path.with_file_name(format!("aggregate_{first}_{last}.json"));
        let dir = csv_path.parent().unwrap_or(Path::new(""));
        let manifest_path = Self::manifest_path(dir, first, last);
        let csv_bytes = crate::input::read_bounded(csv_path, MAX_SHARD_CSV_BYTES, "shard CSV")
            .map_err(|e| malformed(csv_path, &e))?;
        if !manifest_path.exists() {
            return Err(ShardError::NoManifest {
                file: shown,
                manifest: manifest_path.display().to_string(),
            }
            .into());
        }
        let mut r = csv::Reader::from_reader(csv_bytes.as_slice());
        let header: Vec<String> = r
            .headers()
            .map_err(|e| malformed(csv_path, &e))?
            .iter()
            .map(str::to_string)
            .collect();
        if header.first().map(String::as_str) != Some("seed") {
            return Err(malformed(csv_path, &"the first column is not `seed`").into());
        }
        let names = header[1..].to_vec();
        let (mut seeds, mut values) = (Vec::new(), Vec::new());
        for (i, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| malformed(csv_path, &e))?;
            let parse_err =
                |f: &str| malformed(csv_path, &format!("row {}: {f:?} is not a number", i + 1));
            seeds.push(rec[0].parse::<u64>().map_err(|_| parse_err(&rec[0]))?);
            values.push(
                rec.iter()
                    .skip(1)
                    .map(|f| f.parse::<f64>().map_err(|_| parse_err(f)))
                    .collect::<Result<Vec<f64>, _>>()?,
            );
        }
        let agg_text =
            crate::input::read_bounded_text(&agg_path, MAX_SHARD_JSON_BYTES, "shard JSON")
                .map_err(|e| malformed(&agg_path, &e))?;
        let aggregate: Vec<Aggregate> =
            serde_json::from_str(&agg_text).map_err(|e| malformed(&agg_path, &e))?;
        let manifest_text =
            crate::input::read_bounded_text(&manifest_path, MAX_SHARD_JSON_BYTES, "shard JSON")
                .map_err(|e| malformed(&manifest_path, &e))?;
        let manifest: ShardManifest =
            serde_json::from_str(&manifest_text).map_err(|e| malformed(&manifest_path, &e))?;
        if manifest.format != SHARD_FORMAT {
            return Err(malformed(
                &manifest_path,
                &format!("format {:?}, expected {SHARD_FORMAT:?}", manifest.format),
            )
            .into());
        }
        let name_mismatch = |found: String| ShardError::NameMismatch {
            file: shown.clone(),
            first,
            last,
            found,
        };
        if (manifest.seed_start, manifest.seed_end) != (first, last)
            || manifest.seed_count != last - first + 1
        {
            return Err(name_mismatch(format!(
                "its manifest {} says seeds {}..={} ({} seeds)",
                manifest_path.display(),
                manifest.seed_start,
                manifest.seed_end,
                manifest.seed_count
            ))
            .into());
        }
        if let Some(found) = seed_problem(&seeds, first, last) {
            return Err(name_mismatch(found).into());
        }
        let result = SweepResult {
            seeds,
            names,
            values,
            aggregate,
            settings: manifest.settings.clone(),
        };
        result.check(&format!("{shown} (with {})", agg_path.display()))?;
        for (path, recorded, found) in [
            (csv_path, &manifest.seeds_digest, digest(&csv_bytes)),
            (
                agg_path.as_path(),
                &manifest.aggregate_digest,
                digest(agg_text.as_bytes()),
            ),
        ] {
            if *recorded != found {
                return Err(ShardError::Changed {
                    file: path.display().to_string(),
                    manifest: manifest_path.display().to_string(),
                    recorded: recorded.clone(),
                    found,
                }
                .into());
            }
        }
        Ok(result)
    }

    /// What a reader of the sweep must be told: metrics that some or all seeds have no value
    /// for (an empty window; NaN in the CSV, left out of the statistics). `t_end` is the
    /// runs' end time, for the reason.
    pub fn warnings(&self, t_end: Option<f64>) -> Vec<String> {
        let n = self.seeds.len();
        // `min_slip_margin` has no value for a robot whose wheel loads are unknown, whatever
        // the run's length: said on its own, not blamed on the window.
        let no_loads = self
            .aggregate
            .iter()
            .any(|a| a.count == 0 && a.metric == "min_slip_margin");
        let empty: Vec<&str> = self
            .aggregate
            .iter()
            .filter(|a| a.count == 0 && a.metric != "min_slip_margin")
            .map(|a| a.metric.as_str())
            .collect();
        let partial: Vec<String> = self
            .aggregate
            .iter()
            .filter(|a| a.count > 0 && a.count < n)
            .map(|a| format!("{} ({} of {n})", a.metric, n - a.count))
            .collect();
        let mut w = Vec::new();
        if !empty.is_empty() {
            let why = match t_end {
                Some(t) if t < STEADY_FROM => format!(
                    " (t_end = {t} s is shorter than the error window, which starts at \
                     t = {STEADY_FROM} s)"
                ),
                _ => " (every run stopped before the metric's window)".into(),
            };
            w.push(format!(
                "no seed has a value for {}{why}: their statistics are null",
                empty.join(", ")
            ));
        }
        if no_loads {
            w.push(
                "no seed has a value for min_slip_margin (the robot's wheel loads are unknown, \
                 so there is no no-slip margin): its statistics are null"
                    .into(),
            );
        }
        if !partial.is_empty() {
            w.push(format!(
                "seeds without a value (a run that stopped before the window), left out of \
                 the statistics: {}",
                partial.join(", ")
            ));
        }
        w
    }
}

/// Runs `seed_count` seeds from `seed_start` of scenario `base` (noise on) on `robot` with
/// controller `kind`, in parallel (rayon); `progress` ([`ProgressMode`], or `true` for a bar
/// on a terminal) reports on stderr. The metrics are the run summary's
/// ([`crate::runner::Summary::metrics`]); the result records its [`SweepSettings`] (without
/// the robot's options: the command line adds them with [`SweepSettings::with_inputs`]).
pub fn sweep(
    robot: &dyn RobotInstance,
    base: &Scenario,
    kind: ControllerKind,
    seed_start: u64,
    seed_count: u64,
    progress: impl Into<ProgressMode>,
) -> Result<SweepResult, Error> {
    if !base.noise.enabled {
        return Err(bad("noise", "a sweep over noise seeds needs noise on"));
    }
    let info = robot.info();
    let names = Summary::metric_names(&info.output_names, info.p);
    let settings = SweepSettings::of(&info.name, base, kind)?;
    let mut result = sweep_with(names, seed_start, seed_count, progress, |seed| {
        let mut s = base.clone();
        s.noise.seed = seed;
        let run = robot.simulate(&s, kind)?;
        if crate::progress::interrupted() {
            return Err(bad("sweep", "interrupted"));
        }
        Ok(run.summary.metrics().into_iter().map(|(_, v)| v).collect())
    })?;
    result.settings = Some(settings);
    Ok(result)
}

/// A sweep of any run: `run(seed)` gives the metrics named by `names` for one seed; seeds
/// `seed_start..seed_start + seed_count` run in parallel (rayon). At most
/// [`MAX_SEED_COUNT`] seeds; an interrupt ([`crate::progress::interrupted`]) stops it with an
/// error before the next seed.
pub fn sweep_with<F>(
    names: Vec<String>,
    seed_start: u64,
    seed_count: u64,
    progress: impl Into<ProgressMode>,
    run: F,
) -> Result<SweepResult, Error>
where
    F: Fn(u64) -> Result<Vec<f64>, Error> + Sync,
{
    if seed_count == 0 {
        return Err(bad("seed count", "must be >= 1"));
    }
    if seed_count > MAX_SEED_COUNT {
        return Err(bad(
            "seed count",
            format!(
                "{seed_count} is more than {MAX_SEED_COUNT}, the most one sweep runs; run a \
                 larger sweep as shards (--seed-start, --seed-count) and merge them"
            ),
        ));
    }
    let end = seed_start
        .checked_add(seed_count)
        .ok_or_else(|| bad("seed range", "the seed range overflows u64"))?;
    let progress = Progress::new("sweep", seed_count, "seeds", progress.into());
    let one = |seed: u64| -> Result<(u64, Vec<f64>), Error> {
        if crate::progress::interrupted() {
            return Err(bad("sweep", "interrupted"));
        }
        let row = run(seed)?;
        if row.len() != names.len() {
            return Err(bad(
                "sweep",
                format!("{} metrics for {} names", row.len(), names.len()),
            ));
        }
        progress.inc(1);
        Ok((seed, row))
    };
    let rows: Result<Vec<(u64, Vec<f64>)>, Error> =
        (seed_start..end).into_par_iter().map(one).collect();
    progress.finish();
    let rows = rows?;
    let values: Vec<Vec<f64>> = rows.iter().map(|(_, r)| r.clone()).collect();
    Ok(SweepResult {
        seeds: rows.iter().map(|(s, _)| *s).collect(),
        aggregate: aggregate_table(&names, &values),
        names,
        values,
        settings: None,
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
            settings: None,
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
        assert!(
            gap.to_string()
                .contains("seeds 3..=3 are missing: no shard holds them between part 0 and part 1"),
            "{gap}"
        );
    }

    #[test]
    fn written_shards_read_back() {
        let dir = std::env::temp_dir().join(format!("pfaff-sweep-rw-{}", std::process::id()));
        let p = part(5..9, |s| vec![s as f64 / 3.0, f64::NAN]);
        let mut p = p;
        p.settings = Some(settings(30.0));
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

    /// Settings of a paper-wmr sweep that ends at `t_end`.
    fn settings(t_end: f64) -> SweepSettings {
        let mut base = Scenario::new("test", vec![0.0; 5]);
        base.t_end = t_end;
        SweepSettings::of("paper-wmr", &base, ControllerKind::RobustAfl).unwrap()
    }

    fn values(seed: u64, salt: u64) -> Vec<f64> {
        let x = (seed.wrapping_mul(2654435761).wrapping_add(salt) % 10_007) as f64 / 97.0;
        vec![
            x,
            if seed % 5 == 3 {
                f64::NAN
            } else {
                x.sin() + 2.0
            },
        ]
    }

    /// Shards over `0..n` cut at `cuts`, all with `settings(30)`.
    fn shards(n: u64, cuts: &[u64], salt: u64) -> Vec<SweepResult> {
        let mut bounds: Vec<u64> = cuts.iter().map(|c| c % n).filter(|&c| c > 0).collect();
        bounds.push(0);
        bounds.push(n);
        bounds.sort_unstable();
        bounds.dedup();
        bounds
            .windows(2)
            .map(|w| {
                let mut p = part(w[0]..w[1], |s| values(s, salt));
                p.settings = Some(settings(30.0));
                p
            })
            .collect()
    }

    fn labelled(parts: Vec<SweepResult>) -> Vec<(String, SweepResult)> {
        parts
            .into_iter()
            .map(|p| {
                let (a, b) = p.range().unwrap();
                (format!("seeds_{a}_{b}.csv"), p)
            })
            .collect()
    }

    fn shard_err(r: Result<SweepResult, Error>) -> ShardError {
        match r {
            Err(Error::Shard(e)) => *e,
            other => panic!("expected a shard error, got {other:?}"),
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// Shards that tile a range merge into the single sweep, in any order.
        #[test]
        fn tiling_shards_merge(n in 2u64..40, cuts in proptest::collection::vec(0u64..1000, 0..6),
                               salt in 0u64..1000, rot in 0usize..8) {
            let mut parts = shards(n, &cuts, salt);
            let k = parts.len();
            parts.rotate_left(rot % k);
            let merged = SweepResult::merge_labelled(labelled(parts)).unwrap();
            let whole = part(0..n, |s| values(s, salt));
            proptest::prop_assert_eq!(&merged.seeds, &whole.seeds);
            proptest::prop_assert_eq!(format!("{:?}", merged.values), format!("{:?}", whole.values));
            proptest::prop_assert!(merged.check("merged").is_ok());
            proptest::prop_assert_eq!(merged.settings, Some(settings(30.0)));
        }

        /// A missing shard is a gap naming the shards around it and the missing seeds.
        #[test]
        fn a_missing_shard_is_a_gap(n in 3u64..40, cuts in proptest::collection::vec(1u64..1000, 2..6),
                                    salt in 0u64..1000, pick in 0usize..8) {
            let mut parts = shards(n, &cuts, salt);
            proptest::prop_assume!(parts.len() >= 3);
            let i = 1 + pick % (parts.len() - 2);
            let gone = parts.remove(i).range().unwrap();
            let before = parts[i - 1].range().unwrap();
            let after = parts[i].range().unwrap();
            let e = shard_err(SweepResult::merge_labelled(labelled(parts)));
            proptest::prop_assert_eq!(e, ShardError::Gap {
                a: format!("seeds_{}_{}.csv", before.0, before.1),
                b: format!("seeds_{}_{}.csv", after.0, after.1),
                first: gone.0,
                last: gone.1,
            });
        }

        /// A shard that repeats seeds of another (a duplicated seed) is an overlap.
        #[test]
        fn a_repeated_seed_is_an_overlap(n in 2u64..40, cuts in proptest::collection::vec(1u64..1000, 1..6),
                                         salt in 0u64..1000, pick in 0usize..8) {
            let mut parts = shards(n, &cuts, salt);
            proptest::prop_assume!(parts.len() >= 2);
            let i = pick % (parts.len() - 1);
            let (a, b) = parts[i].range().unwrap();
            let mut dup = part(b..b + 1, |s| values(s, salt));
            dup.settings = Some(settings(30.0));
            parts.push(dup);
            let e = shard_err(SweepResult::merge_labelled(labelled(parts)));
            let ok = matches!(&e, ShardError::Overlap { first, last, .. } if *first == b && *last == b);
            proptest::prop_assert!(ok, "{e} (shard {a}..={b})");
            proptest::prop_assert!(e.to_string().contains(&format!("seeds_{b}_{b}.csv")), "{}", e);
        }

        /// Shards run with another end time are refused, naming the field and both shards.
        #[test]
        fn other_settings_are_refused(n in 2u64..40, cuts in proptest::collection::vec(1u64..1000, 1..6),
                                      salt in 0u64..1000, pick in 0usize..8, dt in 1u32..50) {
            let mut parts = shards(n, &cuts, salt);
            proptest::prop_assume!(parts.len() >= 2);
            let i = pick % parts.len();
            let t_end = 30.0 + f64::from(dt) / 4.0;
            parts[i].settings = Some(settings(t_end));
            let e = shard_err(SweepResult::merge_labelled(labelled(parts)));
            let ShardError::Settings { field, left, right, .. } = &e else {
                return Err(proptest::test_runner::TestCaseError::fail(format!("{e}")));
            };
            proptest::prop_assert_eq!(field.as_str(), "scenario.t_end");
            let pair = [left.parse::<f64>().unwrap(), right.parse::<f64>().unwrap()];
            proptest::prop_assert!(pair.contains(&30.0) && pair.contains(&t_end), "{}", e);
        }

        /// A value edited against its aggregate is refused, naming the metric.
        #[test]
        fn an_edited_value_is_refused(n in 2u64..40, cuts in proptest::collection::vec(1u64..1000, 0..6),
                                      salt in 0u64..1000, pick in 0usize..64, by in 1e-6f64..10.0) {
            let mut parts = shards(n, &cuts, salt);
            let i = pick % parts.len();
            let row = pick % parts[i].values.len();
            parts[i].values[row][0] += by;
            let e = shard_err(SweepResult::merge_labelled(labelled(parts)));
            let ok = matches!(&e, ShardError::AggregateMismatch { metric, .. } if metric == "a");
            proptest::prop_assert!(ok, "{}", e);
        }
    }

    #[test]
    fn files_that_disagree_are_refused_naming_them() {
        let dir = std::env::temp_dir().join(format!("pfaff-sweep-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut p = part(0..6, |s| values(s, 7));
        p.settings = Some(settings(30.0));
        let (csv, agg) = p.write(&dir).unwrap();
        let manifest = SweepResult::manifest_path(&dir, 0, 5);
        // NaN != NaN: compare the debug forms.
        assert_eq!(
            format!("{:?}", SweepResult::read(&csv).unwrap()),
            format!("{p:?}")
        );
        let read_err = |path: &Path| match SweepResult::read(path) {
            Err(Error::Shard(e)) => *e,
            other => panic!("expected a shard error, got {other:?}"),
        };
        // One value of the CSV edited: the aggregate disagrees.
        let text = std::fs::read_to_string(&csv).unwrap();
        let row1 = text.lines().nth(2).unwrap().to_string();
        let (seed, rest) = row1.split_once(',').unwrap();
        let (v, tail) = rest.split_once(',').unwrap();
        let edited = format!("{seed},{},{tail}", v.parse::<f64>().unwrap() + 0.5);
        std::fs::write(&csv, text.replace(&row1, &edited)).unwrap();
        let e = read_err(&csv);
        assert!(
            matches!(&e, ShardError::AggregateMismatch { metric, .. } if metric == "a"),
            "{e}"
        );
        assert!(e.to_string().contains("seeds_0_5.csv"), "{e}");
        // Two rows swapped: the statistics agree, the digest does not.
        let lines: Vec<&str> = text.lines().collect();
        let mut swapped: Vec<&str> = lines.clone();
        let (r1, r2) = (
            lines[1].split_once(',').unwrap(),
            lines[2].split_once(',').unwrap(),
        );
        let (l1, l2) = (format!("{},{}", r1.0, r2.1), format!("{},{}", r2.0, r1.1));
        swapped[1] = &l1;
        swapped[2] = &l2;
        std::fs::write(&csv, swapped.join("\n") + "\n").unwrap();
        let e = read_err(&csv);
        assert!(matches!(&e, ShardError::Changed { .. }), "{e}");
        std::fs::write(&csv, &text).unwrap();
        assert!(SweepResult::read(&csv).is_ok());
        // A name that lies about the range.
        let liar = dir.join("seeds_0_6.csv");
        std::fs::copy(&csv, &liar).unwrap();
        std::fs::copy(&agg, dir.join("aggregate_0_6.json")).unwrap();
        std::fs::copy(&manifest, SweepResult::manifest_path(&dir, 0, 6)).unwrap();
        let e = read_err(&liar);
        assert!(
            matches!(
                &e,
                ShardError::NameMismatch {
                    first: 0,
                    last: 6,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("seeds_0_6.csv"), "{e}");
        // No manifest.
        std::fs::remove_file(&manifest).unwrap();
        let e = read_err(&csv);
        assert!(matches!(&e, ShardError::NoManifest { .. }), "{e}");
        assert!(e.to_string().contains("shard_0_5.json"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn empty_sets_have_nan_statistics_and_a_warning() {
        let a = Aggregate::of("x", [f64::NAN, f64::NAN].into_iter());
        assert_eq!(a.count, 0);
        assert!(a.min.is_nan() && a.max.is_nan() && a.mean.is_nan());
        let p = part(0..3, |_| vec![f64::NAN, 1.0]);
        let w = p.warnings(Some(5.0));
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("no seed has a value for a") && w[0].contains("t_end = 5 s"),
            "{w:?}"
        );
        assert!(
            part(0..3, |_| vec![1.0, 1.0])
                .warnings(Some(30.0))
                .is_empty()
        );
    }

    #[test]
    fn an_absurd_seed_count_is_refused_with_the_limit() {
        let e = sweep_with(vec!["a".into()], 0, u64::MAX, false, |_| Ok(vec![0.0])).unwrap_err();
        assert!(e.to_string().contains("1000000"), "{e}");
        let e = sweep_with(vec!["a".into()], 0, MAX_SEED_COUNT + 1, false, |_| {
            Ok(vec![0.0])
        })
        .unwrap_err();
        assert!(e.to_string().contains("more than 1000000"), "{e}");
    }
}
