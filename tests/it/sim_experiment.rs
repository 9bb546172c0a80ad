//! Issue 4 outcomes: exact tracking with exact knowledge, reproducibility, long-run stability,
//! scenario validation, and the command-line outputs.

use std::path::PathBuf;
use std::process::Command;

use pfaff::registry::Registry;
use pfaff::runner::write_run;
use pfaff::scenario::{ControllerKind, ScenarioError};

use crate::common::{robot, scenario, scenario_from_toml};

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
    for reference in ["", "[reference]\nxg = 2.5\nyg = 5.5\nr = 2.5\n"] {
        let text = format!(
            "[robot]\nfriction = {{ enabled = false }}\ndisturbance = {{ enabled = false }}\n\
             [controller]\ntheta_hat0_factors = 1.0\nadaptation = false\n[noise]\nenabled = false\n{reference}"
        );
        let (wmr, s) = scenario_from_toml(&text).unwrap();
        let theta = pfaff::registry::PaperWmr::paper().unwrap().params().theta();
        for kind in [ControllerKind::Afl, ControllerKind::RobustAfl] {
            let r = wmr.simulate(&s, kind).unwrap();
            assert!(!r.summary.diverged, "{reference}: {:?}", r.failure);
            let (e1, e2) = (r.summary.max_e[0], r.summary.max_e[1]);
            assert!(
                e1 <= 1e-3 && e2 <= 1e-3,
                "{reference}: max e = ({e1}, {e2})"
            );
            // θ̂ did not move.
            for (a, b) in r.summary.theta_hat_final.iter().zip(theta.iter()) {
                assert_eq!(a, b);
            }
        }
    }
}

#[test]
fn same_seed_gives_byte_identical_csv_and_another_seed_does_not() {
    let wmr = robot("paper-wmr");
    let mut s = scenario("paper-wmr", "paper-figure");
    s.t_end = 30.0;
    let (a, b, c) = (temp_dir("seed-a"), temp_dir("seed-b"), temp_dir("seed-c"));
    let run = wmr.simulate(&s, ControllerKind::RobustAfl).unwrap();
    write_run(&a, &run).unwrap();
    write_run(&b, &wmr.simulate(&s, ControllerKind::RobustAfl).unwrap()).unwrap();
    let mut other = s.clone();
    other.noise.seed += 1;
    write_run(
        &c,
        &wmr.simulate(&other, ControllerKind::RobustAfl).unwrap(),
    )
    .unwrap();
    let read = |d: &PathBuf| std::fs::read(d.join("trajectory.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
    assert_ne!(read(&a), read(&c));
    let text = String::from_utf8(read(&a)).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "t,x0,y0,phi,v,omega,yr_px,yr_py,e_px,e_py,uR,uL,theta_hat1,theta_hat2,theta_hat3,theta_hat4,theta_hat5,theta_hat6,lambda1"
    );
    assert_eq!(header.split(',').collect::<Vec<_>>(), run.columns);
    // 30 s at 0.02 s: rows for t = 0, 0.02, …, 30.
    assert_eq!(text.lines().count(), 1 + 1501);
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn six_hundred_seconds_in_the_default_configuration_stay_finite() {
    let wmr = robot("paper-wmr");
    for name in ["paper-text", "paper-figure"] {
        let mut s = scenario("paper-wmr", name);
        s.t_end = 600.0;
        for kind in [ControllerKind::Afl, ControllerKind::RobustAfl] {
            let r = wmr.simulate(&s, kind).unwrap();
            assert!(!r.summary.diverged, "{} {kind:?}: {:?}", s.name, r.failure);
            assert_eq!(r.len(), 30001);
            assert!(r.rows().flatten().all(|v| v.is_finite()));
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
    let cases: [(&str, &str); 10] = [
        ("[controller]\ngama = [1.0]\n", "controller.gama"),
        ("t_end = \"long\"\n", "t_end"),
        ("dt = -0.1\n", "dt"),
        (
            "[noise]\nstd = [0.01, 0.01, 0.005, 0.01, -1.0]\n",
            "noise.std[4]",
        ),
        ("[controller]\nalpha = 7.0\n", "controller"),
        ("[reference]\nr = -1.0\n", "reference.r"),
        ("[robot]\nr = -0.15\n", "robot.params"),
        ("bogus_key = 1\n", "bogus_key"),
        // Too long is refused like too short (it used to be cut silently).
        ("initial_state = [1, 2, 0.3, 0, 0, 99]\n", "initial_state"),
        (
            "[controller]\ngamma = [1, 1, 1, 1, 1, 1, 1, 1]\n",
            "controller.gamma",
        ),
    ];
    let wmr = robot("paper-wmr");
    for (text, field) in cases {
        let err = match scenario_from_toml(text) {
            Err(e) => e,
            // Sizes are checked when the scenario meets the robot.
            Ok((_, s)) => wmr.simulate(&s, ControllerKind::RobustAfl).expect_err(text),
        };
        let msg = err.to_string();
        assert!(msg.contains(field), "{text:?}: {msg}");
        assert!(!msg.contains('\n'), "{text:?}: one line: {msg}");
        match &err {
            pfaff::Error::Scenario(ScenarioError::Invalid { field: f, .. }) => {
                assert_eq!(f, field, "{text:?}")
            }
            other => panic!("{text:?}: unexpected {other:?}"),
        }
    }
    let reg = Registry::builtin();
    let none = Default::default();
    let default = pfaff::scenario::Overrides::default();
    assert!(matches!(
        reg.load(Some("no-such-scenario"), None, &none, &default),
        Err(pfaff::Error::Scenario(ScenarioError::Unknown { .. }))
    ));
    assert!(matches!(
        reg.load(Some("/nonexistent/x.toml"), None, &none, &default),
        Err(pfaff::Error::Scenario(ScenarioError::Io { .. }))
    ));
    // A valid partial file: absent keys take the spec's values.
    let (_, s) =
        scenario_from_toml("name = \"short\"\nt_end = 10.0\n[reference]\nwr = 0.03\n").unwrap();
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
    let mut keys: Vec<&str> = summary
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    let mut want = [
        "robot",
        "outputs",
        "rms_e",
        "max_e",
        "rms_e_last40",
        "saturation_fraction",
        "diverged",
        "theta_hat_final",
        "theta_hat_norm_final",
        "max_abs_lambda",
        "wheel_loads",
        "min_slip_margin",
        "mu",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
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
        .find(|a| a["metric"] == "rms_e_px")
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
