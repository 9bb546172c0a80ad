//! The mobile manipulator (a differential-drive base carrying an arm, from URDF) against
//! physics and independent derivations: the paper's WMR in URDF form (eq. 48 by hand), the
//! full tree with the rolling constraints, energy balance with gravity, finite differences,
//! and malformed files. No expected value comes from the code under test.

use std::path::{Path, PathBuf};

use approx::assert_relative_eq;
use nalgebra::{SMatrix, SVector};
use pfaff_control::{
    AdRegressor, Reduced, UnknownInputGains, lie_derivatives, lie_derivatives_mechanical,
    reduced_matrices,
};
use pfaff_model::{
    ControlAffine, DirectTorque, OnConfiguration, OutputMap, ParameterizedModel, PfaffianSystem,
    Regressor, join_state,
};
use pfaff_robots::mobile_manipulator::{
    BaseAndJoints, FullTree, InputGainRegressor, MobileManipulator, MobileManipulator4,
    MobileManipulatorError, MobileManipulatorOptions, TaskSpace, arm_joint_names,
};
use proptest::prelude::*;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn text(rel: &str) -> String {
    std::fs::read_to_string(repo().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn manipulator() -> MobileManipulator4 {
    MobileManipulator4::from_urdf_str(
        &text("data/urdf/turtlebot3_manipulation.urdf"),
        &MobileManipulatorOptions::default(),
    )
    .expect("the real file loads")
}

fn state(seed: u64) -> (SVector<f64, 7>, SVector<f64, 6>) {
    // A small deterministic generator (splitmix64) for states away from any special value.
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) as f64 / u64::MAX as f64) * 2.0 - 1.0
    };
    let q = SVector::<f64, 7>::from_fn(|i, _| if i < 2 { 2.0 * next() } else { 1.2 * next() });
    let v = SVector::<f64, 6>::from_fn(|i, _| if i == 0 { 0.3 * next() } else { next() });
    (q, v)
}

#[test]
fn the_real_file_gives_four_arm_joints_and_the_turtlebot_wheels() {
    let mm = manipulator();
    assert_eq!(mm.arm_joints(), ["joint1", "joint2", "joint3", "joint4"]);
    assert_eq!(
        mm.wheel_joints(),
        &[
            "wheel_right_joint".to_owned(),
            "wheel_left_joint".to_owned()
        ]
    );
    assert!(
        mm.locked_joints()
            .contains(&"gripper_left_joint".to_owned())
    );
    // r from the wheel collision cylinder, b from the joint origins y = ±0.144 (the file).
    assert_relative_eq!(mm.wheel_radius(), 0.033, epsilon = 1e-15);
    assert_relative_eq!(mm.half_track(), 0.144, epsilon = 1e-15);
    assert_eq!(mm.state_names().len(), 13);
    assert_eq!(mm.input_names()[..3], ["tau_R", "tau_L", "tau_joint1"]);
    let names = arm_joint_names(
        &text("data/urdf/turtlebot3_manipulation.urdf"),
        &MobileManipulatorOptions::default(),
    )
    .unwrap();
    assert_eq!(names.len(), 4);
}

#[test]
fn inertia_is_symmetric_positive_definite_and_b2_is_the_drive_geometry() {
    let mm = manipulator();
    for seed in 0..20 {
        let (q, _) = state(seed);
        let m = PfaffianSystem::<7, 1, 6>::inertia_matrix(&mm, &q);
        assert_relative_eq!(m, m.transpose(), epsilon = 1e-15);
        assert!(m.cholesky().is_some(), "M(q) not positive definite at {q}");
        let m2 = mm.fast_dynamics(&q, &SVector::zeros(), false).m2;
        assert!(m2.cholesky().is_some());
    }
    // B₂ = Sᵀ B: wheel torque τ pushes the axle with τ/r and turns it with ±b τ/r.
    let (r, b) = (0.033, 0.144);
    let mut hand = SMatrix::<f64, 6, 6>::identity();
    hand[(0, 0)] = 1.0 / r;
    hand[(0, 1)] = 1.0 / r;
    hand[(1, 0)] = b / r;
    hand[(1, 1)] = -b / r;
    assert_relative_eq!(mm.reduced_input(), hand, epsilon = 1e-12);
}

