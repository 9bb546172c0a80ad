//! The hot paths allocate nothing: one evaluation of `f`, `g`, `L_f h`, `L_f²h`, `D`
//! (on the θ-parametrized WMR and on the generic reduction), one `AdaptiveController::step`,
//! one regressor evaluation (hand-written and AD), and the constraint forces `λ`, the
//! constrained acceleration and the velocity projection of eq. (1) on the WMR and the car.
//!
//! A counting global allocator wraps `System`; it counts only on the thread that opened a
//! measurement and only while it is open (thread-local flag), so the test harness's own
//! allocations on other threads, and everything outside the measured region, are not counted.
//! Each measurement is preceded by one warm-up call.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use nalgebra::{Vector2, Vector5};
use pfaff::control::{
    AdRegressor, AdaptationError, AdaptiveController, Lissajous, Reduced, decoupling_diagnostic,
    lie_derivatives,
};
use pfaff::model::{AtTheta, ControlAffine, OnConfiguration, Regressor};
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams, WmrRegressor, WmrTheta};

struct Counting;

thread_local! {
    static ACTIVE: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // `try_with`: never panic inside the allocator (e.g. during thread teardown).
    let _ = ACTIVE.try_with(|a| {
        if a.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded unchanged to `System`; the bookkeeping touches only
// const-initialized thread-locals without destructors, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` once to warm up, then once more counting this thread's allocations.
fn allocations<R>(mut f: impl FnMut() -> R) -> usize {
    black_box(f());
    COUNT.with(|c| c.set(0));
    ACTIVE.with(|a| a.set(true));
    let r = f();
    ACTIVE.with(|a| a.set(false));
    black_box(r);
    COUNT.with(|c| c.get())
}

fn state() -> Vector5<f64> {
    Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2)
}

/// The counter works, so a 0 below means something.
#[test]
fn the_counter_sees_allocations() {
    assert_eq!(allocations(|| Vec::<f64>::with_capacity(8)), 1);
    assert!(allocations(|| vec![vec![1.0_f64; 3]; 2]) >= 3);
    // The SVD diagnostic is documented to allocate.
    let d = nalgebra::Matrix2::new(1.0, 2.0, 3.0, 4.0);
    assert!(allocations(|| decoupling_diagnostic(&d)) > 0);
    assert_eq!(allocations(|| 1 + 1), 0);
}

#[test]
fn theta_model_evaluations_do_not_allocate() {
    let model = WmrTheta::new(&WmrParams::PAPER);
    let sys = AtTheta::<_, 3, 6>::new(&model, WmrParams::PAPER.theta());
    let out = OnConfiguration(&LookAhead::PAPER);
    let x = state();
    assert_eq!(
        allocations(|| ControlAffine::<5, 2>::drift(&sys, black_box(&x))),
        0,
        "f"
    );
    assert_eq!(
        allocations(|| ControlAffine::<5, 2>::input_fields(&sys, black_box(&x))),
        0,
        "g"
    );
    assert_eq!(
        allocations(|| lie_derivatives(&sys, &out, black_box(&x)).unwrap()),
        0,
        "Lie"
    );
}

#[test]
fn generic_reduction_evaluations_do_not_allocate() {
    let wmr = Wmr::paper();
    let motor = wmr.params().motor().unwrap();
    let sys = Reduced::new(&wmr, &motor);
    let out = OnConfiguration(&LookAhead::PAPER);
    let x = state();
    assert_eq!(
        allocations(|| ControlAffine::<5, 2>::drift(&sys, black_box(&x))),
        0,
        "f"
    );
    assert_eq!(
        allocations(|| ControlAffine::<5, 2>::input_fields(&sys, black_box(&x))),
        0,
        "g"
    );
    assert_eq!(
        allocations(|| lie_derivatives(&sys, &out, black_box(&x)).unwrap()),
        0,
        "Lie"
    );
}

#[test]
fn constraint_forces_do_not_allocate() {
    use nalgebra::{Vector3, Vector4};
    use pfaff::model::{
        constrained_acceleration, constrained_acceleration_stabilized, constraint_forces,
        project_velocity,
    };
    let wmr = Wmr::paper();
    let (q, qd) = (Vector3::new(1.0, 2.0, 0.3), Vector3::new(0.4, 0.1, -0.2));
    let (tau, d) = (Vector2::new(1.0, -0.5), Vector3::new(0.1, 0.0, 0.2));
    assert_eq!(
        allocations(|| constraint_forces(&wmr, black_box(&q), &qd, &tau, &d).unwrap()),
        0,
        "λ (WMR)"
    );
    assert_eq!(
        allocations(|| constrained_acceleration(&wmr, black_box(&q), &qd, &tau, &d).unwrap()),
        0,
        "q̈ (WMR)"
    );
    assert_eq!(
        allocations(|| project_velocity(&wmr, black_box(&q), &qd).unwrap()),
        0,
        "projection (WMR)"
    );
    let car = pfaff::robots::car::Car::typical();
    let (q, qd) = (
        Vector4::new(1.0, 2.0, 0.3, 0.2),
        Vector4::new(0.4, 0.1, -0.2, 0.3),
    );
    let d = Vector4::zeros();
    assert_eq!(
        allocations(|| {
            constrained_acceleration_stabilized(&car, black_box(&q), &qd, &tau, &d, 5.0).unwrap()
        }),
        0,
        "q̈ (car, Baumgarte)"
    );
}

#[test]
fn controller_step_does_not_allocate() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let output = LookAhead::PAPER;
    let reg = AdRegressor::<_, _, 3>::new(&model, &output);
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::SaturationAware, true).unwrap();
    let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &output,
        reg,
        cfg,
        pfaff::paper::theta_hat0(&p),
    )
    .unwrap();
    let x = Vector5::new(2.5, 6.0, -std::f64::consts::FRAC_PI_6, 0.0, 0.0);
    let mut t = 0.0;
    let n = allocations(|| {
        t += 0.02;
        ctl.step(t, black_box(&x), &Lissajous::TEXT, 0.02).unwrap()
    });
    assert_eq!(n, 0, "AdaptiveController::step");
}

