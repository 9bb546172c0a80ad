//! `pfaff urdf` and `--urdf` on the real files: the paper's robot as a URDF gives the
//! built-in robot's numbers; the TurtleBot loads; a malformed file is a typed error.

use std::process::Command;

fn pfaff(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .unwrap()
}

const PAPER_URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/robots/paper_wmr.urdf");
const BURGER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/urdf/turtlebot3_burger.urdf"
);

#[test]
fn urdf_json_has_the_issue_keys_and_the_paper_values() {
    let o = pfaff(&["urdf", PAPER_URDF, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Eq. (52) and the totals of spec S-4: m = 38, I = 19.995.
    for (k, want) in [
        ("r", 0.15),
        ("b", 0.75),
        ("d", 0.3),
        ("m_c", 36.0),
        ("m_w", 1.0),
        ("i_c", 15.625),
        ("i_w", 0.005),
        ("i_m", 0.0025),
        ("m", 38.0),
        ("i", 19.995),
    ] {
        let got = v[k].as_f64().unwrap_or_else(|| panic!("key {k}"));
        assert!((got - want).abs() < 1e-12, "{k}: {got} vs {want}");
    }
    assert_eq!(v["wheel_joints"].as_array().unwrap().len(), 2);
    let b = pfaff(&["urdf", BURGER, "--json"]);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let v: serde_json::Value = serde_json::from_slice(&b.stdout).unwrap();
    assert!((v["r"].as_f64().unwrap() - 0.033).abs() < 1e-12);
    assert!(
        v["wheel_joints"][0]
            .as_str()
            .unwrap()
            .contains("wheel_right_joint")
    );
}

#[test]
fn eval_with_the_paper_urdf_equals_the_built_in_robot() {
    let state = "1,2,0.3,0.5,-0.2";
    let a = pfaff(&["eval", "--state", state]);
    let b = pfaff(&["eval", "--state", state, "--urdf", PAPER_URDF]);
    assert!(
        a.status.success() && b.status.success(),
        "{}",
        String::from_utf8_lossy(&b.stderr)
    );
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&a.stdout).unwrap(),
        serde_json::from_slice(&b.stdout).unwrap(),
    );
    let flat = |v: &serde_json::Value| -> Vec<f64> {
        fn go(v: &serde_json::Value, out: &mut Vec<f64>) {
            match v {
                serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
                serde_json::Value::Array(a) => a.iter().for_each(|x| go(x, out)),
                serde_json::Value::Object(o) => o.values().for_each(|x| go(x, out)),
                _ => {}
            }
        }
        let mut out = Vec::new();
        go(v, &mut out);
        out
    };
    let (fa, fb) = (flat(&a), flat(&b));
    assert_eq!(fa.len(), fb.len());
    for (x, y) in fa.iter().zip(&fb) {
        assert!((x - y).abs() <= 1e-10 * (1.0 + x.abs()), "{x} vs {y}");
    }
    let sim_dir = std::env::temp_dir().join(format!("pfaff-urdf-sim-{}", std::process::id()));
    let sim = pfaff(&[
        "simulate",
        "--scenario",
        "paper-figure",
        "--t-end",
        "5",
        "--urdf",
        BURGER,
        "--out",
        &sim_dir.display().to_string(),
    ]);
    assert!(
        sim.status.success(),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    let _ = std::fs::remove_dir_all(&sim_dir);
}

#[test]
fn malformed_urdf_is_a_typed_error_not_a_panic() {
    let dir = std::env::temp_dir().join(format!("pfaff-urdf-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.urdf");
    std::fs::write(&bad, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    for args in [
        vec!["urdf", bad.to_str().unwrap()],
        vec![
            "eval",
            "--state",
            "0,0,0,0,0",
            "--urdf",
            bad.to_str().unwrap(),
        ],
        vec!["urdf", "/nonexistent.urdf"],
    ] {
        let o = pfaff(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains("pfaff: error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// xacro source (the real ROBOTIS Burger original) is refused with the "expand it first"
/// message, naming the file, by `pfaff urdf` and by `--urdf`; exit code non-zero, no panic.
#[test]
fn xacro_file_is_refused_with_expand_it_first() {
    let xacro = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/urdf/turtlebot3_burger.urdf.xacro"
    );
    for args in [
        vec!["urdf", xacro],
        vec!["urdf", xacro, "--json"],
        vec!["eval", "--state", "0,0,0,0,0", "--urdf", xacro],
    ] {
        let o = pfaff(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(
            err.contains(
                "turtlebot3_burger.urdf.xacro is a xacro file (line 6: <xacro:arg> element)"
            ) && err.contains("expand it first: `xacro in.urdf.xacro > out.urdf`"),
            "{args:?}: {err}"
        );
    }
}
