//! The mobile manipulator's generated Lie derivatives in the controller (issue 22, item 4):
//! the committed `src/generated/mm_controller_lie.rs` is what regenerating gives; with it as
//! the controller's [`LieSource`], [`AdaptiveController`] computes what it computes with the AD
//! engine, to 1e-12, step after step in closed loop; another robot or output is refused.
//!
//! Regenerate the committed file with `PFAFF_REGENERATE=1 cargo test --test it generated_mm`.

use nalgebra::SVector;
use pfaff::control::AdaptiveController;
use pfaff::generated::{GeneratedMmLie, embedded_mobile_manipulator, mm_lie_module};
use pfaff::model::ParameterizedModel;
use pfaff::registry::{Registry, RobotTable, TURTLEBOT3_MANIPULATION_URDF};
use pfaff::robots::mobile_manipulator::{
    BaseAndJoints, InputGainRegressor, MobileManipulator4, MobileManipulatorOptions,
};
use pfaff::scenario::ControllerKind;

use crate::common::close_1e12 as close;

#[test]
fn committed_module_is_what_regenerating_gives() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/generated/mm_controller_lie.rs"
    );
    let fresh = mm_lie_module().unwrap();
    if std::env::var_os("PFAFF_REGENERATE").is_some() {
        std::fs::write(path, &fresh).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == fresh,
        "src/generated/mm_controller_lie.rs is stale: regenerate with \
         `PFAFF_REGENERATE=1 cargo test --test it generated_mm`"
    );
    // Straight-line code; the only conditions are the positive pivots of M₂ = L D Lᵀ (six
    // pivots, `d > 0` and `d < ∞` each).
    for word in [
        "for ", "while ", "loop ", "Vec", "vec!", "Box", "match ", "if ",
    ] {
        assert!(!fresh.contains(word), "generated code contains {word:?}");
    }
    assert_eq!(fresh.matches("valid &= ").count(), 12);
}

/// `x = [q; v]`'s derivative for the plant: `q̇ = S(q) v`, `v̇ = a + G u` at the true input
/// gains `θ = 1` (eq. 8).
fn plant(mm: &MobileManipulator4, x: &SVector<f64, 13>, u: &SVector<f64, 6>) -> SVector<f64, 13> {
    let q = x.fixed_rows::<7>(0).into_owned();
    let v = x.fixed_rows::<6>(7).into_owned();
    let (a, g) = mm.accelerations(&SVector::from_element(1.0), &q, &v);
    let mut dx = SVector::<f64, 13>::zeros();
    dx.fixed_rows_mut::<7>(0)
        .copy_from(&(mm.kinematics(&q) * v));
    dx.fixed_rows_mut::<6>(7).copy_from(&(a + g * u));
    dx
}

#[test]
fn controller_on_generated_lie_equals_the_ad_controller_in_closed_loop() {
    let mm = embedded_mobile_manipulator().unwrap();
    let out = BaseAndJoints::default();
    let ones = SVector::<f64, 6>::from_element(1.0);
    let s = Registry::builtin()
        .build("mobile-manipulator", &RobotTable::new())
        .unwrap()
        .scenario(None)
        .unwrap()
        .resolve::<6, 6, 13>(ControllerKind::RobustAfl, &ones)
        .unwrap();
    // An estimate away from θ, so that D̂ at θ̂ differs from D at θ.
    let th0 = SVector::<f64, 6>::from_column_slice(&[0.8, 1.2, 0.9, 1.1, 0.7, 1.3]);
    let reg = || InputGainRegressor {
        robot: &mm,
        output: &out,
    };
    let mut ad =
        AdaptiveController::<_, _, _, 7, 6, 6, 13>::new(&mm, &out, reg(), s.config, th0).unwrap();
    let mut generated =
        AdaptiveController::<_, _, _, 7, 6, 6, 13>::new(&mm, &out, reg(), s.config, th0)
            .unwrap()
            .with_lie_source(GeneratedMmLie::new(&mm, &out).unwrap());
    let mut x = s.x0;
    let dt = 0.01;
    let mut moved = 0.0_f64;
    for k in 0..300 {
        let t = k as f64 * dt;
        let a = ad.step(t, &x, &s.reference, dt).unwrap();
        let g = generated.step(t, &x, &s.reference, dt).unwrap();
        for i in 0..6 {
            close("ua_cmd", g.ua_cmd[i], a.ua_cmd[i]);
            close("ua_sat", g.ua_sat[i], a.ua_sat[i]);
            close("theta_hat_dot", g.theta_hat_dot[i], a.theta_hat_dot[i]);
            close("theta_hat", generated.theta_hat()[i], ad.theta_hat()[i]);
            close("L_f2 h_hat", g.lie_hat.lie_f2_h[i], a.lie_hat.lie_f2_h[i]);
            for j in 0..6 {
                close(
                    "D_hat",
                    g.lie_hat.decoupling[(i, j)],
                    a.lie_hat.decoupling[(i, j)],
                );
                close("W", g.w[(i, j)], a.w[(i, j)]);
            }
        }
        moved = moved.max((ad.theta_hat() - th0).abs().max());
        // RK4 with the input held over the period.
        let u = a.ua_sat;
        let k1 = plant(&mm, &x, &u);
        let k2 = plant(&mm, &(x + k1 * (dt / 2.0)), &u);
        let k3 = plant(&mm, &(x + k2 * (dt / 2.0)), &u);
        let k4 = plant(&mm, &(x + k3 * dt), &u);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    // The run exercised the adaptation (θ̂ moved) and the robot moved.
    assert!(moved > 1e-6, "theta_hat did not move ({moved:e})");
    assert!((x - s.x0).norm() > 1e-3);
}

#[test]
fn generated_source_refuses_another_robot_or_output() {
    let mm = embedded_mobile_manipulator().unwrap();
    let msg = |e: pfaff::Error| e.to_string();
    // The look-ahead is a constant of the generated code.
    let m = msg(GeneratedMmLie::new(&mm, &BaseAndJoints::new(0.2).unwrap()).unwrap_err());
    assert!(m.contains("robot") && m.contains("differs"), "{m}");
    // A heavier link5: another robot, from the same file otherwise.
    let heavier = TURTLEBOT3_MANIPULATION_URDF.replacen(
        "<mass value=\"1.4327573e-01\" />",
        "<mass value=\"0.3\" />",
        1,
    );
    assert_ne!(heavier, TURTLEBOT3_MANIPULATION_URDF);
    let other =
        MobileManipulator4::from_urdf_str(&heavier, &MobileManipulatorOptions::default()).unwrap();
    let m = msg(GeneratedMmLie::new(&other, &BaseAndJoints::default()).unwrap_err());
    assert!(m.contains("robot") && m.contains("differs"), "{m}");
}
