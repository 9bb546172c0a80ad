//! Issue 4 outcomes: exact tracking with exact knowledge, reproducibility, long-run stability,
//! scenario validation, and the command-line outputs.

use std::path::PathBuf;
use std::process::Command;

use pfaff::scenario::{Scenario, ScenarioError};
use pfaff::sim::{ControllerKind, csv_header, simulate, write_run};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pfaff-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// θ̂ = θ, no friction, disturbance or noise, adaptation off: the closed loop is the designed
/// linear system ë + β₁ ė + β₂ e = 0 (eq. 21 with W θ̃ = δ = 0), apart from the saturated start
/// and the Euler discretization, so after 20 s the error is far below 1e-3 m.
#[test]
fn exact_model_tracks_to_a_millimetre_on_both_setups() {
    for mut s in [Scenario::paper_text(), Scenario::paper_figure()] {
        s.controller.theta_hat0_factors = [1.0; 6];
        s.controller.adaptation = false;
        s.friction.enabled = false;
        s.disturbance.enabled = false;
        s.noise.enabled = false;
        for kind in [ControllerKind::Afl, ControllerKind::RobustAfl] {
            let r = simulate(&s, kind).unwrap();
            assert!(!r.summary.diverged, "{}: {:?}", s.name, r.failure);
            assert!(
                r.summary.max_e1 <= 1e-3 && r.summary.max_e2 <= 1e-3,
                "{}: max e = ({}, {})",
                s.name,
                r.summary.max_e1,
                r.summary.max_e2
            );
            // θ̂ did not move.
            let theta = s.robot.theta();
            for (a, b) in r.summary.theta_hat_final.iter().zip(theta.iter()) {
                assert_eq!(a, b);
            }
        }
    }
}

