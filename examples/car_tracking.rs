//! Closed-loop tracking for the car-like robot with the paper's adaptive controller
//! (eqs. 13–22), nothing hand-derived: `D̂`, `L_f²ĥ` from the generic reduction by AD, `W` from
//! the AD regressor, the unknown parameters being the two input gains
//! (`pfaff::control::UnknownInputGains`, true value 1, initial estimate 0.5) of two DC motors
//! with back-EMF damping, so that every motion needs input.
//!
//! `cargo run --release --example car_tracking`: the steered look-ahead point tracks a
//! figure-of-eight (eq. 51 shape); ends in assertions.

use nalgebra::{Matrix2, Vector2, Vector4, Vector6};
use pfaff::control::{
    AdRegressor, AdaptationError, AdaptiveController, AdaptiveLaw, BoxProjection, ControllerConfig,
    Lissajous, Modification, Reduced, TrackingGains, UnknownInputGains,
};
use pfaff::model::{DcMotor, OutputMap, join_state};
use pfaff::robots::car::{Car, SteeredLookAhead};
use pfaff::runner::{AffinePlant, Integrator};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let car = Car::typical();
    let output = SteeredLookAhead::new(&car, 0.3)?;
    // k1 = 1 (force or torque per unit input), back-EMF damping k2 X v with X = diag(1, 0.05).
    let motor = DcMotor::new(1.0, 4.0, Matrix2::new(1.0, 0.0, 0.0, 0.05))?;
    let model = UnknownInputGains::new(&car, &motor);
    let regressor = AdRegressor::<_, _, 4>::new(&model, &output);
    let config = ControllerConfig {
        gains: TrackingGains::uniform(4.0, 4.0, 2.0)?,
        law: AdaptiveLaw::diagonal(Vector2::new(40.0, 2.0), Modification::sigma(0.001))?
            .with_projection(BoxProjection::floors(&[(0, 0.1), (1, 0.1)])?),
        u_max: Some(Vector2::new(200.0, 20.0)),
        error: AdaptationError::SaturationAware,
        max_condition: 1e10,
    };
    let mut ctl = AdaptiveController::<_, _, _, 4, 2, 2, 6>::new(
        &model,
        &output,
        regressor,
        config,
        Vector2::new(0.5, 0.5),
    )?;
    // The true plant: the reduced car with its true (unit) input gains.
    let plant = AffinePlant(Reduced::new(&car, &motor));
    let reference = Lissajous {
        xg: 0.0,
        yg: 0.0,
        r: 3.0,
        wr: 0.1,
    };

    let (dt, t_end) = (0.01, 80.0);
    let mut x: Vector6<f64> =
        join_state(&Vector4::new(-0.6, -0.3, 0.4, 0.0), &Vector2::new(0.0, 0.0));
    let mut worst_late = 0.0_f64;
    let mut effort_late = 0.0_f64;
    let n = (t_end / dt) as usize;
    for k in 0..=n {
        let t = k as f64 * dt;
        let step = ctl.step(t, &x, &reference, dt)?;
        let e = output.output(&x.fixed_rows::<4>(0).into_owned()) - step.reference.y;
        if k % 1000 == 0 {
            println!(
                "t = {t:5.1} s  |e| = {:.5} m  theta_hat = [{:.3}, {:.3}]  u = [{:.2}, {:.2}]",
                e.norm(),
                ctl.theta_hat()[0],
                ctl.theta_hat()[1],
                step.ua_sat[0],
                step.ua_sat[1]
            );
        }
        if t >= 60.0 {
            worst_late = worst_late.max(e.norm());
            effort_late = effort_late.max(step.ua_sat[0].abs());
        }
        x = Integrator::Rk4.advance(&plant, t, &x, &step.ua_sat, dt, 2);
        assert!(x.iter().all(|v| v.is_finite()), "state blew up at t = {t}");
    }
    println!(
        "max |e| over t >= 60 s: {worst_late:.2e} m; theta_hat = {:?}",
        ctl.theta_hat().as_slice()
    );
    assert!(
        worst_late < 1e-2,
        "tracking error {worst_late} m after 60 s"
    );
    assert!(
        effort_late > 0.1,
        "the motors must work against back-EMF damping: {effort_late}"
    );
    // The estimates moved from 0.5 towards the true gains 1.
    assert!(
        ctl.theta_hat()[0] > 0.6,
        "theta_hat = {:?}",
        ctl.theta_hat()
    );
    assert!(
        x[3].abs() < std::f64::consts::FRAC_PI_2,
        "steering stays in S(q)'s domain"
    );
    println!("ok");
    Ok(())
}
