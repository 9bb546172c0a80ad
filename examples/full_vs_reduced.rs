//! The full model (eq. 1 simulated in `q`-space with the constraint forces `λ`, velocity
//! projection after every step) against the reduced model (eqs. 5–8) for the paper's WMR with its DC motors,
//! the car and tractor-trailer chains, under smooth inputs: a numerical check of the
//! reduction. Both runs use classical RK4 with the same step.
//!
//! `cargo run --release --example full_vs_reduced`: prints the agreement over 10 s at
//! `dt = 1e-3` (robot, max state difference, max constraint drift, max |λ|), the error against
//! the step, and the drift and error under the three stabilizations; ends in assertions.

use nalgebra::{SVector, Vector2, Vector3};
use pfaff::control::{
    Comparison, ControlError, FullModelConfig, Stabilization, compare_full_and_reduced,
};
use pfaff::model::{DirectTorque, Disturbance, NoDisturbance};
use pfaff::robots::car::Car;
use pfaff::robots::trailers::{NTrailer2, NTrailer3};
use pfaff::robots::wmr::Wmr;

/// Known viscous friction `d = c q̇` on every coordinate (eq. 1's `d`).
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

/// The robots, each with its input: a name and a run for a given configuration.
type Run = fn(&FullModelConfig) -> Result<Comparison, ControlError>;

/// The paper's WMR (eq. 52) with its DC motors (eq. 6): sinusoidal voltages, open loop.
fn wmr(config: &FullModelConfig) -> Result<Comparison, ControlError> {
    let wmr = Wmr::paper();
    let motor = wmr
        .params()
        .motor()
        .expect("the paper's motor constants are valid");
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
}

/// The car with viscous friction: drive force holding ~1 m/s plus a sinusoid, PD steering
/// torque tracking a sinusoidal steering angle (keeps `|φ| < π/2`).
fn car(config: &FullModelConfig) -> Result<Comparison, ControlError> {
    let input = |t: f64, q: &SVector<f64, 4>, v: &Vector2<f64>| {
        let force = 20.0 * (1.0 - v[0]) + 5.0 * (0.6 * t).sin();
        let steer = -0.5 * (q[3] - 0.4 * (0.8 * t).sin()) - 0.1 * v[1];
        Vector2::new(force, steer)
    };
    compare_full_and_reduced::<_, _, _, _, 4, 2, 2, 6>(
        &Car::typical(),
        &DirectTorque,
        &Viscous(0.3),
        &SVector::<f64, 4>::new(0.0, 0.0, 0.2, 0.0),
        &Vector2::new(0.5, 0.0),
        input,
        config,
    )
}

/// Tractor-trailer input: speed held near 1 m/s with a sinusoid, sinusoidal yaw torque.
fn tractor_input<const N: usize>(t: f64, _q: &SVector<f64, N>, v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(
        40.0 * (1.0 + 0.3 * (0.5 * t).sin() - v[0]),
        2.0 * (0.9 * t).sin(),
    )
}

/// Two trailers.
fn trailers2(config: &FullModelConfig) -> Result<Comparison, ControlError> {
    compare_full_and_reduced::<_, _, _, _, 5, 3, 2, 7>(
        &NTrailer2::typical(),
        &DirectTorque,
        &NoDisturbance,
        &SVector::<f64, 5>::new(0.0, 0.0, 0.3, 0.1, -0.1),
        &Vector2::new(0.8, 0.0),
        tractor_input::<5>,
        config,
    )
}

/// Three trailers.
fn trailers3(config: &FullModelConfig) -> Result<Comparison, ControlError> {
    compare_full_and_reduced::<_, _, _, _, 6, 4, 2, 8>(
        &NTrailer3::typical(),
        &DirectTorque,
        &NoDisturbance,
        &SVector::<f64, 6>::new(0.0, 0.0, 0.3, 0.1, -0.1, 0.0),
        &Vector2::new(0.8, 0.0),
        tractor_input::<6>,
        config,
    )
}

const ROBOTS: [(&str, Run); 4] = [
    ("paper-wmr (DC motors)", wmr),
    ("car (viscous d)", car),
    ("trailers-2", trailers2),
    ("trailers-3", trailers3),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let tol = 1e-6;
    println!("Full model (eq. 1, q-space, λ, projection) vs reduced model (eq. 8), RK4, 10 s");
    println!();
    println!(
        "{:<22} {:>6} {:>13} {:>13} {:>13} {:>10} {:>8}",
        "robot", "dt", "max|Δq|", "max|Δq̇|", "max‖A q̇‖", "max|λ|", "time"
    );
    let mut worst = 0.0_f64;
    for (name, run) in ROBOTS {
        for dt in [1e-2, 5e-3, 2e-3, 1e-3] {
            let started = std::time::Instant::now();
            let c = run(&FullModelConfig::new(dt, 10.0))?;
            let secs = started.elapsed().as_secs_f64();
            println!(
                "{name:<22} {dt:>6.0e} {:>13.3e} {:>13.3e} {:>13.3e} {:>10.3} {:>7.3}s",
                c.max_q_difference,
                c.max_q_dot_difference,
                c.max_constraint_drift,
                c.max_abs_lambda,
                secs
            );
            if dt == 1e-3 {
                worst = worst.max(c.max_q_difference.max(c.max_q_dot_difference));
                assert!(c.max_constraint_drift < 1e-9, "{name}: drift");
            }
        }
    }
    println!();
    println!("Stabilization: constraint drift max‖A q̇‖ and max|Δq| (full vs reduced)");
    println!(
        "{:<22} {:>6} {:>7} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "robot",
        "dt",
        "t_end",
        "drift none",
        "Δq none",
        "drift B10",
        "Δq B10",
        "drift proj",
        "Δq proj"
    );
    for (name, run) in ROBOTS {
        for (dt, t_end) in [(1e-3, 10.0), (1e-2, 10.0), (1e-2, 100.0)] {
            let with = |stabilization| {
                run(&FullModelConfig {
                    stabilization,
                    ..FullModelConfig::new(dt, t_end)
                })
            };
            let none = with(Stabilization::None)?;
            let baumgarte = with(Stabilization::Baumgarte { alpha: 10.0 })?;
            let proj = with(Stabilization::Projection)?;
            println!(
                "{name:<22} {dt:>6.0e} {t_end:>6}s {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e}",
                none.max_constraint_drift,
                none.max_q_difference,
                baumgarte.max_constraint_drift,
                baumgarte.max_q_difference,
                proj.max_constraint_drift,
                proj.max_q_difference
            );
        }
    }
    println!();
    println!("worst state difference at dt = 1e-3 over 10 s: {worst:.3e} (limit {tol:e})");
    assert!(worst <= tol);
    Ok(())
}
