//! `--robot urdf` (issue 19, `docs/wheels.md`) from the command line: eval with `A` and `S`,
//! tracking, padded sizes, `pfaff urdf --json`'s wheeled keys, and the errors.
//!
//! Hand references: the Burger file's wheels are at `x = 0`, `y = ±0.08` of the root, radius
//! 0.033 m, so the root origin is the axle midpoint and `h = (x + L cos ψ, y + L sin ψ)`, with
//! `v = r (φ̇_L + φ̇_R)/2`, `ω = r (φ̇_R − φ̇_L)/(2b)`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn pfaff(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .unwrap()
}

fn repo(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("urdf_robot_cli_{name}"));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The error line of a failed command (its last stderr line; the ones before are warnings).
fn error(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    let last = err.lines().last().unwrap_or_default();
    for l in err.lines() {
        assert!(l.starts_with("pfaff: warning: ") || l == last, "{err}");
    }
    last.strip_prefix("pfaff: error: ")
        .unwrap_or_else(|| panic!("{err}"))
        .to_owned()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn eval_prints_h_its_derivatives_and_a_and_s_of_the_burger() {
    let (x, y, psi, wl, wr): (f64, f64, f64, f64, f64) = (0.4, -0.3, 0.7, 2.0, -1.0);
    let state = format!("{x},{y},{psi},0.5,-0.2,{wl},{wr}");
    let file = repo("data/urdf/turtlebot3_burger.urdf");
    let v = json(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--urdf",
        &file,
        "--state",
        &state,
        "--look-ahead",
        "0.1",
    ]));
    for key in [
        "state_names",
        "input_names",
        "h",
        "Lf_h",
        "Lf2_h",
        "D",
        "M2",
        "A",
        "S",
    ] {
        assert!(v.get(key).is_some(), "{key}: {v}");
    }
    assert_eq!(
        v["input_names"],
        serde_json::json!(["tau_wheel_left_joint", "tau_wheel_right_joint"])
    );
    let (l, r, b) = (0.1, 0.033, 0.08);
    let h = vector(&v["h"]);
    assert!(
        (h[0] - (x + l * psi.cos())).abs() < 1e-12 && (h[1] - (y + l * psi.sin())).abs() < 1e-12,
        "{h:?}"
    );
    let (vel, om) = (r * (wl + wr) / 2.0, r * (wr - wl) / (2.0 * b));
    let lf = vector(&v["Lf_h"]);
    let want = [
        vel * psi.cos() - l * om * psi.sin(),
        vel * psi.sin() + l * om * psi.cos(),
    ];
    assert!(
        (lf[0] - want[0]).abs() < 1e-12 && (lf[1] - want[1]).abs() < 1e-12,
        "{lf:?} vs {want:?}"
    );
    // A S = 0, and S is the identity on the independent (wheel) coordinates.
    let (a, s) = (matrix(&v["A"]), matrix(&v["S"]));
    assert_eq!((a.len(), a[0].len(), s.len(), s[0].len()), (3, 5, 5, 2));
    for row in &a {
        for k in 0..2 {
            let as_: f64 = row.iter().zip(&s).map(|(a, s)| a * s[k]).sum();
            assert!(as_.abs() < 1e-12, "A S = {as_:e}");
        }
    }
    assert_eq!((s[3][0], s[3][1], s[4][0], s[4][1]), (1.0, 0.0, 0.0, 1.0));
}

