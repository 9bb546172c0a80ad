//! Small items against the spec written out by hand: the disturbance path of eqs. (1), (5),
//! (8), the DC motor of eq. (6), the friction law and defaults of S-6, the reference variants,
//! the P5 variant of S-4.

use nalgebra::{Matrix2, Vector2, Vector3, Vector5};
use pfaff::control::{
    Circle, FromFn, Lissajous, Reduced, Reference, ReferenceSample, StraightLine,
};
use pfaff::model::{Actuator, DcMotor, Disturbance, NoDisturbance, Regressor};
use pfaff::registry::{Friction, WheelDisturbance, WmrPlant};
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams, WmrRegressor, WmrRegressorP5};
use pfaff::runner::Plant;

#[test]
fn disturbance_field_of_eq_8_matches_the_plant_and_spec_s5() {
    let p = WmrParams::PAPER;
    let wmr = Wmr::paper();
    let motor = p.motor().unwrap();
    let red = Reduced::new(&wmr, &motor);
    let th = p.theta();
    let x: Vector5<f64> = Vector5::new(1.0, -2.0, 0.7, 0.6, -0.3);
    // Wheel loads q = [q_R, q_L] as generalized forces d = B(q) q (spec S-4, (48) glyphs).
    let loads = Vector2::new(1.3, -0.4);
    let (s, c) = x[2].sin_cos();
    let b = nalgebra::Matrix3x2::new(c, c, s, s, p.b, -p.b) / p.r;
    let d = b * loads;
    let xi: Vector5<f64> = red.disturbance_field(&x, &d).unwrap();
    // Spec S-5: δ = −J S [θ₁ (q_R + q_L); θ₃ (q_R − q_L)], i.e. v̇ gets −θ₁(q_R+q_L), ω̇ −θ₃(q_R−q_L).
    let want = Vector5::new(
        0.0,
        0.0,
        0.0,
        -th[0] * (loads[0] + loads[1]),
        -th[2] * (loads[0] - loads[1]),
    );
    assert!((xi - want).amax() < 1e-13, "{xi} vs {want}");
    // The same term is what friction adds to the plant: F at the shaft speeds X v.
    let f = Friction::SPEC;
    let with = WmrPlant::new(&p, Some(f), None);
    let without = WmrPlant::new(&p, None, None);
    let u = Vector2::new(3.0, -1.0);
    let diff = with.derivative(0.0, &x, &u) - without.derivative(0.0, &x, &u);
    let ws = p.shaft_map() * Vector2::new(x[3], x[4]);
    let qf = Vector2::new(f.torque(ws[0]), f.torque(ws[1]));
    let xi_f: Vector5<f64> = red.disturbance_field(&x, &(b * qf)).unwrap();
    assert!((diff - xi_f).amax() < 1e-12);
    assert_eq!(
        Disturbance::<3>::disturbance(&NoDisturbance, 1.0, &Vector3::zeros(), &Vector3::zeros()),
        Vector3::zeros()
    );
}

#[test]
fn dc_motor_torque_is_eq_6() {
    let x = Matrix2::new(1.0 / 0.15, 5.0, 1.0 / 0.15, -5.0);
    let m = DcMotor::new(7.2, 2.6, x).unwrap();
    let (u, v) = (Vector2::new(10.0, -4.0), Vector2::new(0.5, 0.2));
    // Shaft speeds X v = [(0.5 + 0.75·0.2)/0.15, (0.5 − 0.75·0.2)/0.15] = [4.3333…, 2.3333…].
    let ws = m.shaft_speeds(&v);
    assert!((ws - Vector2::new(0.65 / 0.15, 0.35 / 0.15)).amax() < 1e-12);
    // τ = k₁ u − k₂ X v.
    let tau = m.torque(&u, &v);
    assert!(
        (tau - Vector2::new(72.0 - 2.6 * 0.65 / 0.15, -28.8 - 2.6 * 0.35 / 0.15)).amax() < 1e-12
    );
    assert!(
        DcMotor::new(0.0, 1.0, x).is_err()
            && DcMotor::new(1.0, -1.0, x).is_err()
            && DcMotor::new(1.0, 1.0, x * f64::NAN).is_err()
    );
}

#[test]
fn friction_law_and_disturbance_of_spec_s6() {
    let f = Friction::SPEC;
    for w in [-20.0, -1.0, -0.05, 0.0, 0.03, 0.5, 7.0] {
        let want = 0.9 * w + 0.75 * (w / 0.1f64).tanh();
        assert_eq!(f.torque(w), want);
        assert!(
            f.torque(w).abs() <= 0.9 * w.abs() + 0.75 + 1e-15,
            "the paper's bound"
        );
    }
    let p = WmrParams::PAPER;
    let plant = WmrPlant::new(&p, None, Some(WheelDisturbance::SPEC));
    // τ_d = 10 sin 3t on both wheels: common mode, so it enters v̇ only (d₂ = [133.3 sin 3t, 0] N).
    let t = 0.4;
    let q = plant.wheel_loads(t, 0.0, 0.0);
    assert_eq!(q, Vector2::repeat(10.0 * (3.0 * t).sin()));
    let d2 = (2.0 / p.r) * 10.0 * (3.0 * t).sin();
    assert!((d2 - 133.333_333_333_333_33 * (3.0 * t).sin()).abs() < 1e-9);
}

