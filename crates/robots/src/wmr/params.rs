//! Physical parameters of the paper's differential-drive WMR (spec S-4, eq. 52).

use nalgebra::{Matrix2, SVector, Vector6};
use pfaff_model::{DcMotor, ModelError};
use serde::{Deserialize, Serialize};

/// Whether the wheels' spin kinetic energy `½ I_w (θ̇_R² + θ̇_L²)` is kept (spec S-4, the
/// `kappa` switch). The paper's (48) reads `M₂ = diag(m, I)`, i.e. neglected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WheelSpin {
    /// `kappa = 0` (default, the paper): `M₂ = diag(m, I)`.
    #[default]
    Neglected,
    /// `kappa = 1`: `M₂ = diag(m̄, Ī)`, `m̄ = m + 2 I_w/r²`, `Ī = I + 2 b² I_w/r²`.
    Included,
}

impl WheelSpin {
    /// The paper's `kappa`: 0 or 1.
    pub fn kappa(self) -> f64 {
        match self {
            Self::Neglected => 0.0,
            Self::Included => 1.0,
        }
    }
}

/// The WMR's physical parameters (spec S-4; the paper's values in eq. 52).
///
/// Geometry: `P₀` is the axle midpoint, the centre of mass `P_C = P₀ + d [cos φ, sin φ]`, the
/// wheels at `P₀ ± b [sin φ, −cos φ]` (+ = right), radius `r`. Deserialized fields that are
/// absent take the paper's values; unknown fields are rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WmrParams {
    /// Wheel radius `r`, in m (paper: 0.15).
    pub r: f64,
    /// Half the track (wheel separation `2b`), `b`, in m (paper: 0.75).
    pub b: f64,
    /// Centre-of-mass offset `d` ahead of the axle, in m (paper: 0.3).
    pub d: f64,
    /// Mass of each wheel with its motor `m_w`, in kg (paper: 1).
    pub m_w: f64,
    /// Platform mass `m_C`, in kg (paper: 36).
    pub m_c: f64,
    /// Wheel spin inertia `I_w` about the wheel axis, in kg m² (paper: 0.005).
    pub i_w: f64,
    /// Wheel inertia `I_m` about a wheel diameter, in kg m² (paper: 0.0025).
    pub i_m: f64,
    /// Platform yaw inertia `I_C` about the vertical through `P_C`, in kg m² (paper: 15.625).
    pub i_c: f64,
    /// Motor torque constant `k₁`, in N m / V (paper: 7.2).
    pub k1: f64,
    /// Motor back-EMF damping `k₂`, in N m s / rad (paper: 2.6).
    pub k2: f64,
    /// The `kappa` wheel-spin switch (paper: neglected).
    pub wheel_spin: WheelSpin,
}

impl WmrParams {
    /// The paper's values, eq. (52), with `kappa = 0`.
    pub const PAPER: Self = Self {
        r: 0.15,
        b: 0.75,
        d: 0.3,
        m_w: 1.0,
        m_c: 36.0,
        i_w: 0.005,
        i_m: 0.0025,
        i_c: 15.625,
        k1: 7.2,
        k2: 2.6,
        wheel_spin: WheelSpin::Neglected,
    };

    /// The paper's values, eq. (52).
    pub fn paper() -> Self {
        Self::PAPER
    }

    /// Checks every field: lengths and masses positive (`d` any finite value, inertias ≥ 0 and
    /// `I_C > 0`), motor constants as [`DcMotor::new`] requires.
    pub fn validate(&self) -> Result<(), ModelError> {
        let positive = [
            ("r", self.r),
            ("b", self.b),
            ("m_c", self.m_c),
            ("i_c", self.i_c),
            ("k1", self.k1),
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
        let non_negative = [
            ("m_w", self.m_w),
            ("i_w", self.i_w),
            ("i_m", self.i_m),
            ("k2", self.k2),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value,
                    requirement: "finite and >= 0",
                });
            }
        }
        if !self.d.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "d",
                value: self.d,
                requirement: "finite",
            });
        }
        Ok(())
    }

    /// Total mass `m = m_C + 2 m_w` (spec S-4), kg.
    pub fn total_mass(&self) -> f64 {
        self.m_c + 2.0 * self.m_w
    }

    /// Total yaw inertia about `P₀`, `I = I_C + m_C d² + 2 m_w b² + 2 I_m` (spec S-4), kg m².
    pub fn total_inertia(&self) -> f64 {
        self.i_c + self.m_c * self.d * self.d + 2.0 * self.m_w * self.b * self.b + 2.0 * self.i_m
    }

    /// `m̄ = m + 2 kappa I_w / r²` (eq. 48), kg: the `v`-channel inertia of `M₂`.
    pub fn reduced_mass(&self) -> f64 {
        self.total_mass() + 2.0 * self.wheel_spin.kappa() * self.i_w / (self.r * self.r)
    }

    /// `Ī = I + 2 kappa b² I_w / r²` (eq. 48), kg m²: the `ω`-channel inertia of `M₂`.
    pub fn reduced_inertia(&self) -> f64 {
        self.total_inertia()
            + 2.0 * self.wheel_spin.kappa() * self.b * self.b * self.i_w / (self.r * self.r)
    }

    /// `X = (1/r) [[1, b], [1, −b]]`: wheel speeds `[θ̇_R, θ̇_L] = X v` (eq. 6, spec S-4).
    pub fn shaft_map(&self) -> Matrix2<f64> {
        Matrix2::new(1.0, self.b, 1.0, -self.b) / self.r
    }

    /// The two DC motors of eq. (6): `τ = k₁ u_a − k₂ X v`.
    pub fn motor(&self) -> Result<DcMotor<2>, ModelError> {
        DcMotor::new(self.k1, self.k2, self.shaft_map())
    }

    /// The exact parameter vector P6 (eq. 50 plus `θ₆`, spec S-4):
    /// `θ = [1/(m̄ r), m_C d/m̄, b/(Ī r), 1/(m̄ r²), b²/(Ī r²), m_C d/Ī]`.
    pub fn theta(&self) -> Vector6<f64> {
        let (m, i, r, b) = (self.reduced_mass(), self.reduced_inertia(), self.r, self.b);
        let mcd = self.m_c * self.d;
        Vector6::new(
            1.0 / (m * r),
            mcd / m,
            b / (i * r),
            1.0 / (m * r * r),
            b * b / (i * r * r),
            mcd / i,
        )
    }

    /// The paper's printed 5-vector (eq. 50), the first five entries of [`Self::theta`].
    pub fn theta_p5(&self) -> SVector<f64, 5> {
        self.theta().fixed_rows::<5>(0).into_owned()
    }
}

impl Default for WmrParams {
    fn default() -> Self {
        Self::PAPER
    }
}
