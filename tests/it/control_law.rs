//! The control law of eqs. (13)–(24) and the safeguards of spec S-7: exact linearization with
//! the true `θ`, the regressor identity (19), gain validation (SPR, eq. 23), projection, KYP
//! (eq. 24), the adaptive-law variants, the ultimate bound (46) and the saturation filter.
//!
//! Expected values come from the spec (S-3, S-5, S-6, S-7), the reference JSON, or formulas
//! written out in the tests (closed form of spec S-5, transfer function of eq. 23).

use crate::common::{assert_close, numbers, reference};
use nalgebra::{Complex, Matrix2, SMatrix, SVector, Vector2, Vector5, Vector6};
use pfaff::control::{
    AdRegressor, AdaptationError, AdaptiveController, AdaptiveLaw, BoxProjection, ControlError,
    ControllerConfig, Lissajous, Modification, RegressorSample, SparseAdRegressor, TrackingGains,
    acceleration_jacobian, acceleration_jacobian_sparse, check_affine_in_theta, check_regressor,
    solve_lyapunov, ultimate_bound,
};
use pfaff::model::{ParameterizedModel, Regressor, Scalar};
use pfaff::registry::{Friction, WheelDisturbance, WmrPlant};
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrRegressor, WmrTheta};
use pfaff::runner::Integrator;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

const GAMMA: [f64; 6] = [2e-4, 0.05, 0.01, 0.02, 0.05, 0.05];
const DT: f64 = 0.02;

fn gamma() -> SMatrix<f64, 6, 6> {
    SMatrix::from_diagonal(&Vector6::from(GAMMA))
}

fn closed_form() -> ClosedForm {
    let p = WmrParams::PAPER;
    ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: LookAhead::PAPER.l,
    }
}

/// Seeded random states `x₀, y₀ ∈ [−20, 20]`, `φ ∈ [−π, π]`, `v, ω ∈ [−2, 2]`.
fn random_state(rng: &mut ChaCha8Rng) -> Vector5<f64> {
    let pi = std::f64::consts::PI;
    Vector5::new(
        rng.random_range(-20.0..20.0),
        rng.random_range(-20.0..20.0),
        rng.random_range(-pi..pi),
        rng.random_range(-2.0..2.0),
        rng.random_range(-2.0..2.0),
    )
}

/// `θ` with each entry in `[0.2, 3] ×` the paper's.
fn random_theta(rng: &mut ChaCha8Rng) -> Vector6<f64> {
    WmrParams::PAPER
        .theta()
        .map(|t| t * rng.random_range(0.2..3.0))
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

fn vec_of<const R: usize>(v: &Value) -> SVector<f64, R> {
    SVector::from_vec(numbers(v))
}

fn mat_of<const R: usize, const C: usize>(v: &Value) -> SMatrix<f64, R, C> {
    SMatrix::from_row_slice(&numbers(v))
}

fn invalid_gain_name(r: Result<impl std::fmt::Debug, ControlError>) -> String {
    match r {
        Err(ControlError::InvalidGain { name, .. }) => name,
        other => panic!("expected InvalidGain, got {other:?}"),
    }
}

type Controller<'a, Reg> = AdaptiveController<'a, WmrTheta, LookAhead, Reg, 3, 2, 6, 5>;

fn controller<'a, Reg: Regressor<5, 2, 2, 6>>(
    model: &'a WmrTheta,
    reg: Reg,
    cfg: ControllerConfig<2, 6>,
    theta_hat0: Vector6<f64>,
) -> Controller<'a, Reg> {
    AdaptiveController::new(model, &LookAhead::PAPER, reg, cfg, theta_hat0).unwrap()
}

// ---------------------------------------------------------------------------------------
// (1) exact linearization with the true θ

