//! The mobile manipulator in `pfaff eval` and `pfaff simulate`.

use std::path::PathBuf;

use pfaff_robots::mobile_manipulator::{BaseAndJoints, MobileManipulatorOptions};

use crate::Error;
use crate::cli::eval_cmd::EvalArgs;
use crate::cli::parse::parse_vector;
use crate::cli::sim_cmd::SimulateArgs;
use crate::mm::{
    MmScenario, arm_size, eval_mobile_manipulator, simulate_mobile_manipulator, urdf_text,
    write_mm_run,
};

fn unsupported(flag: &str) -> Error {
    Error::InvalidArgument {
        what: flag.into(),
        reason: "not used by --robot mobile-manipulator".into(),
    }
}

/// `pfaff eval --robot mobile-manipulator`.
pub fn eval(args: &EvalArgs) -> Result<(), Error> {
    if args.theta_hat.is_some() {
        return Err(unsupported("--theta-hat"));
    }
    if args.t.is_some() {
        return Err(unsupported("--t"));
    }
    if args.reference.is_some() {
        return Err(unsupported("--reference"));
    }
    let xml = urdf_text(args.urdf.as_deref())?;
    let opts = MobileManipulatorOptions::default();
    let n = arm_size(&xml, &opts)?;
    let l = args.look_ahead.unwrap_or(BaseAndJoints::DEFAULT_LOOK_AHEAD);
    let x = parse_vector("--state", &args.state, 2 * n + 5)?;
    let report = eval_mobile_manipulator(&xml, &opts, &x, l)?;
    let text = serde_json::to_string_pretty(&report).map_err(|e| Error::InvalidArgument {
        what: "report".into(),
        reason: e.to_string(),
    })?;
    crate::outln!("{text}");
    Ok(())
}

/// The mobile-manipulator scenario of `pfaff simulate` with its overrides.
pub fn scenario(args: &SimulateArgs) -> Result<MmScenario, Error> {
    scenario_of(&args.scenario)
}

/// The mobile-manipulator scenario of `pfaff simulate` / `sweep` with its overrides.
pub fn scenario_of(a: &crate::cli::sim_cmd::ScenarioArgs) -> Result<MmScenario, Error> {
    let o = crate::scenario::Overrides {
        error: a.error,
        no_projection: a.no_projection,
        no_noise: a.no_noise,
        seed: a.seed,
        dt: a.dt,
        integrator: a.integrator.map(|_| crate::sim::Integrator::Rk4),
        t_end: a.t_end,
        urdf: a.urdf.clone(),
    };
    Ok(MmScenario::load_with(
        a.scenario.as_deref().unwrap_or("mobile-manipulator"),
        &o,
    )?)
}

/// `pfaff simulate --robot mobile-manipulator`.
pub fn simulate(args: &SimulateArgs) -> Result<(), Error> {
    let s = scenario(args)?;
    let kind = args.scenario.controller;
    let run = simulate_mobile_manipulator(&s, kind)?;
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