#[test]
fn regressors_do_not_allocate() {
    let p = WmrParams::PAPER;
    let model = WmrTheta::new(&p);
    let output = LookAhead::PAPER;
    let ad = AdRegressor::<_, _, 3>::new(&model, &output);
    let hand = WmrRegressor::new(&p, &output);
    let (x, ua) = (state(), Vector2::new(3.0, -1.5));
    let n_ad = allocations(|| Regressor::<5, 2, 2, 6>::regressor(&ad, black_box(&x), &ua));
    assert_eq!(n_ad, 0, "AdRegressor");
    let sparse = pfaff::control::SparseAdRegressor::<_, _, 3>::new(&model, &output);
    let n_sparse = allocations(|| Regressor::<5, 2, 2, 6>::regressor(&sparse, black_box(&x), &ua));
    assert_eq!(n_sparse, 0, "SparseAdRegressor");
    assert_eq!(
        allocations(|| hand.regressor(black_box(&x), &ua)),
        0,
        "WmrRegressor"
    );
}

#[test]
fn mobile_manipulator_lie_and_control_step_do_not_allocate() {
    use nalgebra::SVector;
    use pfaff::control::lie_derivatives_mechanical;
    use pfaff::robots::mobile_manipulator::{
        BaseAndJoints, InputGainRegressor, MobileManipulator4, MobileManipulatorOptions,
    };
    let mm = MobileManipulator4::from_urdf_str(
        pfaff::registry::TURTLEBOT3_MANIPULATION_URDF,
        &MobileManipulatorOptions::default(),
    )
    .unwrap();
    let out = BaseAndJoints::default();
    let q = SVector::<f64, 7>::from_column_slice(&[0.5, -0.3, 0.4, 0.2, -0.4, 0.3, 0.5]);
    let v = SVector::<f64, 6>::from_column_slice(&[0.15, 0.2, 0.1, -0.2, 0.15, 0.05]);
    let ones = SVector::<f64, 6>::from_element(1.0);
    assert_eq!(
        allocations(
            || black_box(lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(
                &mm, &ones, &out, &q, &v
            ))
        ),
        0
    );
    let cfg = pfaff::registry::Registry::builtin()
        .build("mobile-manipulator", &Default::default())
        .unwrap()
        .scenario(None)
        .unwrap()
        .resolve::<6, 6, 13>(pfaff::scenario::ControllerKind::RobustAfl, &ones)
        .unwrap()
        .config;
    let mut ctl = AdaptiveController::<_, _, _, 7, 6, 6, 13>::new(
        &mm,
        &out,
        InputGainRegressor {
            robot: &mm,
            output: &out,
        },
        cfg,
        ones,
    )
    .unwrap();
    let x: SVector<f64, 13> = pfaff::model::join_state(&q, &v);
    let reference = pfaff::control::StraightLine::<6> {
        start: SVector::zeros(),
        velocity: SVector::from_element(0.1),
    };
    assert_eq!(
        allocations(|| black_box(ctl.step(1.0, &x, &reference, 0.01).is_ok())),
        0
    );
    // The same step on the generated Lie derivatives (GeneratedMmLie).
    let mut generated = ctl
        .clone()
        .with_lie_source(pfaff::generated::GeneratedMmLie::new(&mm, &out).unwrap());
    assert_eq!(
        allocations(|| black_box(generated.step(1.0, &x, &reference, 0.01).is_ok())),
        0
    );
    assert!(generated.step(1.0, &x, &reference, 0.01).is_ok());
}

