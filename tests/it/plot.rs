//! The figures: both files written, valid PNG/SVG, typed errors, no panics on bad data.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use pfaff::plot::Trace as Trajectory;
use pfaff::plot::{FIGURE_SIZE, PlotError, plot_errors, plot_paths, plot_theta_hat};

const THETA: [f64; 6] = [2.0, 0.8, 0.06, 0.02, 0.5, 0.3];
const NAMES: [&str; 2] = ["P5 unmodified", "P6 sat-aware"];

/// A fresh directory under the system temp dir, removed when the test passes (kept when it
/// fails, or always with `PFAFF_KEEP_PLOTS` set, to look at the figures).
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir =
            std::env::temp_dir().join(format!("pfaff-plot-{name}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if std::thread::panicking() || std::env::var_os("PFAFF_KEEP_PLOTS").is_some() {
            eprintln!("figures kept in {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// The paper's figure-of-eight reference (eq. 51) with the figure-consistent set-up.
fn reference(t: f64) -> [f64; 2] {
    let (xg, yg, r, wr) = (2.5, 5.5, 2.5, 0.05);
    [xg + r * (2.0 * wr * t).sin(), yg + r * (wr * t).sin()]
}

/// A run whose error decays from `e0` with time constant `tau`, plus a small oscillation;
/// the estimates converge from the paper's θ̂(0) factors to the true values.
fn run(e0: [f64; 2], tau: f64, wiggle: f64, t_end: f64) -> Trajectory {
    let dt = 0.02;
    let n = (t_end / dt).round() as usize + 1;
    let mut tr = Trajectory::default();
    let factors = [0.1, 0.05, 0.3, 2.0, 2.0, 0.05];
    for k in 0..n {
        let t = k as f64 * dt;
        let decay = (-t / tau).exp();
        let e = [
            e0[0] * decay * (0.7 * t).cos() + wiggle * (3.0 * t).sin(),
            e0[1] * decay * (0.9 * t).cos() + 0.5 * wiggle * (3.0 * t + 1.0).sin(),
        ];
        let yr = reference(t);
        tr.t.push(t);
        tr.yr.push(yr);
        tr.e.push(e);
        let conv = (-t / (3.0 * tau)).exp();
        tr.theta_hat.push(std::array::from_fn(|i| {
            THETA[i] * (1.0 + (factors[i] - 1.0) * conv + 0.02 * (0.3 * t + i as f64).sin())
        }));
    }
    tr
}

fn reference_path(t_end: f64) -> Vec<[f64; 2]> {
    (0..=1000)
        .map(|k| reference(t_end * f64::from(k) / 1000.0))
        .collect()
}

fn png_dimensions(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.len() > 10_000,
        "{}: only {} bytes",
        path.display(),
        bytes.len()
    );
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

fn svg_text(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(
        text.len() > 2_000,
        "{}: only {} bytes",
        path.display(),
        text.len()
    );
    assert!(text.contains("<svg"), "{}: no <svg element", path.display());
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{}: not closed",
        path.display()
    );
    text
}

/// Both files exist, the PNG has [`FIGURE_SIZE`] and the SVG names every label.
fn check_outputs(base: &Path, labels: &[&str]) -> String {
    let png = base.with_extension("png");
    let svg = base.with_extension("svg");
    assert_eq!(png_dimensions(&png), FIGURE_SIZE);
    let text = svg_text(&svg);
    for label in labels {
        assert!(text.contains(label), "{}: no {label:?}", svg.display());
    }
    text
}

fn two_runs(e0: [f64; 2]) -> (Trajectory, Trajectory) {
    (
        run(e0, 2.0, 0.02, 140.0),
        run([0.6 * e0[0], 0.6 * e0[1]], 1.0, 0.01, 140.0),
    )
}

#[test]
fn paths_figure_is_written() {
    let dir = TempDir::new("paths");
    let (a, b) = two_runs([0.087, 0.45]);
    let base = dir.join("fig2_paths");
    plot_paths(
        &base,
        "Fig. 2: x–y paths",
        &reference_path(140.0),
        &[(NAMES[0], &a), (NAMES[1], &b)],
    )
    .unwrap();
    check_outputs(
        &base,
        &["reference", NAMES[0], NAMES[1], "start", "x [m]", "y [m]"],
    );
}

#[test]
fn a_circle_path_is_written() {
    let dir = TempDir::new("circle");
    let mut tr = Trajectory::default();
    for k in 0..=400 {
        let t = f64::from(k) * 0.05;
        let yr = [(0.1 * PI * t).cos(), (0.1 * PI * t).sin()];
        tr.t.push(t);
        tr.yr.push(yr);
        tr.e.push([0.3 * (-t).exp(), 0.0]);
    }
    let circle: Vec<[f64; 2]> = tr.yr.clone();
    let base = dir.join("circle");
    plot_paths(&base, "circle", &circle, &[("circle run", &tr)]).unwrap();
    check_outputs(&base, &["circle run"]);
}

#[test]
fn errors_figure_is_written() {
    let dir = TempDir::new("errors");
    let (a, b) = two_runs([0.087, 0.45]);
    let base = dir.join("fig3_errors");
    plot_errors(
        &base,
        "Fig. 3: tracking errors",
        &[(NAMES[0], &a), (NAMES[1], &b)],
    )
    .unwrap();
    let svg = check_outputs(&base, &[NAMES[0], NAMES[1], "t [s]", "e1 [m]", "e2 [m]"]);
    assert!(
        !svg.contains("off-scale"),
        "a 0.45 m start must not be clipped"
    );
}

#[test]
fn a_large_initial_error_is_clipped_and_said() {
    let dir = TempDir::new("errors-text");
    let (a, b) = two_runs([-7.41, -19.05]);
    let base = dir.join("fig3_text");
    plot_errors(&base, "text set-up", &[(NAMES[0], &a), (NAMES[1], &b)]).unwrap();
    let svg = check_outputs(&base, &[NAMES[0], NAMES[1]]);
    assert!(svg.contains("off-scale"), "the clipped range must be noted");
}

#[test]
fn theta_figure_is_written() {
    let dir = TempDir::new("theta");
    let (a, b) = two_runs([0.087, 0.45]);
    let base = dir.join("theta_hat");
    plot_theta_hat(
        &base,
        "Parameter estimates θ(t): estimate / true value",
        &[(NAMES[0], &a), (NAMES[1], &b)],
        &THETA,
    )
    .unwrap();
    check_outputs(&base, &[NAMES[0], NAMES[1], "true value", "t [s]"]);
}

#[test]
fn a_zero_true_parameter_is_plotted_unnormalised() {
    let dir = TempDir::new("theta-zero");
    let (a, _) = two_runs([0.087, 0.45]);
    let mut theta = THETA;
    theta[5] = 0.0;
    let base = dir.join("theta_zero");
    plot_theta_hat(&base, "zero θ₆", &[(NAMES[0], &a)], &theta).unwrap();
    check_outputs(&base, &["not normalised"]);
}

#[test]
fn empty_input_is_a_typed_error() {
    let dir = TempDir::new("empty");
    let base = dir.join("empty");
    let empty = Trajectory::default();
    let nan = {
        let mut tr = run([0.1, 0.1], 1.0, 0.0, 1.0);
        tr.e.iter_mut().for_each(|e| *e = [f64::NAN; 2]);
        tr.theta_hat.iter_mut().for_each(|h| *h = [f64::NAN; 6]);
        tr
    };
    let is_no_data = |r: Result<(), PlotError>| matches!(r, Err(PlotError::NoData { .. }));
    for runs in [&[][..], &[("empty", &empty)][..], &[("all NaN", &nan)][..]] {
        assert!(is_no_data(plot_paths(
            &base,
            "t",
            &reference_path(10.0),
            runs
        )));
        assert!(is_no_data(plot_errors(&base, "t", runs)));
        assert!(is_no_data(plot_theta_hat(&base, "t", runs, &THETA)));
    }
    assert!(!base.with_extension("png").exists());
    let err = plot_errors(&base, "t", &[]).unwrap_err();
    assert!(err.to_string().contains("empty"), "{err}");
}

#[test]
fn non_finite_rows_do_not_panic() {
    let dir = TempDir::new("nan");
    let (mut a, b) = two_runs([0.087, 0.45]);
    for k in (1000..1200).chain(3000..3010) {
        a.e[k] = [f64::NAN, f64::INFINITY];
        a.yr[k][0] = f64::NAN;
        a.theta_hat[k] = [f64::NEG_INFINITY; 6];
    }
    a.t[2000] = f64::NAN;
    // A run that blows up and stays non-finite.
    let mut diverged = run([0.2, 0.2], 1.0, 0.0, 140.0);
    for k in 500..diverged.len() {
        let grow = 1e6 * (k as f64 - 500.0);
        diverged.e[k] = if k < 600 {
            [grow, -grow]
        } else {
            [f64::NAN; 2]
        };
        diverged.theta_hat[k] = [if k < 600 { grow } else { f64::NAN }; 6];
    }
    let runs = [(NAMES[0], &a), (NAMES[1], &b), ("diverged", &diverged)];
    let base = dir.join("nan");
    plot_paths(&base.join("paths"), "NaN", &reference_path(140.0), &runs).unwrap();
    plot_errors(&base.join("errors"), "NaN", &runs).unwrap();
    plot_theta_hat(&base.join("theta"), "NaN", &runs, &THETA).unwrap();
    for name in ["paths", "errors", "theta"] {
        check_outputs(&base.join(name), &["diverged"]);
    }
}

#[test]
fn constant_and_zero_data_get_a_range() {
    let dir = TempDir::new("const");
    let mut tr = run([0.0, 0.0], 1.0, 0.0, 10.0);
    tr.theta_hat.iter_mut().for_each(|h| *h = THETA);
    let single = {
        let mut s = Trajectory::default();
        s.t.push(0.0);
        s.yr.push([1.0, 2.0]);
        s.e.push([0.0, 0.0]);
        s.theta_hat.push(THETA);
        s
    };
    for (name, tr) in [("zero", &tr), ("single", &single)] {
        let base = dir.join(name);
        plot_paths(&base.join("paths"), name, &[], &[(name, tr)]).unwrap();
        plot_errors(&base.join("errors"), name, &[(name, tr)]).unwrap();
        plot_theta_hat(&base.join("theta"), name, &[(name, tr)], &THETA).unwrap();
        for fig in ["paths", "errors", "theta"] {
            let svg = std::fs::read_to_string(base.join(fig).with_extension("svg")).unwrap();
            assert!(!svg.contains("NaN"), "{name}/{fig}: NaN in the SVG");
        }
    }
}

#[test]
fn an_unwritable_path_names_the_file() {
    let dir = TempDir::new("unwritable");
    let blocker = dir.join("not-a-dir");
    std::fs::write(&blocker, b"x").unwrap();
    let (a, _) = two_runs([0.1, 0.1]);
    let err = plot_errors(&blocker.join("fig"), "t", &[("a", &a)]).unwrap_err();
    assert!(err.to_string().contains("not-a-dir"), "{err}");
}