/// With `θ̂ = θ`, no saturation and no disturbance, the control step achieves `ÿ = η`
/// (eq. 16 with `D̃ = 0`, `L̃ = 0`): `ÿ = L_f²h + D u_a` from the closed form of spec S-5,
/// and `η` itself equals eq. (20) with the reference (51) written out.
#[test]
fn true_theta_linearizes_exactly() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let cfg = ControllerConfig {
        gains: TrackingGains::paper(),
        law: AdaptiveLaw::diagonal(Vector6::from(GAMMA), Modification::sigma(0.1)).unwrap(),
        u_max: None,
        error: AdaptationError::Paper,
        max_condition: 1e12,
    };
    let ctl = controller(
        &model,
        WmrRegressor::new(&p, &LookAhead::PAPER),
        cfg,
        p.theta(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..64 {
        let x = random_state(&mut rng);
        let t = rng.random_range(0.0..140.0);
        let mut c = ctl.clone();
        let s = c.step(t, &x, &Lissajous::TEXT, DT).unwrap();
        assert_eq!(s.ua_sat, s.ua_cmd, "no saturation configured");
        let cf = closed_form().lie(&p.theta(), &x);
        let ydd = cf.lf2_h + cf.d * s.ua_cmd;
        let scale = 1.0 + s.eta.amax() + cf.lf2_h.amax();
        assert!(
            (ydd - s.eta).amax() <= 1e-12 * scale,
            "ydd {ydd} vs eta {}",
            s.eta
        );
        // η of eq. (20) with y_r of eq. (51): x_g + R sin 2wt, y_g + R sin wt.
        let (xg, yg, r, w) = (10.0, 25.0, 7.5, 0.05);
        let yr = Vector2::new(xg + r * (2.0 * w * t).sin(), yg + r * (w * t).sin());
        let yr_d = Vector2::new(2.0 * r * w * (2.0 * w * t).cos(), r * w * (w * t).cos());
        let yr_dd = Vector2::new(
            -4.0 * r * w * w * (2.0 * w * t).sin(),
            -r * w * w * (w * t).sin(),
        );
        let eta = yr_dd + (yr_d - cf.lf_h) * 6.0 + (yr - cf.h) * 9.0;
        assert!(
            (eta - s.eta).amax() <= 1e-12 * scale,
            "eta {eta} vs {}",
            s.eta
        );
    }
}

// ---------------------------------------------------------------------------------------
// (2) the regressor identity (19)

fn regressor_samples(seed: u64, n: usize) -> Vec<RegressorSample<5, 2, 6>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| RegressorSample {
            x: random_state(&mut rng),
            ua: Vector2::new(rng.random_range(-30.0..30.0), rng.random_range(-30.0..30.0)),
            theta: random_theta(&mut rng),
            theta_hat: random_theta(&mut rng),
        })
        .collect()
}

#[test]
fn ad_regressor_equals_the_hand_written_one() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let ad = AdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER);
    let hand = WmrRegressor::new(&p, &LookAhead::PAPER);
    for s in regressor_samples(21, 64) {
        let (w_ad, w_hand) = (ad.regressor(&s.x, &s.ua), hand.regressor(&s.x, &s.ua));
        let diff = (w_ad - w_hand).amax();
        assert!(diff <= 1e-12 * w_hand.amax().max(1.0), "{w_ad} vs {w_hand}");
    }
}

/// The two AD seedings (scalar passes with `0.0` derivatives on the constants, and passes with
/// the derivative absent) compute the same products bar those with a zero factor: equal to
/// rounding on random states, inputs and estimates, and both equal to the hand-written `W`.
#[test]
fn sparse_and_dense_ad_regressors_agree() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let dense = AdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER);
    let sparse = SparseAdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER);
    let hand = WmrRegressor::new(&p, &LookAhead::PAPER);
    for s in regressor_samples(23, 64) {
        let w_d = dense.regressor(&s.x, &s.ua);
        let w_s = sparse.regressor(&s.x, &s.ua);
        let w_h = hand.regressor(&s.x, &s.ua);
        let scale = w_h.amax().max(1.0);
        assert!((w_s - w_d).amax() <= 1e-14 * scale, "{w_s} vs {w_d}");
        assert!((w_s - w_h).amax() <= 1e-12 * scale, "{w_s} vs {w_h}");
        let (q, v) = pfaff::model::split_state::<f64, 3, 2, 5>(&s.x);
        let (vd_d, y_d) = acceleration_jacobian(&model, &q, &v, &s.ua, &s.theta_hat);
        let (vd_s, y_s) = acceleration_jacobian_sparse(&model, &q, &v, &s.ua, &s.theta_hat);
        assert!((y_s - y_d).amax() <= 1e-14 * y_d.amax().max(1.0));
        assert!((vd_s - vd_d).amax() <= 1e-14 * vd_d.amax().max(1.0));
    }
    check_regressor(
        &model,
        &LookAhead::PAPER,
        &sparse,
        &regressor_samples(24, 32),
        1e-10,
    )
    .unwrap();
}

#[test]
fn check_regressor_accepts_both_regressors() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let samples = regressor_samples(22, 64);
    let ad = AdRegressor::<_, _, 3>::new(&model, &LookAhead::PAPER);
    check_regressor(&model, &LookAhead::PAPER, &ad, &samples, 1e-10).unwrap();
    let hand = WmrRegressor::new(&p, &LookAhead::PAPER);
    check_regressor(&model, &LookAhead::PAPER, &hand, &samples, 1e-10).unwrap();
}

/// The spec's `W` with the sign of column 1 (`θ₁`) flipped.
struct FlippedColumn(WmrRegressor);

impl Regressor<5, 2, 2, 6> for FlippedColumn {
    fn regressor(&self, x: &SVector<f64, 5>, ua: &Vector2<f64>) -> SMatrix<f64, 2, 6> {
        let mut w = self.0.regressor(x, ua);
        w.set_column(0, &(-w.column(0)));
        w
    }
}

