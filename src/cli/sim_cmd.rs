//! `pfaff simulate`: one run.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::scenario::{ErrorKind, Overrides, Scenario};
use crate::sim::{ControllerKind, Integrator, simulate, write_run};

/// Options shared by `simulate` and `sweep` that modify a scenario.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// A built-in scenario (paper-text, paper-figure; mobile-manipulator with
    /// `--robot mobile-manipulator`) or a TOML file [default: paper-text, or
    /// mobile-manipulator for that robot].
    #[arg(long)]
    pub scenario: Option<String>,
    /// The controller.
    #[arg(long, value_enum, default_value = "robust-afl")]
    pub controller: ControllerKind,
    /// The adaptation error [default: the scenario's `controller.error`, which defaults to sat-aware].
    #[arg(long, value_enum)]
    pub error: Option<ErrorKind>,
    /// Turn off the projection floors on θ̂₁, θ̂₃ (spec S-7.1).
    #[arg(long)]
    pub no_projection: bool,
    /// Turn off measurement noise.
    #[arg(long)]
    pub no_noise: bool,
    /// Noise seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Controller period (s); the integration step is dt / substeps.
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// The integrator.
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// End time (s).
    #[arg(long, allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// Robot geometry and inertia from a URDF file (motor constants from the scenario).
    #[arg(long)]
    pub urdf: Option<PathBuf>,
}

/// `--integrator` values.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum IntegratorArg {
    /// Explicit Euler.
    Euler,
    /// Runge–Kutta 4.
    Rk4,
}

impl ScenarioArgs {
    /// The scenario with the command-line overrides applied (and validated).
    pub fn scenario(&self) -> Result<Scenario, Error> {
        let overrides = Overrides {
            error: self.error,
            no_projection: self.no_projection,
            no_noise: self.no_noise,
            seed: self.seed,
            dt: self.dt,
            integrator: self.integrator.map(|i| match i {
                IntegratorArg::Euler => Integrator::Euler,
                IntegratorArg::Rk4 => Integrator::Rk4,
            }),
            t_end: self.t_end,
            urdf: self.urdf.clone(),
        };
        Ok(overrides.load(self.scenario.as_deref().unwrap_or("paper-text"))?)
    }
}

/// Robots `pfaff simulate` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SimRobot {
    /// The paper's differential-drive WMR (eq. 52, or `--urdf`).
    PaperWmr,
    /// A differential-drive base carrying an arm, from a URDF (default: the embedded
    /// TurtleBot3 Waffle Pi + OpenMANIPULATOR-X).
    MobileManipulator,
}

/// Arguments of `pfaff simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The robot.
    #[arg(long, value_enum, default_value = "paper-wmr")]
    pub robot: SimRobot,
    /// Scenario and overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output folder (default `out/simulate/<scenario>/<controller>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `pfaff simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), Error> {
    if args.robot == SimRobot::MobileManipulator {
        return crate::cli::mm_cmd::simulate(args);
    }
    let s = args.scenario.scenario()?;
    let kind = args.scenario.controller;
    let result = simulate(&s, kind)?;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/simulate")
            .join(&s.name)
            .join(kind.name())
    });
    write_run(&dir, &result)?;
    let m = &result.summary;
    crate::outln!(
        "{} / {}: rms_e = ({:.4}, {:.4}) m, max_e = ({:.4}, {:.4}) m (t >= 20 s), |theta_hat| = {:.4}, saturated {:.1} %{}",
        s.name,
        kind.name(),
        m.rms_e1,
        m.rms_e2,
        m.max_e1,
        m.max_e2,
        m.theta_hat_norm_final,
        100.0 * m.saturation_fraction,
        if m.diverged { "  DIVERGED" } else { "" }
    );
    if let Some(f) = &result.failure {
        crate::outln!("stopped early: {f}");
    }
    crate::outln!("wrote {}", dir.display());
    Ok(())
}
