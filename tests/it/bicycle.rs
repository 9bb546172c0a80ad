//! The Whipple bicycle benchmark (Meijaard, Papadopoulos, Ruina, Schwab, Proc. R. Soc. A 463
//! (2007) 1955–1982) and the rolling disk, from the multibody models and the AD linearization,
//! against the paper's closed-form expressions evaluated in 50-digit arithmetic
//! (`crates/robots/tests/data/whipple_reference.json`, made by
//! `scripts/bicycle/meijaard_reference.py`, which also checks them against the published
//! digits) and against the published digits themselves.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use nalgebra::{Complex, Matrix2};
use pfaff::stability::{
    Stability, bicycle_matrix, disk_matrix, linearize_bicycle, stability_sweep,
};
use pfaff_robots::bicycle::{WhippleBicycle, WhippleParams};
use pfaff_robots::rolling::{RollingDisk, RollingDiskParams};
use serde_json::Value;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates/robots/tests/data")
        .join(name)
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data("whipple_reference.json")).expect("reference file");
    serde_json::from_str(&text).expect("reference JSON")
}

fn set(name: &str) -> Value {
    reference()["parameter_sets"]
        .as_array()
        .expect("parameter_sets")
        .iter()
        .find(|s| s["name"] == name)
        .expect("parameter set")
        .clone()
}

fn matrix(v: &Value) -> Matrix2<f64> {
    let e = |i: usize, j: usize| v[i][j].as_f64().expect("number");
    Matrix2::new(e(0, 0), e(0, 1), e(1, 0), e(1, 1))
}

/// Every entry within `rel` of the reference, relative to the entry (zero entries: relative
/// to the matrix's largest entry).
fn assert_matrix(name: &str, got: &Matrix2<f64>, want: &Matrix2<f64>, rel: f64) {
    let scale = want.amax();
    for i in 0..2 {
        for j in 0..2 {
            let (g, w) = (got[(i, j)], want[(i, j)]);
            let tol = rel * if w == 0.0 { scale } else { w.abs() };
            assert!(
                (g - w).abs() <= tol,
                "{name}[{i}][{j}] = {g:e}, reference {w:e} (difference {:e}, tolerance {tol:e})",
                g - w
            );
        }
    }
}

fn assert_eigenvalues(speed: f64, got: &[Complex<f64>], want: &Value, tol: f64) {
    let want = want.as_array().expect("eigenvalue list");
    assert_eq!(got.len(), want.len(), "count at v = {speed}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        let w = Complex::new(w[0].as_f64().unwrap(), w[1].as_f64().unwrap());
        let err = (g - w).norm();
        assert!(
            err <= tol * w.norm().max(1.0),
            "v = {speed}: eigenvalue {k} = {g}, reference {w} (|difference| {err:e})"
        );
    }
}

fn check_set(name: &str, bike: &WhippleBicycle) {
    let s = set(name);
    let l = linearize_bicycle(bike, 5.0).expect("linearization");
    assert_matrix("M", &l.m, &matrix(&s["M"]), 1e-12);
    assert_matrix("C1", &l.c1, &matrix(&s["C1"]), 1e-12);
    assert_matrix("K0", &l.k0, &matrix(&s["K0"]), 1e-12);
    assert_matrix("K2", &l.k2, &matrix(&s["K2"]), 1e-12);
    assert!(
        l.drift < 1e-12,
        "upright rolling is steady: drift {:e}",
        l.drift
    );
    assert!(
        l.coupling < 1e-12,
        "the rear wheel's rate decouples: {:e}",
        l.coupling
    );
    for entry in s["eigenvalues"].as_array().expect("eigenvalues") {
        let v = entry["speed"].as_f64().unwrap();
        let ev = linearize_bicycle(bike, v)
            .expect("linearization")
            .eigenvalues;
        assert_eigenvalues(v, &ev, &entry["values"], 1e-10);
    }
    let speeds: Vec<f64> = (0..=200).map(|i| i as f64 * 0.05).collect();
    let sweep = stability_sweep(
        |v| bicycle_matrix(bike, v),
        Stability::Asymptotic,
        &speeds,
        |_| {},
    )
    .expect("sweep");
    let weave = s["weave_speed"].as_f64().unwrap();
    let capsize = s["capsize_speed"].as_f64().unwrap();
    let w = sweep.weave_speed.expect("a weave speed");
    let c = sweep.capsize_speed.expect("a capsize speed");
    assert!(
        (w - weave).abs() < 1e-8,
        "weave speed {w}, reference {weave}"
    );
    assert!(
        (c - capsize).abs() < 1e-8,
        "capsize speed {c}, reference {capsize}"
    );
    assert_eq!(sweep.stable_intervals, vec![[w, c]]);
}