#[test]
fn same_seed_gives_byte_identical_csv_and_another_seed_does_not() {
    let s = Scenario {
        t_end: 30.0,
        ..Scenario::paper_figure()
    };
    let (a, b, c) = (temp_dir("seed-a"), temp_dir("seed-b"), temp_dir("seed-c"));
    write_run(&a, &simulate(&s, ControllerKind::RobustAfl).unwrap()).unwrap();
    write_run(&b, &simulate(&s, ControllerKind::RobustAfl).unwrap()).unwrap();
    let mut other = s.clone();
    other.noise.seed += 1;
    write_run(&c, &simulate(&other, ControllerKind::RobustAfl).unwrap()).unwrap();
    let read = |d: &PathBuf| std::fs::read(d.join("trajectory.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
    assert_ne!(read(&a), read(&c));
    let text = String::from_utf8(read(&a)).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "t,x0,y0,phi,v,omega,yr1,yr2,e1,e2,uR,uL,theta_hat1,theta_hat2,theta_hat3,theta_hat4,theta_hat5,theta_hat6,lambda1"
    );
    assert_eq!(header.split(',').count(), csv_header().len());
    // 30 s at 0.02 s: rows for t = 0, 0.02, …, 30.
    assert_eq!(text.lines().count(), 1 + 1501);
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn six_hundred_seconds_in_the_default_configuration_stay_finite() {
    for base in [Scenario::paper_text(), Scenario::paper_figure()] {
        let s = Scenario {
            t_end: 600.0,
            ..base
        };
        for kind in [ControllerKind::Afl, ControllerKind::RobustAfl] {
            let r = simulate(&s, kind).unwrap();
            assert!(!r.summary.diverged, "{} {kind:?}: {:?}", s.name, r.failure);
            assert_eq!(r.trajectory.len(), 30001);
            assert!(
                r.trajectory
                    .x
                    .iter()
                    .flatten()
                    .chain(r.trajectory.theta_hat.iter().flatten())
                    .all(|v| v.is_finite())
            );
            eprintln!(
                "600 s {} {kind:?}: rms_e_last40 = {:.4}, |theta_hat| = {:.3}",
                s.name, r.summary.rms_e_last40, r.summary.theta_hat_norm_final
            );
            // Bounded, not small: over 600 s both laws' estimates wander (σ leaks θ̂ towards 0,
            // σ = 0 drifts), and the error grows to tenths of a metre (docs/paper-results.md).
            assert!(
                r.summary.rms_e_last40 < 3.0,
                "{} {kind:?}: rms_e_last40 = {}",
                s.name,
                r.summary.rms_e_last40
            );
        }
    }
}

#[test]
fn malformed_scenarios_get_typed_errors_naming_the_field() {
    let cases: [(&str, &str); 8] = [
        ("[controller]\ngama = [1.0]\n", "gama"),
        ("t_end = \"long\"\n", "t_end"),
        ("dt = -0.1\n", "dt"),
        (
            "[noise]\nstd = [0.01, 0.01, 0.005, 0.01, -1.0]\n",
            "noise.std[4]",
        ),
        ("[controller]\nalpha = 7.0\n", "controller.alpha"),
        ("[reference]\nr = 0.0\n", "reference.r"),
        ("[robot]\nr = -0.15\n", "robot"),
        ("bogus_key = 1\n", "bogus_key"),
    ];
    for (text, field) in cases {
        let err = Scenario::from_toml(text, "test.toml").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(field), "{text:?}: {msg}");
        match (&err, field) {
            (ScenarioError::Toml { .. }, "gama" | "t_end" | "bogus_key") => {}
            (ScenarioError::Invalid { field: f, .. }, _) => assert_eq!(f, field),
            other => panic!("{text:?}: unexpected {other:?}"),
        }
    }
    assert!(matches!(
        Scenario::load("no-such-scenario"),
        Err(ScenarioError::Unknown { .. })
    ));
    assert!(matches!(
        Scenario::load("/nonexistent/x.toml"),
        Err(ScenarioError::Io { .. })
    ));
    // A valid partial file: absent keys take the spec's values.
    let s = Scenario::from_toml(
        "name = \"short\"\nt_end = 10.0\n[reference]\nwr = 0.03\n",
        "ok.toml",
    )
    .unwrap();
    assert_eq!(
        (s.t_end, s.reference.wr, s.reference.r, s.dt),
        (10.0, 0.03, 7.5, 0.02)
    );
}

#[test]
fn simulate_and_sweep_commands_write_their_outputs() {
    let dir = temp_dir("cli");
    let scen = dir.join("short.toml");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        &scen,
        "t_end = 25.0\n[reference]\nxg = 2.5\nyg = 5.5\nr = 2.5\n",
    )
    .unwrap();
    let out = dir.join("run");
    let st = Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args([
            "simulate",
            "--scenario",
            scen.to_str().unwrap(),
            "--controller",
            "afl",
            "--integrator",
            "rk4",
            "--seed",
            "7",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "rms_e1",
        "rms_e2",
        "max_e1",
        "max_e2",
        "rms_e_last40",
        "theta_hat_final",
        "theta_hat_norm_final",
        "saturation_fraction",
        "diverged",
        "max_abs_lambda",
        "min_slip_margin",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary.as_object().unwrap().len(), 11);
    let sweep = dir.join("sweep");
    let st = Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args([
            "sweep",
            "--scenario",
            scen.to_str().unwrap(),
            "--seed-start",
            "3",
            "--seed-count",
            "4",
            "--out",
            sweep.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let csv = std::fs::read_to_string(sweep.join("seeds_3_6.csv")).unwrap();
    let seeds: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(seeds, ["3", "4", "5", "6"]);
    let agg: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sweep.join("aggregate_3_6.json")).unwrap())
            .unwrap();
    let rms = agg
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["metric"] == "rms_e1")
        .unwrap();
    assert_eq!(rms["count"], 4);
    assert!(rms["min"].as_f64().unwrap() <= rms["mean"].as_f64().unwrap());
    // Bad flag values: typed message, non-zero exit, no panic.
    let st = Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(["simulate", "--dt", "-1", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        !st.status.success() && err.contains("dt") && !err.contains("panicked"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
