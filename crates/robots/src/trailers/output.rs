//! The tractor's look-ahead output (eq. 9).

use nalgebra::{SVector, Vector2};
use pfaff_model::{OutputMap, Scalar};

/// A look-ahead point on the tractor, `y = h(q) = [x + L cos θ₀, y + L sin θ₀]` (eq. 9, the
/// WMR's eq. 49 form), for `NQ ≥ 3` coordinates `q = [x, y, θ₀, …]`.
///
/// Relative degree `[2, 2]`, `det D = L det K_u / (m_eff (J₀ + m₀ a₀²))` (derivation in [`crate::trailers`]):
/// `D` is singular exactly when `L = 0`. The trailer angles are internal dynamics.
///
/// `NQ` is part of the type so that `OnConfiguration(&output)` can infer its configuration
/// size; build it with [`NTrailer::look_ahead`](crate::trailers::NTrailer::look_ahead), which
/// takes `NQ` from the robot, or as `TractorLookAhead::<NQ> { l }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractorLookAhead<const NQ: usize> {
    /// Look-ahead distance `L` ahead of the tractor's rear axle, in m (typical: 0.3).
    pub l: f64,
}

impl<const NQ: usize> OutputMap<NQ, 2> for TractorLookAhead<NQ> {
    fn output<T: Scalar>(&self, q: &SVector<T, NQ>) -> Vector2<T> {
        const { assert!(NQ >= 3, "q = [x, y, θ₀, …]") };
        let (s, c) = q[2].sin_cos();
        let l = T::from(self.l);
        Vector2::new(q[0] + l * c, q[1] + l * s)
    }
}
