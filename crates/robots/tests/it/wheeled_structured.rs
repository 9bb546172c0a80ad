//! The structured reduction of wheeled URDF robots (`PfaffianSystem::structured_reduction`,
//! read by `UnknownInputGains`): `M₂ = Sᵀ M S`, `Sᵀ (M Ṡ v + C q̇ + G)`, `B̄₁ = Sᵀ B` (eqs. 5,
//! 7) over the structural non-zeros of `S = T(q)⁻¹ S_b` (eqs. 3–4), with `Ṡ v` in closed form
//! and one RNEA pass, against the dense products with `Ṡ` by AD (`pfaff_control`'s generic
//! route), at pseudo-random states, to 1e-12 relative.

use std::path::Path;

use nalgebra::{SMatrix, SVector};
use pfaff_control::{
    Reduced, UnknownInputGains, lie_derivatives, lie_derivatives_mechanical, null_space_basis_dot,
    reduced_inertia_and_bias, reduced_input_acceleration,
};
use pfaff_model::reduction::{reduced_inertia, reduced_input};
use pfaff_model::{
    Actuator, DcMotor, DirectTorque, OnConfiguration, ParameterizedModel, PfaffianSystem, linalg,
};
use pfaff_robots::urdf::UrdfDocument;
use pfaff_robots::wheeled::{WheelOptions, WheeledModel, WheeledOutput};

/// A small deterministic generator (xorshift), values in `[lo, hi)`.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn close<const R: usize, const C: usize>(
    what: &str,
    got: &SMatrix<f64, R, C>,
    want: &SMatrix<f64, R, C>,
) {
    let scale = want.amax().max(1.0);
    assert!(
        (got - want).amax() <= 1e-12 * scale,
        "{what}: {got} against {want}"
    );
}

fn model(file: &str, opts: &WheelOptions) -> WheeledModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(file);
    let doc = UrdfDocument::load(&path).expect("reads");
    WheeledModel::from_document(&doc, opts).expect("a wheeled robot")
}

