//! The WMR's reduced dynamics linear in `θ` (spec S-4 "(50) parameter vector", S-5).
//!
//! ```text
//! v̇ = k₁ θ₁ (u_R + u_L) + θ₂ ω² − 2 k₂ θ₄ v
//! ω̇ = k₁ θ₃ (u_R − u_L) − 2 k₂ θ₅ ω − θ₆ v ω
//! ```

use nalgebra::{Matrix2, Matrix3x2, SVector, Vector2};
use pfaff_model::{ParameterizedModel, Scalar};

use crate::wmr::WmrParams;

/// `S(q)` of eq. (47), shared by both parametrizations.
#[inline(always)]
fn kinematics<T: Scalar>(q: &SVector<T, 3>) -> Matrix3x2<T> {
    let (s, c) = q[2].sin_cos();
    let (z, o) = (T::zero(), T::one());
    Matrix3x2::new(c, z, s, z, z, o)
}

/// `n(θ) = [θ₂ ω² − 2 k₂ θ₄ v, −2 k₂ θ₅ ω − θ₆ v ω] = −M₂⁻¹ C₂ v` (spec S-5), with `θ₆` passed
/// separately (estimated in P6, a known constant in P5).
#[inline(always)]
fn drift_acceleration<T: Scalar>(k2: f64, th: [T; 3], th6: T, v: &Vector2<T>) -> Vector2<T> {
    let [th2, th4, th5] = th;
    let (lin, om) = (v[0], v[1]);
    let two_k2 = T::from(2.0 * k2);
    Vector2::new(
        th2 * om * om - two_k2 * th4 * lin,
        -(two_k2 * th5 * om) - th6 * lin * om,
    )
}

/// `M₂⁻¹ B₂ = k₁ [[θ₁, θ₁], [θ₃, −θ₃]]` (spec S-5).
#[inline(always)]
fn input_acceleration<T: Scalar>(k1: f64, th1: T, th3: T) -> Matrix2<T> {
    let (a, b) = (th1 * T::from(k1), th3 * T::from(k1));
    Matrix2::new(a, a, b, -b)
}

/// The P6 parametrization (default, exact): `θ ∈ ℝ⁶`, see [`WmrParams::theta`].
/// `k₁`, `k₂` are known (not in `θ`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrTheta {
    /// `k₁`, N m / V.
    pub k1: f64,
    /// `k₂`, N m s / rad.
    pub k2: f64,
}

impl WmrTheta {
    /// The parametrized model of a robot with these motor constants.
    pub fn new(params: &WmrParams) -> Self {
        Self {
            k1: params.k1,
            k2: params.k2,
        }
    }
}

impl ParameterizedModel<3, 2, 6> for WmrTheta {
    /// `S(q) = [[cos φ, 0], [sin φ, 0], [0, 1]]`, straight-line code.
    const INLINE_KINEMATICS: bool = true;

    #[inline(always)]
    fn kinematics<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        kinematics(q)
    }

    /// `n(θ) = [θ₂ ω² − 2 k₂ θ₄ v, −2 k₂ θ₅ ω − θ₆ v ω] = −M₂⁻¹ C₂ v` (spec S-5).
    #[inline(always)]
    fn drift_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, 6>,
        _q: &SVector<T, 3>,
        v: &Vector2<T>,
    ) -> Vector2<T> {
        drift_acceleration(self.k2, [theta[1], theta[3], theta[4]], theta[5], v)
    }

    #[inline(always)]
    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, 6>,
        _q: &SVector<T, 3>,
    ) -> Matrix2<T> {
        input_acceleration(self.k1, theta[0], theta[2])
    }
}

/// The paper-faithful P5 variant (spec S-4): estimate `θ₁…θ₅`; `θ₆ = m_C d / I` is a known
/// constant inside `L_f²ĥ` (its nominal value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrThetaP5 {
    /// `k₁`, N m / V.
    pub k1: f64,
    /// `k₂`, N m s / rad.
    pub k2: f64,
    /// The `θ₆` used, 1/m (nominal: `m_C d / I`).
    pub theta6: f64,
}

impl WmrThetaP5 {
    /// The P5 model with `θ₆` at its true value for `params`.
    pub fn new(params: &WmrParams) -> Self {
        Self {
            k1: params.k1,
            k2: params.k2,
            theta6: params.theta()[5],
        }
    }
}

impl ParameterizedModel<3, 2, 5> for WmrThetaP5 {
    /// `S(q) = [[cos φ, 0], [sin φ, 0], [0, 1]]`, straight-line code.
    const INLINE_KINEMATICS: bool = true;

    fn kinematics<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        kinematics(q)
    }

    fn drift_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, 5>,
        _q: &SVector<T, 3>,
        v: &Vector2<T>,
    ) -> Vector2<T> {
        drift_acceleration(
            self.k2,
            [theta[1], theta[3], theta[4]],
            T::from(self.theta6),
            v,
        )
    }

    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, 5>,
        _q: &SVector<T, 3>,
    ) -> Matrix2<T> {
        input_acceleration(self.k1, theta[0], theta[2])
    }
}
