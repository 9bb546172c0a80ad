//! The closed-loop simulation of the paper's experiment (spec S-6): the true plant with
//! friction, disturbance, saturation and seeded measurement noise; zero-order-hold control;
//! Euler or RK4 integration with the step independent of the control period.

mod integrate;
mod noise;
mod output;
mod plant;
mod record;
mod run;
pub(crate) mod summary;

pub use integrate::Integrator;
pub use noise::MeasurementNoise;
pub use output::{columns, csv_header, write_run, write_trajectory};
pub use plant::{AffinePlant, Friction, Plant, WheelDisturbance, WmrPlant};
pub use record::Trajectory;
pub use run::{
    ControllerKind, DIVERGENCE_LIMIT, RunResult, controller_config, scenario_params, simulate,
};
pub use summary::{LAST_WINDOW, STEADY_FROM, Summary};
