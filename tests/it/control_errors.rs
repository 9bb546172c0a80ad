//! Public paths return typed errors and never panic: non-finite states and estimates, a
//! singular `D̂`, and the `pfaff eval` command line (bad arguments fail with a message naming
//! the problem; good ones print every key of the reference file with its values).

use std::process::{Command, Output};

use crate::common::{assert_close, numbers, reference};
use nalgebra::{Matrix2, Vector5, Vector6};
use pfaff::control::{
    AdaptationError, AdaptiveController, BoxProjection, ControlError, Lissajous, Reduced,
    TrackingGains, decoupling_diagnostic, invert_decoupling, lie_derivatives, ultimate_bound,
};
use pfaff::model::{AtTheta, OnConfiguration};
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams, WmrRegressor, WmrTheta};
use serde_json::Value;

#[test]
fn non_finite_state_is_named_by_index() {
    let model = WmrTheta::new(&WmrParams::PAPER);
    let at = AtTheta::<_, 3, 6>::new(&model, WmrParams::PAPER.theta());
    let wmr = Wmr::paper();
    let motor = wmr.params().motor().unwrap();
    let reduced = Reduced::new(&wmr, &motor);
    let out = OnConfiguration(&LookAhead::PAPER);
    for index in 0..5 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
            x[index] = bad;
            for err in [
                lie_derivatives(&at, &out, &x).unwrap_err(),
                lie_derivatives(&reduced, &out, &x).unwrap_err(),
            ] {
                match err {
                    ControlError::NonFiniteInput {
                        what,
                        index: i,
                        value,
                    } => {
                        assert_eq!((what, i), ("state x", index));
                        assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad));
                        let msg = err.to_string();
                        assert!(
                            msg.contains("state x") && msg.contains(&format!("index {index}")),
                            "{msg}"
                        );
                    }
                    other => panic!("{other:?}"),
                }
            }
        }
    }
}

#[test]
fn non_finite_estimate_and_measurement_are_rejected() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::SaturationAware, true).unwrap();
    let reg = WmrRegressor::new(&p, &LookAhead::PAPER);
    for index in 0..6 {
        let mut th = pfaff::paper::theta_hat0(&p);
        th[index] = f64::NAN;
        let r =
            AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(&model, &LookAhead::PAPER, reg, cfg, th);
        assert!(
            matches!(r, Err(ControlError::NonFiniteInput { what: "theta_hat0", index: i, .. }) if i == index),
            "{r:?}"
        );
    }
    let ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &LookAhead::PAPER,
        reg,
        cfg,
        pfaff::paper::theta_hat0(&p),
    )
    .unwrap();
    let x = Vector5::new(1.0, 2.0, f64::INFINITY, 0.5, -0.2);
    let r = ctl.evaluate(0.0, &x, &Lissajous::TEXT);
    assert!(
        matches!(
            r,
            Err(ControlError::NonFiniteInput {
                what: "measured state",
                index: 2,
                ..
            })
        ),
        "{r:?}"
    );
}

/// `D̂ = k₁ J S [[θ̂₁, θ̂₁], [θ̂₃, −θ̂₃]]` (spec S-5) is singular for `θ̂₁ = 0` or `θ̂₃ = 0`.
#[test]
fn singular_d_hat_is_a_typed_error() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    // No projection: its box would (rightly) reject these initial estimates first.
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, false).unwrap();
    for index in [0, 2] {
        let mut th = p.theta();
        th[index] = 0.0;
        let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &LookAhead::PAPER,
            WmrRegressor::new(&p, &LookAhead::PAPER),
            cfg,
            th,
        )
        .unwrap();
        let x = Vector5::new(2.5, 6.0, -0.5, 0.1, 0.0);
        let r = ctl.evaluate(0.0, &x, &Lissajous::TEXT);
        assert!(
            matches!(
                r,
                Err(ControlError::SingularDecoupling { which: "D_hat", .. })
            ),
            "{r:?}"
        );
        let r = ctl.step(0.0, &x, &Lissajous::TEXT, 0.02);
        assert!(
            matches!(
                r,
                Err(ControlError::SingularDecoupling { which: "D_hat", .. })
            ),
            "{r:?}"
        );
        assert_eq!(
            *ctl.theta_hat(),
            th,
            "a failed step must not change the estimate"
        );
    }
    // And with projection the same estimate is refused up front.
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, true).unwrap();
    let mut th = p.theta();
    th[0] = 0.0;
    let r = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &LookAhead::PAPER,
        WmrRegressor::new(&p, &LookAhead::PAPER),
        cfg,
        th,
    );
    assert!(
        matches!(r, Err(ControlError::InvalidGain { ref name, .. }) if name == "theta_hat0"),
        "{r:?}"
    );
}

