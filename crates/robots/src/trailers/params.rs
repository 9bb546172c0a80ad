//! Physical parameters of the tractor and its on-axle-hitched trailers.

use pfaff_model::ModelError;
use serde::{Deserialize, Serialize};

/// The tractor: a differential-drive body whose rear-axle midpoint is `P₀ = (x, y)`, heading
/// `θ₀`, centre of mass at `P₀ + a₀ [cos θ₀, sin θ₀]` (beyond the paper; the WMR's geometry).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TractorParams {
    /// Tractor mass `m₀`, in kg (typical: 30).
    pub mass: f64,
    /// Tractor yaw inertia `J₀` about the vertical through its centre of mass, in kg m²
    /// (typical: 1.5).
    pub yaw_inertia: f64,
    /// Centre-of-mass offset `a₀` ahead of the rear axle, in m (typical: 0.2; any finite value).
    pub com_offset: f64,
}

impl TractorParams {
    /// `m₀ = 30` kg, `J₀ = 1.5` kg m², `a₀ = 0.2` m.
    pub const TYPICAL: Self = Self {
        mass: 30.0,
        yaw_inertia: 1.5,
        com_offset: 0.2,
    };
}

/// Trailer `i`: hitched on-axle at the previous body's axle midpoint `P_{i−1}`, its own axle
/// midpoint `P_i = P_{i−1} − d_i [cos θ_i, sin θ_i]`, its centre of mass on `P_i`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrailerParams {
    /// Hitch length `d_i`, from the hitch `P_{i−1}` to the trailer's axle midpoint `P_i`, in m
    /// (typical: 0.8).
    pub hitch_length: f64,
    /// Trailer mass `m_i`, in kg (typical: 10).
    pub mass: f64,
    /// Trailer yaw inertia `J_i` about the vertical through `P_i`, in kg m² (typical: 0.5).
    pub yaw_inertia: f64,
}

impl TrailerParams {
    /// `d = 0.8` m, `m = 10` kg, `J = 0.5` kg m².
    pub const TYPICAL: Self = Self {
        hitch_length: 0.8,
        mass: 10.0,
        yaw_inertia: 0.5,
    };
}

/// A tractor and `NT` trailers. (No serde: serde has no impls for arrays of generic length.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NTrailerParams<const NT: usize> {
    /// The tractor.
    pub tractor: TractorParams,
    /// The trailers, first (hitched to the tractor) to last.
    pub trailers: [TrailerParams; NT],
}

/// Parameter names for [`ModelError::InvalidParameter`] (a `&'static str`), trailers 1–10.
const NAMES: [[&str; 3]; 10] = [
    ["d_1", "m_1", "J_1"],
    ["d_2", "m_2", "J_2"],
    ["d_3", "m_3", "J_3"],
    ["d_4", "m_4", "J_4"],
    ["d_5", "m_5", "J_5"],
    ["d_6", "m_6", "J_6"],
    ["d_7", "m_7", "J_7"],
    ["d_8", "m_8", "J_8"],
    ["d_9", "m_9", "J_9"],
    ["d_10", "m_10", "J_10"],
];

impl<const NT: usize> NTrailerParams<NT> {
    /// The typical tractor with `NT` typical trailers.
    pub const TYPICAL: Self = Self {
        tractor: TractorParams::TYPICAL,
        trailers: [TrailerParams::TYPICAL; NT],
    };

    /// A tractor with `NT` identical trailers.
    pub fn uniform(tractor: TractorParams, trailer: TrailerParams) -> Self {
        Self {
            tractor,
            trailers: [trailer; NT],
        }
    }

    /// Checks every field: `m₀`, `J₀`, every `d_i` and `m_i` finite and `> 0`, every `J_i`
    /// finite and `≥ 0`, `a₀` finite. (`M(q)` is then positive definite: zero kinetic energy
    /// forces `θ̇₀ = 0`, `Ṗ₀ = 0`, then `Ṗ_i = 0` and `θ̇_i = 0` trailer by trailer.) Trailers
    /// past the 10th are named `d_i`, `m_i`, `J_i` in the error.
    pub fn validate(&self) -> Result<(), ModelError> {
        let t = &self.tractor;
        for (name, value) in [("m_0", t.mass), ("J_0", t.yaw_inertia)] {
            positive(name, value)?;
        }
        if !t.com_offset.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "a_0",
                value: t.com_offset,
                requirement: "finite",
            });
        }
        for (i, tr) in self.trailers.iter().enumerate() {
            let [d, m, j] = NAMES.get(i).copied().unwrap_or(["d_i", "m_i", "J_i"]);
            positive(d, tr.hitch_length)?;
            positive(m, tr.mass)?;
            if !(tr.yaw_inertia.is_finite() && tr.yaw_inertia >= 0.0) {
                return Err(ModelError::InvalidParameter {
                    name: j,
                    value: tr.yaw_inertia,
                    requirement: "finite and >= 0",
                });
            }
        }
        Ok(())
    }

    /// Total mass `m₀ + Σ m_i`, kg.
    pub fn total_mass(&self) -> f64 {
        self.tractor.mass + self.trailers.iter().map(|t| t.mass).sum::<f64>()
    }

    /// `μ_j = Σ_{i ≥ j} m_i`, the mass towed behind (and including) trailer `j`, for `j = 1…NT`.
    pub fn towed_masses(&self) -> [f64; NT] {
        let mut mu = [0.0; NT];
        let mut acc = 0.0;
        for j in (0..NT).rev() {
            acc += self.trailers[j].mass;
            mu[j] = acc;
        }
        mu
    }
}

impl<const NT: usize> Default for NTrailerParams<NT> {
    fn default() -> Self {
        Self::TYPICAL
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            requirement: "finite and > 0",
        })
    }
}
