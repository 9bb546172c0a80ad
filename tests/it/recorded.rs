//! The outputs recorded before the three simulation stacks (`pfaff::sim`, `pfaff::vehicle`,
//! `pfaff::mm`) were replaced by one runner and one registry (issue 17) are reproduced: the
//! paper's four runs, `car`, `trailers-3` and the mobile manipulator with their default seeds,
//! and a 3-seed sweep of each, `trajectory.csv` and `summary.json` (and the sweep's
//! `seeds_0_2.csv`, `aggregate_0_2.json`) to 1e-12 relative (a sweep's spread statistics, std,
//! `Σ x²` and `M₂`, relative to the magnitude of the metric they spread over).
//!
//! The fixtures (`tests/data/recorded/`, made by `scripts/record_outputs.py` from 709cd5f's
//! binary) keep every 20th trajectory row and the last: every row depends on the ones before
//! it through the closed loop. Only names changed, by design (one schema for every robot):
//! the paper WMR's `yr1, yr2, e1, e2` columns are now `yr_px, yr_py, e_px, e_py`, its summary's
//! `rms_e1, rms_e2, max_e1, max_e2` are `rms_e[0..2]`, `max_e[0..2]`, its sweep metrics
//! `rms_e1 …` are `rms_e_px …`; every summary gained the keys the others had (`robot`,
//! `outputs`, `wheel_loads`, `mu`, `theta_hat_norm_final`, `rms_e_last40`,
//! `min_slip_margin`), which are not compared here.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pfaff::registry::Registry;
use pfaff::runner::Run;
use pfaff::scenario::ControllerKind;

use crate::common::read_csv;

const TOL: f64 = 1e-12;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/recorded")
        .join(name)
}

/// The new name of a recorded column or metric.
fn renamed(name: &str) -> String {
    match name {
        "yr1" => "yr_px".into(),
        "yr2" => "yr_py".into(),
        "e1" => "e_px".into(),
        "e2" => "e_py".into(),
        other => match other.strip_prefix("rms_e").or(other.strip_prefix("max_e")) {
            Some("1") => format!("{}_px", &other[..5]),
            Some("2") => format!("{}_py", &other[..5]),
            _ => other.into(),
        },
    }
}

/// `a` equals `b` to `TOL` relative to `scale` (NaN equals NaN).
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= TOL * scale.max(b.abs())
}

/// Every kept row of the fixture against the run's row of that index, column by column, each
/// column to 1e-12 of its largest recorded magnitude.
fn compare_trajectory(name: &str, run: &Run) {
    let (header, rows) = read_csv(&fixture(name).join("trajectory.csv"));
    assert_eq!(header[0], "row");
    let last = rows.last().unwrap()[0] as usize;
    assert_eq!(run.len(), last + 1, "{name}: row count");
    let mut worst = 0.0_f64;
    for (j, col) in header.iter().enumerate().skip(1) {
        let k = run
            .column_index(&renamed(col))
            .unwrap_or_else(|| panic!("{name}: no column {col}"));
        let scale = rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        for r in &rows {
            let got = run.row(r[0] as usize).unwrap()[k];
            assert!(
                close(got, r[j], scale),
                "{name} row {} {col}: {got} vs recorded {}",
                r[0],
                r[j]
            );
            if scale > 0.0 {
                worst = worst.max((got - r[j]).abs() / scale);
            }
        }
    }
    // The recorded columns are all there, and only the recorded ones (the layout kept).
    assert_eq!(run.columns.len(), header.len() - 1, "{name}: columns");
    eprintln!(
        "recorded {name}: {} rows, largest difference {worst:e} of a column's scale",
        rows.len()
    );
}

/// Every recorded summary key against the new summary.
fn compare_summary(name: &str, run: &Run) {
    let text = std::fs::read_to_string(fixture(name).join("summary.json")).unwrap();
    let old: BTreeMap<String, serde_json::Value> = serde_json::from_str(&text).unwrap();
    let new = serde_json::to_value(&run.summary).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    for (k, v) in &old {
        let (key, index) = match k.as_str() {
            "rms_e1" => ("rms_e", Some(0)),
            "rms_e2" => ("rms_e", Some(1)),
            "max_e1" => ("max_e", Some(0)),
            "max_e2" => ("max_e", Some(1)),
            other => (other, None),
        };
        let got = &new[key];
        let got = match index {
            Some(i) => &got[i],
            None => got,
        };
        match v {
            serde_json::Value::Array(a) => {
                let g = got.as_array().unwrap_or_else(|| panic!("{name}: {k}"));
                assert_eq!(g.len(), a.len(), "{name}: {k}");
                for (x, y) in g.iter().zip(a) {
                    assert!(close(num(x), num(y), 0.0), "{name} {k}: {x} vs {y}");
                }
            }
            serde_json::Value::Number(_) | serde_json::Value::Null => {
                assert!(close(num(got), num(v), 0.0), "{name} {k}: {got} vs {v}");
            }
            _ => assert_eq!(got, v, "{name}: {k}"),
        }
    }
}

