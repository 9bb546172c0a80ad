//! `pfaff eval`.

use clap::{Args, ValueEnum};
use nalgebra::{Vector5, Vector6};
use pfaff_control::Lissajous;
use pfaff_robots::wmr::Wmr;

use crate::Error;
use crate::cli::parse::parse_vector;
use crate::eval::eval_wmr;

/// Robots `pfaff eval` knows.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum RobotName {
    /// The paper's differential-drive WMR (eq. 52).
    PaperWmr,
    /// A differential-drive base carrying an arm (`--urdf`, default the embedded TurtleBot3
    /// Waffle Pi + OpenMANIPULATOR-X); state `x0,y0,phi,q1..qn,v,omega,dq1..dqn`.
    MobileManipulator,
}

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
    /// The robot.
    #[arg(long, value_enum, default_value = "paper-wmr")]
    pub robot: RobotName,
    /// The state x0,y0,phi,v,omega (m, m, rad, m/s, rad/s); for the mobile manipulator
    /// x0,y0,phi,q1..qn,v,omega,dq1..dqn.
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
    /// Look-ahead distance L of the mobile manipulator's base point, m.
    #[arg(long, allow_hyphen_values = true)]
    pub look_ahead: Option<f64>,
}

/// Runs `pfaff eval`.
pub fn run(args: &EvalArgs) -> Result<(), Error> {
    if let RobotName::MobileManipulator = args.robot {
        return crate::cli::mm_cmd::eval(args);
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
