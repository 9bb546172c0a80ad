//! λ of eq. (1) in the simulators against Newton's second law for the whole robot — an
//! independent check: the ground's lateral wheel forces are the only horizontal external
//! forces besides the drive force, so `m a_com = Σ external forces`, with the centre-of-mass
//! acceleration `a_com` by central differences of the plant's own trajectory (RK4 forward and
//! backward from the state with the input held).

use nalgebra::{SVector, Vector2};
use pfaff::model::PfaffianSystem;
use pfaff::model::num_dual::{Dual2_64, Dual64};
use pfaff::registry::{MmPlantModel, TURTLEBOT3_MANIPULATION_URDF};
use pfaff::robots::mobile_manipulator::{MobileManipulator4, MobileManipulatorOptions};
use pfaff::runner::{Integrator, Plant};

/// `x(t0 ± h)` of `plant` by RK4 in `n` steps with `u` held.
fn shifted<P: Plant<NX, K>, const NX: usize, const K: usize>(
    plant: &P,
    x: &SVector<f64, NX>,
    u: &SVector<f64, K>,
    h: f64,
) -> SVector<f64, NX> {
    let n = 4;
    let mut y = *x;
    for i in 0..n {
        y = Integrator::Rk4.step(plant, i as f64 * h / n as f64, &y, u, h / n as f64);
    }
    y
}

/// Mobile manipulator (TurtleBot3 + OpenMANIPULATOR-X, gravity, friction, unequal input
/// gains): `λ = −m n·a_com`, `n = (−sin φ, cos φ)` the axle's lateral direction (A of
/// eq. 47 on the base), the wheel torques and joint friction being internal.
#[test]
fn mobile_manipulator_lambda_is_minus_m_times_lateral_com_acceleration() {
    let robot = MobileManipulator4::from_urdf_str(
        TURTLEBOT3_MANIPULATION_URDF,
        &MobileManipulatorOptions::default(),
    )
    .unwrap();
    // Viscous 0.002 i and Coulomb 0.001 on every wheel and arm coordinate (i ≥ 3).
    let friction = [
        SVector::<f64, 9>::from_fn(|i, _| if i >= 3 { 0.002 * i as f64 } else { 0.0 }),
        SVector::<f64, 9>::from_fn(|i, _| if i >= 3 { 0.001 } else { 0.0 }),
    ];
    let plant = MmPlantModel {
        robot: &robot,
        theta: SVector::<f64, 6>::from_column_slice(&[0.8, 0.9, 1.1, 0.7, 1.0, 1.2]),
        friction,
        smoothing: 0.1,
    };
    let tree = robot.tree_model().with_dof::<9>().unwrap();
    let mass = robot.tree_model().total_mass();
    let states = [
        (
            [0.1, -0.2, 0.4, 0.3, -0.5, 0.6, 0.2],
            [0.15, 0.4, 0.3, -0.2, 0.5, 0.1],
        ),
        (
            [-1.0, 0.5, -1.2, -0.4, 0.2, 0.9, -0.6],
            [-0.1, -0.8, -0.5, 0.6, -0.3, 0.4],
        ),
    ];
    for (q, v) in states {
        let q = SVector::<f64, 7>::from_column_slice(&q);
        let v = SVector::<f64, 6>::from_column_slice(&v);
        let mut x = SVector::<f64, 13>::zeros();
        x.fixed_rows_mut::<7>(0).copy_from(&q);
        x.fixed_rows_mut::<6>(7).copy_from(&v);
        let u = SVector::<f64, 6>::from_column_slice(&[0.3, -0.2, 0.5, 0.4, -0.3, 0.2]);
        let lambda = plant.constraint_force(&q, &v, &u).unwrap()[0];
        let reduced_model_lambda = {
            let fr = friction_q(&robot, &plant, &q, &v);
            let tau = effective_torque(&robot, &plant, &q, &v, &u);
            pfaff::model::constraint_forces(&robot, &q, &q_dot_of(&robot, &q, &v), &tau, &fr)
                .unwrap()[0]
        };
        // a_com = d²/dt² com(q(t)) at t = 0 along q(t) = q + t q̇ + ½ t² q̈, by a second-order
        // dual number; q̇ = S v, q̈ = S v̇ + Ṡ v with v̇ from the plant and Ṡ v by a dual pass.
        let s_of = |q: &SVector<Dual64, 7>| PfaffianSystem::<7, 1, 6>::null_space_basis(&robot, q);
        let q_dot = PfaffianSystem::<7, 1, 6>::null_space_basis(&robot, &q) * v;
        let v_dot = plant
            .derivative(0.0, &x, &u)
            .fixed_rows::<6>(7)
            .into_owned();
        let qd = q.zip_map(&q_dot, Dual64::new);
        let sdot_v = (s_of(&qd) * v.map(Dual64::from)).map(|d| d.eps);
        let q_ddot = PfaffianSystem::<7, 1, 6>::null_space_basis(&robot, &q) * v_dot + sdot_v;
        let path = SVector::<Dual2_64, 7>::from_fn(|i, _| Dual2_64::new(q[i], q_dot[i], q_ddot[i]));
        let c = tree.center_of_mass(&robot.full_configuration(&path));
        let a = Vector2::new(c[0].v2, c[1].v2);
        // The lateral force is the full tree's (wheel joints kept, rolling constraints
        // explicit), not the one of the model with the wheels eliminated by the rolling map:
        // see docs/model.md, "Constraint forces".
        let n = Vector2::new(-q[2].sin(), q[2].cos());
        let want = -mass * n.dot(&a);
        assert!(
            (lambda - want).abs() < 1e-12 * (1.0 + want.abs()),
            "lambda {lambda} vs Newton {want}"
        );
        // The model with the wheels eliminated reduces exactly but its q-space λ is off (here
        // by ~0.3 %): why the simulator takes λ from the full tree.
        assert!(
            (reduced_model_lambda - want).abs() > 1e-4 * want.abs(),
            "{reduced_model_lambda}"
        );
    }
}

