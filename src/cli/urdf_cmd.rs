//! `pfaff urdf FILE [--json] [--strict]`: the WMR parameters extracted from a URDF file
//! (spec S-4), with the reader's warnings (`docs/urdf.md`).

use std::path::PathBuf;

use clap::Args;
use pfaff_robots::urdf::{UrdfDocument, UrdfOptions, UrdfWarning, refuse_warnings};

use crate::Error;

/// Arguments of `pfaff urdf`.
#[derive(Debug, Args)]
pub struct UrdfArgs {
    /// The URDF file.
    pub file: PathBuf,
    /// Print JSON (keys r, b, d, m_c, m_w, i_c, i_w, i_m, m, i, wheel_joints, diagnostics,
    /// warnings).
    #[arg(long)]
    pub json: bool,
    /// Every warning is an error (the first is reported).
    #[arg(long)]
    pub strict: bool,
    /// The right drive-wheel joint (when not found automatically).
    #[arg(long)]
    pub right_wheel_joint: Option<String>,
    /// The left drive-wheel joint.
    #[arg(long)]
    pub left_wheel_joint: Option<String>,
    /// The base link (default: the root of the tree).
    #[arg(long)]
    pub base_link: Option<String>,
    /// Movable joints to take as fixed at 0, `NAME,...` (a file with more than a differential
    /// drive is refused otherwise; each one taken is a warning saying what it drops).
    #[arg(long, value_delimiter = ',')]
    pub fixed_joints: Vec<String>,
}

/// Runs `pfaff urdf`.
pub fn run(args: &UrdfArgs) -> Result<(), Error> {
    let opts = UrdfOptions {
        right_wheel_joint: args.right_wheel_joint.clone(),
        left_wheel_joint: args.left_wheel_joint.clone(),
        base_link: args.base_link.clone(),
        fixed_joints: args.fixed_joints.clone(),
        ..UrdfOptions::default()
    };
    let doc = UrdfDocument::load(&args.file)?;
    let wmr = doc.wmr(&opts)?;
    if args.strict {
        refuse_warnings(&wmr.warnings)?;
    }
    print_warnings(&wmr.warnings);
    let summary = wmr.summary();
    if args.json {
        let text = serde_json::to_string_pretty(&summary).map_err(|e| Error::InvalidArgument {
            what: "summary".into(),
            reason: e.to_string(),
        })?;
        crate::outln!("{text}");
    } else {
        crate::outln!("{}", args.file.display());
        for (name, unit, v) in [
            ("r (wheel radius)", "m", wmr.r),
            ("b (half track)", "m", wmr.b),
            ("d (CoM ahead of axle)", "m", wmr.d),
            ("m_c (chassis mass)", "kg", wmr.m_c),
            ("m_w (wheel mass)", "kg", wmr.m_w),
            ("i_c (chassis yaw inertia)", "kg m^2", wmr.i_c),
            ("i_w (wheel spin inertia)", "kg m^2", wmr.i_w),
            ("i_m (wheel inertia, vertical)", "kg m^2", wmr.i_m),
            ("m (total mass)", "kg", wmr.total_mass()),
            ("i (total yaw inertia)", "kg m^2", wmr.total_inertia()),
        ] {
            crate::outln!("  {name:<31} {v:>14.8} {unit}");
        }
        crate::outln!(
            "  wheel joints (right, left)      {}, {}",
            wmr.wheel_joints[0],
            wmr.wheel_joints[1]
        );
    }
    Ok(())
}

/// Prints each warning on stderr, one line each: `pfaff: warning: FILE:LINE: message`.
pub fn print_warnings(warnings: &[UrdfWarning]) {
    for w in warnings {
        eprintln!("pfaff: warning: {w}");
    }
}
