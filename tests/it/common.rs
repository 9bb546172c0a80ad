//! Shared test helpers: the spec's reference file and tolerance checks.
#![allow(dead_code, reason = "each test binary uses a subset")]

use serde_json::Value;

/// `tests/data/wmr_reference.json`: the symbolic reference values of spec S-8
/// (`docs/model.md` §10), copied verbatim into the repository; provenance in
/// `tests/data/README.md`.
pub(crate) fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/wmr_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference file")).expect("json")
}

/// All numbers of a JSON value, flattened row-major.
pub(crate) fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        other => panic!("not numeric: {other}"),
    }
}

/// `|a − b| ≤ rel · |b| + abs` entry by entry, with a message naming the key.
pub(crate) fn assert_close(key: &str, got: &[f64], want: &[f64], rel: f64, abs: f64) {
    assert_eq!(
        got.len(),
        want.len(),
        "{key}: length {} vs {}",
        got.len(),
        want.len()
    );
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let tol = rel * w.abs() + abs;
        assert!(
            (g - w).abs() <= tol,
            "{key}[{i}]: got {g:e}, want {w:e}, |diff| {:e} > {tol:e}",
            (g - w).abs()
        );
    }
}

/// A built-in robot with its default table.
pub(crate) fn robot(name: &str) -> Box<dyn pfaff::registry::RobotInstance> {
    pfaff::registry::Registry::builtin()
        .build(name, &Default::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A built-in scenario of a built-in robot.
pub(crate) fn scenario(robot_name: &str, scenario: &str) -> pfaff::scenario::Scenario {
    robot(robot_name).scenario(Some(scenario)).unwrap()
}

/// A scenario from TOML text (robot from the text, else paper-wmr).
pub(crate) fn scenario_from_toml(
    text: &str,
) -> Result<
    (
        Box<dyn pfaff::registry::RobotInstance>,
        pfaff::scenario::Scenario,
    ),
    pfaff::Error,
> {
    pfaff::registry::Registry::builtin().load_text(
        text,
        "test.toml",
        "test",
        None,
        None,
        &Default::default(),
    )
}

/// A CSV file as its header and rows of numbers.
pub(crate) fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|f| f.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Asserts `a` equals `b` to `1e-12` of `max(|b|, 1)`, naming `what`.
pub(crate) fn close_1e12(what: &str, a: f64, b: f64) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1.0),
        "{what}: {a:e} vs {b:e} (difference {:e})",
        (a - b).abs()
    );
}