#[test]
fn multibody_algorithms_do_not_allocate() {
    use pfaff::model::num_dual::{Dual, Dual64};
    use pfaff::robots::multibody::{MultibodyModel, MultibodyOptions};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/urdf/turtlebot3_manipulation.urdf"
    );
    let model =
        MultibodyModel::from_urdf_file(path.as_ref(), &MultibodyOptions::default()).unwrap();
    let mb = model.with_dof::<7>().unwrap();
    let q = nalgebra::SVector::<f64, 7>::from_fn(|i, _| 0.2 * i as f64 - 0.5);
    let v = nalgebra::SVector::<f64, 7>::from_fn(|i, _| 0.4 - 0.1 * i as f64);
    let qd = q.map(|x| Dual64::new(x, 1.0));
    let qdd = q.map(|x| Dual::new(Dual64::new(x, 1.0), Dual64::new(1.0, 0.0)));
    assert_eq!(allocations(|| mb.mass_matrix(black_box(&q))), 0, "M f64");
    assert_eq!(
        allocations(|| mb.mass_matrix(black_box(&qd))),
        0,
        "M Dual64"
    );
    assert_eq!(
        allocations(|| mb.mass_matrix(black_box(&qdd))),
        0,
        "M Dual<Dual64>"
    );
    assert_eq!(
        allocations(|| mb.inverse_dynamics(black_box(&q), &v, &v, true)),
        0,
        "RNEA"
    );
    assert_eq!(
        allocations(|| mb.coriolis(black_box(&qd), &qd)),
        0,
        "C q̇ Dual64"
    );
    assert_eq!(allocations(|| mb.kinetic_energy(black_box(&q), &v)), 0, "T");
    assert_eq!(allocations(|| mb.potential_energy(black_box(&qd))), 0, "V");
    assert_eq!(allocations(|| mb.center_of_mass(black_box(&q))), 0, "CoM");
    assert_eq!(
        allocations(|| mb.link_position(black_box(&q), 5)),
        0,
        "link"
    );
}