#[test]
fn check_regressor_rejects_a_wrong_regressor_at_the_first_bad_sample() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let mut samples = regressor_samples(23, 4);
    // Samples 0 and 1 have θ̂ = θ (θ̃ = 0): any W passes there.
    for s in &mut samples[..2] {
        s.theta_hat = s.theta;
    }
    // Sample 2: θ̃₁ ≠ 0 and u_R + u_L ≠ 0, so the flipped column matters.
    samples[2].ua = Vector2::new(10.0, 5.0);
    samples[2].theta_hat[0] = 0.5 * samples[2].theta[0];
    let bad = FlippedColumn(WmrRegressor::new(&p, &LookAhead::PAPER));
    let err = check_regressor(&model, &LookAhead::PAPER, &bad, &samples, 1e-10).unwrap_err();
    assert!(
        matches!(err, ControlError::RegressorCheck { sample: 2, residual, .. } if residual > 1e-3),
        "{err:?}"
    );
}

/// A WMR-shaped model whose input gain is `θ₁²` instead of `θ₁`: not affine in `θ`.
struct SquaredGain(WmrTheta);

impl ParameterizedModel<3, 2, 6> for SquaredGain {
    fn kinematics<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 2> {
        self.0.kinematics(q)
    }
    fn drift_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, 6>,
        q: &SVector<T, 3>,
        v: &SVector<T, 2>,
    ) -> SVector<T, 2> {
        self.0.drift_acceleration(theta, q, v)
    }
    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, 6>,
        _q: &SVector<T, 3>,
    ) -> SMatrix<T, 2, 2> {
        let k1 = T::from(self.0.k1);
        let (a, b) = (theta[0] * theta[0] * k1, theta[2] * k1);
        Matrix2::new(a, a, b, -b)
    }
}

#[test]
fn check_affine_in_theta_accepts_the_wmr_and_rejects_a_quadratic_model() {
    let p = WmrParams::PAPER;
    let mut samples = regressor_samples(24, 32);
    check_affine_in_theta::<_, 3, 2, 6, 5>(&WmrTheta::new(&p), &samples, 1e-10).unwrap();
    samples[0].ua = Vector2::new(10.0, 5.0);
    let err =
        check_affine_in_theta::<_, 3, 2, 6, 5>(&SquaredGain(WmrTheta::new(&p)), &samples, 1e-10)
            .unwrap_err();
    assert!(
        matches!(err, ControlError::RegressorCheck { sample: 0, .. }),
        "{err:?}"
    );
}

// ---------------------------------------------------------------------------------------
// (3) gain validation

#[test]
fn invalid_tracking_gains_are_rejected_by_name() {
    let nan = f64::NAN;
    let cases = [
        ((6.0, 9.0, 6.0), "alpha[0]"), // α = β₁: not strictly positive real
        ((6.0, 9.0, 7.0), "alpha[0]"), // α > β₁
        ((6.0, 9.0, 0.0), "alpha[0]"), // α = 0: Re T(j0) = 0
        ((6.0, 9.0, -1.0), "alpha[0]"),
        ((6.0, 9.0, nan), "alpha[0]"),
        ((0.0, 9.0, 3.0), "beta1[0]"),
        ((-6.0, 9.0, 3.0), "beta1[0]"),
        ((nan, 9.0, 3.0), "beta1[0]"),
        ((f64::INFINITY, 9.0, 3.0), "beta1[0]"),
        ((6.0, 0.0, 3.0), "beta2[0]"),
        ((6.0, -9.0, 3.0), "beta2[0]"),
        ((6.0, nan, 3.0), "beta2[0]"),
    ];
    for ((b1, b2, a), name) in cases {
        assert_eq!(
            invalid_gain_name(TrackingGains::<2>::uniform(b1, b2, a)),
            name,
            "{b1} {b2} {a}"
        );
    }
    // The failing channel is named.
    let g = TrackingGains::new(
        Vector2::new(6.0, 6.0),
        Vector2::new(9.0, 9.0),
        Vector2::new(3.0, 6.5),
    );
    assert_eq!(invalid_gain_name(g), "alpha[1]");
    assert!(TrackingGains::<2>::uniform(6.0, 9.0, 5.999).is_ok());
}

