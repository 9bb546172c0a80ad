//! `pfaff dynamics FILE.urdf [--q NAME=VAL,…] [--v NAME=VAL,…] [--json] [--strict]`: the
//! fixed-root tree's joint-space dynamics `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ` at one state, with
//! the reader's warnings (`docs/urdf.md`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use nalgebra::{DMatrix, SVector};
use pfaff_robots::multibody::{MAX_BODIES, MultibodyModel, MultibodyOptions};
use pfaff_robots::urdf::{UrdfDocument, refuse_warnings};
use serde::Serialize;

use crate::Error;

/// The largest number of coordinates the command handles (the tree's bodies, a movable joint
/// each plus the root, are at most [`MAX_BODIES`]).
pub const MAX_CLI_DOF: usize = MAX_BODIES - 1;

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
    /// Print JSON (keys joints, M, g, coriolis, frames, total_mass, com, warnings).
    #[arg(long)]
    pub json: bool,
    /// Every warning is an error (the first is reported).
    #[arg(long)]
    pub strict: bool,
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
    /// Every warning (the reading's, the tree's, and `M(q)` singular at this state), one line
    /// each, `FILE:LINE: message`.
    pub warnings: Vec<String>,
}

/// Parses `NAME=VAL,...` into a vector in the model's coordinate order; unknown names are an
/// error naming them.
pub fn assignments(model: &MultibodyModel, what: &str, text: &str) -> Result<Vec<f64>, Error> {
    let mut out = vec![0.0; model.nv()];
    let mut unknown = Vec::new();
    let mut seen: Vec<String> = Vec::new();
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
        let name = name.trim();
        if seen.iter().any(|s| s == name) {
            return Err(bad(format!(
                "joint '{name}' is given twice; give each joint once"
            )));
        }
        seen.push(name.to_owned());
        match model.coordinate_index(name) {
            Some(i) => out[i] = value,
            None => unknown.push(name.to_owned()),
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

/// The report for a model padded to `NV` coordinates ([`MultibodyModel::with_padding`]):
/// the first `nv` entries are the model's, the padding's rows and columns are dropped.
fn report<const NV: usize>(
    model: &MultibodyModel,
    q: &[f64],
    v: &[f64],
) -> Result<DynamicsReport, Error> {
    let nv = model.nv();
    let padded = model.with_padding(NV)?;
    let mb = padded.with_dof::<NV>()?;
    let mut qs = SVector::<f64, NV>::zeros();
    let mut vs = SVector::<f64, NV>::zeros();
    qs.as_mut_slice()[..nv].copy_from_slice(q);
    vs.as_mut_slice()[..nv].copy_from_slice(v);
    let com = mb.center_of_mass(&qs);
    let m = mb.mass_matrix(&qs);
    let first = |x: SVector<f64, NV>| x.as_slice()[..nv].to_vec();
    Ok(DynamicsReport {
        joints: model.coordinate_names().to_vec(),
        m: (0..nv)
            .map(|i| (0..nv).map(|j| m[(i, j)]).collect())
            .collect(),
        g: first(mb.gravity(&qs)),
        coriolis: first(mb.coriolis(&qs, &vs)),
        frames: mb.frame_origins(&qs).into_iter().collect(),
        total_mass: model.total_mass(),
        com: [com.x, com.y, com.z],
        warnings: model.warnings().to_vec(),
    })
}

/// Dispatches the runtime `nv` to a const-generic `report::<NV>`: exact up to 8, else the next
/// multiple of 8 (padded), to keep the number of compiled sizes small.
macro_rules! dispatch {
    ($nv:expr, $model:expr, $q:expr, $v:expr; $($n:literal)*) => {{
        let nv = $nv;
        let size = if nv <= 8 { nv } else { nv.div_ceil(8) * 8 };
        match size {
            $($n => report::<$n>($model, $q, $v),)*
            _ => Err(Error::InvalidArgument {
                what: "URDF".into(),
                reason: format!("{nv} coordinates; pfaff dynamics handles 1 to {MAX_CLI_DOF}"),
            }),
        }
    }};
}

/// The fixed-root dynamics of `model` at `q`, `v` (in its coordinate order, `nv` entries
/// each, finite), with the model's warnings.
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
    let r = dispatch!(model.nv(), model, q, v; 1 2 3 4 5 6 7 8 16 24 32 40 48 56 64)?;
    check_finite(&r)?;
    Ok(r)
}

/// Every number of the report is finite, or an error naming the first that is not: JSON has no
/// infinity or NaN (serde writes `null`), and pfaff writes no number it cannot stand behind.
fn check_finite(r: &DynamicsReport) -> Result<(), Error> {
    let name = |i: usize| r.joints.get(i).map_or("?", String::as_str);
    let mut entries: Vec<(String, f64)> = Vec::new();
    for (i, row) in r.m.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            entries.push((format!("M['{}', '{}']", name(i), name(j)), x));
        }
    }
    for (i, &x) in r.g.iter().enumerate() {
        entries.push((format!("g['{}']", name(i)), x));
    }
    for (i, &x) in r.coriolis.iter().enumerate() {
        entries.push((format!("coriolis['{}']", name(i)), x));
    }
    for (link, p) in &r.frames {
        for (k, &x) in p.iter().enumerate() {
            entries.push((format!("frames['{link}'][{k}]"), x));
        }
    }
    for (k, &x) in r.com.iter().enumerate() {
        entries.push((format!("com[{k}]"), x));
    }
    entries.push(("total_mass".into(), r.total_mass));
    match crate::json::first_non_finite(entries) {
        None => Ok(()),
        Some((what, _)) if what.starts_with("com") && r.total_mass == 0.0 => {
            Err(Error::InvalidArgument {
                what: "URDF".into(),
                reason: "com (the centre of mass) is undefined: no link has mass \
                         (total_mass 0); pfaff writes only finite numbers"
                    .into(),
            })
        }
        Some((what, x)) => Err(Error::InvalidArgument {
            what: "state (--q, --v)".into(),
            reason: format!(
                "{what} is {x}, not a finite number: the state given is too large for f64 \
                 arithmetic; pfaff writes only finite numbers"
            ),
        }),
    }
}

/// [`dynamics_report`] with `M(q)` checked against the file's inertias
/// ([`MultibodyModel::check_mass_matrix`]: an error where a tensor that is not positive
/// definite makes `M` indefinite, a warning where `M` is singular) and, with `strict`, every
/// warning an error. `doc` is the document `model` was built from.
pub fn checked_report(
    doc: &UrdfDocument,
    model: &MultibodyModel,
    q: &[f64],
    v: &[f64],
    strict: bool,
) -> Result<DynamicsReport, Error> {
    if strict {
        refuse_warnings(model.warnings())?;
    }
    let mut r = dynamics_report(model, q, v)?;
    let n = r.joints.len();
    let m = DMatrix::from_fn(n, n, |i, j| r.m[i][j]);
    let state = model.check_mass_matrix(doc, &m)?;
    if strict {
        refuse_warnings(&state)?;
    }
    r.warnings.extend(state.iter().map(ToString::to_string));
    Ok(r)
}

/// Runs `pfaff dynamics`.
pub fn run(args: &DynamicsArgs) -> Result<(), Error> {
    let doc = UrdfDocument::load(&args.file)?;
    let model = MultibodyModel::from_document(&doc, &MultibodyOptions::default())?;
    let q = assignments(&model, "q", &args.q)?;
    let v = assignments(&model, "v", &args.v)?;
    let r = checked_report(&doc, &model, &q, &v, args.strict)?;
    for w in &r.warnings {
        eprintln!("pfaff: warning: {w}");
    }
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
