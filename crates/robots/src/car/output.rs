//! Outputs of the car (eq. 9): a point on the chassis, and a point carried by the steered
//! front wheel.

use nalgebra::{SVector, Vector2};
use pfaff_model::{ModelError, OutputMap, Scalar};

use crate::car::Car;

/// A look-ahead point on the chassis, `y = h(q) = [x + L cos θ, y + L sin θ]` (eq. 9, with the
/// WMR's eq. 49 form).
///
/// **Its decoupling matrix is singular everywhere.** Every chassis-fixed point moves with
/// `ẏ = v_r w(θ, φ)`, `w = [cos θ − L sin θ tan φ/ℓ, sin θ + L cos θ tan φ/ℓ]`: the chassis has
/// one velocity degree of freedom once `φ` is fixed, and the steering rate `φ̇` does not enter
/// `ẏ`. So `J S = [w, 0]` and `D = J S M₂⁻¹ B₂ = w (M₂⁻¹ B₂)₁,:` has rank one, for every `L`.
/// Use [`SteeredLookAhead`] for a decoupling controller (or extend the dynamics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RearLookAhead {
    /// Look-ahead distance `L` ahead of the rear axle, in m.
    pub l: f64,
}

impl OutputMap<4, 2> for RearLookAhead {
    fn output<T: Scalar>(&self, q: &SVector<T, 4>) -> Vector2<T> {
        let (s, c) = q[2].sin_cos();
        let l = T::from(self.l);
        Vector2::new(q[0] + l * c, q[1] + l * s)
    }
}

/// A look-ahead point carried by the steered front wheel, a distance `L` ahead of the front
/// axle along the wheel's heading `θ + φ` (eq. 9; beyond the paper):
/// `y = h(q) = [x + ℓ cos θ + L cos(θ+φ), y + ℓ sin θ + L sin(θ+φ)]`.
///
/// Relative degree `[2, 2]`, with `det D = L cos φ det K_u / (I_s (m cos²φ + (I_z + m a²) sin²φ / ℓ²))`
/// (derivation in [`crate::car`]): `D` is singular exactly when `L = 0`, and tends to singular
/// as `|φ| → π/2`, the edge of the chart of `S(q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeredLookAhead {
    wheelbase: f64,
    l: f64,
}

impl SteeredLookAhead {
    /// The look-ahead point of `car` at `l` m ahead of the front axle (`l` finite; `l = 0`, the
    /// front-axle point itself, is allowed but makes `D` singular).
    pub fn new(car: &Car, l: f64) -> Result<Self, ModelError> {
        if !l.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "L",
                value: l,
                requirement: "finite",
            });
        }
        Ok(Self {
            wheelbase: car.params().wheelbase,
            l,
        })
    }

    /// Look-ahead distance `L` ahead of the front axle, m.
    pub fn l(&self) -> f64 {
        self.l
    }

    /// The car's wheelbase `ℓ`, m.
    pub fn wheelbase(&self) -> f64 {
        self.wheelbase
    }
}

impl OutputMap<4, 2> for SteeredLookAhead {
    fn output<T: Scalar>(&self, q: &SVector<T, 4>) -> Vector2<T> {
        let (s, c) = q[2].sin_cos();
        let (sf, cf) = (q[2] + q[3]).sin_cos();
        let (wb, l) = (T::from(self.wheelbase), T::from(self.l));
        Vector2::new(q[0] + wb * c + l * cf, q[1] + wb * s + l * sf)
    }
}
