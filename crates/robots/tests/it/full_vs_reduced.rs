//! The full model (eq. 1 in `q`-space with the constraint forces `λ`) against the reduced
//! model (eqs. 5–8) over 10 s, RK4 with `dt = 1e-3`: the paper's WMR with its DC motors
//! (eq. 6, eq. 52), the car and a two-trailer chain, under smooth inputs. Both runs integrate
//! different equations (`2N` vs `N + K` states, `λ` vs `S`, `Ṡ`), so agreement to the
//! integration error checks the reduction.

use nalgebra::{SVector, Vector2, Vector3};
use pfaff_control::{
    Comparison, ControlError, FullModelConfig, Stabilization, compare_full_and_reduced,
    simulate_full_model,
};
use pfaff_model::{DirectTorque, Disturbance, ModelError, NoDisturbance};
use pfaff_robots::car::Car;
use pfaff_robots::trailers::NTrailer2;
use pfaff_robots::wmr::Wmr;

/// Known viscous friction `d = c q̇` on every coordinate (eq. 1's `d`, on the left).
struct Viscous(f64);

impl<const N: usize> Disturbance<N> for Viscous {
    fn disturbance(
        &self,
        _t: f64,
        _q: &SVector<f64, N>,
        q_dot: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        q_dot * self.0
    }
}

const TOL: f64 = 1e-6;

fn check(name: &str, c: &Comparison) {
    eprintln!(
        "{name}: max |q_full − q_red| {:.2e}, max |q̇_full − S v_red| {:.2e}, max ‖A q̇‖ {:.2e}, max |λ| {:.3}",
        c.max_q_difference, c.max_q_dot_difference, c.max_constraint_drift, c.max_abs_lambda
    );
    assert!(
        c.max_q_difference <= TOL,
        "{name}: q differs by {:e}",
        c.max_q_difference
    );
    assert!(
        c.max_q_dot_difference <= TOL,
        "{name}: q̇ differs by {:e}",
        c.max_q_dot_difference
    );
    assert!(
        c.max_constraint_drift <= 1e-9,
        "{name}: drift {:e}",
        c.max_constraint_drift
    );
    assert_eq!(c.full.t.len(), 10_001);
    assert!((c.full.t[10_000] - 10.0).abs() < 1e-12);
    // The run moved: the comparison is not between two resting robots.
    let travelled =
        (c.full.q[10_000][0] - c.full.q[0][0]).hypot(c.full.q[10_000][1] - c.full.q[0][1]);
    assert!(travelled > 1.0, "{name}: travelled only {travelled} m");
    assert!(c.max_abs_lambda > 0.1, "{name}: no constraint force");
}

/// The paper's WMR with its motors: voltages `u_R, u_L` as sinusoids (open loop).
fn wmr_run(config: &FullModelConfig) -> Comparison {
    let wmr = Wmr::paper();
    let motor = wmr.params().motor().unwrap();
    let input = |t: f64, _q: &Vector3<f64>, _v: &Vector2<f64>| {
        Vector2::new(2.0 + 1.5 * (0.7 * t).sin(), 1.8 + 1.5 * (0.5 * t).cos())
    };
    compare_full_and_reduced::<_, _, _, _, 3, 1, 2, 5>(
        &wmr,
        &motor,
        &NoDisturbance,
        &Vector3::new(0.5, -0.3, 0.4),
        &Vector2::new(0.2, 0.1),
        input,
        config,
    )
    .unwrap()
}

#[test]
fn wmr_full_model_agrees_with_the_reduced_model() {
    check("WMR", &wmr_run(&FullModelConfig::new(1e-3, 10.0)));
}

#[test]
fn car_full_model_agrees_with_the_reduced_model() {
    // Drive force holding ~1 m/s plus a sinusoid; a PD steering torque tracking a sinusoidal
    // steering angle (keeps |φ| < π/2, the chart of S).
    let car = Car::typical();
    let input = |t: f64, q: &SVector<f64, 4>, v: &Vector2<f64>| {
        let force = 20.0 * (1.0 - v[0]) + 5.0 * (0.6 * t).sin();
        let steer = -0.5 * (q[3] - 0.4 * (0.8 * t).sin()) - 0.1 * v[1];
        Vector2::new(force, steer)
    };
    let c = compare_full_and_reduced::<_, _, _, _, 4, 2, 2, 6>(
        &car,
        &DirectTorque,
        &Viscous(0.3),
        &SVector::<f64, 4>::new(0.0, 0.0, 0.2, 0.0),
        &Vector2::new(0.5, 0.0),
        input,
        &FullModelConfig::new(1e-3, 10.0),
    )
    .unwrap();
    check("car", &c);
}

