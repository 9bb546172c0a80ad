//! What `pfaff urdf FILE --json` and Python's `pfaff.urdf` print: the spec S-4 WMR parameters
//! where the file is a differential drive, and the wheels and rows of any wheeled file
//! (`docs/urdf.md`, `docs/wheels.md`).

use pfaff_robots::urdf::{UrdfDocument, UrdfOptions, UrdfWarning, refuse_warnings};
use pfaff_robots::wheeled::{WheelOptions, WheeledModel};
use serde_json::{Map, Value};

use crate::Error;

/// The report of one file and the warnings to print (one line each).
#[derive(Debug, Clone)]
pub struct UrdfReport {
    /// The JSON object: the WMR keys (`r`, `b`, `d`, `m_c`, `m_w`, `i_c`, `i_w`, `i_m`, `m`,
    /// `i`, `wheel_joints`, `diagnostics`, `warnings`) where the WMR loader reads the file,
    /// else `not_a_differential_drive` (why not); and the wheeled keys (`wheels`,
    /// `constraints`, `N`, `M`, `K`, `state_names`, `input_names`, `independent`,
    /// `base_mobility`, `notes`) where the wheels are found, else `wheels_error` (why not).
    pub json: Value,
    /// The WMR parameters, where the file is a differential drive.
    pub wmr: Option<pfaff_robots::urdf::UrdfWmr>,
    /// The wheeled reading, where it succeeds.
    pub wheeled: Option<WheeledModel>,
    /// The reader's warnings.
    pub warnings: Vec<UrdfWarning>,
}

/// Reads `doc` both ways ([`UrdfReport`]). An error only where neither reading succeeds (the
/// wheeled reading's error when wheel options were given, else the WMR loader's), or, with
/// `strict`, for the first warning.
pub fn urdf_report(
    doc: &UrdfDocument,
    wmr_opts: &UrdfOptions,
    wheel_opts: &WheelOptions,
    strict: bool,
) -> Result<UrdfReport, Error> {
    let wmr = doc.wmr(wmr_opts);
    let wheeled = WheeledModel::from_document(doc, wheel_opts);
    let (mut json, warnings) = match (&wmr, &wheeled) {
        (Ok(w), _) => (
            serde_json::to_value(w.summary()).map_err(json_error)?,
            w.warnings.clone(),
        ),
        (Err(e), Ok(_)) => {
            let mut m = Map::new();
            m.insert(
                "not_a_differential_drive".into(),
                Value::String(e.to_string()),
            );
            m.insert(
                "warnings".into(),
                serde_json::to_value(doc.warnings()).map_err(json_error)?,
            );
            (Value::Object(m), doc.warnings().to_vec())
        }
        // Neither: the wheeled reading's error where wheel options were given (it is about
        // them), else the WMR loader's.
        (Err(e), Err(we)) => {
            let asked = !(wheel_opts.wheels.is_empty()
                && wheel_opts.wheel_radius.is_empty()
                && wheel_opts.locked.is_empty()
                && wheel_opts.actuated.is_empty()
                && wheel_opts.linkages.is_empty());
            return Err(if asked {
                Error::Wheel(Box::new(we.clone()))
            } else {
                e.clone().into()
            });
        }
    };
    if strict {
        refuse_warnings(&warnings)?;
    }
    let obj = json.as_object_mut().expect("an object");
    match &wheeled {
        Ok(m) => {
            if let Value::Object(w) = serde_json::to_value(m.report()).map_err(json_error)? {
                obj.extend(w);
            }
        }
        Err(e) => {
            obj.insert("wheels_error".into(), Value::String(e.to_string()));
        }
    }
    Ok(UrdfReport {
        json,
        wmr: wmr.ok(),
        wheeled: wheeled.ok(),
        warnings,
    })
}

fn json_error(e: serde_json::Error) -> Error {
    Error::InvalidArgument {
        what: "report".into(),
        reason: e.to_string(),
    }
}