#[test]
fn the_benchmark_bicycle_equals_meijaard_table_2_and_the_closed_form() {
    check_set("benchmark", &WhippleBicycle::benchmark());
}

#[test]
fn the_benchmark_matrices_equal_the_published_digits() {
    // Meijaard et al. (2007), eq. (A 22)-(A 25) values, as printed (14 significant digits).
    let l = linearize_bicycle(&WhippleBicycle::benchmark(), 0.0).expect("linearization");
    let published = [
        (
            "M",
            l.m,
            Matrix2::new(
                80.81722,
                2.31941332208709,
                2.31941332208709,
                0.29784188199686,
            ),
        ),
        (
            "C1",
            l.c1,
            Matrix2::new(0.0, 33.86641391492494, -0.85035641456978, 1.68540397397560),
        ),
        (
            "K0",
            l.k0,
            Matrix2::new(
                -80.95,
                -2.59951685249872,
                -2.59951685249872,
                -0.80329488458618,
            ),
        ),
        (
            "K2",
            l.k2,
            Matrix2::new(0.0, 76.59734589573222, 0.0, 2.65431523794604),
        ),
    ];
    for (name, got, want) in published {
        // The printed digits are rounded at 1e-14 absolute.
        assert!(
            (got - want).amax() < 2e-14 * want.amax().max(1.0),
            "{name} = {got}, published {want}"
        );
    }
    // v = 5 m/s, the published eigenvalues and speeds (their last digit is not rounded
    // exactly: the 50-digit values differ by up to 3e-14).
    let ev = linearize_bicycle(&WhippleBicycle::benchmark(), 5.0)
        .expect("linearization")
        .eigenvalues;
    let want = [
        Complex::new(-0.32286642900409, 0.0),
        Complex::new(-0.77534188219585, 4.46486771378823),
        Complex::new(-0.77534188219585, -4.46486771378823),
        Complex::new(-14.07838969279822, 0.0),
    ];
    for (g, w) in ev.iter().zip(want) {
        assert!(
            (g - w).norm() < 1e-12 * w.norm().max(1.0),
            "{g} vs published {w}"
        );
    }
}

#[test]
fn another_parameter_file_gives_what_the_paper_formulas_give() {
    let p = WhippleParams::from_toml_file(&data("whipple_other.toml")).expect("params");
    let want = &set("other")["params"];
    for (name, value) in pfaff_robots::bicycle::PARAM_NAMES.iter().zip(p.values()) {
        assert_eq!(value, want[name].as_f64().unwrap(), "parameter {name}");
    }
    check_set("other", &WhippleBicycle::new(&p).expect("bicycle"));
}

#[test]
fn the_rolling_disk_is_stable_exactly_above_the_classical_speed() {
    let r = reference();
    for case in r["rolling_disk"]["cases"].as_array().expect("cases") {
        let p = RollingDiskParams {
            radius: case["radius"].as_f64().unwrap(),
            mass: case["mass"].as_f64().unwrap(),
            g: r["rolling_disk"]["g"].as_f64().unwrap(),
        };
        let disk = RollingDisk::new(&p).expect("disk");
        let vc = case["critical_speed"].as_f64().unwrap();
        let speeds: Vec<f64> = (0..=60).map(|i| i as f64 * 0.05).collect();
        let sweep = stability_sweep(
            |v| disk_matrix(&disk, v),
            Stability::Neutral,
            &speeds,
            |_| {},
        )
        .expect("sweep");
        assert_eq!(
            sweep.stable_intervals.len(),
            1,
            "{:?}",
            sweep.stable_intervals
        );
        let [from, to] = sweep.stable_intervals[0];
        assert!(
            (from - vc).abs() < 1e-8,
            "r = {}: threshold {from}, classical {vc}",
            p.radius
        );
        assert_eq!(to, 3.0);
        // Below: one real root of positive real part; above: the roll pair is imaginary.
        let below = pfaff_control::sorted_eigenvalues(&disk_matrix(&disk, 0.9 * vc).unwrap());
        assert!(below[0].re > 0.1 && below[0].im == 0.0, "{below:?}");
        let above = pfaff_control::sorted_eigenvalues(&disk_matrix(&disk, 1.1 * vc).unwrap());
        assert!(above.iter().all(|z| z.re.abs() < 1e-9), "{above:?}");
        assert!(above.iter().any(|z| z.im.abs() > 0.1), "{above:?}");
    }
}

