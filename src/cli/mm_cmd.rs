//! The mobile manipulator in `pfaff eval` and `pfaff simulate`.

use std::path::PathBuf;

use pfaff_robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator, MobileManipulatorOptions,
};

use crate::Error;
use crate::cli::eval_cmd::EvalArgs;
use crate::cli::parse::parse_vector;
use crate::cli::sim_cmd::SimulateArgs;
use crate::mm::{MmScenario, arm_size, mm_eval_report, simulate_mm, urdf_text, write_mm_run};
use crate::sim::ControllerKind;

fn unsupported(flag: &str) -> Error {
    Error::InvalidArgument {
        what: flag.into(),
        reason: "not used by --robot mobile-manipulator".into(),
    }
}

fn eval_n<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    xml: &str,
    opts: &MobileManipulatorOptions,
    state: &str,
    look_ahead: f64,
) -> Result<String, Error> {
    let robot = MobileManipulator::<N, K, NF>::from_urdf_str(xml, opts)?;
    let x = parse_vector("--state", state, NX)?;
    let report = mm_eval_report::<N, K, NF, NX>(&robot, &x, look_ahead)?;
    serde_json::to_string_pretty(&report).map_err(|e| Error::InvalidArgument {
        what: "report".into(),
        reason: e.to_string(),
    })
}

/// `pfaff eval --robot mobile-manipulator`.
pub fn eval(args: &EvalArgs) -> Result<(), Error> {
    if args.theta_hat.is_some() {
        return Err(unsupported("--theta-hat"));
    }
    let xml = urdf_text(args.urdf.as_deref())?;
    let opts = MobileManipulatorOptions::default();
    let n = arm_size(&xml, &opts)?;
    let l = args.look_ahead.unwrap_or(BaseAndJoints::DEFAULT_LOOK_AHEAD);
    let text = crate::with_arm_size!(n, eval_n(&xml, &opts, &args.state, l))?;
    crate::outln!("{text}");
    Ok(())
}

fn simulate_n<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    xml: &str,
    opts: &MobileManipulatorOptions,
    s: &MmScenario,
    kind: ControllerKind,
) -> Result<crate::mm::MmRun, Error> {
    let robot = MobileManipulator::<N, K, NF>::from_urdf_str(xml, opts)?;
    simulate_mm::<N, K, NF, NX>(s, &robot, kind)
}

/// The mobile-manipulator scenario of `pfaff simulate` with its overrides.
pub fn scenario(args: &SimulateArgs) -> Result<MmScenario, Error> {
    let a = &args.scenario;
    let mut s = MmScenario::load(a.scenario.as_deref().unwrap_or("mobile-manipulator"))?;
    if a.integrator.is_some() {
        return Err(Error::InvalidArgument {
            what: "--integrator".into(),
            reason: "the mobile manipulator is integrated by RK4 (scenario key substeps)".into(),
        });
    }
    if let Some(e) = a.error {
        s.controller.error = e;
    }
    if a.no_projection {
        // The box is the projection; widening it to everything positive keeps θ̂ > 0 only.
        s.controller.theta_bounds = [1e-9, 1e9];
    }
    if a.no_noise {
        s.noise.enabled = false;
    }
    if let Some(seed) = a.seed {
        s.noise.seed = seed;
    }
    if let Some(dt) = a.dt {
        s.dt = dt;
    }
    if let Some(t) = a.t_end {
        s.t_end = t;
    }
    if let Some(u) = &a.urdf {
        s.urdf = Some(u.clone());
    }
    s.validate()?;
    Ok(s)
}

/// `pfaff simulate --robot mobile-manipulator`.
pub fn simulate(args: &SimulateArgs) -> Result<(), Error> {
    let s = scenario(args)?;
    let kind = args.scenario.controller;
    let xml = urdf_text(s.urdf.as_deref())?;
    let opts = MobileManipulatorOptions {
        arm_joints: s.arm_joints.clone(),
        ..Default::default()
    };
    let n = arm_size(&xml, &opts)?;
    let run = crate::with_arm_size!(n, simulate_n(&xml, &opts, &s, kind))?;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/simulate")
            .join(&s.name)
            .join(kind.name())
    });
    write_mm_run(&dir, &run)?;
    let m = &run.summary;
    let rms: Vec<String> = m
        .outputs
        .iter()
        .zip(&m.rms_e)
        .map(|(o, e)| format!("{o} {e:.4}"))
        .collect();
    crate::outln!(
        "{} / {}: rms_e (t >= 20 s) = [{}], saturated {:.1} %{}",
        s.name,
        kind.name(),
        rms.join(", "),
        100.0 * m.saturation_fraction,
        if m.diverged { "  DIVERGED" } else { "" }
    );
    if let Some(f) = &run.failure {
        crate::outln!("stopped early: {f}");
    }
    crate::outln!("wrote {}", dir.display());
    Ok(())
}