#[test]
fn christoffel_coriolis_makes_m_dot_minus_2c_skew() {
    let mm = manipulator();
    let (q, v) = state(3);
    let s = PfaffianSystem::<7, 1, 6>::null_space_basis(&mm, &q);
    let q_dot = s * v;
    let h = 1e-6;
    let m_dot = (PfaffianSystem::<7, 1, 6>::inertia_matrix(&mm, &(q + q_dot * h))
        - PfaffianSystem::<7, 1, 6>::inertia_matrix(&mm, &(q - q_dot * h)))
        / (2.0 * h);
    let c = mm.coriolis_matrix(&q, &q_dot);
    let n = m_dot - c * 2.0;
    assert!((n + n.transpose()).amax() < 1e-7 * m_dot.amax().max(1.0));
}

#[test]
fn reduced_equals_the_full_tree_with_rolling_constraints() {
    let mm = manipulator();
    let full = FullTree { robot: &mm };
    for seed in 0..10 {
        let (q, v) = state(seed);
        let qf = mm.full_configuration(&q);
        let a = reduced_matrices::<f64, _, _, 7, 1, 6>(&mm, &DirectTorque, &q, &v);
        let f = reduced_matrices::<f64, _, _, 9, 3, 6>(&full, &DirectTorque, &qf, &v);
        // S_f spans the null space of the full constraints.
        let af = full.constraint_matrix(&qf) * full.null_space_basis(&qf);
        assert!(af.amax() < 1e-14);
        assert_relative_eq!(a.m2, f.m2, max_relative = 1e-12, epsilon = 1e-14);
        assert_relative_eq!(a.b2, f.b2, max_relative = 1e-12, epsilon = 1e-14);
        assert_relative_eq!(
            a.c2 * v + a.g2,
            f.c2 * v + f.g2,
            max_relative = 1e-10,
            epsilon = 1e-12
        );
        // The no-AD path (CRBA, RNEA) gives the same reduced quantities.
        let fd = mm.fast_dynamics(&q, &v, true);
        assert_relative_eq!(fd.m2, a.m2, max_relative = 1e-12, epsilon = 1e-14);
        assert_relative_eq!(
            fd.bias,
            a.c2 * v + a.g2,
            max_relative = 1e-10,
            epsilon = 1e-12
        );
    }
}

#[test]
fn gravity_acts_on_the_arm_and_not_on_the_planar_base() {
    let mm = manipulator();
    let (q, _) = state(5);
    let g = mm.generalized_forces(&q, &SVector::zeros());
    // A horizontal translation or a yaw of the whole robot does no work against gravity,
    // up to the wheels' tiny centre-of-mass offsets from their axes.
    assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12);
    assert!(g[2].abs() < 1e-9, "yaw gravity {}", g[2]);
    // Joint 2 lifts every link beyond it: a real torque, N m.
    assert!(g[4].abs() > 0.05, "joint2 gravity torque {}", g[4]);
}

