//! `pfaff simulate`: one run.

use std::path::PathBuf;

use clap::Args;

use crate::Error;
use crate::cli::robot::{RobotArg, resolve_robot};
use crate::scenario::{ErrorKind, Overrides, Scenario};
use crate::sim::{ControllerKind, Integrator, simulate, write_run};
use crate::vehicle::VehicleScenario;

/// Options shared by `simulate` and `sweep` that modify a scenario.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// A built-in scenario (paper-text, paper-figure; mobile-manipulator, car, trailers-N for
    /// those robots) or a TOML file (its `robot` key names the robot) [default: paper-text, or
    /// the robot's own].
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

/// Arguments of `pfaff simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The robot: paper-wmr, car, trailers-N (N = 1..=10), mobile-manipulator [default: the
    /// scenario's `robot`, else paper-wmr].
    #[arg(long, value_parser = parse_robot)]
    pub robot: Option<RobotArg>,
    /// Scenario and overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output folder (default `out/simulate/<scenario>/<controller>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `--robot` values.
pub fn parse_robot(s: &str) -> Result<RobotArg, String> {
    s.parse()
}

fn not_for(flag: &str, robot: RobotArg) -> Error {
    Error::InvalidArgument {
        what: flag.into(),
        reason: format!("not used by --robot {robot}"),
    }
}

/// The car / trailer scenario of `--robot car|trailers-N` with the command-line overrides.
pub fn vehicle_scenario(robot: RobotArg, a: &ScenarioArgs) -> Result<VehicleScenario, Error> {
    let name = robot.to_string();
    let mut s = match a.scenario.as_deref() {
        None => VehicleScenario::for_robot(&name)?,
        Some(x) if x == name => VehicleScenario::for_robot(&name)?,
        Some(path) => VehicleScenario::from_file(std::path::Path::new(path), &name)?,
    };
    if a.urdf.is_some() {
        return Err(not_for("--urdf", robot));
    }
    if a.no_projection {
        return Err(not_for("--no-projection", robot));
    }
    if let Some(e) = a.error {
        s.controller.error = e;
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
    if let Some(i) = a.integrator {
        s.integrator = match i {
            IntegratorArg::Euler => Integrator::Euler,
            IntegratorArg::Rk4 => Integrator::Rk4,
        };
    }
    if let Some(t) = a.t_end {
        s.t_end = t;
    }
    s.validate()?;
    Ok(s)
}

/// Prints the no-slip warning on stderr when the margin went negative.
pub fn warn_slip(min_slip_margin: f64, mu: f64) {
    if min_slip_margin < 0.0 {
        eprintln!(
            "warning: min_slip_margin = {min_slip_margin:.3} < 0: a wheel needs more lateral \
             force than friction gives (mu = {mu}); the no-slip constraint of eq. (2) does not \
             hold along this run"
        );
    }
}

fn simulate_vehicle_cmd(robot: RobotArg, args: &SimulateArgs) -> Result<(), Error> {
    let s = vehicle_scenario(robot, &args.scenario)?;
    let kind = args.scenario.controller;
    let run = crate::vehicle::simulate_named(&s, kind)?;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out/simulate")
            .join(&s.name)
            .join(kind.name())
    });
    crate::vehicle::write_vehicle_run(&dir, &run)?;
    let m = &run.summary;
    crate::outln!(
        "{} / {}: rms_e = ({:.4}, {:.4}) m, max_e = ({:.4}, {:.4}) m (t >= 20 s), max |lambda| = {:.3} N, min slip margin {:.3}, saturated {:.1} %{}",
        s.name,
        kind.name(),
        m.rms_e[0],
        m.rms_e[1],
        m.max_e[0],
        m.max_e[1],
        m.max_abs_lambda,
        m.min_slip_margin,
        100.0 * m.saturation_fraction,
        if m.diverged { "  DIVERGED" } else { "" }
    );
    warn_slip(m.min_slip_margin, m.mu);
    if let Some(f) = &run.failure {
        crate::outln!("stopped early: {f}");
    }
    crate::outln!("wrote {}", dir.display());
    Ok(())
}

/// Runs `pfaff simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), Error> {
    let robot = resolve_robot(args.robot, args.scenario.scenario.as_deref())?;
    match robot {
        RobotArg::MobileManipulator => return crate::cli::mm_cmd::simulate(args),
        RobotArg::Car | RobotArg::Trailers(_) => return simulate_vehicle_cmd(robot, args),
        RobotArg::PaperWmr => {}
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
    warn_slip(m.min_slip_margin, result.mu);
    if let Some(f) = &result.failure {
        crate::outln!("stopped early: {f}");
    }
    crate::outln!("wrote {}", dir.display());
    Ok(())
}
