//! The generated control step (issue 10, part 4): the committed `src/generated/
//! wmr_control_step.rs` is what regenerating gives; it computes what the generic controller
//! ([`AdaptiveController`] with the AD regressor) computes, to 1e-12, step after step in closed
//! loop and at random states (saturated and not); errors are the generic controller's.
//!
//! Regenerate the committed file with `PFAFF_REGENERATE=1 cargo test --test it generated_step`.

use nalgebra::{Vector2, Vector5};
use pfaff::control::{
    AdRegressor, AdaptationError, AdaptiveController, ControlError, Lissajous, Reference,
    control_step_generic,
};
use pfaff::generated::{
    CONTROL_INPUTS, GeneratedWmrController, output_entries, paper_config, step_input,
    trace_wmr_control_step, wmr, wmr_control_module,
};
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrTheta};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng as StdRng;

use crate::common::close_1e12 as close;

const ERRORS: [AdaptationError; 2] = [AdaptationError::SaturationAware, AdaptationError::Paper];

#[test]
fn committed_module_is_what_regenerating_gives() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/generated/wmr_control_step.rs"
    );
    let fresh = wmr_control_module().unwrap();
    if std::env::var_os("PFAFF_REGENERATE").is_some() {
        std::fs::write(path, &fresh).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == fresh,
        "src/generated/wmr_control_step.rs is stale: regenerate with \
         `PFAFF_REGENERATE=1 cargo test --test it generated_step`"
    );
    // Straight-line code: no loops, no calls but f64's own functions, no allocation.
    for word in [
        "for ", "while ", "loop ", "Vec", "vec!", "Box", "match ", "if ",
    ] {
        assert!(!fresh.contains(word), "generated code contains {word:?}");
    }
}

/// Random inputs in the generated layout: states around the paper's workspace, `θ̂` within a
/// factor 3 of `θ`, some `ζ`, references with accelerations large enough to saturate.
fn random_inputs(rng: &mut StdRng) -> [f64; 22] {
    let theta = WmrParams::PAPER.theta();
    let mut x = [0.0; 22];
    x[0] = rng.random_range(-20.0..20.0);
    x[1] = rng.random_range(-20.0..20.0);
    x[2] = rng.random_range(-7.0..7.0);
    x[3] = rng.random_range(-1.5..1.5);
    x[4] = rng.random_range(-2.0..2.0);
    for i in 0..6 {
        x[5 + i] = theta[i] * rng.random_range(0.3..3.0);
    }
    // Now and then θ̂₁, θ̂₃ just above their projection floors (0.01), so that the update
    // crosses them.
    if rng.random_range(0.0..1.0) < 0.3 {
        x[5] = 0.01 + rng.random_range(0.0..1e-4);
        x[7] = 0.01 + rng.random_range(0.0..1e-4);
    }
    for v in &mut x[11..15] {
        *v = rng.random_range(-0.2..0.2);
    }
    // The reference near the output point (look-ahead 0.1 m), moderate speed and acceleration.
    x[15] = x[0] + 0.1 * x[2].cos() + rng.random_range(-2.0..2.0);
    x[16] = x[1] + 0.1 * x[2].sin() + rng.random_range(-2.0..2.0);
    for v in &mut x[17..21] {
        *v = rng.random_range(-1.5..1.5);
    }
    x[21] = rng.random_range(0.001..0.05);
    x
}

