//! Writing a vehicle run: `trajectory.csv`, `summary.json` and the figures `path`, `errors`
//! and `lambda` (each PNG and SVG).

use std::path::Path;

use super::VehicleRun;
use crate::Error;
use crate::plot::{Panel, Series, plot_panels};

/// Writes `dir/trajectory.csv`, `dir/summary.json` and the figures.
pub fn write_vehicle_run(dir: &Path, run: &VehicleRun) -> Result<(), Error> {
    crate::mm::write_table_and_summary(dir, &run.header, &run.rows, &run.summary)?;
    if run.rows.is_empty() {
        return Ok(());
    }
    let col = |n: &str| {
        run.header
            .iter()
            .position(|h| h == n)
            .ok_or_else(|| Error::InvalidArgument {
                what: "trajectory column".into(),
                reason: format!("{n} missing"),
            })
    };
    let pts = |f: &dyn Fn(&[f64]) -> (f64, f64)| run.rows.iter().map(|r| f(r)).collect();
    let (t, yrx, yry, ex, ey) = (
        col("t")?,
        col("yr_px")?,
        col("yr_py")?,
        col("e_px")?,
        col("e_py")?,
    );
    let robot = &run.summary.robot;
    plot_panels(
        &dir.join("path"),
        &format!("{robot}: tracked point"),
        &[Panel {
            caption: "x-y plane".into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            series: vec![
                Series {
                    name: "reference".into(),
                    points: pts(&|r| (r[yrx], r[yry])),
                    reference: true,
                },
                Series {
                    name: "look-ahead point".into(),
                    points: pts(&|r| (r[yrx] + r[ex], r[yry] + r[ey])),
                    reference: false,
                },
            ],
            equal_aspect: true,
        }],
    )?;
    plot_panels(
        &dir.join("errors"),
        &format!("{robot}: tracking errors"),
        &[("e_px", ex), ("e_py", ey)].map(|(name, c)| Panel {
            caption: name.into(),
            x_label: "t [s]".into(),
            y_label: "error [m]".into(),
            series: vec![Series {
                name: name.into(),
                points: pts(&|r| (r[t], r[c])),
                reference: false,
            }],
            equal_aspect: false,
        }),
    )?;
    plot_lambda(
        &dir.join("lambda"),
        &format!("{robot}: constraint forces and the friction limit"),
        run.rows.iter().map(|r| r[t]).collect(),
        &run.header,
        &run.rows,
        &run.summary.wheel_loads,
        run.summary.mu,
    )
}

/// `λ_j(t)` (columns `lambda1…`) with the friction limits `±μ N_j`, one panel per constraint.
pub fn plot_lambda(
    out_base: &Path,
    title: &str,
    t: Vec<f64>,
    header: &[String],
    rows: &[Vec<f64>],
    loads: &[f64],
    mu: f64,
) -> Result<(), Error> {
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    );
    let mut panels = Vec::new();
    for (j, n) in loads.iter().enumerate() {
        let name = format!("lambda{}", j + 1);
        let Some(c) = header.iter().position(|h| *h == name) else {
            continue;
        };
        let limit = mu * n;
        panels.push(Panel {
            caption: format!("{name}, friction limit mu N = {limit:.1} N"),
            x_label: "t [s]".into(),
            y_label: "force [N]".into(),
            series: vec![
                Series {
                    name: name.clone(),
                    points: t.iter().zip(rows).map(|(t, r)| (*t, r[c])).collect(),
                    reference: false,
                },
                Series {
                    name: "+mu N".into(),
                    points: vec![(t0, limit), (t1, limit)],
                    reference: true,
                },
                Series {
                    name: "-mu N".into(),
                    points: vec![(t0, -limit), (t1, -limit)],
                    reference: true,
                },
            ],
            equal_aspect: false,
        });
    }
    if panels.is_empty() {
        return Ok(());
    }
    Ok(plot_panels(out_base, title, &panels)?)
}
