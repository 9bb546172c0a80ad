//! Every control quantity of `pfaff eval` against the spec's reference at its three states.

use crate::common::{assert_close, numbers, reference};
use nalgebra::{Vector5, Vector6};
use pfaff::control::Lissajous;
use pfaff::eval::control_report;
use pfaff::robots::wmr::{LookAhead, Wmr};

const KEYS: [&str; 12] = [
    "e",
    "e_dot",
    "eta",
    "eps",
    "ua_cmd",
    "ua_sat",
    "W_at_ua_sat",
    "W_at_ua_cmd",
    "theta_hat_dot_sigma0",
    "theta_hat_dot_sigma",
    "ua_cmd_with_exact_theta",
    "ua_cmd_variant_P5_theta6_known",
];

#[test]
fn control_quantities_match_reference_at_all_cases() {
    let r = reference();
    for case in r["test_cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let x = Vector5::from_vec(numbers(&case["inputs"]["x"]));
        let th = Vector6::from_vec(numbers(&case["inputs"]["theta_hat"]));
        let t = case["inputs"]["t"].as_f64().unwrap();
        let report = control_report(
            &Wmr::paper(),
            &LookAhead::PAPER,
            &x,
            &th,
            t,
            &Lissajous::TEXT,
        )
        .unwrap();
        let got = serde_json::to_value(&report).unwrap();
        for key in KEYS {
            assert_close(
                &format!("{name}.{key}"),
                &numbers(&got[key]),
                &numbers(&case[key]),
                1e-12,
                1e-13,
            );
        }
    }
}

/// The state every control-step benchmark times (`pfaff::bench::wmr_timing_case`) is the
/// reference file's case C, which the peers in `bench/peers/` time.
#[test]
fn the_benchmarks_time_the_reference_files_case_c() {
    let r = reference();
    let case = &r["test_cases"][2];
    assert_eq!(case["name"].as_str(), Some("C_near_reference_unsaturated"));
    let (x, t, th) = pfaff::bench::wmr_timing_case();
    assert_close("x", x.as_slice(), &numbers(&case["inputs"]["x"]), 0.0, 0.0);
    assert_eq!(Some(t), case["inputs"]["t"].as_f64());
    let th_ref = numbers(&case["inputs"]["theta_hat"]);
    assert_close("theta_hat", th.as_slice(), &th_ref, 1e-15, 0.0);
}