#[test]
fn generated_equals_the_generic_step_and_the_trace_at_random_inputs() {
    let params = WmrParams::PAPER;
    let model = WmrTheta::new(&params);
    let out = LookAhead::PAPER;
    let mut rng = StdRng::seed_from_u64(10);
    for error in ERRORS {
        let config = paper_config(error).unwrap();
        let export = trace_wmr_control_step(&params, out.l, &config).unwrap();
        let (mut saturated, mut floored) = (0, 0);
        for _ in 0..2000 {
            let x = random_inputs(&mut rng);
            let generic = control_step_generic::<f64, _, _, 3, 2, 6, 5>(
                &model,
                &out,
                &config,
                &step_input(&x),
            );
            assert!(generic.well_conditioned);
            let want = output_entries(&generic);
            let mut got = [0.0; 20];
            let ok = match error {
                AdaptationError::SaturationAware => wmr::paper_wmr_control_step(&x, &mut got),
                AdaptationError::Paper => wmr::paper_wmr_control_step_paper_error(&x, &mut got),
            };
            assert!(ok, "the condition guard fails at {x:?}");
            let traced: Vec<f64> = export.eval(&x).unwrap().concat();
            for k in 0..20 {
                close(&format!("generated out[{k}]"), got[k], want[k]);
                close(&format!("trace-then-evaluate out[{k}]"), traced[k], want[k]);
            }
            saturated += usize::from(generic.ua_sat != generic.ua_cmd);
            floored +=
                usize::from(generic.theta_hat_next[0] == 0.01 || generic.theta_hat_next[2] == 0.01);
        }
        // Both sides of the saturation and of the projection were exercised.
        assert!(saturated > 200 && saturated < 1800, "{saturated} saturated");
        assert!(floored > 20 && floored < 1900, "{floored} projected");
    }
    assert_eq!(CONTROL_INPUTS.len(), 22);
}

#[test]
fn generic_step_equals_the_adaptive_controller() {
    // The generic function with T = f64 against AdaptiveController::step (AD regressor): the
    // same ua and θ̂, ζ updates to 1e-12 at random inputs.
    let params = WmrParams::PAPER;
    let model = WmrTheta::new(&params);
    let out = LookAhead::PAPER;
    let mut rng = StdRng::seed_from_u64(11);
    for error in ERRORS {
        let config = paper_config(error).unwrap();
        for _ in 0..500 {
            let x = random_inputs(&mut rng);
            let input = step_input(&x);
            let g = control_step_generic::<f64, _, _, 3, 2, 6, 5>(&model, &out, &config, &input);
            let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::with_state(
                &model,
                &out,
                AdRegressor::<_, _, 3>::new(&model, &out),
                config,
                input.theta_hat,
                input.zeta,
                input.zeta_dot,
            )
            .unwrap();
            let fixed = Fixed(input.reference);
            let s = ctl.step(0.0, &input.x, &fixed, input.dt).unwrap();
            let pairs = [
                ("ua_cmd", s.ua_cmd.as_slice(), g.ua_cmd.as_slice()),
                ("ua_sat", s.ua_sat.as_slice(), g.ua_sat.as_slice()),
                (
                    "theta_hat_dot",
                    s.theta_hat_dot.as_slice(),
                    g.theta_hat_dot.as_slice(),
                ),
                (
                    "theta_hat_next",
                    ctl.theta_hat().as_slice(),
                    g.theta_hat_next.as_slice(),
                ),
                ("zeta", ctl.zeta().0.as_slice(), g.zeta_next.as_slice()),
                (
                    "zeta_dot",
                    ctl.zeta().1.as_slice(),
                    g.zeta_dot_next.as_slice(),
                ),
            ];
            for (name, a, b) in pairs {
                for (a, b) in a.iter().zip(b) {
                    close(name, *a, *b);
                }
            }
        }
    }
}

/// A reference that returns one fixed sample.
struct Fixed([Vector2<f64>; 3]);

impl Reference<2> for Fixed {
    fn sample(&self, _t: f64) -> pfaff::control::ReferenceSample<2> {
        pfaff::control::ReferenceSample {
            y: self.0[0],
            y_dot: self.0[1],
            y_ddot: self.0[2],
        }
    }
}