// ---------------------------------------------------------------------------------------
// the `pfaff eval` command line

fn pfaff(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .expect("run pfaff")
}

fn assert_fails_naming(args: &[&str], needles: &[&str]) {
    let out = pfaff(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{args:?}: {n:?} not in {stderr:?}");
    }
}

#[test]
fn bad_command_lines_fail_with_a_message() {
    assert_fails_naming(
        &["eval", "--state", "1,2,3"],
        &["state", "expected 5", "got 3"],
    );
    assert_fails_naming(
        &["eval", "--state", "1,2,x,0,0"],
        &["--state", "entry 3", "not a number"],
    );
    assert_fails_naming(
        &["eval", "--state", "1,2,inf,0,0"],
        &["--state", "entry 3", "not finite"],
    );
    assert_fails_naming(
        &["eval", "--state", "1,2,NaN,0,0"],
        &["--state", "entry 3", "not finite"],
    );
    assert_fails_naming(
        &["eval", "--state", "1,2,3,0,0", "--theta-hat", "1,2"],
        &["theta_hat", "expected 6", "got 2"],
    );
    assert_fails_naming(
        &["eval", "--state", "1,2,3,0,0", "--theta-hat", "0,1,1,1,1,1"],
        &["theta_hat", "θ̂1 = 0", "1/(m r)", "> 0"],
    );
    // A tiny but physical θ̂₁ still reaches the conditioning rule: D̂ is refused as singular.
    assert_fails_naming(
        &[
            "eval",
            "--state",
            "1,2,3,0,0",
            "--theta-hat",
            "1e-300,1,1,1,1,1",
        ],
        &["D_hat", "singular", "θ̂₁ θ̂₃ = 0"],
    );
    assert_fails_naming(
        &["eval", "--state", "1,2,3,0,0", "--t", "NaN"],
        &["invalid --t", "not finite"],
    );
}