/// At `states` pseudo-random states of robot `file` sized `<N, M, K>`: the structured
/// reduction (if `structured`, else its absence) equals the dense one, and so do
/// `UnknownInputGains`' accelerations (with `actuator`) and the mechanical Lie engine on it
/// against the generic engine on `Reduced`.
fn check<const N: usize, const M: usize, const K: usize, const NX: usize, Act: Actuator<K>>(
    file: &str,
    opts: &WheelOptions,
    actuator: &Act,
    structured: bool,
) {
    let wm = model(file, opts);
    let sys = wm.sized::<N, M, K>().expect("sizes");
    assert_eq!(sys.null_space_pattern().is_some(), structured, "{file}");
    let out = WheeledOutput::<N, K>::new(&sys, wm.default_output(0.1).unwrap()).unwrap();
    let uig = UnknownInputGains::<_, _, N, M, K>::new(&sys, actuator);
    let reduced = Reduced::<_, _, N, M, K>::new(&sys, actuator);
    let n = wm.n();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..8 {
        // The robot's own coordinates anywhere, padding at rest (as the rows hold it).
        let q = SVector::<f64, N>::from_fn(|i, _| if i < n { rng.next(-3.0, 3.0) } else { 0.0 });
        let v = SVector::<f64, K>::from_fn(|_, _| rng.next(-1.5, 1.5));
        let theta = SVector::<f64, K>::from_fn(|_, _| rng.next(0.5, 1.5));
        let at = format!("{file} at q = {q}, v = {v}");

        // The dense products: S, Ṡ by AD, M, C q̇ + G, B.
        let (s, s_dot) = null_space_basis_dot::<f64, _, N, M, K>(&sys, &q, &v);
        let q_dot = s * v;
        let m = sys.inertia_matrix(&q);
        let m2 = reduced_inertia(&m, &s);
        let forces = s.transpose() * (m * (s_dot * v) + sys.bias_forces(&q, &q_dot));
        let b1 = reduced_input(&s, &sys.input_matrix(&q));
        match (sys.structured_reduction(&q, &v), structured) {
            (Some(r), true) => {
                close(&format!("M2, {at}"), &r.m2, &m2);
                close(&format!("S^T f, {at}"), &r.forces, &forces);
                close(&format!("B1, {at}"), &r.b1, &b1);
                let r0 = sys.structured_inertia_input(&q).expect("structured");
                close(&format!("M2 (q only), {at}"), &r0.m2, &m2);
                close(&format!("B1 (q only), {at}"), &r0.b1, &b1);
                assert_eq!(r0.forces, SVector::<f64, K>::zeros());
            }
            (None, false) => assert!(sys.structured_inertia_input(&q).is_none()),
            (r, _) => panic!("{at}: structured reduction {:?}", r.is_some()),
        }

        // UnknownInputGains against pfaff_control's dense route.
        let (m2d, bias) = reduced_inertia_and_bias::<f64, _, _, N, M, K>(&sys, actuator, &q, &v);
        let a_dense = -linalg::solve_spd(&m2d, &bias).expect("SPD");
        let g_dense =
            reduced_input_acceleration::<f64, _, _, N, M, K>(&sys, actuator, &q).expect("SPD");
        let g_dense = SMatrix::<f64, K, K>::from_fn(|i, j| theta[i] * g_dense[(i, j)]);
        let (a, g) = uig.accelerations(&theta, &q, &v);
        close(&format!("a, {at}"), &a, &a_dense);
        close(&format!("G, {at}"), &g, &g_dense);
        close(
            &format!("drift_acceleration, {at}"),
            &uig.drift_acceleration(&theta, &q, &v),
            &a_dense,
        );
        close(
            &format!("input_acceleration, {at}"),
            &uig.input_acceleration(&theta, &q),
            &g_dense,
        );

        // The mechanical engine on UnknownInputGains (θ = 1) against the generic engine on
        // Reduced (the dense reduction throughout).
        let ones = SVector::<f64, K>::from_element(1.0);
        let fast = lie_derivatives_mechanical::<f64, _, _, N, K, K, K>(&uig, &ones, &out, &q, &v);
        let x = SVector::<f64, NX>::from_fn(|i, _| if i < N { q[i] } else { v[i - N] });
        let slow = lie_derivatives::<_, _, NX, K, K>(&reduced, &OnConfiguration(&out), &x).unwrap();
        close(&format!("h, {at}"), &fast.lie.h, &slow.h);
        close(&format!("Lf h, {at}"), &fast.lie.lie_f_h, &slow.lie_f_h);
        close(&format!("Lf2 h, {at}"), &fast.lie.lie_f2_h, &slow.lie_f2_h);
        close(&format!("D, {at}"), &fast.lie.decoupling, &slow.decoupling);
        // Without the structural zeros of S (f64) as with them (Dual64); at θ = 1 and θ.
        let inline = crate::sparse_engine::Inline(&uig);
        crate::sparse_engine::assert_sparse_equals_dense(file, 1e-13, &inline, &ones, &out, &q, &v);
        crate::sparse_engine::assert_sparse_equals_dense(
            file, 1e-13, &inline, &theta, &out, &q, &v,
        );
    }
}

#[test]
fn the_structured_reduction_equals_the_dense_one() {
    let d = WheelOptions::default();
    let arm = WheelOptions {
        locked: vec!["gripper_left_joint".into()],
        ..WheelOptions::default()
    };
    // The mobile manipulator of issue 19, as bench_report reads it and with the file's frames.
    check::<9, 3, 6, 15, _>(
        "data/urdf/turtlebot3_manipulation.urdf",
        &arm,
        &DirectTorque,
        true,
    );
    check::<9, 3, 6, 15, _>(
        "data/urdf/turtlebot3_manipulation.urdf",
        &WheelOptions {
            idealise_frames: false,
            ..arm
        },
        &DirectTorque,
        true,
    );
    // Differential drives, exact and padded, with direct torque and with DC motors
    // (`K_v ≠ 0`, `K_u ≠ I`).
    let motor = DcMotor::<2>::new(7.2, 2.6, SMatrix::<f64, 2, 2>::new(1.5, 0.2, -0.3, 1.1))
        .expect("a motor");
    check::<5, 3, 2, 7, _>("data/urdf/turtlebot3_burger.urdf", &d, &DirectTorque, true);
    check::<5, 3, 2, 7, _>("data/urdf/turtlebot3_waffle_pi.urdf", &d, &motor, true);
    check::<24, 22, 2, 26, _>("data/urdf/turtlebot3_burger.urdf", &d, &motor, true);
    // Castor swivels move wheels: S_b(q) is not constant, the dense reduction stays.
    check::<9, 7, 2, 11, _>(
        "tests/data/castor_diff_drive.urdf",
        &d,
        &DirectTorque,
        false,
    );
    check::<9, 7, 2, 11, _>("tests/data/castor_diff_drive.urdf", &d, &motor, false);
}
