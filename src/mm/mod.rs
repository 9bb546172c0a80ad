//! The mobile manipulator from the command line and the library: the embedded TurtleBot3
//! Waffle Pi + OpenMANIPULATOR-X URDF, the runtime arm size mapped onto the const-generic
//! model, `pfaff eval --robot mobile-manipulator`, and the closed-loop run of
//! `pfaff simulate --robot mobile-manipulator` (see `docs/mobile-manipulator.md`).

mod eval;
mod plant;
mod run;
mod scenario;
mod write;

use std::path::Path;

pub use eval::{MmEvalReport, mm_eval_report};
pub use plant::MmPlantModel;
pub use run::{
    DIVERGENCE_LIMIT, MmReferenceTrajectory, MmRun, MmSummary, STEADY_FROM, mm_controller_config,
    simulate_mm,
};
pub use scenario::{BUILT_IN, MmController, MmNoise, MmPlant, MmReference, MmScenario};
pub use write::write_mm_run;
pub(crate) use write::write_table_and_summary;

use crate::Error;
use pfaff_robots::mobile_manipulator::{MobileManipulatorOptions, arm_joint_names};

/// The TurtleBot3 Waffle Pi + OpenMANIPULATOR-X (ROBOTIS, Apache-2.0, xacro-expanded; see
/// `data/urdf/README.md`), the default robot of the mobile-manipulator commands.
pub const TURTLEBOT3_MANIPULATION_URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/urdf/turtlebot3_manipulation.urdf"
));

/// The URDF text at `path`, or the embedded TurtleBot3 manipulator.
pub fn urdf_text(path: Option<&Path>) -> Result<String, Error> {
    match path {
        None => Ok(TURTLEBOT3_MANIPULATION_URDF.to_owned()),
        Some(p) => std::fs::read_to_string(p).map_err(|e| Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        }),
    }
}

/// The number of arm joints the file gives with these options.
pub fn arm_size(xml: &str, opts: &MobileManipulatorOptions) -> Result<usize, Error> {
    Ok(arm_joint_names(xml, opts)?.len())
}

/// The largest arm the command line maps onto a model type.
pub const MAX_ARM_JOINTS: usize = 6;

/// Calls `$f::<N, K, NF, NX>($args…)` for an arm of `$n` joints (`N = 3 + n`, `K = 2 + n`,
/// `NF = N + 2`, `NX = N + K`), or returns an error above [`MAX_ARM_JOINTS`].
#[macro_export]
macro_rules! with_arm_size {
    ($n:expr, $f:ident ( $($args:expr),* $(,)? )) => {
        match $n {
            0 => $f::<3, 2, 5, 5>($($args),*),
            1 => $f::<4, 3, 6, 7>($($args),*),
            2 => $f::<5, 4, 7, 9>($($args),*),
            3 => $f::<6, 5, 8, 11>($($args),*),
            4 => $f::<7, 6, 9, 13>($($args),*),
            5 => $f::<8, 7, 10, 15>($($args),*),
            6 => $f::<9, 8, 11, 17>($($args),*),
            n => Err($crate::Error::InvalidArgument {
                what: "arm joints".into(),
                reason: format!(
                    "{n} arm joints; the command line handles up to {} (lock some with arm_joints)",
                    $crate::mm::MAX_ARM_JOINTS
                ),
            }),
        }
    };
}

fn eval_n<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    xml: &str,
    opts: &MobileManipulatorOptions,
    state: &[f64],
    look_ahead: f64,
) -> Result<MmEvalReport, Error> {
    let robot =
        pfaff_robots::mobile_manipulator::MobileManipulator::<N, K, NF>::from_urdf_str(xml, opts)?;
    mm_eval_report::<N, K, NF, NX>(&robot, state, look_ahead)
}

/// `pfaff eval --robot mobile-manipulator` as a library call: the robot read from `xml`
/// (see [`urdf_text`]) at `state` (`x0, y0, phi, q1..qn, v, omega, dq1..dqn`).
pub fn eval_mobile_manipulator(
    xml: &str,
    opts: &MobileManipulatorOptions,
    state: &[f64],
    look_ahead: f64,
) -> Result<MmEvalReport, Error> {
    let n = arm_size(xml, opts)?;
    crate::with_arm_size!(n, eval_n(xml, opts, state, look_ahead))
}

fn simulate_n<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    xml: &str,
    opts: &MobileManipulatorOptions,
    s: &MmScenario,
    kind: crate::sim::ControllerKind,
) -> Result<MmRun, Error> {
    let robot =
        pfaff_robots::mobile_manipulator::MobileManipulator::<N, K, NF>::from_urdf_str(xml, opts)?;
    simulate_mm::<N, K, NF, NX>(s, &robot, kind)
}

/// `pfaff simulate --robot mobile-manipulator` as a library call: the scenario's URDF (or the
/// embedded TurtleBot3 manipulator) with its arm joints, one closed-loop run.
pub fn simulate_mobile_manipulator(
    s: &MmScenario,
    kind: crate::sim::ControllerKind,
) -> Result<MmRun, Error> {
    let xml = urdf_text(s.urdf.as_deref())?;
    let opts = MobileManipulatorOptions {
        arm_joints: s.arm_joints.clone(),
        ..Default::default()
    };
    let n = arm_size(&xml, &opts)?;
    crate::with_arm_size!(n, simulate_n(&xml, &opts, s, kind))
}

/// The metrics of a mobile-manipulator summary as (name, value), for sweeps: `rms_e_<output>`,
/// `max_e_<output>`, `theta_hat_final<i>`, `saturation_fraction`, `diverged`, `max_abs_lambda`.
pub fn mm_metrics(s: &MmSummary) -> Vec<(String, f64)> {
    let mut m = Vec::new();
    for (o, v) in s.outputs.iter().zip(&s.rms_e) {
        m.push((format!("rms_e_{o}"), *v));
    }
    for (o, v) in s.outputs.iter().zip(&s.max_e) {
        m.push((format!("max_e_{o}"), *v));
    }
    for (i, v) in s.theta_hat_final.iter().enumerate() {
        m.push((format!("theta_hat_final{}", i + 1), *v));
    }
    m.push(("saturation_fraction".into(), s.saturation_fraction));
    m.push(("diverged".into(), if s.diverged { 1.0 } else { 0.0 }));
    m.push(("max_abs_lambda".into(), s.max_abs_lambda));
    m
}
