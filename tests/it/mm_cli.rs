//! `pfaff eval --robot mobile-manipulator` and `pfaff simulate --robot mobile-manipulator`:
//! the JSON keys and values (by hand on the paper's robot as a URDF, eqs. 47–49 with wheel
//! spin), the closed loop on the real TurtleBot3 manipulator against the targets, and
//! bad input.

use std::process::Command;

use nalgebra::{Matrix2, Vector2};

fn pfaff(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .unwrap()
}

const PAPER_URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/robots/paper_wmr.urdf");
const MANIPULATOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/urdf/turtlebot3_manipulation.urdf"
);

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn vec_of(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn eval_on_the_paper_robot_matches_eqs_47_to_49_by_hand() {
    let (x0, y0, phi, v, w, l) = (1.0, -2.0, 0.4_f64, 0.8, -0.3, 0.1);
    let state = format!("{x0},{y0},{phi},{v},{w}");
    let j = json(&pfaff(&[
        "eval",
        "--robot",
        "mobile-manipulator",
        "--urdf",
        PAPER_URDF,
        "--state",
        &state,
    ]));
    let mut keys: Vec<&str> = j.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "B2",
            "C2",
            "D",
            "G2",
            "Lf2_h",
            "Lf_h",
            "M2",
            "det_D",
            "f_x",
            "g_x",
            "h",
            "input_names",
            "look_ahead",
            "output_names",
            "robot",
            "state_names"
        ]
    );
    assert_eq!(j["robot"], "mobile-manipulator");
    assert_eq!(j["look_ahead"], 0.1);
    assert_eq!(j["state_names"].as_array().unwrap().len(), 5);
    assert_eq!(j["input_names"][0], "tau_R");
    // eq. (52) robot, wheels spinning: m̄ = m + 2 I_w/r², Ī = I + 2 b² I_w/r².
    let (r, b, iw, m_c, d) = (0.15, 0.75, 0.005, 36.0, 0.3);
    let m2 = Matrix2::new(
        38.0 + 2.0 * iw / (r * r),
        0.0,
        0.0,
        19.995 + 2.0 * b * b * iw / (r * r),
    );
    let (s, c) = phi.sin_cos();
    let js = Matrix2::new(c, -l * s, s, l * c);
    let b2 = Matrix2::new(1.0 / r, 1.0 / r, b / r, -b / r);
    let a = -m2.try_inverse().unwrap() * Vector2::new(-m_c * d * w * w, m_c * d * v * w);
    let curvature = Vector2::new(-w * v * s - l * w * w * c, w * v * c - l * w * w * s);
    let want_h = [x0 + l * c, y0 + l * s];
    let want_lfh = js * Vector2::new(v, w);
    let want_lf2h = curvature + js * a;
    let want_d = js * m2.try_inverse().unwrap() * b2;
    for i in 0..2 {
        assert!((vec_of(&j["h"])[i] - want_h[i]).abs() < 1e-12);
        assert!((vec_of(&j["Lf_h"])[i] - want_lfh[i]).abs() < 1e-12);
        assert!(
            (vec_of(&j["Lf2_h"])[i] - want_lf2h[i]).abs() < 1e-10,
            "Lf2_h {i}"
        );
        for k in 0..2 {
            assert!((vec_of(&j["M2"][i])[k] - m2[(i, k)]).abs() < 1e-10);
            assert!(
                (vec_of(&j["D"][i])[k] - want_d[(i, k)]).abs() < 1e-12,
                "D {i}{k}"
            );
        }
    }
}