fn q_dot_of(
    robot: &MobileManipulator4,
    q: &SVector<f64, 7>,
    v: &SVector<f64, 6>,
) -> SVector<f64, 7> {
    PfaffianSystem::<7, 1, 6>::null_space_basis(robot, q) * v
}

/// The plant's joint friction as `q`-space forces of the wheel-eliminated model, `Tᵀ F`.
fn friction_q(
    robot: &MobileManipulator4,
    plant: &MmPlantModel<'_, 7, 6, 9>,
    q: &SVector<f64, 7>,
    v: &SVector<f64, 6>,
) -> SVector<f64, 7> {
    let rates = robot.full_null_space(q) * v;
    let f = SVector::<f64, 9>::from_fn(|i, _| {
        plant.friction[0][i] * rates[i] + plant.friction[1][i] * (rates[i] / plant.smoothing).tanh()
    });
    robot.rolling_map(q).transpose() * f
}

/// `τ = B₂⁻¹ M₂ diag(θ) M₂⁻¹ B₂ u`.
fn effective_torque(
    robot: &MobileManipulator4,
    plant: &MmPlantModel<'_, 7, 6, 9>,
    q: &SVector<f64, 7>,
    v: &SVector<f64, 6>,
    u: &SVector<f64, 6>,
) -> SVector<f64, 6> {
    let fd = robot.fast_dynamics(q, v, false);
    let b2 = robot.reduced_input();
    let a = fd
        .m2
        .lu()
        .solve(&(b2 * u))
        .unwrap()
        .component_mul(&plant.theta);
    b2.lu().solve(&(fd.m2 * a)).unwrap()
}

/// The car: `m a_com = τ₁ e_θ − λ₁ n_rear − λ₂ n_front` (drive force along the heading, both
/// wheels' lateral forces; the steering torque is internal), solved for `λ` from `a_com`.
#[test]
fn car_lambda_satisfies_newton_for_the_whole_car() {
    use pfaff::control::Reduced;
    use pfaff::model::{Actuator, DcMotor, PfaffianSystem, constraint_forces};
    use pfaff::robots::car::Car;
    use pfaff::runner::AffinePlant;
    let car = Car::typical();
    let motor = DcMotor::new(1.0, 4.0, nalgebra::Matrix2::new(1.0, 0.0, 0.0, 0.05)).unwrap();
    let plant = AffinePlant(Reduced::new(&car, &motor));
    let p = *car.params();
    let com = |x: &SVector<f64, 6>| {
        Vector2::new(
            x[0] + p.com_offset * x[2].cos(),
            x[1] + p.com_offset * x[2].sin(),
        )
    };
    for (q, v, u) in [
        ([0.2, -0.1, 0.5, 0.3], [1.2, -0.4], [30.0, 2.0]),
        ([-1.0, 2.0, -2.0, -0.6], [-0.5, 0.7], [-10.0, -3.0]),
    ] {
        let q = SVector::<f64, 4>::from_column_slice(&q);
        let v = Vector2::from(v);
        let u = Vector2::from(u);
        let x = SVector::<f64, 6>::from_column_slice(&[q[0], q[1], q[2], q[3], v[0], v[1]]);
        let tau = motor.torque(&u, &v);
        let lambda = constraint_forces(
            &car,
            &q,
            &(car.null_space_basis(&q) * v),
            &tau,
            &SVector::zeros(),
        )
        .unwrap();
        let h = 1e-4;
        let a = (com(&shifted(&plant, &x, &u, h)) - 2.0 * com(&x)
            + com(&shifted(&plant, &x, &u, -h)))
            / (h * h);
        let (th, ph) = (q[2], q[3]);
        let rhs = p.mass * a - tau[0] * Vector2::new(th.cos(), th.sin());
        // rhs = −λ₁ n_r − λ₂ n_f
        let nr = Vector2::new(-th.sin(), th.cos());
        let nf = Vector2::new(-(th + ph).sin(), (th + ph).cos());
        let m = nalgebra::Matrix2::from_columns(&[-nr, -nf]);
        let want = m.try_inverse().unwrap() * rhs;
        for j in 0..2 {
            assert!(
                (lambda[j] - want[j]).abs() < 1e-5 * (1.0 + want[j].abs()),
                "lambda{} {} vs Newton {}",
                j + 1,
                lambda[j],
                want[j]
            );
        }
    }
}
