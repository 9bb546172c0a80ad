//! The closed-loop runner of every robot (spec S-6): the robot's controller model under the
//! paper's adaptive controller (eqs. 13–22), its true plant (the reduced model (8) with the
//! robot's actuator, known forces and disturbance, or the robot's own), saturation, seeded
//! measurement noise, Euler or RK4 with the step independent of the control period, and the
//! constraint forces `λ` of eq. (1) at every row; one typed [`Run`] (named columns and one
//! [`Summary`]) and one writer ([`write_run`]: `trajectory.csv`, `summary.json`, figures).
//!
//! A robot registered in [`crate::registry`] gets this through its part of the interface; code
//! that has its own robot types calls [`run_closed_loop`] directly.

mod integrate;
mod noise;
mod plant;
mod reference;
mod run;
mod summary;
mod write;

pub use integrate::Integrator;
pub use noise::MeasurementNoise;
pub use plant::{AffinePlant, ConstraintForces, Plant, ReducedPlant};
pub use reference::ScenarioReference;
pub use run::{
    ClosedLoop, DIVERGENCE_LIMIT, Extras, INTERRUPTED, Names, NoExtras, Run, run_closed_loop,
    simulate_system,
};
pub use summary::{LAST_WINDOW, Layout, STEADY_FROM, Summary};
pub use write::{
    RUN_FIGURES, is_run_file, render_file_atomically, temporary_name, trajectory_to,
    write_dir_atomically, write_file_atomically, write_run, write_run_files, write_summary,
    write_trajectory,
};