#[test]
fn eval_on_the_manipulator_has_the_arm_and_its_look_ahead() {
    let state = "0,0,0.3,0.1,-0.4,0.3,0.5,0.1,0.2,0,0,0,0";
    let j = json(&pfaff(&[
        "eval",
        "--robot",
        "mobile-manipulator",
        "--state",
        state,
    ]));
    let names: Vec<&str> = j["state_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        names[..7],
        ["x0", "y0", "phi", "joint1", "joint2", "joint3", "joint4"]
    );
    assert_eq!(names[7..9], ["v", "omega"]);
    let h = vec_of(&j["h"]);
    assert_eq!(h.len(), 6);
    assert!((h[0] - 0.1 * 0.3f64.cos()).abs() < 1e-15);
    assert_eq!(h[2..], [0.1, -0.4, 0.3, 0.5]);
    // The embedded file is the repository's file.
    let k = json(&pfaff(&[
        "eval",
        "--robot",
        "mobile-manipulator",
        "--urdf",
        MANIPULATOR,
        "--state",
        state,
    ]));
    assert_eq!(j, k);
    let l = json(&pfaff(&[
        "eval",
        "--robot",
        "mobile-manipulator",
        "--state",
        state,
        "--look-ahead",
        "0.25",
    ]));
    assert!((vec_of(&l["h"])[0] - 0.25 * 0.3f64.cos()).abs() < 1e-15);
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let o = pfaff(&["eval", "--robot", "mobile-manipulator", "--state", "1,2,3"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("state") && e.contains("13"), "{e}");
    let o = pfaff(&[
        "eval",
        "--robot",
        "mobile-manipulator",
        "--state",
        "0,0,0,0,0,0,0,0,0,0,0,0,0",
        "--look-ahead",
        "0",
    ]);
    assert!(!o.status.success());
    let dir = std::env::temp_dir().join("pfaff-mm-cli-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let toml = dir.join("bad.toml");
    std::fs::write(&toml, "[controller]\ngamma = 0.1\nbogus_key = 1\n").unwrap();
    let o = pfaff(&[
        "simulate",
        "--robot",
        "mobile-manipulator",
        "--scenario",
        toml.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("bogus_key"));
    // The arm's references: one per arm joint (4 here), not 2.
    std::fs::write(&toml, "[reference]\noffset = [0.0, 0.1]\n").unwrap();
    let o = pfaff(&[
        "simulate",
        "--robot",
        "mobile-manipulator",
        "--scenario",
        toml.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("reference.offset") && e.contains("2 entries"),
        "{e}"
    );
    // The old key names the new one's table in its message.
    std::fs::write(&toml, "[reference]\narm_offset = [0.0, 0.1, 0.2, 0.3]\n").unwrap();
    let o = pfaff(&[
        "simulate",
        "--robot",
        "mobile-manipulator",
        "--scenario",
        toml.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("arm_offset"));
}

#[test]
fn closed_loop_on_the_real_manipulator_meets_the_targets() {
    let dir = std::env::temp_dir().join("pfaff-mm-cli-run");
    let _ = std::fs::remove_dir_all(&dir);
    let o = pfaff(&[
        "simulate",
        "--robot",
        "mobile-manipulator",
        "--urdf",
        MANIPULATOR,
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["diverged"], false);
    let rms = vec_of(&s["rms_e"]);
    assert_eq!(rms.len(), 6);
    assert_eq!(vec_of(&s["max_e"]).len(), 6);
    assert!(s["saturation_fraction"].as_f64().unwrap() >= 0.0);
    // Issue targets: ≤ 0.05 m for the base point, ≤ 0.05 rad for each arm joint, t ≥ 20 s.
    assert!(rms[0] <= 0.05 && rms[1] <= 0.05, "base rms {rms:?}");
    assert!(rms[2..].iter().all(|e| *e <= 0.05), "arm rms {rms:?}");
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,x0,y0,phi,joint1,joint2,joint3,joint4,v,omega,joint1_dot"));
    for col in [
        "e_px",
        "e_joint4",
        "tau_R",
        "tau_joint4",
        "theta_hat6",
        "yr_py",
    ] {
        assert!(header.split(',').any(|h| h == col), "{col} missing");
    }
    assert_eq!(
        csv.lines().count(),
        6002,
        "header + 6001 rows (60 s at 0.01 s)"
    );
    for fig in ["path", "errors", "outputs", "extras", "lambda"] {
        for ext in ["png", "svg"] {
            let p = dir.join(format!("{fig}.{ext}"));
            assert!(
                std::fs::metadata(&p)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{p:?}"
            );
        }
    }
}

#[test]
fn wmr_only_flags_are_refused_for_the_mobile_manipulator() {
    let state = "0,0,0,0,0,0,0,0,0,0,0,0,0";
    for (extra, name) in [
        (["--t", "1.0"], "invalid t:"),
        (["--reference", "figure"], "reference"),
        (["--theta-hat", "1,1,1,1,1,1"], "theta_hat"),
    ] {
        let mut args = vec!["eval", "--robot", "mobile-manipulator", "--state", state];
        args.extend(extra);
        let o = pfaff(&args);
        assert!(!o.status.success(), "{extra:?} accepted");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(name),
            "{extra:?}"
        );
    }
    // --look-ahead is every built-in robot's option, the paper's WMR's too: h moves with it.
    let j = json(&pfaff(&[
        "eval",
        "--state",
        "1,2,0.3,0.5,-0.2",
        "--look-ahead",
        "0.2",
    ]));
    assert!((vec_of(&j["h"])[0] - (1.0 + 0.2 * 0.3f64.cos())).abs() < 1e-15);
}