#[test]
fn energy_balance_with_gravity() {
    // d/dt (T + V) = vᵀ B₂ τ on the reduced system: integrate with a constant τ by RK4 and
    // compare T + V − ∫ vᵀ B₂ τ dt at the start and the end.
    let mm = manipulator();
    let sys = Reduced::new(&mm, &DirectTorque);
    let tree = mm.tree_model().with_dof::<9>().unwrap();
    let tau = SVector::<f64, 6>::from_column_slice(&[0.02, -0.01, 0.01, 0.05, -0.02, 0.005]);
    let (q0, v0) = state(7);
    let mut x: SVector<f64, 13> = join_state(&q0, &(v0 * 0.3));
    let energy = |x: &SVector<f64, 13>| {
        let q: SVector<f64, 7> = x.fixed_rows::<7>(0).into_owned();
        let v: SVector<f64, 6> = x.fixed_rows::<6>(7).into_owned();
        let m2 = mm.fast_dynamics(&q, &v, false).m2;
        0.5 * v.dot(&(m2 * v)) + tree.potential_energy(&mm.full_configuration(&q))
    };
    let power = |x: &SVector<f64, 13>| {
        let v: SVector<f64, 6> = x.fixed_rows::<6>(7).into_owned();
        v.dot(&(mm.reduced_input() * tau))
    };
    let f = |x: &SVector<f64, 13>| {
        ControlAffine::<13, 6>::drift(&sys, x) + ControlAffine::<13, 6>::input_fields(&sys, x) * tau
    };
    let (e0, mut work) = (energy(&x), 0.0);
    let h = 2.5e-4;
    for _ in 0..2000 {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        let p1 = power(&x);
        let p2 = power(&(x + k1 * (h / 2.0)));
        let p3 = power(&(x + k2 * (h / 2.0)));
        let p4 = power(&(x + k3 * h));
        work += (p1 + 2.0 * p2 + 2.0 * p3 + p4) * h / 6.0;
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    let drift = energy(&x) - e0 - work;
    assert!(
        drift.abs() < 1e-8 * (1.0 + work.abs()),
        "energy balance off by {drift:e} (work {work:e})"
    );
}

#[test]
fn controller_model_is_unknown_input_gains_with_no_ad() {
    let mm = manipulator();
    let uig = UnknownInputGains::new(&mm, &DirectTorque);
    let out = BaseAndJoints::default();
    let theta = SVector::<f64, 6>::from_column_slice(&[0.9, 1.1, 0.8, 1.2, 1.0, 0.7]);
    for seed in 0..5 {
        let (q, v) = state(seed);
        assert_relative_eq!(
            mm.drift_acceleration(&theta, &q, &v),
            uig.drift_acceleration(&theta, &q, &v),
            max_relative = 1e-10,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            mm.input_acceleration(&theta, &q),
            uig.input_acceleration(&theta, &q),
            max_relative = 1e-12,
            epsilon = 1e-12
        );
        let x: SVector<f64, 13> = join_state(&q, &v);
        let u = SVector::<f64, 6>::from_column_slice(&[0.1, -0.2, 0.3, 0.05, -0.1, 0.2]);
        let w_closed = InputGainRegressor {
            robot: &mm,
            output: &out,
        }
        .regressor(&x, &u);
        let w_ad = AdRegressor::<_, _, 7>::new(&uig, &out).regressor(&x, &u);
        assert_relative_eq!(w_closed, w_ad, max_relative = 1e-10, epsilon = 1e-12);
    }
}

#[test]
fn lie_derivatives_match_central_differences_and_both_engines() {
    let mm = manipulator();
    let out = BaseAndJoints::default();
    let sys = Reduced::new(&mm, &DirectTorque);
    let (q, v) = state(11);
    let x: SVector<f64, 13> = join_state(&q, &v);
    let general =
        lie_derivatives::<_, _, 13, 6, 6>(&sys, &OnConfiguration::<_, 7>(&out), &x).unwrap();
    let mech = lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(
        &mm,
        &SVector::from_element(1.0),
        &out,
        &q,
        &v,
    );
    assert_relative_eq!(
        general.lie_f2_h,
        mech.lie.lie_f2_h,
        max_relative = 1e-9,
        epsilon = 1e-11
    );
    assert_relative_eq!(
        general.decoupling,
        mech.lie.decoupling,
        max_relative = 1e-10
    );
    // Central differences: L_f h = ∂h/∂x f, L_f²h = ∂(L_f h)/∂x f, D = ∂(L_f h)/∂x g.
    let h_of =
        |x: &SVector<f64, 13>| OutputMap::<7, 6>::output(&out, &x.fixed_rows::<7>(0).into_owned());
    let f = ControlAffine::<13, 6>::drift(&sys, &x);
    let g = ControlAffine::<13, 6>::input_fields(&sys, &x);
    let eps = 1e-6;
    let dir = |fun: &dyn Fn(&SVector<f64, 13>) -> SVector<f64, 6>, d: &SVector<f64, 13>| {
        (fun(&(x + d * eps)) - fun(&(x - d * eps))) / (2.0 * eps)
    };
    let lf_h = |y: &SVector<f64, 13>| {
        let fy = ControlAffine::<13, 6>::drift(&sys, y);
        let e = 1e-6;
        (h_of(&(y + fy * e)) - h_of(&(y - fy * e))) / (2.0 * e)
    };
    assert_relative_eq!(dir(&h_of, &f), general.lie_f_h, epsilon = 1e-8);
    assert_relative_eq!(
        dir(&lf_h, &f),
        general.lie_f2_h,
        epsilon = 2e-4,
        max_relative = 1e-4
    );
    for j in 0..6 {
        let gj: SVector<f64, 13> = g.column(j).into_owned();
        let col: SVector<f64, 6> = general.decoupling.column(j).into_owned();
        assert_relative_eq!(dir(&lf_h, &gj), col, epsilon = 1e-3, max_relative = 1e-4);
    }
}

#[test]
fn decoupling_is_nonsingular_for_the_default_output_and_task_space_is_square() {
    let mm = manipulator();
    let out = BaseAndJoints::default();
    for seed in 0..10 {
        let (q, v) = state(seed);
        let d = lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(
            &mm,
            &SVector::from_element(1.0),
            &out,
            &q,
            &v,
        )
        .lie
        .decoupling;
        // det D = det(J S) det(M₂)⁻¹ det(B₂) with det(J S) = L (module docs).
        let m2 = mm.fast_dynamics(&q, &v, false).m2;
        let expected = 0.1 * mm.reduced_input().determinant() / m2.determinant();
        assert_relative_eq!(d.determinant(), expected, max_relative = 1e-9);
    }
    let task = TaskSpace::new(&mm, 0.1, None).unwrap();
    let (q, v) = state(2);
    let lie = lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(
        &mm,
        &SVector::from_element(1.0),
        &task,
        &q,
        &v,
    );
    assert!(lie.lie.decoupling.determinant().abs() > 0.0);
    assert!(lie.lie.h[4] > 0.0, "the end effector is above the ground");
}

#[test]
fn the_paper_wmr_as_a_mobile_manipulator_without_arm_is_eq_48() {
    // data/robots/paper_wmr.urdf is the eq. (52) robot; with its wheels spinning (always in
    // the tree model): M₂ = diag(m + 2 I_w/r², I + 2 b² I_w/r²), C₂ v = m_C d [−ω², v ω]
    // (eq. 48), with m = 38, I = 19.995, m_C = 36, d = 0.3, I_w = 0.005, r = 0.15, b = 0.75.
    let mm = MobileManipulator::<3, 2, 5>::from_urdf_str(
        &text("data/robots/paper_wmr.urdf"),
        &MobileManipulatorOptions::default(),
    )
    .unwrap();
    let (r, b, i_w) = (0.15, 0.75, 0.005);
    let m2_hand = nalgebra::Matrix2::new(
        38.0 + 2.0 * i_w / (r * r),
        0.0,
        0.0,
        19.995 + 2.0 * b * b * i_w / (r * r),
    );
    for (phi, v, w) in [(0.3, 1.2, -0.4), (-2.0, -0.5, 0.9)] {
        let q = SVector::<f64, 3>::new(1.0, -2.0, phi);
        let vv = SVector::<f64, 2>::new(v, w);
        let fd = mm.fast_dynamics(&q, &vv, true);
        assert_relative_eq!(fd.m2, m2_hand, max_relative = 1e-12, epsilon = 1e-12);
        let c2v = SVector::<f64, 2>::new(-36.0 * 0.3 * w * w, 36.0 * 0.3 * v * w);
        assert_relative_eq!(fd.bias, c2v, max_relative = 1e-12, epsilon = 1e-12);
        let rm = reduced_matrices::<f64, _, _, 3, 1, 2>(&mm, &DirectTorque, &q, &vv);
        assert_relative_eq!(
            rm.c2 * vv + rm.g2,
            c2v,
            max_relative = 1e-10,
            epsilon = 1e-10
        );
    }
}

fn err(xml: &str, opts: &MobileManipulatorOptions) -> MobileManipulatorError {
    MobileManipulator4::from_urdf_str(xml, opts).expect_err("must be rejected")
}

#[test]
fn bad_files_and_options_get_typed_errors_naming_the_element() {
    let real = text("data/urdf/turtlebot3_manipulation.urdf");
    let default = MobileManipulatorOptions::default();
    // One wheel: the right wheel joint becomes fixed.
    let one_wheel = real.replacen(
        "<joint name=\"wheel_right_joint\" type=\"continuous\">",
        "<joint name=\"wheel_right_joint\" type=\"fixed\">",
        1,
    );
    let e = err(&one_wheel, &default);
    assert!(matches!(e, MobileManipulatorError::Base(_)), "{e}");
    // Unknown arm joint.
    let named = MobileManipulatorOptions {
        arm_joints: Some(vec!["joint1".into(), "elbow".into()]),
        ..Default::default()
    };
    let e = err(&real, &named);
    assert!(matches!(&e, MobileManipulatorError::UnknownArmJoint { name, .. } if name == "elbow"));
    // A wheel named as an arm joint.
    let wheel = MobileManipulatorOptions {
        arm_joints: Some(vec!["wheel_left_joint".into()]),
        ..Default::default()
    };
    let e = err(&real, &wheel);
    assert!(
        matches!(&e, MobileManipulatorError::NotAnArmJoint { name, .. } if name == "wheel_left_joint")
    );
    // A floating joint in the arm.
    let floating = real.replacen(
        "<joint name=\"joint3\" type=\"revolute\">",
        "<joint name=\"joint3\" type=\"floating\">",
        1,
    );
    let e = err(&floating, &default);
    assert!(e.to_string().contains("joint3"), "{e}");
    // Negative mass.
    let negative = real.replacen(
        "<mass value=\"1.3850917e-01\" />",
        "<mass value=\"-1.0\" />",
        1,
    );
    let e = err(&negative, &default);
    assert!(e.to_string().contains("link3"), "{e}");
    // A loop: link1 also made the child of link4.
    let looped = real.replacen(
        "<link name=\"link1\">",
        "<joint name=\"loop\" type=\"fixed\"><parent link=\"link4\"/><child link=\"link1\"/></joint>\n  <link name=\"link1\">",
        1,
    );
    let e = err(&looped, &default);
    assert!(e.to_string().contains("link1"), "{e}");
    // The wrong arm size for the type.
    let three = MobileManipulatorOptions {
        arm_joints: Some(vec!["joint1".into(), "joint2".into(), "joint3".into()]),
        ..Default::default()
    };
    let e = err(&real, &three);
    assert!(matches!(
        e,
        MobileManipulatorError::ArmSize {
            expected: 4,
            found: 3,
            ..
        }
    ));
    assert!(MobileManipulator::<6, 5, 8>::from_urdf_str(&real, &three).is_ok());
    // L = 0 makes D singular: refused.
    assert!(BaseAndJoints::new(0.0).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn fast_and_generic_reductions_agree(seed in 0u64..1_000_000) {
        let mm = manipulator();
        let (q, v) = state(seed);
        let a = reduced_matrices::<f64, _, _, 7, 1, 6>(&mm, &DirectTorque, &q, &v);
        let fd = mm.fast_dynamics(&q, &v, true);
        prop_assert!((fd.m2 - a.m2).amax() <= 1e-12 * a.m2.amax());
        prop_assert!((fd.bias - (a.c2 * v + a.g2)).amax() <= 1e-10 * (1.0 + fd.bias.amax()));
    }
}

/// The model's accelerations from one CRBA, the block structure of `S_f` and one `L D Lᵀ`
/// factorization (`ParameterizedModel::accelerations`) equal the dense route: `M₂`, `C₂ v + G₂`
/// and `B₂` by AD on the reduced system (`reduced_matrices`), `B₂ = S_fᵀ E` as a dense product,
/// and `M₂⁻¹` by nalgebra's LU; and they equal the model's two separate methods.
#[test]
fn one_factorization_equals_the_dense_route() {
    let mm = manipulator();
    let q0 = SVector::<f64, 7>::zeros();
    assert_eq!(
        mm.reduced_input(),
        mm.full_null_space(&q0).transpose() * mm.input_placement()
    );
    let theta = SVector::<f64, 6>::from_fn(|i, _| 0.7 + 0.13 * i as f64);
    for seed in 0..10 {
        let (q, v) = state(seed);
        let rm = reduced_matrices::<f64, _, _, 7, 1, 6>(&mm, &DirectTorque, &q, &v);
        let lu = rm.m2.lu();
        let a_dense = -lu.solve(&(rm.c2 * v + rm.g2)).unwrap();
        let g_dense = SMatrix::<f64, 6, 6>::from_diagonal(&theta) * lu.solve(&rm.b2).unwrap();
        let (a, g) = ParameterizedModel::<7, 6, 6>::accelerations(&mm, &theta, &q, &v);
        assert_relative_eq!(a, a_dense, max_relative = 1e-10, epsilon = 1e-12);
        assert_relative_eq!(g, g_dense, max_relative = 1e-12, epsilon = 1e-12);
        let a_sep = ParameterizedModel::<7, 6, 6>::drift_acceleration(&mm, &theta, &q, &v);
        let g_sep = ParameterizedModel::<7, 6, 6>::input_acceleration(&mm, &theta, &q);
        assert_relative_eq!(a, a_sep, max_relative = 1e-14, epsilon = 1e-14);
        assert_relative_eq!(g, g_sep, max_relative = 1e-14, epsilon = 1e-14);
    }
}
