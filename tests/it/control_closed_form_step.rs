//! The hand-written closed-form control step (used by the benchmarks) against the spec's
//! reference values, and against the generic AD controller on random states.

use crate::common::{assert_close, numbers, reference};
use nalgebra::{Vector2, Vector5, Vector6};
use pfaff::control::{AdRegressor, AdaptationError, AdaptiveController, Lissajous, Reference};
use pfaff::robots::wmr::closed_form::{ClosedForm, StepSettings};
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrTheta};

fn settings(sigma: f64) -> StepSettings {
    StepSettings {
        beta1: 6.0,
        beta2: 9.0,
        alpha: 3.0,
        gamma: Vector6::from(pfaff::paper::GAMMA_DIAG),
        sigma,
        u_max: 24.0,
        floors: [0.01, 0.01],
        dt: 0.02,
    }
}

#[test]
fn benchmark_settings_are_the_spec_gains() {
    // The bench and the report time the closed form with these; they must be spec S-6's.
    assert_eq!(pfaff::paper::closed_form_settings(0.1, 0.02), settings(0.1));
}

#[test]
fn closed_form_step_matches_reference() {
    let p = WmrParams::PAPER;
    let cf = ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: 0.1,
    };
    for case in reference()["test_cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let inp = &case["inputs"];
        let x = Vector5::from_vec(numbers(&inp["x"]));
        let th = Vector6::from_vec(numbers(&inp["theta_hat"]));
        let yr = [
            Vector2::from_vec(numbers(&inp["yr"])),
            Vector2::from_vec(numbers(&inp["yr_dot"])),
            Vector2::from_vec(numbers(&inp["yr_ddot"])),
        ];
        let s = cf.control_step(&x, &yr, &th, &settings(0.1));
        assert_close(
            &format!("{name}.ua_cmd"),
            s.ua_cmd.as_slice(),
            &numbers(&case["ua_cmd"]),
            1e-12,
            1e-13,
        );
        assert_close(
            &format!("{name}.ua_sat"),
            s.ua_sat.as_slice(),
            &numbers(&case["ua_sat"]),
            1e-12,
            1e-13,
        );
        assert_close(
            &format!("{name}.W"),
            s.w.transpose().as_slice(),
            &numbers(&case["W_at_ua_sat"]),
            1e-12,
            1e-13,
        );
        assert_close(
            &format!("{name}.eps"),
            s.eps.as_slice(),
            &numbers(&case["eps"]),
            1e-12,
            1e-13,
        );
        assert_close(
            &format!("{name}.thd"),
            s.theta_hat_dot.as_slice(),
            &numbers(&case["theta_hat_dot_sigma"]),
            1e-12,
            1e-13,
        );
    }
}

#[test]
fn closed_form_step_equals_generic_step_on_random_states() {
    use rand::{RngExt, SeedableRng};
    let p = WmrParams::PAPER;
    let out = LookAhead::PAPER;
    let cf = ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: out.l,
    };
    let model = WmrTheta::new(&p);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    for _ in 0..200 {
        let x = Vector5::from_fn(|i, _| match i {
            0 | 1 => rng.random_range(-20.0..20.0),
            2 => rng.random_range(-3.2..3.2),
            _ => rng.random_range(-1.5..1.5),
        });
        let th = p.theta().map(|t| t * rng.random_range(0.3..3.0));
        let t = rng.random_range(0.0..140.0);
        let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, true).unwrap();
        let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &out,
            AdRegressor::<_, _, 3>::new(&model, &out),
            cfg,
            th,
        )
        .unwrap();
        let step = ctl.step(t, &x, &Lissajous::TEXT, 0.02).unwrap();
        let r = Lissajous::TEXT.sample(t);
        let c = cf.control_step(&x, &[r.y, r.y_dot, r.y_ddot], &th, &settings(0.1));
        assert_close(
            "ua_cmd",
            step.ua_cmd.as_slice(),
            c.ua_cmd.as_slice(),
            1e-10,
            1e-10,
        );
        assert_close("W", step.w.as_slice(), c.w.as_slice(), 1e-12, 1e-12);
        assert_close(
            "theta_hat_dot",
            step.theta_hat_dot.as_slice(),
            c.theta_hat_dot.as_slice(),
            1e-10,
            1e-12,
        );
        assert_close(
            "theta_hat_next",
            ctl.theta_hat().as_slice(),
            c.theta_hat_next.as_slice(),
            1e-10,
            1e-12,
        );
    }
}
