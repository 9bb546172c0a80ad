//! Writing a mobile-manipulator run: `trajectory.csv`, `summary.json` and the figures
//! (`base_path`, `arm_joints`, `end_effector`, each PNG and SVG).

use std::io::Write;
use std::path::Path;

use super::MmRun;
use crate::Error;
use crate::plot::{Panel, Series, plot_panels};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn column(run: &MmRun, name: &str) -> Option<usize> {
    run.header.iter().position(|h| h == name)
}

fn series(run: &MmRun, x: usize, y: usize, name: &str, reference: bool) -> Series {
    Series {
        name: name.to_owned(),
        points: run.rows.iter().map(|r| (r[x], r[y])).collect(),
        reference,
    }
}

/// Writes `dir/trajectory.csv` (`header`, then `rows` at full precision) and
/// `dir/summary.json` (`summary`, pretty-printed), creating `dir`.
pub(crate) fn write_table_and_summary<S: serde::Serialize>(
    dir: &Path,
    header: &[String],
    rows: &[Vec<f64>],
    summary: &S,
) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let path = dir.join("trajectory.csv");
    let mut w = csv::Writer::from_path(&path).map_err(|e| io_err(&path, e))?;
    w.write_record(header).map_err(|e| io_err(&path, e))?;
    for row in rows {
        w.write_record(row.iter().map(f64::to_string))
            .map_err(|e| io_err(&path, e))?;
    }
    w.flush().map_err(|e| io_err(&path, e))?;
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(summary).map_err(|e| io_err(&path, e))?;
    let mut f = std::fs::File::create(&path).map_err(|e| io_err(&path, e))?;
    writeln!(f, "{text}").map_err(|e| io_err(&path, e))
}

/// Writes `dir/trajectory.csv`, `dir/summary.json` and the three figures.
pub fn write_mm_run(dir: &Path, run: &MmRun) -> Result<(), Error> {
    write_table_and_summary(dir, &run.header, &run.rows, &run.summary)?;
    if run.rows.is_empty() {
        return Ok(());
    }

    let col = |n: &str| {
        column(run, n).ok_or_else(|| Error::InvalidArgument {
            what: "trajectory column".into(),
            reason: format!("{n} missing"),
        })
    };
    let (t, yrx, yry, ex, ey) = (
        col("t")?,
        col("yr_px")?,
        col("yr_py")?,
        col("e_px")?,
        col("e_py")?,
    );
    let base = Series {
        name: "look-ahead point".into(),
        points: run
            .rows
            .iter()
            .map(|r| (r[yrx] + r[ex], r[yry] + r[ey]))
            .collect(),
        reference: false,
    };
    plot_panels(
        &dir.join("base_path"),
        "Mobile manipulator: base look-ahead point",
        &[Panel {
            caption: "x-y plane".into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![series(run, yrx, yry, "reference", true), base],
            equal_aspect: true,
        }],
    )?;
    let arm: Vec<String> = run.summary.outputs[2..].to_vec();
    if !arm.is_empty() {
        let mut panels = Vec::new();
        for a in &arm {
            let (yr, e) = (col(&format!("yr_{a}"))?, col(&format!("e_{a}"))?);
            let q = Series {
                name: a.clone(),
                points: run.rows.iter().map(|r| (r[t], r[yr] + r[e])).collect(),
                reference: false,
            };
            panels.push(Panel {
                caption: a.clone(),
                x_label: "t [s]".into(),
                y_label: "angle [rad]".into(),
                series: vec![series(run, t, yr, "reference", true), q],
                equal_aspect: false,
            });
        }
        plot_panels(
            &dir.join("arm_joints"),
            "Arm joints and references",
            &panels,
        )?;
    }
    let (xe, ye, ze) = (col("ee_x")?, col("ee_y")?, col("ee_z")?);
    plot_panels(
        &dir.join("end_effector"),
        &format!("End effector ({})", run.end_effector),
        &[
            Panel {
                caption: "x-y".into(),
                x_label: "x [m]".into(),
                y_label: "y [m]".into(),
                series: vec![series(run, xe, ye, "end effector", false)],
                equal_aspect: true,
            },
            Panel {
                caption: "x-z".into(),
                x_label: "x [m]".into(),
                y_label: "z [m]".into(),
                series: vec![series(run, xe, ze, "end effector", false)],
                equal_aspect: false,
            },
        ],
    )?;
    Ok(())
}
