//! `pfaff eval`: a robot's model and Lie-derivative quantities at one state, as JSON.

use clap::Args;

use crate::Error;
use crate::cli::args::{ReferenceName, RobotArgs};
use crate::cli::parse::parse_list;
use crate::eval::EvalRequest;
use crate::registry::Registry;

/// Arguments of `pfaff eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The robot and its options (paper-wmr by default).
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The state `x = [q; v]`, comma-separated in the robot's state order (`pfaff robots`
    /// lists it; paper-wmr: x0,y0,phi,v,omega).
    #[arg(long, allow_hyphen_values = true)]
    pub state: String,
    /// θ̂ (paper-wmr: 6 entries, P6); default θ̂(0) of spec S-6.
    #[arg(long, allow_hyphen_values = true)]
    pub theta_hat: Option<String>,
    /// Time t (s) at which the reference is evaluated (paper-wmr) [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    pub t: Option<f64>,
    /// The reference variant (paper-wmr) [default: text].
    #[arg(long, value_enum)]
    pub reference: Option<ReferenceName>,
}

/// Runs `pfaff eval`.
pub fn run(args: &EvalArgs, registry: &Registry) -> Result<(), Error> {
    let robot = args.robot.build(registry)?;
    let state = parse_list("--state", &args.state)?;
    let request = EvalRequest {
        theta_hat: args
            .theta_hat
            .as_deref()
            .map(|t| parse_list("--theta-hat", t))
            .transpose()?,
        t: args.t,
        reference: args.reference.map(ReferenceName::lissajous),
    };
    if let Some(t) = request.t
        && !t.is_finite()
    {
        return Err(Error::InvalidArgument {
            what: "--t".into(),
            reason: format!("{t} is not finite"),
        });
    }
    let report = robot.eval(&state, &request)?;
    let text = serde_json::to_string_pretty(&report).map_err(|e| Error::InvalidArgument {
        what: "report".into(),
        reason: e.to_string(),
    })?;
    crate::outln!("{text}");
    Ok(())
}