const KEYS: [&str; 25] = [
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

fn eval_json(args: &[&str]) -> Value {
    let out = pfaff(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {stderr}");
    serde_json::from_slice(&out.stdout).expect("pfaff eval prints JSON")
}

fn case(name: &str) -> Value {
    let r = reference();
    r["test_cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap()
        .clone()
}

fn assert_matches_case(got: &Value, want: &Value) {
    let name = want["name"].as_str().unwrap();
    for key in KEYS {
        assert!(got.get(key).is_some(), "{name}: key {key} missing");
        assert_close(
            &format!("{name}.{key}"),
            &numbers(&got[key]),
            &numbers(&want[key]),
            1e-12,
            1e-13,
        );
    }
}

fn csv(v: &Value) -> String {
    numbers(v)
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// Defaults: `θ̂ = θ̂(0)`, `t = 0`, the text reference: case B of the reference file.
#[test]
fn eval_at_the_initial_state_reproduces_case_b() {
    let got = eval_json(&["eval", "--state", "2.5,6,-0.5235987755982988,0,0"]);
    assert_matches_case(&got, &case("B_initial_state"));
}

#[test]
fn eval_with_time_and_estimate_reproduces_case_c() {
    let c = case("C_near_reference_unsaturated");
    let (state, theta_hat) = (csv(&c["inputs"]["x"]), csv(&c["inputs"]["theta_hat"]));
    let got = eval_json(&[
        "eval",
        "--t",
        "2",
        "--theta-hat",
        &theta_hat,
        "--state",
        &state,
    ]);
    assert_matches_case(&got, &c);
}

/// Spec S-6: the figure reference `(x_g, y_g, R) = (2.5, 5.5, 2.5)` has `y_r(0) = (2.5, 5.5)`,
/// so `e = h − y_r = (2.5 + 0.1 cos(−π/6) − 2.5, 6 + 0.1 sin(−π/6) − 5.5) = (0.0866…, 0.45)`.
#[test]
fn eval_with_the_figure_reference() {
    let got = eval_json(&[
        "eval",
        "--state",
        "2.5,6,-0.5235987755982988,0,0",
        "--reference",
        "figure",
    ]);
    let phi = -std::f64::consts::FRAC_PI_6;
    let want = [0.1 * phi.cos(), 0.5 + 0.1 * phi.sin()];
    assert_close("e (figure)", &numbers(&got["e"]), &want, 1e-12, 1e-15);
    assert!((want[0] - 0.0866025403784).abs() < 1e-12 && (want[1] - 0.45).abs() < 1e-15);
    // The model keys do not depend on the reference.
    let b = case("B_initial_state");
    assert_close("h", &numbers(&got["h"]), &numbers(&b["h"]), 1e-12, 1e-13);
    let th = Vector6::from_vec(numbers(&got["theta_hat_dot_sigma0"]));
    assert!(th.iter().all(|v| v.is_finite()));
}

// ---------------------------------------------------------------------------------------
// Regression tests for library bugs found while writing this suite (now fixed).

fn non_finite_matrices() -> [Matrix2<f64>; 3] {
    [
        Matrix2::new(f64::NAN, 1.0, 1.0, 1.0),
        Matrix2::new(f64::INFINITY, 1.0, 1.0, 1.0),
        Matrix2::from_element(f64::NAN),
    ]
}

#[test]
fn non_finite_decoupling_matrix_is_a_typed_error() {
    for d in non_finite_matrices() {
        let r = invert_decoupling(&d, "D", 1e12);
        assert!(r.is_err(), "{d}: {r:?}");
        let diag = decoupling_diagnostic(&d);
        assert!(
            !diag.sigma_min.is_finite() || !diag.condition.is_finite(),
            "{diag:?}"
        );
    }
}

/// `AdaptiveController::new` accepts any finite `θ̂(0)`; `θ̂ = 1e308` makes `D̂` infinite.
#[test]
fn huge_finite_estimate_is_a_typed_error() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let th = Vector6::repeat(1e308);
    let x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, true).unwrap();
    let reg = WmrRegressor::new(&p, &LookAhead::PAPER);
    let ctl =
        AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(&model, &LookAhead::PAPER, reg, cfg, th)
            .unwrap();
    let r = ctl.evaluate(0.0, &x, &Lissajous::TEXT);
    assert!(r.is_err(), "{r:?}");
    let r = pfaff::eval::control_report(
        &Wmr::paper(),
        &LookAhead::PAPER,
        &x,
        &th,
        0.0,
        &Lissajous::TEXT,
    );
    assert!(r.is_err());
}

/// At `x₀ = 10³⁰⁶ m` every input is finite, but `Wᵀε` overflows to ∞ and `Γ (Wᵀε)` has
/// `0 · ∞ = NaN` entries.
#[test]
fn overflowing_adaptation_rate_is_a_typed_error() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, false).unwrap();
    let reg = WmrRegressor::new(&p, &LookAhead::PAPER);
    let th0 = pfaff::paper::theta_hat0(&p);
    let mut ctl =
        AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(&model, &LookAhead::PAPER, reg, cfg, th0)
            .unwrap();
    let far = Vector5::new(1e306, 25.0, 0.0, 0.0, 0.0);
    let r = ctl.step(0.0, &far, &Lissajous::TEXT, 0.02);
    assert!(
        r.is_err() || ctl.theta_hat().iter().all(|v| v.is_finite()),
        "step returned Ok and left theta_hat = {}",
        ctl.theta_hat()
    );
    // Whatever happened, the next step at an ordinary state must not panic.
    let _ = ctl.step(
        0.02,
        &Vector5::new(2.5, 6.0, 0.0, 0.0, 0.0),
        &Lissajous::TEXT,
        0.02,
    );
}

