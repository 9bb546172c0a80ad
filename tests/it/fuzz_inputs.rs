//! Property-based fuzzing of the facade's text inputs: the one TOML scenario loader
//! (`Registry::load_text`, every robot) and the command line's number lists
//! (`cli::parse::parse_vector`, `cli::dynamics_cmd::assignments`). On any input each returns
//! `Ok` or a typed error whose message names the input, never panics, and what it accepts
//! holds its contract (counts, finiteness, bounded step count, TOML round trip).
//!
//! Inputs, [`CASES`] per target per run (`PFAFF_FUZZ_CASES` overrides): arbitrary strings, lossy
//! UTF-8 of arbitrary bytes, strings shaped like the input (`key = value` lines, number lists),
//! and mutated copies of every robot's built-in scenario and `data/scenarios/*.toml`
//! (`crates/robots/tests/support/mutate.rs`). Run:
//! `cargo test --test it fuzz_inputs -- --nocapture` (each target prints its count and time).
//! The named `#[test]`s at the end hold the minimal input of each fault class found.

#[path = "../../crates/robots/tests/support/mutate.rs"]
mod mutate;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use pfaff::cli::dynamics_cmd::assignments;
use pfaff::cli::parse::parse_vector;
use pfaff::registry::Registry;
use pfaff::robots::multibody::{MultibodyModel, MultibodyOptions};
use pfaff::scenario::{MAX_STEPS, MAX_SUBSTEPS, Overrides, ScenarioError};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

/// Cases per target per run (issue 11: at least 10⁴).
const CASES: u32 = 10_000;

const MM_TOML: &str = include_str!("../../data/scenarios/mobile-manipulator.toml");
const MANIPULATOR: &str = include_str!("../../data/urdf/turtlebot3_manipulation.urdf");