#[test]
fn the_castor_robot_tracks_the_figure_eight() {
    let out = dir("castor");
    let o = pfaff(&[
        "simulate",
        "--robot",
        "urdf",
        "--urdf",
        &repo("tests/data/castor_diff_drive.urdf"),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for e in vector(&s["rms_e"]) {
        assert!(e <= 0.05, "rms over t ≥ 20 s: {s}");
    }
    let header = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = header.lines().next().unwrap();
    assert!(
        header.starts_with(
            "t,root_x,root_y,root_yaw,left_wheel_joint,right_wheel_joint,left_swivel_joint"
        ),
        "{header}"
    );
}

#[test]
fn a_robot_of_an_uncompiled_size_runs_padded_and_shows_only_its_own_coordinates() {
    // The manipulator with two arm joints locked: N = 8, K = 5, run at the compiled N = 24.
    let file = repo("data/urdf/turtlebot3_manipulation.urdf");
    let lock = "joint3,joint4";
    let out = dir("padded");
    let o = pfaff(&[
        "simulate",
        "--robot",
        "urdf",
        "--urdf",
        &file,
        "--locked",
        lock,
        "--t-end",
        "0.5",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = text.lines().next().unwrap();
    assert!(!header.contains("padding"), "{header}");
    assert!(header.starts_with("t,root_x,root_y,root_yaw,wheel_left_joint,wheel_right_joint,joint1,joint2,gripper_left_joint,wheel_left_joint_dot"), "{header}");
    assert!(header.ends_with("lambda1,lambda2,lambda3"), "{header}");
    // eval takes the robot's own 13 entries and prints A as 3 × 8.
    let state = "0,0,0.3,0,0,0.1,0.2,0,0.5,0.4,0,0,0";
    let v = json(&pfaff(&[
        "eval", "--robot", "urdf", "--urdf", &file, "--locked", lock, "--state", state,
    ]));
    let a = matrix(&v["A"]);
    assert_eq!((a.len(), a[0].len()), (3, 8));
    assert_eq!(v["state_names"].as_array().unwrap().len(), 13);
    let e = error(&pfaff(&[
        "eval", "--robot", "urdf", "--urdf", &file, "--locked", lock, "--state", "0,0,0",
    ]));
    assert!(e.contains("has 3 entries, urdf has 13"), "{e}");
    let e = error(&pfaff(&[
        "export", "--robot", "urdf", "--urdf", &file, "--locked", lock, "--format", "rust",
    ]));
    assert!(e.contains("runs at a padded compiled size"), "{e}");
}

#[test]
fn inputs_that_do_not_fit_and_bad_flags_are_errors_naming_them() {
    let tri = repo("tests/data/tricycle.urdf");
    let e = error(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--urdf",
        &tri,
        "--state",
        "0,0,0,0,0,0,0,0,0",
    ]));
    assert!(
        e.contains("inputs: 4 actuated joints for K = 2 pseudo-velocities"),
        "{e}"
    );
    let o = pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--urdf",
        &tri,
        "--actuated",
        "rear_left_wheel_joint,steering_joint",
        "--state",
        "0,0,0,0,0,0.2,0,1,0.5",
    ]);
    let v = json(&o);
    assert_eq!(
        v["input_names"],
        serde_json::json!(["tau_rear_left_wheel_joint", "tau_steering_joint"])
    );
    let e = error(&pfaff(&[
        "eval",
        "--robot",
        "paper-wmr",
        "--wheels",
        "a",
        "--state",
        "0,0,0,0,0",
    ]));
    assert!(
        e.contains("robot paper-wmr has no option \"wheels\""),
        "{e}"
    );
    let e = error(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--wheel-radius",
        "wheel_left_joint",
        "--state",
        "0,0,0,0,0,0,0",
    ]));
    assert!(
        e.contains("invalid --wheel-radius: \"wheel_left_joint\": expected NAME=R"),
        "{e}"
    );
    let e = error(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--wheels",
        "nope",
        "--state",
        "0,0,0,0,0,0,0",
    ]));
    assert!(
        e.contains("--wheels: joint 'nope' is not a movable joint"),
        "{e}"
    );
}

