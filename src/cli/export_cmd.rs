//! `pfaff export`: a robot traced into SymPy, LaTeX or Rust.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::Error;
use crate::cli::args::RobotArgs;
use crate::cli::parse::parse_list;
use crate::export::{ExportFormat, ExportWhat};
use crate::registry::Registry;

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
    /// The robot and its options.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The output format.
    #[arg(long, value_enum)]
    pub format: FormatName,
    /// Which quantities.
    #[arg(long, value_enum, default_value = "all")]
    pub what: WhatName,
    /// θ̂ (paper-wmr, 6 entries): also export Lf2_h_hat, D_hat (eq. 15).
    #[arg(long, allow_hyphen_values = true)]
    pub theta_hat: Option<String>,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl From<WhatName> for ExportWhat {
    fn from(w: WhatName) -> Self {
        match w {
            WhatName::All => ExportWhat::All,
            WhatName::Model => ExportWhat::Model,
            WhatName::Lie => ExportWhat::Lie,
            WhatName::Control => ExportWhat::Control,
        }
    }
}

impl From<FormatName> for ExportFormat {
    fn from(f: FormatName) -> Self {
        match f {
            FormatName::Sympy => ExportFormat::Sympy,
            FormatName::Latex => ExportFormat::Latex,
            FormatName::Rust => ExportFormat::Rust,
        }
    }
}

/// Runs `pfaff export`.
pub fn run(args: &ExportArgs, registry: &Registry) -> Result<(), Error> {
    let robot = args.robot.build(registry)?;
    let theta_hat = args
        .theta_hat
        .as_deref()
        .map(|t| parse_list("--theta-hat", t))
        .transpose()?;
    let text = robot.export_text(args.what.into(), theta_hat.as_deref(), args.format.into())?;
    match &args.out {
        Some(p) => crate::runner::write_file_atomically(p, |w| {
            std::io::Write::write_all(w, text.as_bytes())
        })?,
        None => crate::out!("{text}"),
    }
    Ok(())
}
