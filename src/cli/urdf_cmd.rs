//! `pfaff urdf FILE [--json] [--strict]`: the WMR parameters extracted from a URDF file
//! (spec S-4), with the reader's warnings (`docs/urdf.md`).

use std::path::PathBuf;

use clap::Args;
use pfaff_robots::urdf::{UrdfDocument, UrdfOptions, UrdfWarning};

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
    /// The wheeled reading's options.
    #[command(flatten)]
    pub wheel: crate::cli::args::WheelFlags,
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
    let wheel_opts = args.wheel.options(args.base_link.clone())?;
    let doc = UrdfDocument::load(&args.file)?;
    let report = crate::urdf_report::urdf_report(&doc, &opts, &wheel_opts, args.strict)?;
    print_warnings(&report.warnings);
    if args.json {
        let text =
            serde_json::to_string_pretty(&report.json).map_err(|e| Error::InvalidArgument {
                what: "summary".into(),
                reason: e.to_string(),
            })?;
        crate::outln!("{text}");
        return Ok(());
    }
    let Some(wmr) = &report.wmr else {
        crate::outln!("{}", args.file.display());
        if let Some(why) = report
            .json
            .get("not_a_differential_drive")
            .and_then(|v| v.as_str())
        {
            crate::outln!("  not a differential drive: {why}");
        }
        print_wheeled(&report)?;
        return Ok(());
    };
    {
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
        print_wheeled(&report)?;
    }
    Ok(())
}

/// The wheeled reading, in a few lines.
fn print_wheeled(report: &crate::urdf_report::UrdfReport) -> Result<(), Error> {
    match &report.wheeled {
        Some(m) => {
            let r = m.report();
            crate::outln!(
                "  wheeled: N = {}, M = {}, K = {}, wheels {}",
                r.n,
                r.m,
                r.k,
                r.wheels
                    .iter()
                    .map(|w| format!(
                        "{} (r = {} m{})",
                        w.joint,
                        w.radius,
                        if w.castor { ", castor" } else { "" }
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            for row in &r.constraints.removed {
                crate::outln!(
                    "  row removed: {:?} of {}: {}",
                    row.kind,
                    row.wheel,
                    row.reason
                );
            }
            for n in &r.notes {
                crate::outln!("  note: {n}");
            }
        }
        None => {
            if let Some(e) = report.json.get("wheels_error").and_then(|v| v.as_str()) {
                crate::outln!("  wheeled: {e}");
            }
        }
    }
    Ok(())
}

/// Prints each warning on stderr, one line each: `pfaff: warning: FILE:LINE: message`.
pub fn print_warnings(warnings: &[UrdfWarning]) {
    for w in warnings {
        eprintln!("pfaff: warning: {w}");
    }
}
