//! `pfaff dynamics FILE.urdf [--q NAME=VAL,…] [--v NAME=VAL,…] [--json]`: the fixed-root
//! tree's joint-space dynamics `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ` at one state.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use nalgebra::SVector;
use pfaff_robots::multibody::{MultibodyModel, MultibodyOptions};
use serde::Serialize;

use crate::Error;

/// The largest number of coordinates the command dispatches to a const-generic model.
pub const MAX_CLI_DOF: usize = 24;

/// Arguments of `pfaff dynamics`.
#[derive(Debug, Args)]
pub struct DynamicsArgs {
    /// The URDF file.
    pub file: PathBuf,
    /// Joint positions, `NAME=VAL,...` (rad or m); joints not named are 0.
    #[arg(long, default_value = "")]
    pub q: String,
    /// Joint velocities, `NAME=VAL,...`; joints not named are 0.
    #[arg(long, default_value = "")]
    pub v: String,
    /// Print JSON (keys joints, M, g, coriolis, frames, total_mass, com).
    #[arg(long)]
    pub json: bool,
}

/// The JSON report of `pfaff dynamics` (and of the Python `pfaff.dynamics`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsReport {
    /// Coordinate (movable joint) names in pfaff's order.
    pub joints: Vec<String>,
    /// `M(q)`, rows and columns in that order.
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
    /// `G(q)`, with `M q̈ + C q̇ + G = τ`.
    pub g: Vec<f64>,
    /// `C(q, q̇) q̇`.
    pub coriolis: Vec<f64>,
    /// Every link frame's origin in the root frame.
    pub frames: BTreeMap<String, [f64; 3]>,
    /// Mass of all links, kg.
    pub total_mass: f64,
    /// Whole-robot centre of mass in the root frame, m.
    pub com: [f64; 3],
}

/// Parses `NAME=VAL,...` into a vector in the model's coordinate order; unknown names are an
/// error naming them.
pub fn assignments(model: &MultibodyModel, what: &str, text: &str) -> Result<Vec<f64>, Error> {
    let mut out = vec![0.0; model.nv()];
    let mut unknown = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let bad = |reason: String| Error::InvalidArgument {
            what: format!("--{what}"),
            reason,
        };
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| bad(format!("'{item}' is not NAME=VALUE")))?;
        let value: f64 = value
            .trim()
            .parse()
            .map_err(|_| bad(format!("'{value}' is not a number")))?;
        if !value.is_finite() {
            return Err(bad(format!("{name}: value is not finite")));
        }
        match model.coordinate_index(name.trim()) {
            Some(i) => out[i] = value,
            None => unknown.push(name.trim().to_owned()),
        }
    }
    if unknown.is_empty() {
        Ok(out)
    } else {
        Err(Error::InvalidArgument {
            what: format!("--{what}"),
            reason: format!(
                "unknown joint(s) {unknown:?}; coordinates are {:?}",
                model.coordinate_names()
            ),
        })
    }
}

/// The report for `NV` coordinates.
fn report<const NV: usize>(
    model: &MultibodyModel,
    q: &[f64],
    v: &[f64],
) -> Result<DynamicsReport, Error> {
    let mb = model.with_dof::<NV>()?;
    let q = SVector::<f64, NV>::from_column_slice(q);
    let v = SVector::<f64, NV>::from_column_slice(v);
    let com = mb.center_of_mass(&q);
    Ok(DynamicsReport {
        joints: model.coordinate_names().to_vec(),
        m: crate::json::rows(&mb.mass_matrix(&q)),
        g: crate::json::vector(&mb.gravity(&q)),
        coriolis: crate::json::vector(&mb.coriolis(&q, &v)),
        frames: mb.frame_origins(&q).into_iter().collect(),
        total_mass: model.total_mass(),
        com: [com.x, com.y, com.z],
    })
}

/// Dispatches the runtime `nv` to the const-generic `report::<NV>`.
macro_rules! dispatch {
    ($nv:expr, $model:expr, $q:expr, $v:expr; $($n:literal)*) => {
        match $nv {
            $($n => report::<$n>($model, $q, $v),)*
            nv => Err(Error::InvalidArgument {
                what: "URDF".into(),
                reason: format!("{nv} coordinates; pfaff dynamics handles 1 to {MAX_CLI_DOF}"),
            }),
        }
    };
}

/// The fixed-root dynamics of `model` at `q`, `v` (in its coordinate order, `nv` entries
/// each, finite).
pub fn dynamics_report(
    model: &MultibodyModel,
    q: &[f64],
    v: &[f64],
) -> Result<DynamicsReport, Error> {
    for (what, x) in [("q", q), ("v", v)] {
        if x.len() != model.nv() {
            return Err(Error::InvalidArgument {
                what: what.into(),
                reason: format!(
                    "{} values, the tree has {} coordinates {:?}",
                    x.len(),
                    model.nv(),
                    model.coordinate_names()
                ),
            });
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::InvalidArgument {
                what: what.into(),
                reason: format!("entry {i} ({}) is not finite", model.coordinate_names()[i]),
            });
        }
    }
    dispatch!(model.nv(), model, q, v;
        1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24)
}

/// Runs `pfaff dynamics`.
pub fn run(args: &DynamicsArgs) -> Result<(), Error> {
    let model = MultibodyModel::from_urdf_file(&args.file, &MultibodyOptions::default())?;
    let q = assignments(&model, "q", &args.q)?;
    let v = assignments(&model, "v", &args.v)?;
    let r = dynamics_report(&model, &q, &v)?;
    if args.json {
        let text = serde_json::to_string_pretty(&r).map_err(|e| Error::InvalidArgument {
            what: "report".into(),
            reason: e.to_string(),
        })?;
        crate::outln!("{text}");
        return Ok(());
    }
    crate::outln!(
        "{} ({} coordinates, fixed root)",
        args.file.display(),
        r.joints.len()
    );
    crate::outln!(
        "  total mass {:.6} kg, centre of mass {:?} m",
        r.total_mass,
        r.com
    );
    crate::outln!(
        "  {:<24} {:>14} {:>14} {:>14}",
        "coordinate",
        "M_ii",
        "G",
        "C(q,v) v"
    );
    for (i, name) in r.joints.iter().enumerate() {
        crate::outln!(
            "  {name:<24} {:>14.6e} {:>14.6e} {:>14.6e}",
            r.m[i][i],
            r.g[i],
            r.coriolis[i]
        );
    }
    Ok(())
}
