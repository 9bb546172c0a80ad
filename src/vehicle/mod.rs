//! Cars and tractor-trailer chains in `pfaff simulate` / `sweep` / `eval`: the generic
//! closed-loop run ([`simulate_vehicle`]) over any [`Vehicle`], with the constraint forces λ
//! of eq. (1) and the no-slip margin.

mod eval;
mod robots;
mod run;
mod scenario;
mod write;

pub use eval::{VehicleEvalReport, eval_named, eval_vehicle};
pub use robots::{Vehicle, differential_drive_load};
pub use run::{
    DIVERGENCE_LIMIT, VehicleRun, VehicleSummary, simulate_vehicle, slip_margin,
    vehicle_controller_config,
};
pub use scenario::{
    SlipSpec, VehicleController, VehicleMotor, VehicleNoise, VehicleReference, VehicleScenario,
    trailer_count,
};
pub use write::{plot_lambda, write_vehicle_run};

use crate::Error;
use crate::sim::ControllerKind;

/// Runs a vehicle scenario on its robot (`s.robot`: `car` or `trailers-N`).
pub fn simulate_named(s: &VehicleScenario, kind: ControllerKind) -> Result<VehicleRun, Error> {
    s.validate()?;
    if s.robot == "car" {
        return simulate_vehicle::<_, 4, 2, 6>(s, &pfaff_robots::car::Car::typical(), kind);
    }
    let n = trailer_count(&s.robot).unwrap_or(0);
    crate::with_trailers!(
        n,
        |robot, NQ, M, NX| simulate_vehicle::<_, NQ, M, NX>(s, &robot, kind),
        Err(Error::InvalidArgument {
            what: "robot".into(),
            reason: format!("{:?}: expected car or trailers-N, N = 1..=10", s.robot),
        })
    )
}

/// The metrics of a summary as (name, value), for sweeps: `rms_e_px`, `rms_e_py`, `max_e_px`,
/// `max_e_py`, `rms_e_last40`, `theta_hat_final1..2`, `saturation_fraction`, `diverged`,
/// `max_abs_lambda`, `min_slip_margin`.
pub fn vehicle_metrics(s: &VehicleSummary) -> Vec<(String, f64)> {
    let mut m = Vec::new();
    for (o, v) in s.outputs.iter().zip(&s.rms_e) {
        m.push((format!("rms_e_{o}"), *v));
    }
    for (o, v) in s.outputs.iter().zip(&s.max_e) {
        m.push((format!("max_e_{o}"), *v));
    }
    m.push(("rms_e_last40".into(), s.rms_e_last40));
    for (i, v) in s.theta_hat_final.iter().enumerate() {
        m.push((format!("theta_hat_final{}", i + 1), *v));
    }
    m.push(("saturation_fraction".into(), s.saturation_fraction));
    m.push(("diverged".into(), if s.diverged { 1.0 } else { 0.0 }));
    m.push(("max_abs_lambda".into(), s.max_abs_lambda));
    m.push(("min_slip_margin".into(), s.min_slip_margin));
    m
}