#[test]
fn invalid_adaptation_gains_are_rejected_by_name() {
    let none = Modification::<2>::None;
    let reason = |r: Result<AdaptiveLaw<2>, ControlError>| match r {
        Err(ControlError::InvalidGain { name, reason }) => format!("{name}: {reason}"),
        other => panic!("expected InvalidGain, got {other:?}"),
    };
    let msg = reason(AdaptiveLaw::new(Matrix2::new(1.0, 0.5, 0.0, 1.0), none));
    assert!(
        msg.starts_with("Gamma") && msg.contains("symmetric"),
        "{msg}"
    );
    for gamma in [
        Matrix2::new(1.0, 0.0, 0.0, 0.0),
        Matrix2::new(1.0, 0.0, 0.0, -2.0),
        Matrix2::new(1.0, 2.0, 2.0, 1.0),
    ] {
        let msg = reason(AdaptiveLaw::new(gamma, none));
        assert!(
            msg.starts_with("Gamma") && msg.contains("positive definite"),
            "{gamma}: {msg}"
        );
    }
    assert!(
        reason(AdaptiveLaw::new(
            Matrix2::new(f64::NAN, 0.0, 0.0, 1.0),
            none
        ))
        .starts_with("Gamma")
    );
    let ok = Vector2::new(1.0, 1.0);
    assert_eq!(
        invalid_gain_name(AdaptiveLaw::diagonal(
            ok,
            Modification::Sigma(Vector2::new(0.1, -0.1))
        )),
        "sigma"
    );
    assert_eq!(
        invalid_gain_name(AdaptiveLaw::diagonal(ok, Modification::E1 { nu: 0.0 })),
        "nu"
    );
    let sw = Modification::SwitchingSigma {
        sigma0: 0.1,
        threshold: 0.0,
    };
    assert_eq!(
        invalid_gain_name(AdaptiveLaw::diagonal(ok, sw)),
        "switching sigma"
    );
    let law = AdaptiveLaw::diagonal(ok, none).unwrap();
    assert_eq!(invalid_gain_name(law.with_dead_zone(-1.0)), "dead_zone");
    assert_eq!(
        invalid_gain_name(law.with_normalization(0.0)),
        "normalization"
    );
    let bad_box = BoxProjection::new(Vector2::new(0.0, 2.0), Vector2::new(1.0, 1.0));
    assert_eq!(invalid_gain_name(bad_box), "projection[1]");
}

#[test]
fn invalid_input_limits_are_rejected_by_name() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let base =
        pfaff::paper::controller_config(0.1, AdaptationError::SaturationAware, true).unwrap();
    let cases = [
        (Vector2::new(24.0, 0.0), "u_max[1]"),
        (Vector2::new(-24.0, 24.0), "u_max[0]"),
        (Vector2::new(f64::NAN, 24.0), "u_max[0]"),
        (Vector2::new(24.0, f64::INFINITY), "u_max[1]"),
    ];
    for (u, name) in cases {
        let cfg = ControllerConfig {
            u_max: Some(u),
            ..base
        };
        assert_eq!(invalid_gain_name(cfg.validate()), name);
        let ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &LookAhead::PAPER,
            WmrRegressor::new(&p, &LookAhead::PAPER),
            cfg,
            pfaff::paper::theta_hat0(&p),
        );
        assert_eq!(invalid_gain_name(ctl.map(|_| ())), name);
    }
    let cfg = ControllerConfig {
        max_condition: 1.0,
        ..base
    };
    assert_eq!(invalid_gain_name(cfg.validate()), "max_condition");
}

// ---------------------------------------------------------------------------------------
// (4) projection (spec S-7.1)

/// Runs the text scenario from `x(0) = [2.5, 6, −π/6, 0, 0]`, `θ̂(0)` of spec S-6, for 300
/// Euler steps of the plant with the spec's friction and disturbance; returns the minima of
/// `θ̂₁` and `θ̂₃` over the run and whether `θ̂₃` sat exactly on its floor at some step.
fn run_text_scenario(error: AdaptationError, projection: bool) -> (f64, f64, bool) {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let cfg = pfaff::paper::controller_config(0.1, error, projection).unwrap();
    let mut ctl = controller(
        &model,
        WmrRegressor::new(&p, &LookAhead::PAPER),
        cfg,
        pfaff::paper::theta_hat0(&p),
    );
    let plant = WmrPlant::new(&p, Some(Friction::SPEC), Some(WheelDisturbance::SPEC));
    let mut x = Vector5::new(2.5, 6.0, -std::f64::consts::FRAC_PI_6, 0.0, 0.0);
    let (mut min1, mut min3, mut on_floor) = (f64::INFINITY, f64::INFINITY, false);
    for k in 0..300 {
        let t = k as f64 * DT;
        let Ok(s) = ctl.step(t, &x, &Lissajous::TEXT, DT) else {
            assert!(
                !projection,
                "the projected controller must not fail (step {k})"
            );
            break;
        };
        let th = ctl.theta_hat();
        (min1, min3) = (min1.min(th[0]), min3.min(th[2]));
        on_floor |= th[2] == 0.01;
        x = Integrator::Euler.step(&plant, t, &x, &s.ua_sat, DT);
    }
    (min1, min3, on_floor)
}