#[test]
fn generated_controller_follows_the_generic_controller_in_closed_loop() {
    // 3000 steps (60 s) of the paper's Lissajous on the nominal plant (v̇ = a + G u at the
    // true θ, Euler), driven by the generic controller. At every step the generated function,
    // given the generic controller's θ̂, ζ, ζ̇, agrees with the generic step to 1e-12 (and with
    // the controller to 1e-10), through saturation
    // (the start saturates); the generated controller running on its own state stays within
    // 1e-8 of it (rounding differences compound through θ̂ over the run).
    let params = WmrParams::PAPER;
    let model = WmrTheta::new(&params);
    let out = LookAhead::PAPER;
    let theta = params.theta();
    let reference = Lissajous::TEXT;
    for error in ERRORS {
        let config = paper_config(error).unwrap();
        let th0 = pfaff::paper::theta_hat0(&params);
        let mut generic = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &out,
            AdRegressor::<_, _, 3>::new(&model, &out),
            config,
            th0,
        )
        .unwrap();
        let mut generated = GeneratedWmrController::new(error, th0).unwrap();
        // The paper's initial state (spec S-6).
        let mut x = Vector5::from(pfaff::paper::INITIAL_STATE);
        let dt = 0.02;
        let mut saturated = 0;
        let mut worst_free = 0.0_f64;
        for k in 0..3000 {
            let t = k as f64 * dt;
            let r = reference.sample(t);
            let mut input = [0.0; 22];
            input[..5].copy_from_slice(x.as_slice());
            input[5..11].copy_from_slice(generic.theta_hat().as_slice());
            input[11..13].copy_from_slice(generic.zeta().0.as_slice());
            input[13..15].copy_from_slice(generic.zeta().1.as_slice());
            for (i, v) in [r.y, r.y_dot, r.y_ddot].iter().enumerate() {
                input[15 + 2 * i..17 + 2 * i].copy_from_slice(v.as_slice());
            }
            input[21] = dt;
            let mut o = [0.0; 20];
            let ok = match error {
                AdaptationError::SaturationAware => wmr::paper_wmr_control_step(&input, &mut o),
                AdaptationError::Paper => wmr::paper_wmr_control_step_paper_error(&input, &mut o),
            };
            assert!(ok, "guard failed at step {k}");
            let a = generic.step(t, &x, &reference, dt).unwrap();
            let want: Vec<f64> = a
                .ua_cmd
                .iter()
                .chain(a.ua_sat.iter())
                .chain(a.theta_hat_dot.iter())
                .chain(generic.theta_hat().iter())
                .chain(generic.zeta().0.iter())
                .chain(generic.zeta().1.iter())
                .copied()
                .collect();
            // Against the generic step (T = f64) at the same inputs: 1e-12.
            let g64 = output_entries(&control_step_generic::<f64, _, _, 3, 2, 6, 5>(
                &model,
                &out,
                &config,
                &step_input(&input),
            ));
            for (i, (g, w)) in o.iter().zip(&g64).enumerate() {
                close(&format!("step {k}: out[{i}]"), *g, *w);
            }
            // Against the controller: it inverts D̂ by nalgebra's LU (scaled), the generic step
            // by the adjugate, which differ by rounding in u_cmd's cancellation
            // D̂⁻¹ (η − L_f²ĥ) (measured up to 2.5e-11 relative where θ̂₁ sits at its floor).
            for (i, (g, w)) in o.iter().zip(&want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-10 * w.abs().max(1.0),
                    "step {k}: out[{i}] {g:e} vs the controller's {w:e}"
                );
            }
            let b = generated.step(t, &x, &reference, dt).unwrap();
            for i in 0..2 {
                worst_free = worst_free.max((b.ua_sat[i] - a.ua_sat[i]).abs() / 24.0);
            }
            for i in 0..6 {
                let (g, w) = (generated.theta_hat()[i], generic.theta_hat()[i]);
                worst_free = worst_free.max((g - w).abs() / w.abs().max(1e-3));
            }
            saturated += usize::from(a.ua_sat != a.ua_cmd);
            // The plant: q̇ = S v, v̇ = a(θ) + G(θ) u (eq. 8), one Euler step.
            let q = x.fixed_rows::<3>(0).into_owned();
            let v = x.fixed_rows::<2>(3).into_owned();
            use pfaff::model::ParameterizedModel;
            let qd = model.kinematics(&q) * v;
            let vd = model.drift_acceleration(&theta, &q, &v)
                + model.input_acceleration(&theta, &q) * a.ua_sat;
            x = Vector5::new(
                x[0] + dt * qd[0],
                x[1] + dt * qd[1],
                x[2] + dt * qd[2],
                x[3] + dt * vd[0],
                x[4] + dt * vd[1],
            );
        }
        assert!(saturated > 0, "the run never saturated");
        assert!(worst_free < 1e-8, "free-running difference {worst_free:e}");
        // With the saturation-aware error the loop tracks (|e| ≈ 0.01 m at 60 s); with the
        // paper's error and ±24 V saturation θ̂ wanders and |e| stays at ~1 m (the reason for
        // spec S-7.2), so only the first is asserted.
        let r = reference.sample(60.0);
        let y = Vector2::new(x[0] + out.l * x[2].cos(), x[1] + out.l * x[2].sin());
        assert!(
            error == AdaptationError::Paper || (y - r.y).norm() < 0.05,
            "not tracking: y = {y:?}, y_r = {:?}",
            r.y
        );
    }
}