#[test]
fn pfaff_urdf_json_reports_the_wheels_and_rows_of_any_wheeled_file() {
    let v = json(&pfaff(&[
        "urdf",
        &repo("tests/data/urdf-corpus/pybullet_data/racecar/racecar.urdf"),
        "--json",
    ]));
    assert!(
        v["not_a_differential_drive"]
            .as_str()
            .unwrap()
            .contains("more than a differential drive")
    );
    assert_eq!(
        (v["N"].as_u64(), v["M"].as_u64(), v["K"].as_u64()),
        (Some(9), Some(7), Some(2))
    );
    let wheels = v["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), 4);
    for w in wheels {
        for key in ["joint", "radius", "spin_axis", "contact_point"] {
            assert!(w.get(key).is_some(), "{key}: {w}");
        }
    }
    let kept = v["constraints"]["kept"].as_array().unwrap();
    assert_eq!(kept.len(), 7);
    assert!(
        kept.iter()
            .all(|r| ["lateral", "rolling"].contains(&r["kind"].as_str().unwrap()))
    );
    let removed = v["constraints"]["removed"].as_array().unwrap();
    assert_eq!(
        removed[0]["reason"],
        "the same as the lateral row of 'left_rear_wheel_joint'"
    );
    assert_eq!(v["state_names"].as_array().unwrap().len(), 11);
    assert!(v["notes"].as_array().unwrap().iter().any(|n| {
        n.as_str()
            .unwrap()
            .starts_with("at q = 0 the rows have rank 6 < M = 7")
    }));
    // A differential drive keeps its WMR keys and gains the wheeled ones.
    let v = json(&pfaff(&[
        "urdf",
        &repo("data/urdf/turtlebot3_burger.urdf"),
        "--json",
    ]));
    assert!((v["r"].as_f64().unwrap() - 0.033).abs() < 1e-15);
    assert_eq!(
        (v["N"].as_u64(), v["M"].as_u64(), v["K"].as_u64()),
        (Some(5), Some(3), Some(2))
    );
}

/// Item 7 on the robots that need more than the default reading: the single-track car and the
/// tractor with three trailers (massless wheels: `M(q)` singular, `λ` by the null-space form)
/// and the MIT racecar with `--ackermann`. Runs of 30 s (rms over t ≥ 20 s); docs/wheels.md
/// has the 60-s table.
#[test]
fn the_car_the_trailers_and_the_ackermann_racecar_track_the_figure_eight() {
    let racecar = repo("tests/data/urdf-corpus/pybullet_data/racecar/racecar.urdf");
    let car = repo("data/urdf/car_typical.urdf");
    let trailers = repo("data/urdf/tractor_3_trailers.urdf");
    let runs: [(&str, Vec<&str>); 3] = [
        (
            "car",
            vec![
                "--urdf",
                &car,
                "--actuated",
                "rear_wheel_joint,steering_joint",
            ],
        ),
        ("trailers", vec!["--urdf", &trailers]),
        (
            "racecar",
            vec![
                "--urdf",
                &racecar,
                "--ackermann",
                "left_steering_hinge_joint,right_steering_hinge_joint",
                "--actuated",
                "left_rear_wheel_joint,left_steering_hinge_joint",
            ],
        ),
    ];
    for (name, flags) in runs {
        let out = dir(name);
        let out_s = out.display().to_string();
        let mut args = vec![
            "simulate", "--robot", "urdf", "--t-end", "30", "--out", &out_s,
        ];
        args.extend(flags);
        let o = pfaff(&args);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let s: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        for e in vector(&s["rms_e"]) {
            assert!(e <= 0.05, "{name}: rms over t ≥ 20 s: {s}");
        }
    }
}

#[test]
fn ackermann_and_parallel_linkages_are_reported_by_pfaff_urdf() {
    let racecar = repo("tests/data/urdf-corpus/pybullet_data/racecar/racecar.urdf");
    let hinges = "left_steering_hinge_joint,right_steering_hinge_joint";
    let v = json(&pfaff(&["urdf", &racecar, "--json", "--ackermann", hinges]));
    assert_eq!(
        (v["N"].as_u64(), v["M"].as_u64(), v["K"].as_u64()),
        (Some(8), Some(6), Some(2)),
        "{v}"
    );
    let notes = v["notes"].to_string();
    assert!(notes.contains("exact Ackermann relation"), "{notes}");
    assert!(
        !v["state_names"]
            .to_string()
            .contains("right_steering_hinge_joint"),
        "{v}"
    );
    let v = json(&pfaff(&["urdf", &racecar, "--json", "--parallel", hinges]));
    assert_eq!(v["base_mobility"].as_u64(), Some(0), "{v}");
    assert!(
        v["notes"].to_string().contains("only straight motion"),
        "{v}"
    );
    let e = error(&pfaff(&[
        "urdf",
        &racecar,
        "--json",
        "--ackermann",
        "left_steering_hinge_joint",
    ]));
    assert!(e.contains("it takes two, LEADER,FOLLOWER"), "{e}");
    // Neither reading succeeds: the error is the wheeled one, which the options are about.
    let e = error(&pfaff(&[
        "urdf",
        &racecar,
        "--json",
        "--ackermann",
        "left_rear_wheel_joint,right_steering_hinge_joint",
    ]));
    assert!(
        e.contains("'left_rear_wheel_joint' is not a steering hinge"),
        "{e}"
    );
    let e = error(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--urdf",
        &racecar,
        "--ackermann",
        "left_rear_wheel_joint,right_steering_hinge_joint",
        "--state",
        "0",
    ]));
    assert!(e.contains("--ackermann left_rear_wheel_joint,right_steering_hinge_joint: 'left_rear_wheel_joint' is not a steering hinge"), "{e}");
}

/// `--output`: a point of a link and joint angles. For the Burger, the point 0.2 m ahead of
/// `base_link` (at the root's origin, heading ψ) is `(x + 0.2 cos ψ, y + 0.2 sin ψ)`, by hand.
#[test]
fn a_given_output_tracks_a_point_of_a_named_link() {
    let state = "0.3,-0.2,0.7,0.1,0.4,0.5,-0.3";
    let v = json(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--output",
        "base_link@0.2:0:0",
        "--state",
        state,
    ]));
    let h = vector(&v["h"]);
    let (x, y, psi) = (0.3_f64, -0.2_f64, 0.7_f64);
    assert!((h[0] - (x + 0.2 * psi.cos())).abs() < 1e-12, "{h:?}");
    assert!((h[1] - (y + 0.2 * psi.sin())).abs() < 1e-12, "{h:?}");
    assert_eq!(
        v["output_names"],
        serde_json::json!(["base_link_x", "base_link_y"])
    );
    for (spec, want) in [
        ("nowhere@0:0:0", "no link 'nowhere'"),
        (
            "base_link@0.2:0:0,wheel_left_joint",
            "has 3 values for K = 2",
        ),
        ("base_link@a:b", "the point must be X:Y or X:Y:Z"),
        ("no_joint", "'no_joint': not a joint coordinate"),
    ] {
        let e = error(&pfaff(&[
            "eval", "--robot", "urdf", "--output", spec, "--state", state,
        ]));
        assert!(e.contains(want), "{spec}: {e}");
    }
    let e = error(&pfaff(&[
        "eval",
        "--robot",
        "urdf",
        "--output",
        "base_link@0.2:0:0",
        "--look-ahead",
        "0.3",
        "--state",
        state,
    ]));
    assert!(e.contains("the look-ahead would have no effect"), "{e}");
}