#[test]
fn the_papers_four_runs_are_reproduced() {
    let robot = Registry::builtin()
        .build("paper-wmr", &Default::default())
        .unwrap();
    for scenario in ["paper-text", "paper-figure"] {
        for kind in [ControllerKind::Afl, ControllerKind::RobustAfl] {
            let s = robot.scenario(Some(scenario)).unwrap();
            let run = robot.simulate(&s, kind).unwrap();
            let name = format!("{scenario}_{}", kind.name());
            compare_trajectory(&name, &run);
            compare_summary(&name, &run);
        }
    }
}

#[test]
fn car_trailers_and_the_mobile_manipulator_are_reproduced() {
    let reg = Registry::builtin();
    for name in ["car", "trailers-3", "mobile-manipulator"] {
        let robot = reg.build(name, &Default::default()).unwrap();
        let s = robot.scenario(None).unwrap();
        let run = robot.simulate(&s, ControllerKind::RobustAfl).unwrap();
        compare_trajectory(name, &run);
        compare_summary(name, &run);
    }
}

#[test]
fn the_sweeps_are_reproduced() {
    let reg = Registry::builtin();
    for name in ["paper-wmr", "car", "trailers-3", "mobile-manipulator"] {
        let robot = reg.build(name, &Default::default()).unwrap();
        let mut s = robot.scenario(None).unwrap();
        s.t_end = 25.0;
        let r = pfaff::sweep::sweep(&*robot, &s, ControllerKind::RobustAfl, 0, 3, false).unwrap();
        let dir = fixture(&format!("sweep_{name}"));
        let (header, rows) = read_csv(&dir.join("seeds_0_2.csv"));
        assert_eq!(r.seeds, [0, 1, 2]);
        for (j, col) in header.iter().enumerate().skip(1) {
            let k = r
                .names
                .iter()
                .position(|n| *n == renamed(col))
                .unwrap_or_else(|| panic!("{name}: no metric {col}"));
            for (i, row) in rows.iter().enumerate() {
                assert!(
                    close(r.values[i][k], row[j], 0.0),
                    "{name} seed {i} {col}: {} vs {}",
                    r.values[i][k],
                    row[j]
                );
            }
        }
        let text = std::fs::read_to_string(dir.join("aggregate_0_2.json")).unwrap();
        let old: Vec<pfaff::sweep::Aggregate> = serde_json::from_str(&text).unwrap();
        for a in &old {
            let b = r
                .aggregate
                .iter()
                .find(|b| b.metric == renamed(&a.metric))
                .unwrap_or_else(|| panic!("{name}: no aggregate {}", a.metric));
            assert_eq!(a.count, b.count, "{name} {}", a.metric);
            // The spread statistics are differences of nearly equal numbers: values that agree
            // to 1e-12 of their own magnitude `x` give a standard deviation that agrees to
            // 1e-12 of `x` (not of itself: three seeds' θ̂ of ≈ 1 have a std of ≈ 0.002), and
            // `Σ x²`, `M₂` to 1e-12 of `count · x²`. Mean, min, max and sum: of themselves.
            let x_scale = a.min.abs().max(a.max.abs());
            let sq_scale = a.count as f64 * x_scale * x_scale;
            for (x, y, scale, what) in [
                (b.mean, a.mean, 0.0, "mean"),
                (b.std, a.std, x_scale, "std"),
                (b.min, a.min, 0.0, "min"),
                (b.max, a.max, 0.0, "max"),
                (b.sum, a.sum, 0.0, "sum"),
                (b.sum_sq, a.sum_sq, sq_scale, "sum_sq"),
                (b.m2, a.m2, sq_scale, "m2"),
            ] {
                assert!(close(x, y, scale), "{name} {} {what}: {x} vs {y}", a.metric);
            }
        }
    }
}
