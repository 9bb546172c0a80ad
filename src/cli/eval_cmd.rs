//! `pfaff eval`.

use clap::{Args, ValueEnum};
use nalgebra::{Vector5, Vector6};
use pfaff_control::Lissajous;
use pfaff_robots::wmr::Wmr;

use crate::Error;
use crate::cli::parse::parse_vector;
use crate::cli::robot::RobotArg;
use crate::eval::eval_wmr;

/// The reference of eq. (51).
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ReferenceName {
    /// The text's (x_g, y_g, R, ω_r) = (10, 25, 7.5, 0.05).
    Text,
    /// The figure-consistent (2.5, 5.5, 2.5, 0.05).
    Figure,
}

impl ReferenceName {
    /// The reference's parameters.
    pub fn lissajous(self) -> Lissajous {
        match self {
            Self::Text => Lissajous::TEXT,
            Self::Figure => Lissajous::FIGURE,
        }
    }
}

/// Arguments of `pfaff eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The robot: paper-wmr, car, trailers-N (N = 1..=10), mobile-manipulator (a base
    /// carrying an arm, `--urdf`, default the embedded TurtleBot3 Waffle Pi +
    /// OpenMANIPULATOR-X).
    #[arg(long, value_parser = crate::cli::sim_cmd::parse_robot, default_value = "paper-wmr")]
    pub robot: RobotArg,
    /// The state x0,y0,phi,v,omega (m, m, rad, m/s, rad/s); for the mobile manipulator
    /// x0,y0,phi,q1..qn,v,omega,dq1..dqn; for the car x,y,theta,phi,v_r,phi_dot; for
    /// trailers-N x,y,theta0..thetaN,v0,omega0.
    #[arg(long, allow_hyphen_values = true)]
    pub state: String,
    /// θ̂ (6 entries, P6); default θ̂(0) of spec S-6.
    #[arg(long, allow_hyphen_values = true)]
    pub theta_hat: Option<String>,
    /// Time t (s) at which the reference is evaluated [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    pub t: Option<f64>,
    /// The reference variant [default: text].
    #[arg(long, value_enum)]
    pub reference: Option<ReferenceName>,
    /// Take the robot's geometry and inertia from a URDF file (motor constants k1, k2 of the paper).
    #[arg(long)]
    pub urdf: Option<std::path::PathBuf>,
    /// Look-ahead distance L of the tracked point, m (mobile manipulator: default 0.1; car and
    /// trailers: default 0.3).
    #[arg(long, allow_hyphen_values = true)]
    pub look_ahead: Option<f64>,
}

/// Runs `pfaff eval`.
pub fn run(args: &EvalArgs) -> Result<(), Error> {
    match args.robot {
        RobotArg::MobileManipulator => return crate::cli::mm_cmd::eval(args),
        RobotArg::Car | RobotArg::Trailers(_) => return eval_vehicle_cmd(args),
        RobotArg::PaperWmr => {}
    }
    if args.look_ahead.is_some() {
        return Err(Error::InvalidArgument {
            what: "--look-ahead".into(),
            reason: "only for --robot mobile-manipulator (the paper's WMR has L = 0.1 m)".into(),
        });
    }
    let x = Vector5::from_vec(parse_vector("--state", &args.state, 5)?);
    let wmr = match &args.urdf {
        Some(path) => crate::urdf_robot(path)?,
        None => Wmr::paper(),
    };
    let theta_hat = match &args.theta_hat {
        Some(t) => Some(Vector6::from_vec(parse_vector("--theta-hat", t, 6)?)),
        None => None,
    };
    let report = eval_wmr(
        &wmr,
        &x,
        theta_hat.as_ref(),
        args.t.unwrap_or(0.0),
        &args.reference.unwrap_or(ReferenceName::Text).lissajous(),
    )?;
    let text = serde_json::to_string_pretty(&report).map_err(|e| Error::InvalidArgument {
        what: "report".into(),
        reason: e.to_string(),
    })?;
    crate::outln!("{text}");
    Ok(())
}

fn eval_vehicle_cmd(args: &EvalArgs) -> Result<(), Error> {
    let refuse = |flag: &str| Error::InvalidArgument {
        what: flag.into(),
        reason: format!("not used by --robot {}", args.robot),
    };
    if args.theta_hat.is_some() {
        return Err(refuse("--theta-hat"));
    }
    if args.t.is_some() {
        return Err(refuse("--t"));
    }
    if args.reference.is_some() {
        return Err(refuse("--reference"));
    }
    if args.urdf.is_some() {
        return Err(refuse("--urdf"));
    }
    let name = args.robot.to_string();
    let n = match args.robot {
        RobotArg::Trailers(n) => n + 5,
        _ => 6,
    };
    let x = parse_vector("--state", &args.state, n)?;
    let report = crate::vehicle::eval_named(&name, &x, args.look_ahead.unwrap_or(0.3))?;
    let text = serde_json::to_string_pretty(&report).map_err(|e| Error::InvalidArgument {
        what: "report".into(),
        reason: e.to_string(),
    })?;
    crate::outln!("{text}");
    Ok(())
}