#[test]
fn generated_controller_reports_the_generic_controllers_errors() {
    let th0 = pfaff::paper::theta_hat0(&WmrParams::PAPER);
    let mut c = GeneratedWmrController::new(AdaptationError::SaturationAware, th0).unwrap();
    let bad = Vector5::new(1.0, f64::NAN, 0.0, 0.0, 0.0);
    match c.step(0.0, &bad, &Lissajous::TEXT, 0.02) {
        Err(ControlError::NonFiniteInput { index: 1, .. }) => {}
        other => panic!("expected NonFiniteInput at index 1, got {other:?}"),
    }
    // The state is unchanged by a refused step.
    assert_eq!(c.theta_hat(), &th0);
    // Non-finite inputs other than the state (every entry of the state, ±∞ too, a NaN
    // reference, a NaN or infinite dt) are errors as from the generic controller, never a
    // finite step: the saturation's min/max would swallow a NaN, the output checks do not.
    for i in 0..5 {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = Vector5::new(11.45, 25.70, 0.47, 0.82, 0.02);
            x[i] = v;
            assert!(
                matches!(
                    c.step(2.0, &x, &Lissajous::TEXT, 0.02),
                    Err(ControlError::NonFiniteInput { index, .. }) if index == i
                ),
                "state[{i}] = {v}"
            );
        }
    }
    let x = Vector5::new(11.45, 25.70, 0.47, 0.82, 0.02);
    let nan_ref = pfaff::control::FromFn(|_t: f64| pfaff::control::ReferenceSample {
        y: Vector2::new(f64::NAN, 1.0),
        y_dot: Vector2::zeros(),
        y_ddot: Vector2::zeros(),
    });
    assert!(c.step(2.0, &x, &nan_ref, 0.02).is_err(), "NaN reference");
    let params = WmrParams::PAPER;
    let model = WmrTheta::new(&params);
    let out = LookAhead::PAPER;
    let mut generic = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &out,
        AdRegressor::<_, _, 3>::new(&model, &out),
        paper_config(AdaptationError::SaturationAware).unwrap(),
        th0,
    )
    .unwrap();
    for dt in [f64::NAN, f64::INFINITY, 0.0, -0.02] {
        for r in [
            c.step(2.0, &x, &Lissajous::TEXT, dt).map(|_| ()),
            generic.step(2.0, &x, &Lissajous::TEXT, dt).map(|_| ()),
        ] {
            assert!(
                matches!(&r, Err(ControlError::InvalidGain { name, .. }) if name == "dt"),
                "dt = {dt}: {r:?}"
            );
        }
    }
    assert_eq!(generic.theta_hat(), &th0);
    assert_eq!(c.theta_hat(), &th0);
    // θ̂(0) below the projection floor is refused as by the generic controller.
    let mut low = th0;
    low[0] = 0.001;
    assert!(matches!(
        GeneratedWmrController::new(AdaptationError::Paper, low),
        Err(ControlError::InvalidGain { .. })
    ));
}