fn config() -> ProptestConfig {
    let cases = std::env::var("PFAFF_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CASES);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Runs the cases of `strategy` through `check` (panics are caught, minimised and reported by
/// proptest); prints the count, how many `check` accepted, and the time.
fn fuzz<S: Strategy>(name: &str, strategy: S, check: impl Fn(S::Value) -> bool) {
    let (cases, accepted) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let start = Instant::now();
    let result = TestRunner::new(config()).run(&strategy, |v| {
        cases.fetch_add(1, Ordering::Relaxed);
        if check(v) {
            accepted.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    });
    eprintln!(
        "fuzz_inputs {name}: {} inputs ({} accepted), {:.2} s",
        cases.load(Ordering::Relaxed),
        accepted.load(Ordering::Relaxed),
        start.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

fn load(text: &str) -> Result<(String, pfaff::scenario::Scenario), pfaff::Error> {
    thread_local! {
        static REGISTRY: Registry = Registry::builtin();
    }
    REGISTRY.with(|r| {
        r.load_text(text, "fuzz.toml", "fuzz", None, None, &Default::default())
            .map(|(robot, s)| (robot.info().name, s))
    })
}

/// An accepted scenario (any robot) has a bounded step count and a safe name, its values
/// pass validation, and its TOML text reads back equal for the same robot; an error is
/// one line naming the input.
fn check_scenario(text: &str) -> bool {
    match load(text) {
        Ok((robot, s)) => {
            assert!((s.t_end / s.dt).round() <= MAX_STEPS);
            assert!((1..=MAX_SUBSTEPS).contains(&s.substeps));
            assert!(!s.name.is_empty() && !s.name.contains('/'));
            s.validate().expect("an accepted scenario is valid");
            let again = s.to_toml().expect("an accepted scenario serializes");
            let again = format!("robot = {robot:?}\n{again}");
            let (r2, back) = load(&again).expect("and reads back");
            assert_eq!(r2, robot);
            assert_eq!(back, s);
            true
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.is_empty());
            assert!(!msg.contains('\n'), "one line: {msg}");
            if matches!(e, pfaff::Error::Scenario(ScenarioError::Toml { .. })) {
                assert!(msg.starts_with("fuzz.toml"), "{msg}");
            }
            false
        }
    }
}

/// `parse_vector` with `n` entries: `Ok` has exactly `n` finite numbers; the error names `what`.
fn check_vector(text: &str, n: usize) -> bool {
    match parse_vector("--state", text, n) {
        Ok(v) => {
            assert_eq!(v.len(), n);
            assert!(v.iter().all(|x| x.is_finite()));
            assert_eq!(text.split(',').count(), n);
            true
        }
        Err(e) => {
            assert!(e.to_string().contains("--state"), "{e}");
            false
        }
    }
}

/// `assignments` on the TurtleBot3 manipulator's tree: `Ok` has one finite value per
/// coordinate; the error names the option.
fn check_assignments(model: &MultibodyModel, text: &str) -> bool {
    match assignments(model, "q", text) {
        Ok(v) => {
            assert_eq!(v.len(), model.nv());
            assert!(v.iter().all(|x| x.is_finite()));
            true
        }
        Err(e) => {
            assert!(e.to_string().contains("--q"), "{e}");
            false
        }
    }
}

/// The scenario texts to mutate: every robot's built-in scenario written out (with its
/// robot's name), and the shipped file.
fn scenario_seeds() -> Vec<String> {
    let reg = Registry::builtin();
    let mut seeds = Vec::new();
    for name in [
        "paper-wmr",
        "car",
        "trailers-1",
        "trailers-3",
        "mobile-manipulator",
    ] {
        let r = reg
            .build(name, &Default::default())
            .expect("built-in robot");
        for s in r.info().scenarios {
            let sc = r.scenario(Some(&s)).expect("built-in scenario");
            seeds.push(format!(
                "robot = {name:?}\n{}",
                sc.to_toml().expect("built-in serializes")
            ));
        }
    }
    seeds.push(MM_TOML.to_owned());
    seeds
}

/// `key = value` lines with the scenarios' keys and values of every kind.
fn toml_shaped() -> impl Strategy<Value = String> {
    let key = proptest::sample::select(
        &[
            "name",
            "t_end",
            "dt",
            "substeps",
            "integrator",
            "initial_state",
            "look_ahead",
            "urdf",
            "seed",
            "std",
            "enabled",
            "r",
            "wr",
            "beta1",
            "alpha",
            "gamma",
            "sigma",
            "u_max",
            "theta_min",
            "theta_max",
            "theta_hat0",
            "theta_hat0_factors",
            "offset",
            "amplitude",
            "projection",
            "error",
            "regressor",
            "m_c",
            "wheel_spin",
        ][..],
    );
    let value = prop_oneof![
        "-?[0-9]{1,4}(\\.[0-9]{0,3})?(e-?[0-9]{1,3})?",
        proptest::sample::select(
            &[
                "nan",
                "inf",
                "-inf",
                "true",
                "\"\"",
                "\"..\"",
                "\"a/b\"",
                "\"rk4\"",
                "\"paper\"",
                "\"car\"",
                "\"trailers-2\"",
                "\"mobile-manipulator\"",
                "[]",
                "[1.0, 2.0]",
                "[nan]",
                "{}",
                "18446744073709551615",
                "-1",
                "1e308",
                "0",
                "1979-05-27"
            ][..]
        )
        .prop_map(str::to_owned),
        "\\[(-?[0-9]\\.?[0-9]?, ?){0,8}\\]",
    ];
    let table = proptest::sample::select(
        &[
            "",
            "[reference]\n",
            "[controller]\n",
            "[noise]\n",
            "[robot]\n",
            "[robot.plant]\n",
            "[robot.friction]\n",
            "[robot.disturbance]\n",
            "[robot.motor]\n",
            "[slip]\n",
        ][..],
    );
    proptest::collection::vec((table, key, value), 0..10).prop_map(|lines| {
        lines
            .into_iter()
            .map(|(t, k, v)| format!("{t}{k} = {v}\n"))
            .collect()
    })
}

#[test]
fn scenario_arbitrary_strings() {
    fuzz("Scenario: arbitrary strings", any::<String>(), |s| {
        check_scenario(&s)
    });
}

#[test]
fn scenario_arbitrary_bytes() {
    let bytes = proptest::collection::vec(any::<u8>(), 0..1024);
    fuzz("Scenario: arbitrary bytes", bytes, |b| {
        check_scenario(&String::from_utf8_lossy(&b))
    });
}

#[test]
fn scenario_toml_shaped() {
    fuzz("Scenario: TOML-shaped", toml_shaped(), |s| {
        check_scenario(&s)
    });
}

#[test]
fn scenario_mutated() {
    let seeds = scenario_seeds();
    let input = (0..seeds.len(), mutate::mutations());
    fuzz("Scenario: mutated files", input, |(k, ms)| {
        check_scenario(&mutate::apply(&seeds[k], &ms))
    });
}

#[test]
fn parse_vector_arbitrary_strings() {
    fuzz(
        "parse_vector: arbitrary strings",
        (any::<String>(), 0..8usize),
        |(s, n)| check_vector(&s, n),
    );
}

#[test]
fn parse_vector_number_lists() {
    let item = prop_oneof![
        4 => "-?[0-9]{0,3}(\\.[0-9]{0,3})?(e[-+]?[0-9]{1,3})?",
        1 => proptest::sample::select(&mutate::BAD_NUMBERS[..]).prop_map(str::to_owned),
        1 => any::<f64>().prop_map(|x| x.to_string()),
    ];
    let list = (proptest::collection::vec(item, 0..8), " ?, ?");
    fuzz(
        "parse_vector: number lists",
        (list, 0..8usize),
        |((items, sep), n)| check_vector(&items.join(&sep), n),
    );
}

#[test]
fn assignments_arbitrary_strings() {
    let model = MultibodyModel::from_urdf_str(MANIPULATOR, &MultibodyOptions::default())
        .expect("the shipped manipulator loads");
    fuzz("assignments: arbitrary strings", any::<String>(), |s| {
        check_assignments(&model, &s)
    });
}

#[test]
fn assignments_name_value_lists() {
    let model = MultibodyModel::from_urdf_str(MANIPULATOR, &MultibodyOptions::default())
        .expect("the shipped manipulator loads");
    let name = prop_oneof![
        proptest::sample::select(model.coordinate_names().to_vec()),
        "[a-z0-9_ ]{0,8}",
    ];
    let value = prop_oneof![
        "-?[0-9]{0,3}(\\.[0-9]{0,3})?",
        proptest::sample::select(&mutate::BAD_NUMBERS[..]).prop_map(str::to_owned),
    ];
    let item = (name, "=?=?", value).prop_map(|(n, eq, v)| format!("{n}{eq}{v}"));
    fuzz(
        "assignments: NAME=VAL lists",
        proptest::collection::vec(item, 0..8),
        |items| check_assignments(&model, &items.join(",")),
    );
}

// Regression tests, one per fault class found (minimal inputs).

/// Fault class "step count overflow": `t_end / dt` of 10³⁰⁰ / 10⁻³⁰⁰ was accepted, and the
/// simulators' `(t_end / dt).round() as usize` saturates to `usize::MAX`, whose `+ 1` overflows
/// (a panic with debug assertions; without, an unbounded loop). Now refused by name, from a
/// file and from the command line's `--t-end`/`--dt` overrides alike; so is `substeps` beyond
/// [`MAX_SUBSTEPS`].
#[test]
fn regression_step_count_is_bounded() {
    let field_of = |e: pfaff::Error| match e {
        pfaff::Error::Scenario(ScenarioError::Invalid { field, reason }) => (field, reason),
        other => panic!("{other:?}"),
    };
    for text in ["t_end = 1e300\ndt = 1e-300\n", "t_end = 1e9\ndt = 1e-3\n"] {
        for robot in ["", "robot = \"mobile-manipulator\"\n", "robot = \"car\"\n"] {
            let (field, reason) = field_of(load(&format!("{robot}{text}")).unwrap_err());
            assert!(
                field == "dt" && reason.contains("controller periods"),
                "{field}: {reason}"
            );
        }
    }
    let o = Overrides {
        t_end: Some(1e300),
        dt: Some(1e-300),
        ..Overrides::default()
    };
    // From the command line's overrides the error names the flag.
    for robot in [None, Some("mobile-manipulator")] {
        let e = Registry::builtin()
            .load(None, robot, &Default::default(), &o)
            .err()
            .unwrap();
        match e {
            pfaff::Error::Scenario(ScenarioError::Argument { flag, reason }) => {
                assert!(
                    flag == "--dt" && reason.contains("controller periods"),
                    "{flag}: {reason}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(load("substeps = 18446744073709551615\n").is_err());
    let (field, _) = field_of(load("substeps = 10001\n").unwrap_err());
    assert_eq!(field, "substeps");
    // The edge is accepted: 10⁷ periods.
    assert!(load("t_end = 1e5\ndt = 0.01\n").is_ok());
}

/// Fault class "non-finite numbers accepted by the mobile-manipulator scenario" (found as
/// `nan` in the shipped file's `arm_offset`): per-entry lists and gains are checked for
/// finiteness whatever the robot's size, and refused by name.
#[test]
fn regression_scenario_lists_and_gains_must_be_finite() {
    for (text, field) in [
        ("[reference]\noffset = [nan, -0.3]\n", "reference.offset[0]"),
        (
            "[reference]\nfrequency = [0.1, inf]\n",
            "reference.frequency[1]",
        ),
        ("initial_state = [0.0, -inf]\n", "initial_state[1]"),
        (
            "[controller]\nbeta1 = [nan, 9.0, 3.0]\n",
            "controller.beta1[0]",
        ),
        ("[controller]\ngamma = inf\n", "controller.gamma"),
    ] {
        for robot in ["", "robot = \"mobile-manipulator\"\n"] {
            let e = load(&format!("{robot}{text}")).unwrap_err();
            assert!(
                matches!(&e, pfaff::Error::Scenario(ScenarioError::Invalid { field: f, .. }) if f == field),
                "{text}: {e:?}"
            );
        }
    }
}

/// Fault class "a name that leaves the output folder": `name = ".."` was accepted and the run
/// is written under `out/simulate/<name>/`. Every robot's scenario now refuses it.
#[test]
fn regression_scenario_name_cannot_leave_the_output_folder() {
    for text in [
        "name = \"..\"\n",
        "name = \".\"\n",
        "name = \"a/b\"\n",
        "name = \"\"\n",
    ] {
        for robot in ["", "robot = \"mobile-manipulator\"\n"] {
            let e = load(&format!("{robot}{text}")).unwrap_err();
            assert!(
                matches!(&e, pfaff::Error::Scenario(ScenarioError::Invalid { field, .. }) if field == "name"),
                "{e:?}"
            );
        }
    }
}
