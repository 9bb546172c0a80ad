//! The WMR as trait impls: eq. (47) constraint, the 3-coordinate `M`, `C`, `B` of spec S-4,
//! and the look-ahead output of eq. (49).

use nalgebra::{Matrix1x3, Matrix3, Matrix3x2, SVector, Vector2};
use pfaff_model::{ModelError, OutputMap, PfaffianSystem, Scalar, christoffel_coriolis};

use crate::wmr::WmrParams;

/// The paper's differential-drive WMR, `q = [x₀, y₀, φ]`, `v = [v, ω]`, `u_a = [u_R, u_L]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wmr {
    params: WmrParams,
}

impl Wmr {
    /// A WMR with validated parameters.
    pub fn new(params: WmrParams) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The paper's robot (eq. 52).
    pub fn paper() -> Self {
        Self {
            params: WmrParams::PAPER,
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &WmrParams {
        &self.params
    }
}

impl PfaffianSystem<3, 1, 2> for Wmr {
    /// `M(q)` of spec S-4: `[[m, 0, −m_C d s], [0, m, m_C d c], [−m_C d s, m_C d c, I]]`, plus,
    /// with `kappa = 1`, the wheel-spin term `(2 I_w/r²) [[c², cs, 0], [cs, s², 0], [0, 0, b²]]`.
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3<T> {
        let p = &self.params;
        let (s, c) = q[2].sin_cos();
        let m = T::from(p.total_mass());
        let i = T::from(p.total_inertia());
        let mcd = T::from(p.m_c * p.d);
        let z = T::zero();
        let base = Matrix3::new(m, z, -mcd * s, z, m, mcd * c, -mcd * s, mcd * c, i);
        let kappa = p.wheel_spin.kappa();
        if kappa == 0.0 {
            return base;
        }
        let w = T::from(2.0 * kappa * p.i_w / (p.r * p.r));
        let b2 = T::from(p.b * p.b);
        base + Matrix3::new(c * c, c * s, z, c * s, s * s, z, z, z, b2) * w
    }

    /// `C(q, q̇)` in Christoffel form: `[[0, 0, −m_C d φ̇ c], [0, 0, −m_C d φ̇ s], [0, 0, 0]]`
    /// (spec S-4) for `kappa = 0`; from [`christoffel_coriolis`] of `M(q)` for `kappa = 1`.
    fn coriolis_matrix<T: Scalar>(&self, q: &SVector<T, 3>, q_dot: &SVector<T, 3>) -> Matrix3<T> {
        let p = &self.params;
        if p.wheel_spin.kappa() != 0.0 {
            return christoffel_coriolis(|q| self.inertia_matrix(q), q, q_dot);
        }
        let (s, c) = q[2].sin_cos();
        let k = T::from(p.m_c * p.d) * q_dot[2];
        let z = T::zero();
        Matrix3::new(z, z, -k * c, z, z, -k * s, z, z, z)
    }

    /// `B(q) = (1/r) [[c, c], [s, s], [b, −b]]` (spec S-4), torques `[τ_R, τ_L]`.
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        let p = &self.params;
        let (s, c) = q[2].sin_cos();
        let inv_r = T::from(1.0 / p.r);
        let b = T::from(p.b / p.r);
        Matrix3x2::new(c * inv_r, c * inv_r, s * inv_r, s * inv_r, b, -b)
    }

    /// `A(q) = [−sin φ, cos φ, 0]` (eq. 47): no lateral slip.
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix1x3<T> {
        let (s, c) = q[2].sin_cos();
        Matrix1x3::new(-s, c, T::zero())
    }

    /// `S(q) = [[cos φ, 0], [sin φ, 0], [0, 1]]` (eq. 47).
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        let (s, c) = q[2].sin_cos();
        let (z, o) = (T::zero(), T::one());
        Matrix3x2::new(c, z, s, z, z, o)
    }
}

/// The look-ahead output of eq. (49): `y = h(q) = [x₀ + L cos φ, y₀ + L sin φ]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LookAhead {
    /// Look-ahead distance `L`, in m (paper: 0.1). `L = 0` makes `D` singular (spec S-5).
    pub l: f64,
}

impl LookAhead {
    /// The paper's `L = 0.1` m.
    pub const PAPER: Self = Self { l: 0.1 };
}

impl OutputMap<3, 2> for LookAhead {
    // Inlined so that the controller's several evaluations at one `φ` (real and dual) share
    // one `sin_cos`: out of line, the paper run made 3 more libm calls per step.
    #[inline(always)]
    fn output<T: Scalar>(&self, q: &SVector<T, 3>) -> Vector2<T> {
        let (s, c) = q[2].sin_cos();
        let l = T::from(self.l);
        Vector2::new(q[0] + l * c, q[1] + l * s)
    }
}
