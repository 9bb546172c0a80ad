//! `pfaff export`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::Error;
use crate::export::{ExportFormat, ExportRequest, ExportRobot, ExportWhat, export_text};

/// Output formats of `pfaff export`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum FormatName {
    /// Python source for SymPy: `state`, `exprs`, `conditions`.
    Sympy,
    /// LaTeX `aligned` blocks with CSE temporaries.
    Latex,
    /// A straight-line Rust function over `&[f64; NX]`.
    Rust,
}

/// What `pfaff export` prints.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum WhatName {
    /// Model and Lie derivatives (M2, C2, B2, f_x, g_x, h, Lf_h, Lf2_h, D).
    All,
    /// M2, C2, B2 (and G2 if non-zero), eq. 7.
    Model,
    /// f_x, g_x, h, Lf_h, Lf2_h, D, eqs. 8–12.
    Lie,
    /// The paper WMR's whole control step (robust AFL, saturation-aware error): ua_cmd,
    /// ua_sat, theta_hat_dot, theta_hat_next, zeta_next, zeta_dot_next as functions of the
    /// state, θ̂, ζ, ζ̇, the reference sample and dt.
    Control,
}

/// Arguments of `pfaff export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The robot: paper-wmr, car, trailers-N (N = 1..10), mobile-manipulator.
    #[arg(long)]
    pub robot: String,
    /// A URDF file (paper-wmr: geometry and inertia; mobile-manipulator: the robot, default
    /// the embedded TurtleBot3 manipulator).
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// The output format.
    #[arg(long, value_enum)]
    pub format: FormatName,
    /// Which quantities.
    #[arg(long, value_enum, default_value = "all")]
    pub what: WhatName,
    /// θ̂ (paper-wmr, 6 entries): also export Lf2_h_hat, D_hat (eq. 15).
    #[arg(long, allow_hyphen_values = true)]
    pub theta_hat: Option<String>,
    /// The output's look-ahead distance L in m (default: paper-wmr 0.1, car 0.3,
    /// trailers 0.3, mobile-manipulator 0.1).
    #[arg(long)]
    pub look_ahead: Option<f64>,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn parse_list(what: &str, text: &str) -> Result<Vec<f64>, Error> {
    text.split(',')
        .map(str::trim)
        .enumerate()
        .map(|(i, p)| {
            p.parse::<f64>().map_err(|_| Error::InvalidArgument {
                what: what.into(),
                reason: format!("entry {} ({p:?}) is not a number", i + 1),
            })
        })
        .collect()
}

/// Runs `pfaff export`.
pub fn run(args: &ExportArgs) -> Result<(), Error> {
    let robot = ExportRobot::parse(&args.robot)?;
    let what = match args.what {
        WhatName::All => ExportWhat::All,
        WhatName::Model => ExportWhat::Model,
        WhatName::Lie => ExportWhat::Lie,
        WhatName::Control => ExportWhat::Control,
    };
    let format = match args.format {
        FormatName::Sympy => ExportFormat::Sympy,
        FormatName::Latex => ExportFormat::Latex,
        FormatName::Rust => ExportFormat::Rust,
    };
    let theta_hat = args
        .theta_hat
        .as_deref()
        .map(|t| parse_list("--theta-hat", t))
        .transpose()?;
    let req = ExportRequest {
        robot,
        urdf: args.urdf.clone(),
        what,
        theta_hat,
        look_ahead: args.look_ahead,
    };
    let text = export_text(&req, format)?;
    match &args.out {
        Some(p) => std::fs::write(p, &text).map_err(|e| Error::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        })?,
        None => crate::out!("{text}"),
    }
    Ok(())
}
