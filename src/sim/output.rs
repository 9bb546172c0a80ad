//! Writing a run's `trajectory.csv` and `summary.json`.

use std::io::Write;
use std::path::Path;

use crate::Error;
use crate::sim::{RunResult, Trajectory};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The CSV header: `t,x0,y0,phi,v,omega,yr1,yr2,e1,e2,uR,uL,theta_hat1,...,theta_hat6,lambda1`.
pub fn csv_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "t", "x0", "y0", "phi", "v", "omega", "yr1", "yr2", "e1", "e2", "uR", "uL",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend((1..=6).map(|i| format!("theta_hat{i}")));
    h.push("lambda1".into());
    h
}

/// The trajectory as columns named by [`csv_header`], in its order (the values written to
/// `trajectory.csv`, for callers that want arrays rather than a file).
pub fn columns(traj: &Trajectory) -> Vec<(String, Vec<f64>)> {
    let mut cols: Vec<Vec<f64>> = vec![traj.t.clone()];
    cols.extend((0..5).map(|j| traj.x.iter().map(|r| r[j]).collect()));
    cols.extend((0..2).map(|j| traj.yr.iter().map(|r| r[j]).collect()));
    cols.extend((0..2).map(|j| traj.e.iter().map(|r| r[j]).collect()));
    cols.extend((0..2).map(|j| traj.ua.iter().map(|r| r[j]).collect()));
    cols.extend((0..6).map(|j| traj.theta_hat.iter().map(|r| r[j]).collect()));
    cols.push(traj.lambda.iter().map(|r| r[0]).collect());
    csv_header().into_iter().zip(cols).collect()
}

/// Writes `trajectory.csv` (full-precision floats, one row per controller step).
pub fn write_trajectory(path: &Path, traj: &Trajectory) -> Result<(), Error> {
    let mut w = csv::Writer::from_path(path).map_err(|e| io_err(path, e))?;
    w.write_record(csv_header()).map_err(|e| io_err(path, e))?;
    let mut row: Vec<String> = Vec::with_capacity(19);
    for i in 0..traj.len() {
        row.clear();
        row.push(traj.t[i].to_string());
        row.extend(traj.x[i].iter().map(f64::to_string));
        row.extend(traj.yr[i].iter().map(f64::to_string));
        row.extend(traj.e[i].iter().map(f64::to_string));
        row.extend(traj.ua[i].iter().map(f64::to_string));
        row.extend(traj.theta_hat[i].iter().map(f64::to_string));
        row.extend(traj.lambda[i].iter().map(f64::to_string));
        w.write_record(&row).map_err(|e| io_err(path, e))?;
    }
    w.flush().map_err(|e| io_err(path, e))
}

/// Writes a run's folder: `trajectory.csv`, `summary.json` and the figure `lambda` (λ(t) of
/// eq. (1) with the friction limits `±μ N`, PNG and SVG).
pub fn write_run(dir: &Path, run: &RunResult) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    write_trajectory(&dir.join("trajectory.csv"), &run.trajectory)?;
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&run.summary).map_err(|e| io_err(&path, e))?;
    let mut f = std::fs::File::create(&path).map_err(|e| io_err(&path, e))?;
    writeln!(f, "{text}").map_err(|e| io_err(&path, e))?;
    let traj = &run.trajectory;
    if traj.lambda.iter().any(|l| l[0].is_finite()) {
        let rows: Vec<Vec<f64>> = traj.lambda.iter().map(|l| vec![l[0]]).collect();
        crate::vehicle::plot_lambda(
            &dir.join("lambda"),
            "paper-wmr: constraint force and the friction limit",
            traj.t.clone(),
            &["lambda1".to_string()],
            &rows,
            &[run.axle_load],
            run.mu,
        )?;
    }
    Ok(())
}
