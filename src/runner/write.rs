//! The one writer of a run's folder: `trajectory.csv` (full-precision floats, one row per
//! controller step), `summary.json` and the figures, each PNG and SVG:
//!
//! * `path`: the first two outputs in their plane, reference and tracked point (robots with
//!   at least two outputs);
//! * `errors`: each output's error over time;
//! * `outputs`: each further output (3…K) and its reference over time (e.g. arm joints);
//! * `lambda`: each constraint force `λ_j` (eq. 1), with the friction limits `±μ N_j` where the
//!   wheel loads are known;
//! * `extras`: the robot's extra columns over time (e.g. the end effector's position).
//!
//! Every file is written to a temporary name beside it and renamed into place, so an
//! interrupted or failed write never leaves a truncated file under the final name.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::Error;
use crate::plot::{Panel, Series, plot_panels};
use crate::runner::{Run, Summary};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `path` through `write` into a temporary file in the same folder, then renames it
/// into place (a reader sees the old file or the complete new one, never a partial one).
pub fn write_file_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    Ok(())
}

/// Writes `trajectory.csv`: the run's column names, then its rows at full precision.
pub fn write_trajectory(path: &Path, run: &Run) -> Result<(), Error> {
    write_file_atomically(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record(&run.columns)?;
        let mut row: Vec<String> = Vec::with_capacity(run.columns.len());
        for r in run.rows() {
            row.clear();
            row.extend(r.iter().map(f64::to_string));
            c.write_record(&row)?;
        }
        c.flush()
    })
}

/// Writes `summary.json` (pretty-printed, non-finite values as `null`).
pub fn write_summary(path: &Path, summary: &Summary) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(summary).map_err(|e| io_err(path, e))?;
    write_file_atomically(path, |w| writeln!(w, "{text}"))
}

/// Writes a run's folder `dir` (created if needed): `trajectory.csv`, `summary.json` and the
/// figures of the module documentation.
pub fn write_run(dir: &Path, run: &Run) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    write_trajectory(&dir.join("trajectory.csv"), run)?;
    write_summary(&dir.join("summary.json"), &run.summary)?;
    if run.is_empty() {
        return Ok(());
    }
    write_figures(dir, run)
}

fn write_figures(dir: &Path, run: &Run) -> Result<(), Error> {
    let l = &run.layout;
    let [_, yr0, e0, _, _, x0, lam0] = l.starts();
    let robot = &run.summary.robot;
    let outputs = &run.summary.outputs;
    let t = run.column_at(0);
    let over_t = |c: usize| -> Vec<(f64, f64)> { run.rows().map(|r| (r[0], r[c])).collect() };
    let panel = |caption: String, y_label: &str, series: Vec<Series>| Panel {
        caption,
        x_label: "t [s]".into(),
        y_label: y_label.into(),
        series,
        equal_aspect: false,
    };
    let line = |name: &str, points: Vec<(f64, f64)>, reference: bool| Series {
        name: name.to_owned(),
        points,
        reference,
    };
    if l.outputs >= 2 {
        let (a, b) = (&outputs[0], &outputs[1]);
        plot_panels(
            &dir.join("path"),
            &format!("{robot}: tracked point"),
            &[Panel {
                caption: format!("{a}-{b} plane"),
                x_label: format!("{a} [m]"),
                y_label: format!("{b} [m]"),
                series: vec![
                    line(
                        "reference",
                        run.rows().map(|r| (r[yr0], r[yr0 + 1])).collect(),
                        true,
                    ),
                    line(
                        "tracked point",
                        run.rows()
                            .map(|r| (r[yr0] + r[e0], r[yr0 + 1] + r[e0 + 1]))
                            .collect(),
                        false,
                    ),
                ],
                equal_aspect: true,
            }],
        )?;
    }
    let errors: Vec<Panel> = outputs
        .iter()
        .enumerate()
        .map(|(j, o)| {
            panel(
                format!("e_{o}"),
                "error",
                vec![line(&format!("e_{o}"), over_t(e0 + j), false)],
            )
        })
        .collect();
    plot_panels(
        &dir.join("errors"),
        &format!("{robot}: tracking errors"),
        &errors,
    )?;
    if l.outputs > 2 {
        let panels: Vec<Panel> = (2..l.outputs)
            .map(|j| {
                let o = &outputs[j];
                panel(
                    o.clone(),
                    "output",
                    vec![
                        line("reference", over_t(yr0 + j), true),
                        line(
                            o,
                            run.rows().map(|r| (r[0], r[yr0 + j] + r[e0 + j])).collect(),
                            false,
                        ),
                    ],
                )
            })
            .collect();
        plot_panels(
            &dir.join("outputs"),
            &format!("{robot}: outputs and their references"),
            &panels,
        )?;
    }
    if l.extras > 0 {
        let panels: Vec<Panel> = (0..l.extras)
            .map(|j| {
                let name = &run.columns[x0 + j];
                panel(name.clone(), name, vec![line(name, over_t(x0 + j), false)])
            })
            .collect();
        plot_panels(
            &dir.join("extras"),
            &format!("{robot}: extra columns"),
            &panels,
        )?;
    }
    let any_lambda = run
        .rows()
        .any(|r| r[lam0..lam0 + l.lambda].iter().any(|v| v.is_finite()));
    if l.lambda > 0 && any_lambda {
        let (t0, t1) = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        );
        let mu = run.summary.mu;
        let panels: Vec<Panel> = (0..l.lambda)
            .map(|j| {
                let name = format!("lambda{}", j + 1);
                let mut series = vec![line(&name, over_t(lam0 + j), false)];
                let caption = match run.summary.wheel_loads.as_ref().and_then(|w| w.get(j)) {
                    Some(n) => {
                        let limit = mu * n;
                        series.push(line("+mu N", vec![(t0, limit), (t1, limit)], true));
                        series.push(line("-mu N", vec![(t0, -limit), (t1, -limit)], true));
                        format!("{name}, friction limit mu N = {limit:.1} N")
                    }
                    None => name.clone(),
                };
                Panel {
                    caption,
                    x_label: "t [s]".into(),
                    y_label: "force [N]".into(),
                    series,
                    equal_aspect: false,
                }
            })
            .collect();
        plot_panels(
            &dir.join("lambda"),
            &format!("{robot}: constraint forces and the friction limit"),
            &panels,
        )?;
    }
    Ok(())
}