#[test]
fn linearization_errors_are_typed() {
    let bike = WhippleBicycle::benchmark();
    let e = linearize_bicycle(&bike, f64::NAN).expect_err("NaN speed");
    assert!(e.to_string().contains("speed"), "{e}");
    let (q, v) = bike.steady_motion(1.0);
    let sys = bike.system();
    let u = nalgebra::SVector::<f64, 3>::zeros();
    // The contact heights do not fix root_x and root_y.
    let e = pfaff_control::linearize(sys, &pfaff_model::DirectTorque, &q, &v, &u, &[4], &[0, 1])
        .expect_err("x and y are not fixed by the heights");
    assert!(
        matches!(e, pfaff_control::LinearizeError::Dependent { .. }),
        "{e}"
    );
    let e = pfaff_control::linearize(sys, &pfaff_model::DirectTorque, &q, &v, &u, &[2], &[2, 5])
        .expect_err("kept and dependent overlap");
    assert!(
        matches!(e, pfaff_control::LinearizeError::Coordinate { index: 2 }),
        "{e}"
    );
    let mut bad = q;
    bad[4] = f64::INFINITY;
    let e = pfaff_control::linearize(sys, &pfaff_model::DirectTorque, &bad, &v, &u, &[4], &[2, 5])
        .expect_err("infinite roll");
    assert!(e.to_string().contains("q[4]"), "{e}");
}

/// A fresh folder under the system's temporary folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pfaff-bicycle-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn pfaff(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .expect("run pfaff")
}