/// `θ̂₁ = θ̂₃ = 10⁻³⁰⁰` makes `D̂` tiny but well conditioned, and a robot `10²⁰ m` from the
/// reference makes `η` huge: `u_cmd = D̂⁻¹ (η − L_f²ĥ)` overflows to `±∞`, which saturation
/// would clip to a finite `±u_max` with a finite `W` and `θ̂̇`. The step must still refuse,
/// naming `ua_cmd`, and leave the state unchanged — with the hand-written and the AD regressor.
#[test]
fn infinite_u_cmd_hidden_by_saturation_is_a_typed_error() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let cfg =
        pfaff::paper::controller_config(0.1, AdaptationError::SaturationAware, false).unwrap();
    assert!(cfg.u_max.is_some(), "the paper's settings saturate");
    let mut th = p.theta();
    th[0] = 1e-300;
    th[2] = 1e-300;
    let x = Vector5::new(1e20, 2.0, 0.3, 0.5, -0.2);
    let check = |r: Result<pfaff::control::ControlStep<2, 6>, ControlError>| {
        assert!(
            matches!(r, Err(ControlError::NonFinite { what: "ua_cmd" })),
            "{r:?}"
        );
    };
    let mut hand = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &LookAhead::PAPER,
        WmrRegressor::new(&p, &LookAhead::PAPER),
        cfg,
        th,
    )
    .unwrap();
    check(hand.evaluate(0.0, &x, &Lissajous::TEXT));
    check(hand.step(0.0, &x, &Lissajous::TEXT, 0.02));
    assert_eq!(*hand.theta_hat(), th);
    let mut ad = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &LookAhead::PAPER,
        pfaff::control::AdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER),
        cfg,
        th,
    )
    .unwrap();
    check(ad.step(0.0, &x, &Lissajous::TEXT, 0.02));
    assert_eq!(*ad.theta_hat(), th);
    assert_eq!(
        ad.zeta(),
        (&nalgebra::Vector2::zeros(), &nalgebra::Vector2::zeros())
    );
}

/// The hand-written `W` with one NaN entry.
struct NanEntry(WmrRegressor);

impl pfaff::model::Regressor<5, 2, 2, 6> for NanEntry {
    fn regressor(
        &self,
        x: &Vector5<f64>,
        ua: &nalgebra::Vector2<f64>,
    ) -> nalgebra::SMatrix<f64, 2, 6> {
        let mut w = self.0.regressor(x, ua);
        w[(1, 4)] = f64::NAN;
        w
    }
}

/// A non-finite `W` is refused whether the rate reads it (eq. 13 as printed: the NaN reaches
/// `θ̂̇`) or not (a dead-zone wide enough that the rate is `0` without reading `W`, so only
/// the controller's own test of `W` can see it).
#[test]
fn non_finite_regressor_is_a_typed_error_with_and_without_a_dead_zone() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let plain = pfaff::paper::controller_config(0.1, AdaptationError::Paper, true).unwrap();
    let mut dead = plain;
    dead.law = dead.law.with_dead_zone(1e9).unwrap();
    let x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
    for cfg in [plain, dead] {
        let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &LookAhead::PAPER,
            NanEntry(WmrRegressor::new(&p, &LookAhead::PAPER)),
            cfg,
            pfaff::paper::theta_hat0(&p),
        )
        .unwrap();
        let r = ctl.step(0.0, &x, &Lissajous::TEXT, 0.02);
        assert!(
            matches!(
                r,
                Err(ControlError::NonFinite {
                    what: "adaptation rate theta_hat_dot (or W)"
                })
            ),
            "{r:?}"
        );
        assert_eq!(*ctl.theta_hat(), pfaff::paper::theta_hat0(&p));
    }
}

#[test]
fn projection_does_not_invent_values_for_nan() {
    let proj = BoxProjection::<6>::floors(&[(0, 0.01), (2, 0.01)]).unwrap();
    let out = proj.apply(&Vector6::repeat(f64::NAN));
    assert!(out.iter().all(|v| v.is_nan()), "NaN mapped to {out}");
}

#[test]
fn ultimate_bound_rejects_a_non_finite_gamma() {
    let g = Matrix2::new(f64::NAN, 0.0, 0.0, 1.0);
    let r = ultimate_bound(&TrackingGains::<2>::paper(), &g, 0.1, 1.0, 1.0, 1.0);
    assert!(matches!(r, Err(ControlError::InvalidGain { .. })), "{r:?}");
}
