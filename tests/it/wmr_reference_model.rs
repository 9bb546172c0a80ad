//! Every model and Lie-derivative quantity of `pfaff eval` against the spec's symbolic
//! reference values (`tests/data/wmr_reference.json`, spec S-8 in `docs/model.md`; provenance in
//! `tests/data/README.md`) at its three states, to 1e-12.

use crate::common::{assert_close, numbers, reference};
use nalgebra::{Vector5, Vector6};
use pfaff::eval::model_report;
use pfaff::robots::wmr::{LookAhead, Wmr};

const KEYS: [&str; 13] = [
    "M2",
    "C2",
    "B2",
    "f_x",
    "g_x",
    "h",
    "Lf_h",
    "Lf2_h",
    "D",
    "det_D",
    "Lf2_h_hat",
    "D_hat",
    "det_D_hat",
];

#[test]
fn model_quantities_match_reference_at_all_cases() {
    let r = reference();
    let cases = r["test_cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let x = Vector5::from_vec(numbers(&case["inputs"]["x"]));
        let th = Vector6::from_vec(numbers(&case["inputs"]["theta_hat"]));
        let report = model_report(&Wmr::paper(), &LookAhead::PAPER, &x, &th).unwrap();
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

#[test]
fn true_theta_of_the_paper_matches_reference() {
    let r = reference();
    let theta = pfaff::robots::wmr::WmrParams::PAPER.theta();
    assert_close(
        "theta_true",
        theta.as_slice(),
        &numbers(&r["theta_true"]),
        1e-14,
        0.0,
    );
    let p = pfaff::robots::wmr::WmrParams::PAPER;
    assert_close(
        "m",
        &[p.total_mass()],
        &[r["derived"]["m"].as_f64().unwrap()],
        1e-15,
        0.0,
    );
    assert_close(
        "I",
        &[p.total_inertia()],
        &[r["derived"]["I"].as_f64().unwrap()],
        1e-15,
        0.0,
    );
    assert_close(
        "X",
        p.shaft_map().transpose().as_slice(),
        &numbers(&r["derived"]["X"]),
        1e-15,
        0.0,
    );
}
