//! The car as trait impls: the two no-lateral-slip constraints (eqs. 2–4), and `M`, `C`, `B`
//! (eq. 1) derived from its kinetic energy and the virtual work of its inputs.

use nalgebra::{Matrix2x4, Matrix4, Matrix4x2, SVector};
use pfaff_model::{ModelError, PfaffianSystem, Scalar, christoffel_coriolis};

use crate::car::CarParams;

/// A front-steered car (kinematic bicycle with dynamics), `q = [x, y, θ, φ]`, pseudo-velocities
/// `v = [v_r, φ̇]` (rear-axle speed, steering rate), inputs `u_a = [F, τ_s]` (drive force along
/// the heading at the rear axle, steering torque). Beyond the paper (whose robot is the WMR);
/// it uses the paper's eqs. (1)–(4) unchanged, with `N = 4`, `M = 2`, `K = 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    params: CarParams,
}

impl Car {
    /// A car with validated parameters.
    pub fn new(params: CarParams) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The car of [`CarParams::TYPICAL`].
    pub fn typical() -> Self {
        Self {
            params: CarParams::TYPICAL,
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &CarParams {
        &self.params
    }
}

/// `tan φ` as `sin φ · (cos φ)⁻¹`: `recip` keeps the `f64` and dual real parts bit-identical
/// (num-dual divides as `a · b⁻¹`, `f64` as `a / b`).
#[inline(always)]
fn tan<T: Scalar>(phi: T) -> T {
    let (s, c) = phi.sin_cos();
    s * c.recip()
}

impl PfaffianSystem<4, 2, 2> for Car {
    /// `M(q)` (eq. 1) from the kinetic energy
    /// `T = ½ m |Ṗ_c|² + ½ I_z θ̇² + ½ I_s (θ̇ + φ̇)²`, `P_c = (x, y) + a [cos θ, sin θ]`:
    ///
    /// ```text
    /// M = [[ m,         0,          −m a sin θ,           0  ],
    ///      [ 0,         m,           m a cos θ,           0  ],
    ///      [ −m a sin θ, m a cos θ,  I_z + m a² + I_s,    I_s],
    ///      [ 0,         0,           I_s,                 I_s]]
    /// ```
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, 4>) -> Matrix4<T> {
        let p = &self.params;
        let (s, c) = q[2].sin_cos();
        let m = T::from(p.mass);
        let ma = T::from(p.mass * p.com_offset);
        let i_s = T::from(p.steer_inertia);
        let i_th = T::from(p.rear_axle_inertia() + p.steer_inertia);
        let z = T::zero();
        #[rustfmt::skip]
        let mm = Matrix4::new(
            m,       z,      -ma * s, z,
            z,       m,       ma * c, z,
            -ma * s, ma * c,  i_th,   i_s,
            z,       z,       i_s,    i_s,
        );
        mm
    }

    /// `C(q, q̇)` (eq. 1) in Christoffel form, by [`christoffel_coriolis`] of `M(q)`; in closed
    /// form its only non-zero entries are `C₁₃ = −m a θ̇ cos θ`, `C₂₃ = −m a θ̇ sin θ`.
    fn coriolis_matrix<T: Scalar>(&self, q: &SVector<T, 4>, q_dot: &SVector<T, 4>) -> Matrix4<T> {
        christoffel_coriolis(|q| self.inertia_matrix(q), q, q_dot)
    }

    /// `B(q)` (eq. 1) from the virtual work `δW = F (cos θ δx + sin θ δy) + τ_s δφ`: the drive
    /// force acts along the heading at the rear axle; the steering torque acts between chassis
    /// and steering assembly (`+τ_s` on `θ + φ`, `−τ_s` on `θ`), so it does work on `φ` only.
    /// `B = [[cos θ, 0], [sin θ, 0], [0, 0], [0, 1]]`.
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 4>) -> Matrix4x2<T> {
        let (s, c) = q[2].sin_cos();
        let (z, o) = (T::zero(), T::one());
        Matrix4x2::new(c, z, s, z, z, z, z, o)
    }

    /// `A(q)` (eq. 2): no lateral slip of the rear wheel, `−sin θ ẋ + cos θ ẏ = 0`, and of the
    /// front wheel (heading `θ + φ`, at `(x, y) + ℓ [cos θ, sin θ]`),
    /// `−sin(θ+φ) ẋ + cos(θ+φ) ẏ + ℓ cos φ θ̇ = 0`.
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 4>) -> Matrix2x4<T> {
        let (s, c) = q[2].sin_cos();
        let (sf, cf) = (q[2] + q[3]).sin_cos();
        let l_cos_phi = q[3].cos() * T::from(self.params.wheelbase);
        let z = T::zero();
        Matrix2x4::new(-s, c, z, z, -sf, cf, l_cos_phi, z)
    }

    /// `S(q) = [[cos θ, 0], [sin θ, 0], [tan φ / ℓ, 0], [0, 1]]` (eqs. 3–4): `v = [v_r, φ̇]`.
    /// Defined for `|φ| < π/2` (at `φ = ±π/2` the rear wheel cannot roll).
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 4>) -> Matrix4x2<T> {
        let (s, c) = q[2].sin_cos();
        let yaw_rate = tan(q[3]) * T::from(1.0 / self.params.wheelbase);
        let (z, o) = (T::zero(), T::one());
        Matrix4x2::new(c, z, s, z, yaw_rate, z, z, o)
    }
}
