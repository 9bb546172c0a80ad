//! The loader's result: the spec S-4 WMR geometry and inertias read from a URDF, with the
//! diagnostics of what the model could not represent.

use pfaff_model::ModelError;
use serde::Serialize;

use super::UrdfWarning;
use crate::wmr::{WheelSpin, WmrParams};

/// Whether an ignored element is a link or a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum IgnoredKind {
    /// A `<link>`.
    Link,
    /// A `<joint>`.
    Joint,
}

/// A link or joint that the WMR model does not represent, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ignored {
    /// Link or joint.
    pub kind: IgnoredKind,
    /// Its name as written in the file.
    pub name: String,
    /// Why it is left out (e.g. a movable non-wheel joint), with the mass dropped, if any.
    pub reason: String,
}

/// What the loader found that the spec S-4 model cannot hold, so it is not silently dropped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct UrdfDiagnostics {
    /// The `<robot name>`.
    pub robot_name: String,
    /// The base link (robot frame: x forward, y left, z up).
    pub base_link: String,
    /// Links aggregated into the chassis (`m_C`, `P_C`, `I_C`), base first.
    pub chassis_links: Vec<String>,
    /// Links aggregated into each wheel, right then left (normally just the wheel link).
    pub wheel_links: [Vec<String>; 2],
    /// Links with an `<inertial>` of mass 0: massless frames, or rotational inertia only (a
    /// nonzero tensor is used as given, with a warning).
    pub zero_mass_links: Vec<String>,
    /// Chassis centre of mass `P_C` in the base frame, m.
    pub chassis_com: [f64; 3],
    /// Axle midpoint `P₀` in the base frame, m.
    pub axle_midpoint: [f64; 3],
    /// `(P_C − P₀)·ŷ`, m: the chassis COM's lateral offset. The model assumes 0 (COM on the
    /// forward axis); the `m_C e²` it would add to `I` is not included.
    pub com_lateral_offset: f64,
    /// `(P_C − P₀)·ẑ`, m: the chassis COM's height above the axle (irrelevant to the planar
    /// model).
    pub com_height_above_axle: f64,
    /// Largest angle between a wheel spin axis and the axle line, rad.
    pub axis_misalignment_rad: f64,
    /// Per wheel (right, left): `+1` if a positive joint rotation rolls the robot forward
    /// (spin axis along `+y`), `−1` if backward.
    pub forward_sign: [f64; 2],
    /// Distance of each wheel's centre of mass from its joint origin, m (the model assumes 0).
    pub wheel_com_offset: [f64; 2],
    /// Links and joints left out of the model, with the reason.
    pub ignored: Vec<Ignored>,
    /// Total mass of the ignored links, kg (not part of `m`).
    pub ignored_mass: f64,
    /// The WMR model's own remarks (small wheel asymmetries averaged, a wheel's centre of mass
    /// off its axis, ...), one line each as in [`UrdfWmr::warnings`], which has them too.
    pub warnings: Vec<String>,
}

/// The spec S-4 WMR parameters read from a URDF (everything but the motor constants).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct UrdfWmr {
    /// Wheel radius `r` (collision cylinder of the wheel links), m.
    pub r: f64,
    /// Half the distance between the wheel joint origins, `b`, m.
    pub b: f64,
    /// Forward offset of the chassis COM from the axle midpoint, `d = (P_C − P₀)·x̂`, m.
    pub d: f64,
    /// Chassis mass `m_C` (links fixed to the base), kg.
    pub m_c: f64,
    /// Mass of one wheel `m_w`, kg.
    pub m_w: f64,
    /// Chassis yaw inertia `I_C` about the vertical through `P_C`, kg m².
    pub i_c: f64,
    /// Wheel inertia `I_w` about its spin axis, kg m².
    pub i_w: f64,
    /// Wheel inertia `I_m` about the vertical through its COM (a diameter), kg m².
    pub i_m: f64,
    /// The wheel joints' names, right then left.
    pub wheel_joints: [String; 2],
    /// What the model cannot represent.
    pub diagnostics: UrdfDiagnostics,
    /// Every warning of this load: the reading's ([`super::UrdfDocument::warnings`]) and the
    /// WMR model's, one line each (`FILE:LINE: message`).
    pub warnings: Vec<UrdfWarning>,
}

/// The JSON shape of a loaded URDF: exactly `r, b, d, m_c, m_w, i_c, i_w, i_m, m, i,
/// wheel_joints` (right then left), with everything else under `diagnostics`, and the
/// `warnings`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct UrdfSummary {
    /// `r`, m.
    pub r: f64,
    /// `b`, m.
    pub b: f64,
    /// `d`, m.
    pub d: f64,
    /// `m_C`, kg.
    pub m_c: f64,
    /// `m_w`, kg.
    pub m_w: f64,
    /// `I_C`, kg m².
    pub i_c: f64,
    /// `I_w`, kg m².
    pub i_w: f64,
    /// `I_m`, kg m².
    pub i_m: f64,
    /// `m = m_C + 2 m_w` (spec S-4), kg.
    pub m: f64,
    /// `I = I_C + m_C d² + 2 m_w b² + 2 I_m` (spec S-4), kg m².
    pub i: f64,
    /// Right then left wheel joint.
    pub wheel_joints: [String; 2],
    /// See [`UrdfDiagnostics`].
    pub diagnostics: UrdfDiagnostics,
    /// Every warning, one line each (`FILE:LINE: message`), as `pfaff urdf` prints them.
    pub warnings: Vec<UrdfWarning>,
}

impl UrdfWmr {
    /// The full [`WmrParams`] (spec S-4, eq. 52 layout) with the motor constants `k₁`, `k₂` and
    /// the wheel-spin switch, validated by [`WmrParams::validate`].
    pub fn to_params(
        &self,
        k1: f64,
        k2: f64,
        wheel_spin: WheelSpin,
    ) -> Result<WmrParams, ModelError> {
        let params = WmrParams {
            r: self.r,
            b: self.b,
            d: self.d,
            m_w: self.m_w,
            m_c: self.m_c,
            i_w: self.i_w,
            i_m: self.i_m,
            i_c: self.i_c,
            k1,
            k2,
            wheel_spin,
        };
        params.validate()?;
        Ok(params)
    }

    /// Total mass `m = m_C + 2 m_w` (spec S-4), kg.
    pub fn total_mass(&self) -> f64 {
        self.m_c + 2.0 * self.m_w
    }

    /// Total yaw inertia about `P₀`, `I = I_C + m_C d² + 2 m_w b² + 2 I_m` (spec S-4), kg m².
    pub fn total_inertia(&self) -> f64 {
        self.i_c + self.m_c * self.d * self.d + 2.0 * self.m_w * self.b * self.b + 2.0 * self.i_m
    }

    /// The serializable summary (the `pfaff urdf FILE --json` shape).
    pub fn summary(&self) -> UrdfSummary {
        UrdfSummary {
            r: self.r,
            b: self.b,
            d: self.d,
            m_c: self.m_c,
            m_w: self.m_w,
            i_c: self.i_c,
            i_w: self.i_w,
            i_m: self.i_m,
            m: self.total_mass(),
            i: self.total_inertia(),
            wheel_joints: self.wheel_joints.clone(),
            diagnostics: self.diagnostics.clone(),
            warnings: self.warnings.clone(),
        }
    }
}