#[test]
fn projection_keeps_the_input_gain_estimates_above_their_floors() {
    for error in [AdaptationError::Paper, AdaptationError::SaturationAware] {
        let (min1, min3, on_floor) = run_text_scenario(error, true);
        assert!(
            min1 >= 0.01 && min3 >= 0.01,
            "{error:?}: min theta_hat1 {min1}, theta_hat3 {min3}"
        );
        assert!(
            on_floor,
            "{error:?}: the floor of theta_hat3 was never active"
        );
        // Without projection the same run drives θ̂₃ below the floor (through zero).
        let (_, min3, _) = run_text_scenario(error, false);
        assert!(
            min3 < 0.01,
            "{error:?}: without projection min theta_hat3 = {min3}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// (5) KYP (eq. 24) and SPR (eq. 23)

/// The closed form of spec S-3: `P = [[αβ₁ + β₂, α], [α, 1]]`, `Q = diag(2αβ₂, 2(β₁ − α))`.
fn kyp_by_hand(b1: f64, b2: f64, a: f64) -> (Matrix2<f64>, Matrix2<f64>) {
    (
        Matrix2::new(a * b1 + b2, a, a, 1.0),
        Matrix2::new(2.0 * a * b2, 0.0, 0.0, 2.0 * (b1 - a)),
    )
}

/// `T(jω) = (jω + α) / ((jω)² + β₁ jω + β₂)` (eq. 23).
fn transfer(b1: f64, b2: f64, a: f64, w: f64) -> Complex<f64> {
    let s = Complex::new(0.0, w);
    (s + a) / (s * s + s * b1 + b2)
}

#[test]
fn kyp_solution_equals_the_closed_form() {
    let mut rng = ChaCha8Rng::seed_from_u64(51);
    for _ in 0..32 {
        let b1 = Vector2::from_fn(|_, _| rng.random_range(0.5..20.0));
        let b2 = Vector2::from_fn(|_, _| rng.random_range(0.1..100.0));
        let a = Vector2::from_fn(|j, _| b1[j] * rng.random_range(0.05..0.95));
        let g = TrackingGains::new(b1, b2, a).unwrap();
        for j in 0..2 {
            let kyp = g.kyp(j).unwrap();
            let (p, q) = kyp_by_hand(b1[j], b2[j], a[j]);
            assert!((kyp.p - p).amax() <= 1e-10 * p.amax(), "P {} vs {p}", kyp.p);
            assert!((kyp.q - q).amax() <= 1e-12 * q.amax(), "Q {} vs {q}", kyp.q);
        }
    }
    let r = reference();
    let (p, q) = (
        mat_of::<2, 2>(&r["KYP"]["P"]),
        mat_of::<2, 2>(&r["KYP"]["Q"]),
    );
    assert_eq!(p, Matrix2::new(27.0, 3.0, 3.0, 1.0));
    assert_eq!(q, Matrix2::new(54.0, 0.0, 0.0, 6.0));
    for j in 0..2 {
        let kyp = TrackingGains::<2>::paper().kyp(j).unwrap();
        assert!(
            (kyp.p - p).amax() < 1e-12 && (kyp.q - q).amax() < 1e-12,
            "{kyp:?}"
        );
    }
}

/// For the spec's gains `Re T(jω) > 0` on a log grid, equal to the spec's formula
/// `[αβ₂ + (β₁ − α) ω²] / |β₂ − ω² + jβ₁ω|²`, and — the frequency-domain face of KYP — to
/// `½ z* Q z` with `z = (jωI − A)⁻¹ B` for the library's realization and `Q`
/// (`2 Re C z = −z*(AᵀP + PA) z` when `PB = Cᵀ`); `T = C z` as well.
#[test]
fn transfer_function_is_strictly_positive_real() {
    let g = TrackingGains::<2>::paper();
    let (b1, b2, a) = (6.0, 9.0, 3.0);
    let (am, bm, cm) = g.channel_realization(0);
    assert_eq!(am, Matrix2::new(0.0, 1.0, -b2, -b1));
    let q = g.kyp(0).unwrap().q;
    for i in 0..=120 {
        let w = 10f64.powf(-3.0 + 6.0 * i as f64 / 120.0);
        let t = transfer(b1, b2, a, w);
        let spec = (a * b2 + (b1 - a) * w * w) / ((b2 - w * w).powi(2) + (b1 * w).powi(2));
        assert!(t.re > 0.0, "Re T(j{w}) = {}", t.re);
        assert!((t.re - spec).abs() <= 1e-12 * spec, "{} vs {spec}", t.re);
        // z = (jωI − A)⁻¹ B by Cramer's rule on the 2×2 complex system.
        let j = Complex::new(0.0, w);
        let (m11, m12, m21, m22) = (j - am[(0, 0)], -am[(0, 1)], -am[(1, 0)], j - am[(1, 1)]);
        let det = m11 * m22 - m12 * m21;
        let z = [
            (bm[0] * m22 - m12 * bm[1]) / det,
            (m11 * bm[1] - m21 * bm[0]) / det,
        ];
        let cz = z[0] * cm[(0, 0)] + z[1] * cm[(0, 1)];
        assert!((cz - t).norm() <= 1e-12 * t.norm(), "C z {cz} vs T {t}");
        let zqz = (z[0].conj() * z[0] * q[(0, 0)] + z[1].conj() * z[1] * q[(1, 1)]).re;
        assert!(
            (0.5 * zqz - t.re).abs() <= 1e-12 * t.re,
            "{} vs {}",
            0.5 * zqz,
            t.re
        );
    }
    // The rejected boundary cases fail SPR for the reason the spec gives: α > β₁ makes
    // Re T < 0 at high frequency.
    assert!(transfer(6.0, 9.0, 7.0, 100.0).re < 0.0);
}

#[test]
fn lyapunov_solution_satisfies_the_equation() {
    let mut rng = ChaCha8Rng::seed_from_u64(52);
    for _ in 0..64 {
        let a: Matrix2<f64> = Matrix2::from_fn(|_, _| rng.random_range(-5.0..5.0));
        let l = Matrix2::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let q = l * l.transpose() + Matrix2::identity();
        let eig = a.complex_eigenvalues();
        if (eig[0] + eig[1]).norm() < 1e-3 || (eig[0].re.abs() < 1e-3) || (eig[1].re.abs() < 1e-3) {
            continue; // near the singular set λᵢ + λⱼ = 0 of the Lyapunov operator
        }
        let p = solve_lyapunov(&a, &q).unwrap();
        let residual = a.transpose() * p + p * a + q;
        assert!(
            residual.amax() <= 1e-9 * (1.0 + p.amax() * a.amax()),
            "residual {residual}"
        );
        assert_eq!(p, p.transpose());
    }
    // λ₁ + λ₂ = 0: no unique solution.
    assert!(solve_lyapunov(&Matrix2::new(1.0, 0.0, 0.0, -1.0), &Matrix2::identity()).is_none());
}

// ---------------------------------------------------------------------------------------
// (6) adaptive-law variants

/// `Γ (Wᵀε − σθ̂)` (eq. 13) at the JSON's `W_at_ua_sat` and `eps` reproduces its
/// `theta_hat_dot_sigma` (σ = 0.1) and `theta_hat_dot_sigma0` (σ = 0) for the 3 cases.
#[test]
fn sigma_modification_matches_the_reference() {
    let r = reference();
    let sigma = r["gains"]["sigma"].as_f64().unwrap();
    let gamma = SMatrix::<f64, 6, 6>::from_diagonal(&vec_of::<6>(&r["gains"]["Gamma_diag"]));
    let law = AdaptiveLaw::new(gamma, Modification::sigma(sigma)).unwrap();
    let law0 = AdaptiveLaw::new(gamma, Modification::None).unwrap();
    for c in r["test_cases"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let w = mat_of::<2, 6>(&c["W_at_ua_sat"]);
        let eps = vec_of::<2>(&c["eps"]);
        let th = vec_of::<6>(&c["inputs"]["theta_hat"]);
        let rate = law.rate(&w, &eps, &th);
        assert_close(
            name,
            rate.as_slice(),
            &numbers(&c["theta_hat_dot_sigma"]),
            1e-12,
            1e-15,
        );
        let by_hand = gamma * (w.transpose() * eps - th * sigma);
        assert_close(name, rate.as_slice(), by_hand.as_slice(), 1e-14, 0.0);
        let rate0 = law0.rate(&w, &eps, &th);
        assert_close(
            name,
            rate0.as_slice(),
            &numbers(&c["theta_hat_dot_sigma0"]),
            1e-12,
            1e-15,
        );
    }
}

/// Case C's `W`, `ε`, `θ̂` (unsaturated, realistic magnitudes).
fn case_c_data() -> (SMatrix<f64, 2, 6>, Vector2<f64>, Vector6<f64>) {
    let c = case("C_near_reference_unsaturated");
    (
        mat_of(&c["W_at_ua_sat"]),
        vec_of(&c["eps"]),
        vec_of(&c["inputs"]["theta_hat"]),
    )
}

fn rate_of(
    m: Modification<6>,
    w: &SMatrix<f64, 2, 6>,
    eps: &Vector2<f64>,
    th: &Vector6<f64>,
) -> Vector6<f64> {
    AdaptiveLaw::new(gamma(), m).unwrap().rate(w, eps, th)
}

fn assert_vec_close(what: &str, a: &Vector6<f64>, b: &Vector6<f64>) {
    assert!(
        (a - b).amax() <= 1e-14 * b.amax().max(1e-300),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn leakage_to_a_prior_generalizes_sigma_modification() {
    let (w, eps, th) = case_c_data();
    let s = Vector6::repeat(0.1);
    let sigma = rate_of(Modification::Sigma(s), &w, &eps, &th);
    let zero_prior = rate_of(
        Modification::LeakageToPrior {
            sigma: s,
            prior: Vector6::zeros(),
        },
        &w,
        &eps,
        &th,
    );
    assert_vec_close("prior 0", &zero_prior, &sigma);
    let prior = WmrParams::PAPER.theta();
    let got = rate_of(
        Modification::LeakageToPrior { sigma: s, prior },
        &w,
        &eps,
        &th,
    );
    assert_vec_close(
        "prior theta",
        &got,
        &(gamma() * (w.transpose() * eps - (th - prior) * 0.1)),
    );
}

#[test]
fn switching_sigma_is_off_below_m0_and_full_beyond_2_m0() {
    let (w, eps, th) = case_c_data();
    let (sigma0, n) = (0.3, th.norm());
    let plain = gamma() * (w.transpose() * eps);
    let at = |m0: f64| {
        rate_of(
            Modification::SwitchingSigma {
                sigma0,
                threshold: m0,
            },
            &w,
            &eps,
            &th,
        )
    };
    assert_vec_close("below M0", &at(2.0 * n), &plain);
    assert_vec_close(
        "beyond 2 M0",
        &at(n / 3.0),
        &(plain - gamma() * th * sigma0),
    );
    // In between, linear: ‖θ̂‖ = 1.5 M0 gives σ_s = σ₀ (1.5 − 1).
    assert_vec_close(
        "1.5 M0",
        &at(n / 1.5),
        &(plain - gamma() * th * (0.5 * sigma0)),
    );
}

#[test]
fn e1_modification_scales_with_the_error_norm() {
    let (w, eps, th) = case_c_data();
    let nu = 0.7;
    let got = rate_of(Modification::E1 { nu }, &w, &eps, &th);
    assert_vec_close(
        "e1",
        &got,
        &(gamma() * (w.transpose() * eps - th * (nu * eps.norm()))),
    );
    // With W = 0 only the leakage remains: proportional to ‖ε‖.
    let w0 = SMatrix::<f64, 2, 6>::zeros();
    let r1 = rate_of(Modification::E1 { nu }, &w0, &eps, &th);
    let r2 = rate_of(Modification::E1 { nu }, &w0, &(eps * 2.0), &th);
    assert_vec_close("2 eps", &r2, &(r1 * 2.0));
}

#[test]
fn dead_zone_and_normalization() {
    let (w, eps, th) = case_c_data();
    let plain = AdaptiveLaw::new(gamma(), Modification::None).unwrap();
    let inside = plain.with_dead_zone(1.5 * eps.norm()).unwrap();
    assert_eq!(inside.rate(&w, &eps, &th), Vector6::zeros());
    let outside = plain.with_dead_zone(0.5 * eps.norm()).unwrap();
    assert_eq!(outside.rate(&w, &eps, &th), plain.rate(&w, &eps, &th));
    let nu = 0.01;
    let normalized = plain.with_normalization(nu).unwrap();
    // ‖W‖_F² written out.
    let w2: f64 = w.iter().map(|x| x * x).sum();
    let want = gamma() * (w.transpose() * eps) / (1.0 + nu * w2);
    assert_vec_close("normalized", &normalized.rate(&w, &eps, &th), &want);
}

#[test]
fn update_applies_the_projection_floors() {
    let law = AdaptiveLaw::new(gamma(), Modification::None)
        .unwrap()
        .with_projection(BoxProjection::floors(&[(0, 0.01), (2, 0.01)]).unwrap());
    let th = Vector6::repeat(0.02);
    let rate = Vector6::new(-1.0, -1.0, -1.0, 0.5, -1.0, 0.0);
    let next = law.update(&th, &rate, DT);
    assert_eq!(next, Vector6::new(0.01, 0.0, 0.01, 0.03, 0.0, 0.02));
}

// ---------------------------------------------------------------------------------------
// (7) the ultimate bound (46)

/// Spec S-3 (34)–(46), corrected, by hand for the spec's gains: `Q = diag(54, 6)` so
/// `μ_Q = 6`, `ν₁ = 1.5`; `P = [[27, 3], [3, 1]]` has eigenvalues `14 ± √178` (from
/// `λ² − 28λ + 18 = 0`); `‖C‖² = α² + 1 = 10`; `λ(Γ) ∈ [2e-4, 0.05]`.
#[test]
fn ultimate_bound_matches_a_hand_computation() {
    let (sigma, delta_bar, kappa) = (0.1, 2.0, 1.0);
    let theta_norm = WmrParams::PAPER.theta().norm();
    let b = ultimate_bound(
        &TrackingGains::<2>::paper(),
        &gamma(),
        sigma,
        delta_bar,
        theta_norm,
        kappa,
    )
    .unwrap();
    let (mu_q, nu1) = (6.0, 1.5);
    let (p_max, p_min) = (14.0 + 178f64.sqrt(), 14.0 - 178f64.sqrt());
    let nu2 = sigma * (1.0 - 1.0 / (2.0 * kappa * kappa));
    let rho =
        delta_bar * delta_bar * 10.0 / mu_q + 0.5 * sigma * kappa * kappa * theta_norm * theta_norm;
    let k = (2.0 * nu1 / p_max).min(2.0 * nu2 * 2e-4);
    let x_bound = (2.0 * rho / (k * p_min)).sqrt();
    let theta_bound = (2.0 * rho * 0.05 / k).sqrt();
    let got = [
        b.mu_q,
        b.nu1,
        b.nu2,
        b.rho,
        b.k,
        b.x_bound,
        b.theta_tilde_bound,
    ];
    let want = [mu_q, nu1, nu2, rho, k, x_bound, theta_bound];
    assert_close("ultimate bound", &got, &want, 1e-12, 0.0);
}

#[test]
fn ultimate_bound_rejects_sigma_zero_and_bad_constants() {
    let g = TrackingGains::<2>::paper();
    assert_eq!(
        invalid_gain_name(ultimate_bound(&g, &gamma(), 0.0, 1.0, 1.0, 1.0)),
        "sigma"
    );
    assert_eq!(
        invalid_gain_name(ultimate_bound(&g, &gamma(), 0.1, 1.0, 1.0, 0.7)),
        "kappa"
    );
    assert_eq!(
        invalid_gain_name(ultimate_bound(&g, &gamma(), 0.1, -1.0, 1.0, 1.0)),
        "delta_bar/theta_norm"
    );
    let not_pd = SMatrix::<f64, 6, 6>::from_diagonal(&Vector6::new(1.0, 1.0, 0.0, 1.0, 1.0, 1.0));
    assert_eq!(
        invalid_gain_name(ultimate_bound(&g, &not_pd, 0.1, 1.0, 1.0, 1.0)),
        "Gamma"
    );
}

// ---------------------------------------------------------------------------------------
// (8) the saturation-aware ζ filter (spec S-7.2)

/// Near the reference (case C) nothing saturates: `ζ` stays 0 and the sat-aware controller
/// is step for step identical to the paper's `ε = ė + α e`.
#[test]
fn zeta_filter_is_inert_without_saturation() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let c = case("C_near_reference_unsaturated");
    let th0 = vec_of::<6>(&c["inputs"]["theta_hat"]);
    let mk = |error| {
        let cfg = pfaff::paper::controller_config(0.1, error, true).unwrap();
        controller(&model, WmrRegressor::new(&p, &LookAhead::PAPER), cfg, th0)
    };
    let (mut aware, mut paper) = (
        mk(AdaptationError::SaturationAware),
        mk(AdaptationError::Paper),
    );
    let plant = WmrPlant::new(&p, None, None);
    let mut x = vec_of::<5>(&c["inputs"]["x"]);
    for k in 0..100 {
        let t = 2.0 + k as f64 * DT;
        let (sa, sp) = (
            aware.step(t, &x, &Lissajous::TEXT, DT).unwrap(),
            paper.step(t, &x, &Lissajous::TEXT, DT).unwrap(),
        );
        assert_eq!(sa.ua_sat, sa.ua_cmd, "step {k} saturated");
        assert_eq!(
            aware.zeta(),
            (&Vector2::zeros(), &Vector2::zeros()),
            "step {k}"
        );
        assert_eq!(sa.eps, sp.eps, "step {k}");
        assert_eq!(sa.eps, sa.e_dot + sa.e * 3.0, "step {k}");
        assert_eq!(aware.theta_hat(), paper.theta_hat(), "step {k}");
        x = Integrator::Euler.step(&plant, t, &x, &sa.ua_sat, DT);
    }
}

/// At the initial state (case B) both motors saturate. From `ζ = ζ̇ = 0`, one Euler step of
/// `ζ̈ + β₁ζ̇ + β₂ζ = D̂ (u_sat − u_cmd)` gives `ζ = 0`, `ζ̇ = dt D̂ (u_sat − u_cmd)` (JSON
/// values); a second step at the same state feeds `ε = (ė − ζ̇) + α (e − ζ)`.
#[test]
fn zeta_filter_integrates_the_saturation_mismatch() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let c = case("B_initial_state");
    let x = vec_of::<5>(&c["inputs"]["x"]);
    let cfg =
        pfaff::paper::controller_config(0.1, AdaptationError::SaturationAware, false).unwrap();
    let mut ctl = controller(
        &model,
        WmrRegressor::new(&p, &LookAhead::PAPER),
        cfg,
        pfaff::paper::theta_hat0(&p),
    );
    let s = ctl.step(0.0, &x, &Lissajous::TEXT, DT).unwrap();
    let (d_hat, ua_sat, ua_cmd) = (
        mat_of::<2, 2>(&c["D_hat"]),
        vec_of::<2>(&c["ua_sat"]),
        vec_of::<2>(&c["ua_cmd"]),
    );
    assert_ne!(s.ua_sat, s.ua_cmd, "case B must saturate");
    let want = d_hat * (ua_sat - ua_cmd) * DT;
    let (zeta, zeta_dot) = ctl.zeta();
    assert_eq!(*zeta, Vector2::zeros());
    assert_close(
        "zeta_dot",
        zeta_dot.as_slice(),
        want.as_slice(),
        1e-12,
        1e-12,
    );
    // Before the filter has state, the sat-aware ε equals the paper's (JSON eps).
    assert_close(
        "eps step 1",
        s.eps.as_slice(),
        &numbers(&c["eps"]),
        1e-12,
        1e-13,
    );
    let zeta_dot1 = *zeta_dot;
    let s2 = ctl.step(0.0, &x, &Lissajous::TEXT, DT).unwrap();
    let (e, e_dot) = (vec_of::<2>(&c["e"]), vec_of::<2>(&c["e_dot"]));
    let eps2 = (e_dot - zeta_dot1) + e * 3.0;
    assert_close(
        "eps step 2",
        s2.eps.as_slice(),
        eps2.as_slice(),
        1e-12,
        1e-12,
    );
    assert_close(
        "zeta step 2",
        ctl.zeta().0.as_slice(),
        (zeta_dot1 * DT).as_slice(),
        1e-15,
        0.0,
    );
}
