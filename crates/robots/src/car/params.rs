//! Physical parameters of the front-steered car (kinematic bicycle with dynamics).

use pfaff_model::ModelError;
use serde::{Deserialize, Serialize};

/// The car's physical parameters (beyond the paper, whose robot is the WMR).
///
/// Geometry: `P = (x, y)` is the rear-axle midpoint, the front axle is at
/// `P + ℓ [cos θ, sin θ]`, the chassis centre of mass at `P + a [cos θ, sin θ]`. The steering
/// assembly (front wheel, knuckle) yaws with `θ + φ` about the vertical steering axis through
/// the front-axle point, where its centre of mass lies; its mass is counted in `mass`.
/// Wheel spin inertia is neglected (as the paper's `kappa = 0` for the WMR).
///
/// Typical values: [`CarParams::TYPICAL`], a 1:5-scale car-like robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarParams {
    /// Wheelbase `ℓ`, rear to front axle, in m (typical: 0.5).
    pub wheelbase: f64,
    /// Total mass `m` (chassis and steering assembly), in kg (typical: 20).
    pub mass: f64,
    /// Centre-of-mass offset `a` ahead of the rear axle, in m (typical: 0.25; any finite value).
    pub com_offset: f64,
    /// Chassis yaw inertia `I_z` about the vertical through its centre of mass, in kg m²
    /// (typical: 0.6).
    pub yaw_inertia: f64,
    /// Steering-assembly yaw inertia `I_s` about the steering axis, in kg m² (typical: 0.02).
    pub steer_inertia: f64,
}

impl CarParams {
    /// A 1:5-scale car-like robot: `ℓ = 0.5` m, `m = 20` kg, `a = 0.25` m, `I_z = 0.6` kg m²,
    /// `I_s = 0.02` kg m².
    pub const TYPICAL: Self = Self {
        wheelbase: 0.5,
        mass: 20.0,
        com_offset: 0.25,
        yaw_inertia: 0.6,
        steer_inertia: 0.02,
    };

    /// Checks every field: `ℓ`, `m`, `I_z`, `I_s` finite and `> 0` (each is needed for `M(q)`
    /// to be positive definite, or for `S(q)` to exist), `a` finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = [
            ("wheelbase", self.wheelbase),
            ("mass", self.mass),
            ("yaw_inertia", self.yaw_inertia),
            ("steer_inertia", self.steer_inertia),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value,
                    requirement: "finite and > 0",
                });
            }
        }
        if !self.com_offset.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "com_offset",
                value: self.com_offset,
                requirement: "finite",
            });
        }
        Ok(())
    }

    /// Chassis yaw inertia about the rear axle, `I_z + m a²` (parallel axes), kg m².
    pub fn rear_axle_inertia(&self) -> f64 {
        self.yaw_inertia + self.mass * self.com_offset * self.com_offset
    }
}

impl Default for CarParams {
    fn default() -> Self {
        Self::TYPICAL
    }
}