fn fd_check<R: Reference<2>>(r: &R, t: f64) {
    let h = 1e-5;
    let (a, b, s) = (r.sample(t + h), r.sample(t - h), r.sample(t));
    let yd = (a.y - b.y) / (2.0 * h);
    let ydd = (a.y_dot - b.y_dot) / (2.0 * h);
    assert!((yd - s.y_dot).amax() < 1e-7 * (1.0 + s.y_dot.amax()), "ẏ_r");
    assert!(
        (ydd - s.y_ddot).amax() < 1e-7 * (1.0 + s.y_ddot.amax()),
        "ÿ_r"
    );
}

#[test]
fn references_have_consistent_derivatives_and_the_spec_values() {
    let circle = Circle {
        center: Vector2::new(1.0, -2.0),
        radius: 3.0,
        omega: 0.4,
        phase: 0.3,
    };
    let line = StraightLine {
        start: Vector2::new(1.0, 2.0),
        velocity: Vector2::new(0.5, -0.25),
    };
    let user = FromFn(|t: f64| ReferenceSample {
        y: Vector2::new(t * t, t.sin()),
        y_dot: Vector2::new(2.0 * t, t.cos()),
        y_ddot: Vector2::new(2.0, -t.sin()),
    });
    for t in [0.0, 1.3, 17.0, 99.0] {
        fd_check(&Lissajous::TEXT, t);
        fd_check(&Lissajous::FIGURE, t);
        fd_check(&circle, t);
        fd_check(&line, t);
        fd_check(&user, t);
    }
    // Eq. (51) with the figure-consistent values (2.5, 5.5, 2.5, 0.05) at t = 10: sin(1), sin(0.5).
    let s = Lissajous::FIGURE.sample(10.0);
    assert!(
        (s.y - Vector2::new(2.5 + 2.5 * 1.0f64.sin(), 5.5 + 2.5 * 0.5f64.sin())).amax() < 1e-14
    );
    assert!(
        (circle.sample(0.0).y - Vector2::new(1.0 + 3.0 * 0.3f64.cos(), -2.0 + 3.0 * 0.3f64.sin()))
            .amax()
            < 1e-14
    );
    assert_eq!(line.sample(2.0).y, Vector2::new(2.0, 1.5));
}

#[test]
fn p5_variant_is_the_first_five_entries_and_columns() {
    let p = WmrParams::PAPER;
    let out = LookAhead::PAPER;
    assert_eq!(p.theta_p5().as_slice(), &p.theta().as_slice()[..5]);
    let x = Vector5::new(0.3, 0.1, -1.2, 0.7, 0.4);
    let u = Vector2::new(5.0, -3.0);
    let w6 = WmrRegressor::new(&p, &out).regressor(&x, &u);
    let w5: nalgebra::SMatrix<f64, 2, 5> = WmrRegressorP5::new(&p, &out).regressor(&x, &u);
    assert_eq!(w5, w6.fixed_columns::<5>(0).into_owned());
}

#[test]
fn scenario_defaults_are_spec_s6() {
    use pfaff::scenario::PerEntry;
    let robot = pfaff::registry::Registry::builtin()
        .build("paper-wmr", &Default::default())
        .unwrap();
    let s = robot.scenario(None).unwrap();
    assert_eq!(s.name, "paper-text");
    assert_eq!(
        s.initial_state,
        [2.5, 6.0, -std::f64::consts::PI / 6.0, 0.0, 0.0]
    );
    assert_eq!((s.t_end, s.dt), (140.0, 0.02));
    let wmr = pfaff::registry::PaperWmr::paper().unwrap();
    assert_eq!(
        pfaff::registry::Robot::<3, 1, 2, 5>::look_ahead(&wmr),
        Some(0.1)
    );
    assert_eq!(
        s.noise.std,
        PerEntry::Each(vec![0.01, 0.01, 0.005, 0.01, 0.01])
    );
    let plant = wmr.plant();
    let f = plant.friction.unwrap();
    assert_eq!((f.viscous, f.coulomb, f.smoothing), (0.9, 0.75, 0.1));
    let d = plant.disturbance.unwrap();
    assert_eq!((d.amplitude, d.frequency), (10.0, 3.0));
    assert_eq!(
        (
            s.reference.xg,
            s.reference.yg,
            s.reference.r,
            s.reference.wr
        ),
        (10.0, 25.0, 7.5, 0.05)
    );
    let f = robot.scenario(Some("paper-figure")).unwrap();
    assert_eq!(
        (f.reference.xg, f.reference.yg, f.reference.r),
        (2.5, 5.5, 2.5)
    );
    let c = &s.controller;
    assert_eq!(
        c.gamma,
        PerEntry::Each(vec![2e-4, 0.05, 0.01, 0.02, 0.05, 0.05])
    );
    assert_eq!(
        c.theta_hat0_factors,
        Some(PerEntry::Each(vec![0.1, 0.05, 0.3, 2.0, 2.0, 0.05]))
    );
    assert_eq!(
        (&c.beta1, &c.beta2, &c.alpha, c.sigma, &c.u_max),
        (
            &PerEntry::One(6.0),
            &PerEntry::One(9.0),
            &PerEntry::One(3.0),
            0.1,
            &PerEntry::One(24.0)
        )
    );
    // The S-7.1 floors on θ̂₁, θ̂₃ (and θ̂₄, θ̂₅ for the recommended controller).
    let inf = f64::INFINITY;
    assert_eq!(
        c.theta_min,
        PerEntry::Each(vec![0.01, -inf, 0.01, -inf, -inf, -inf])
    );
    assert_eq!(
        c.recommended_theta_min,
        PerEntry::Each(vec![0.01, -inf, 0.01, 0.01, 0.01, -inf])
    );
}
