//! The regressor of eq. (19): `(L_f²h − L_f²ĥ) + (D − D̂) u_a = W(x, u_a) θ̃`.

use nalgebra::{SMatrix, SVector};

/// A regressor `W(x, u_a)` (`NY × P`) satisfying eq. (19) for a model linear in `θ`:
/// `(L_f²h − L_f²ĥ) + (D − D̂) u_a = W(x, u_a) (θ − θ̂)`.
///
/// Write one by hand (the paper's `W = J S Y`, spec S-5), or use `pfaff_control::AdRegressor`,
/// which computes `W = J S ∂v̇/∂θ` by AD from a [`crate::ParameterizedModel`]; check a hand
/// written one with `pfaff_control::check_regressor`.
pub trait Regressor<const NX: usize, const NU: usize, const NY: usize, const P: usize> {
    /// `W(x, u_a)`.
    fn regressor(&self, x: &SVector<f64, NX>, ua: &SVector<f64, NU>) -> SMatrix<f64, NY, P>;

    /// `W(x, u_a)` when the caller already has the output-velocity Jacobian `J S = ∂ẏ/∂v`
    /// (the controller does); a regressor of the form `W = J S Y` reuses it. The default
    /// ignores it.
    fn regressor_with_output_jacobian(
        &self,
        x: &SVector<f64, NX>,
        ua: &SVector<f64, NU>,
        js: &SMatrix<f64, NY, NU>,
    ) -> SMatrix<f64, NY, P> {
        let _ = js;
        self.regressor(x, ua)
    }
}