#[test]
fn trailer_chain_full_model_agrees_with_the_reduced_model() {
    let robot = NTrailer2::typical();
    let input = |t: f64, _q: &SVector<f64, 5>, v: &Vector2<f64>| {
        Vector2::new(
            40.0 * (1.0 + 0.3 * (0.5 * t).sin() - v[0]),
            2.0 * (0.9 * t).sin(),
        )
    };
    let c = compare_full_and_reduced::<_, _, _, _, 5, 3, 2, 7>(
        &robot,
        &DirectTorque,
        &NoDisturbance,
        &SVector::<f64, 5>::new(0.0, 0.0, 0.3, 0.1, -0.1),
        &Vector2::new(0.8, 0.0),
        input,
        &FullModelConfig::new(1e-3, 10.0),
    )
    .unwrap();
    check("trailers-2", &c);
}

#[test]
fn every_stabilization_stays_on_the_manifold_and_projection_drifts_least() {
    // dt = 1e-2 makes the per-step drift visible. The projected samples satisfy A q̇ = 0 to
    // round-off; the drift one step leaves is no larger than the unstabilized drift, which
    // accumulates.
    let with = |stabilization| {
        wmr_run(&FullModelConfig {
            stabilization,
            ..FullModelConfig::new(1e-2, 10.0)
        })
    };
    let none = with(Stabilization::None);
    let baumgarte = with(Stabilization::Baumgarte { alpha: 10.0 });
    let proj = with(Stabilization::Projection);
    eprintln!(
        "dt = 1e-2, 10 s: drift none {:.2e}, Baumgarte α = 10 {:.2e}, projection {:.2e}",
        none.max_constraint_drift, baumgarte.max_constraint_drift, proj.max_constraint_drift
    );
    for c in [&none, &baumgarte, &proj] {
        assert!(c.max_constraint_drift < 1e-6 && c.max_q_difference < 1e-5);
    }
    assert!(proj.max_constraint_drift <= none.max_constraint_drift);
    for (q, qd) in proj.full.q.iter().zip(&proj.full.q_dot).skip(1) {
        let phi: f64 = q[2];
        let residual = -phi.sin() * qd[0] + phi.cos() * qd[1]; // A = [−sin φ, cos φ, 0]
        assert!(residual.abs() < 1e-14, "{residual:e}");
    }
}

#[test]
fn bad_settings_and_states_are_typed_errors() {
    let wmr = Wmr::paper();
    let motor = wmr.params().motor().unwrap();
    let input = |_t: f64, _q: &Vector3<f64>, _v: &Vector2<f64>| Vector2::new(1.0, 1.0);
    let q0 = Vector3::zeros();
    let run = |config: FullModelConfig, q0: Vector3<f64>| {
        simulate_full_model(
            &wmr,
            &motor,
            &NoDisturbance,
            &q0,
            &Vector3::zeros(),
            input,
            &config,
        )
    };
    for (config, name) in [
        (FullModelConfig::new(0.0, 1.0), "dt"),
        (FullModelConfig::new(f64::NAN, 1.0), "dt"),
        (FullModelConfig::new(1e-3, -1.0), "t_end"),
        (
            FullModelConfig {
                stabilization: Stabilization::Baumgarte { alpha: -1.0 },
                ..FullModelConfig::new(1e-3, 1.0)
            },
            "alpha",
        ),
        (FullModelConfig::new(1e-12, 1e6), "t_end / dt"),
    ] {
        match run(config, q0) {
            Err(ControlError::InvalidSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let nan = Vector3::new(0.0, 0.0, f64::NAN);
    assert!(matches!(
        run(FullModelConfig::new(1e-3, 1.0), nan),
        Err(ControlError::NonFiniteInput {
            what: "q0",
            index: 2,
            ..
        })
    ));
    // An input that turns infinite at t = 0.5 s: reported with the time, naming tau.
    let blow_up = |t: f64, _q: &Vector3<f64>, _v: &Vector2<f64>| {
        Vector2::new(if t >= 0.5 { f64::INFINITY } else { 1.0 }, 1.0)
    };
    match simulate_full_model(
        &wmr,
        &motor,
        &NoDisturbance,
        &q0,
        &Vector3::zeros(),
        blow_up,
        &FullModelConfig::new(0.1, 1.0),
    ) {
        Err(ControlError::Model {
            t,
            source: ModelError::NonFinite { what: "tau" },
        }) => assert!((t - 0.5).abs() < 1e-12, "{t}"),
        other => panic!("{other:?}"),
    }
    // Zero steps: one sample, the initial state.
    let one = run(FullModelConfig::new(1e-3, 0.0), q0).unwrap();
    assert_eq!(one.t, vec![0.0]);
    assert_eq!(one.q, vec![vec![0.0; 3]]);
    // The WMR at rest under equal voltages: λ(0) = 0 (no turn, no lateral force needed).
    assert!(one.lambda[0][0].abs() < 1e-12);
}