#[test]
fn pfaff_linearize_prints_the_matrices_and_eigenvalues() {
    let out = pfaff(&[
        "linearize",
        "--robot",
        "whipple-bicycle",
        "--speed",
        "5",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let s = set("benchmark");
    assert_eq!(v["speed"], 5.0);
    for key in ["M", "C1", "K0", "K2"] {
        assert_matrix(key, &matrix(&v[key]), &matrix(&s[key]), 1e-12);
    }
    assert_eq!(v["A"].as_array().map(Vec::len), Some(4));
    let ev: Vec<Complex<f64>> = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| Complex::new(z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
        .collect();
    let at5 = s["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["speed"] == 5.0)
        .unwrap();
    assert_eigenvalues(5.0, &ev, &at5["values"], 1e-10);
    // The text form, and a parameter file.
    let other = data("whipple_other.toml");
    let out = pfaff(&[
        "linearize",
        "--robot",
        "whipple-bicycle",
        "--params",
        other.to_str().unwrap(),
        "--speed",
        "3",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for key in ["M =", "C1 =", "K0 =", "K2 =", "A =", "eigenvalues ="] {
        assert!(text.contains(key), "{text}");
    }
}

#[test]
fn pfaff_stability_writes_the_sweep_and_the_figure() {
    let dir = scratch("stability");
    let out_dir = dir.join("stab");
    let out = pfaff(&[
        "stability",
        "--robot",
        "whipple-bicycle",
        "--speeds",
        "0:10:0.1",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(out_dir.join("eigenvalues.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("speed,re1,im1,re2,im2,re3,im3,re4,im4"));
    assert_eq!(lines.count(), 101);
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    let s = set("benchmark");
    let (w, c) = (
        s["weave_speed"].as_f64().unwrap(),
        s["capsize_speed"].as_f64().unwrap(),
    );
    assert!((summary["weave_speed"].as_f64().unwrap() - w).abs() < 1e-8);
    assert!((summary["capsize_speed"].as_f64().unwrap() - c).abs() < 1e-8);
    let stable = summary["stable_speeds"].as_array().unwrap();
    assert!((stable[0].as_f64().unwrap() - w).abs() < 1e-8);
    assert!((stable[1].as_f64().unwrap() - c).abs() < 1e-8);
    for f in ["eigenvalues_vs_speed.png", "eigenvalues_vs_speed.svg"] {
        assert!(
            std::fs::metadata(out_dir.join(f)).unwrap().len() > 1000,
            "{f}"
        );
    }
    // Passed: nothing left behind (a failure keeps the folder to look at).
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_rolling_arguments_are_refused_by_name() {
    let dir = scratch("bad");
    let toml = dir.join("bad.toml");
    std::fs::write(&toml, "w = 1.0\nwheelbase = 2.0\n").unwrap();
    let x = dir.join("x");
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "linearize",
                "--robot",
                "whipple-bicycle",
                "--speed",
                "1",
                "--params",
                toml.to_str().unwrap(),
            ],
            "wheelbase",
        ),
        (
            &["linearize", "--robot", "paper-wmr", "--speed", "1"],
            "whipple-bicycle, rolling-disk",
        ),
        (
            &[
                "linearize",
                "--robot",
                "rolling-disk",
                "--speed",
                "1",
                "--radius",
                "-1",
            ],
            "radius",
        ),
        (
            &[
                "linearize",
                "--robot",
                "whipple-bicycle",
                "--speed",
                "1",
                "--mass",
                "2",
            ],
            "no option \"mass\"",
        ),
        (
            &[
                "stability",
                "--robot",
                "rolling-disk",
                "--speeds",
                "0:1:0",
                "--out",
                x.to_str().unwrap(),
            ],
            "STEP",
        ),
    ];
    for (args, needle) in cases {
        let out = pfaff(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    }
    assert!(!x.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `linearize_nonholonomic` on a registered robot without holonomic constraints (the paper's
/// WMR, every coordinate kept): `B = ∂ẋ/∂u` is the input field `g(x)` of eq. (8) and the drift
/// is `max |f(x)|`, both from the spec's symbolic reference (`tests/data/wmr_reference.json`);
/// `A`'s configuration block is `∂(S(q) v)/∂q`, by hand for `S = [[cos φ, 0], [sin φ, 0], [0, 1]]`.
#[test]
fn any_robot_linearizes_the_paper_wmr_against_the_spec() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/wmr_reference.json"),
    )
    .unwrap();
    let r: Value = serde_json::from_str(&text).unwrap();
    let wmr = pfaff_robots::wmr::Wmr::paper();
    let motor = pfaff_robots::wmr::WmrParams::PAPER.motor().unwrap();
    for case in r["test_cases"].as_array().unwrap() {
        let x: Vec<f64> = case["inputs"]["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let q = nalgebra::Vector3::new(x[0], x[1], x[2]);
        let v = nalgebra::Vector2::new(x[3], x[4]);
        let l = pfaff_control::linearize_nonholonomic(
            &wmr,
            &motor,
            &q,
            &v,
            &nalgebra::Vector2::zeros(),
            &[0, 1, 2],
        )
        .unwrap();
        assert_eq!((l.a.nrows(), l.b.ncols()), (5, 2));
        for i in 0..5 {
            for j in 0..2 {
                let want = case["g_x"][i][j].as_f64().unwrap();
                assert!(
                    (l.b[(i, j)] - want).abs() < 1e-12,
                    "B[{i}][{j}] = {}, g_x {want}",
                    l.b[(i, j)]
                );
            }
        }
        let f_max = case["f_x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap().abs())
            .fold(0.0, f64::max);
        assert!(
            (l.drift - f_max).abs() < 1e-12,
            "drift {} vs max |f| {f_max}",
            l.drift
        );
        // ∂(S v)/∂φ = (−v sin φ, v cos φ, 0); ∂(S v)/∂v = S.
        let (s, c) = x[2].sin_cos();
        for (i, want) in [(0, -x[3] * s), (1, x[3] * c), (2, 0.0)] {
            assert!((l.a[(i, 2)] - want).abs() < 1e-12, "A[{i}][2]");
        }
        for (i, j, want) in [(0, 3, c), (1, 3, s), (2, 4, 1.0), (0, 4, 0.0)] {
            assert!((l.a[(i, j)] - want).abs() < 1e-12, "A[{i}][{j}]");
        }
    }
}
