//! `pfaff dynamics` on the real TurtleBot3 manipulator against Pinocchio 4.1
//! (`tests/data/pinocchio_turtlebot3_manipulation.json`, from `bench/peers/pinocchio_dynamics.py`).

use std::process::Command;

const MANIPULATOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/urdf/turtlebot3_manipulation.urdf"
);
const REFERENCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/pinocchio_turtlebot3_manipulation.json"
);

fn pfaff(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .unwrap()
}

/// `NAME=VAL,...` with full-precision values.
fn assignment(map: &serde_json::Value) -> String {
    map.as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| format!("{k}={:?}", v.as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",")
}

fn max_diff(a: &serde_json::Value, b: &serde_json::Value) -> f64 {
    match (a, b) {
        (serde_json::Value::Array(x), serde_json::Value::Array(y)) => {
            assert_eq!(x.len(), y.len());
            x.iter()
                .zip(y)
                .map(|(p, q)| max_diff(p, q))
                .fold(0.0, f64::max)
        }
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
            assert_eq!(x.len(), y.len());
            x.iter()
                .map(|(k, p)| max_diff(p, &y[k]))
                .fold(0.0, f64::max)
        }
        _ => (a.as_f64().unwrap() - b.as_f64().unwrap()).abs(),
    }
}

#[test]
fn dynamics_json_matches_pinocchio() {
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(REFERENCE).unwrap()).unwrap();
    let s = &r["states"][3];
    let (q, v) = (assignment(&s["q"]), assignment(&s["v"]));
    let o = pfaff(&["dynamics", MANIPULATOR, "--q", &q, "--v", &v, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut keys: Vec<&str> = out
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "M",
            "com",
            "coriolis",
            "frames",
            "g",
            "joints",
            "total_mass",
            "warnings"
        ]
    );
    assert_eq!(out["warnings"], serde_json::json!([]));
    assert_eq!(out["joints"], r["joints"]);
    for key in ["M", "g", "coriolis", "frames", "total_mass", "com"] {
        let d = max_diff(&out[key], &s[key]);
        assert!(d <= 1e-10, "{key}: {d:e}");
    }
}

#[test]
fn unknown_joint_is_an_error_naming_it() {
    let o = pfaff(&["dynamics", MANIPULATOR, "--q", "joint1=0.1,elbow_typo=0.2"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("elbow_typo"), "{err}");
}

#[test]
fn human_summary_lists_the_coordinates() {
    let o = pfaff(&["dynamics", MANIPULATOR]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("gripper_left_joint") && text.contains("total mass"),
        "{text}"
    );
}

/// xacro source is refused with the "expand it first" message, exit code non-zero, no panic.
#[test]
fn xacro_file_is_refused_with_expand_it_first() {
    let xacro = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/robots/tests/data/diff_drive.urdf.xacro"
    );
    let o = pfaff(&["dynamics", xacro]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains("diff_drive.urdf.xacro is a xacro file (line 9: <xacro:arg> element)")
            && err.contains("expand it first"),
        "{err}"
    );
}
