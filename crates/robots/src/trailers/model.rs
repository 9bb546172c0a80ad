//! The tractor with `NT` on-axle trailers as trait impls: `NT + 1` no-lateral-slip
//! constraints (eqs. 2–4), and `M`, `C`, `B` (eq. 1) from the kinetic energy and virtual work.

use nalgebra::{SMatrix, SVector};
use pfaff_model::{
    ModelError, PfaffianSystem, Scalar, christoffel_coriolis, christoffel_coriolis_forces,
};

use crate::trailers::{NTrailerParams, TractorLookAhead};

/// A tractor towing `NT` trailers hitched on-axle (beyond the paper, whose robot is the WMR;
/// its eqs. (1)–(4) apply unchanged with `N = NQ`, `M`, `K = 2`).
///
/// `q = [x, y, θ₀, θ₁, …, θ_NT]` (tractor rear-axle midpoint, tractor and trailer headings),
/// `v = [v₀, ω₀]` (tractor speed and turn rate), `u_a = [F, τ]` (drive force along the
/// tractor's heading at its rear axle, yaw torque on the tractor).
///
/// Stable Rust cannot write `NT + 3` in a type, so the sizes are separate const parameters,
/// checked at compile time: `NQ = NT + 3` coordinates, `M = NT + 1` constraints (a
/// mismatch fails to build at the first call of [`NTrailer::new`]). Use the aliases
/// [`NTrailer1`](crate::trailers::NTrailer1) … [`NTrailer10`](crate::trailers::NTrailer10);
/// the reduced state `x = [q; v]` has `NQ + 2` entries.
///
/// ```compile_fail,E0080
/// // two trailers need q ∈ ℝ⁵: does not build
/// let robot = pfaff_robots::trailers::NTrailer::<2, 4, 3>::typical();
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NTrailer<const NT: usize, const NQ: usize, const M: usize> {
    params: NTrailerParams<NT>,
}

impl<const NT: usize, const NQ: usize, const M: usize> NTrailer<NT, NQ, M> {
    /// The compile-time size check `NQ = NT + 3`, `M = NT + 1`, evaluated by every constructor.
    const SIZES: () = assert!(
        NQ == NT + 3 && M == NT + 1,
        "NTrailer<NT, NQ, M> needs NQ = NT + 3, M = NT + 1"
    );

    /// A tractor-trailer system with validated parameters.
    pub fn new(params: NTrailerParams<NT>) -> Result<Self, ModelError> {
        let () = Self::SIZES;
        params.validate()?;
        Ok(Self { params })
    }

    /// The typical tractor with `NT` typical trailers ([`NTrailerParams::TYPICAL`]).
    pub fn typical() -> Self {
        let () = Self::SIZES;
        Self {
            params: NTrailerParams::TYPICAL,
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &NTrailerParams<NT> {
        &self.params
    }

    /// The tractor's look-ahead point `L` m ahead of its rear axle (eq. 9), sized for this
    /// robot's `q`.
    pub fn look_ahead(&self, l: f64) -> TractorLookAhead<NQ> {
        TractorLookAhead { l }
    }
}

impl<const NT: usize, const NQ: usize, const M: usize> PfaffianSystem<NQ, M, 2>
    for NTrailer<NT, NQ, M>
{
    /// `C` is the Christoffel matrix of `M`: the reduction needs only directional derivatives
    /// of `M` (`O(N²)` per pass, not the `O(N³)` of forming `C`).
    const CORIOLIS_IS_CHRISTOFFEL: bool = true;

    /// `M(q)` (eq. 1) from the kinetic energy
    /// `T = ½ m₀ |Ṗ_c0|² + ½ J₀ θ̇₀² + Σ_i (½ m_i |Ṗ_i|² + ½ J_i θ̇_i²)`, with
    /// `Ṗ_c0 = [ẋ, ẏ] + a₀ θ̇₀ n₀`, `Ṗ_i = [ẋ, ẏ] − Σ_{j≤i} d_j θ̇_j n_j`,
    /// `n_j = [−sin θ_j, cos θ_j]`. Writing `μ_j = Σ_{i≥j} m_i`:
    ///
    /// ```text
    /// M_xx = M_yy = m₀ + Σ m_i,   M_xθ₀ = −m₀ a₀ sin θ₀,   M_yθ₀ = m₀ a₀ cos θ₀,   M_θ₀θ₀ = J₀ + m₀ a₀²
    /// M_xθj = μ_j d_j sin θ_j,    M_yθj = −μ_j d_j cos θ_j
    /// M_θjθk = μ_max(j,k) d_j d_k cos(θ_j − θ_k) + δ_jk J_j,   M_θ₀θj = 0,   M_xy = 0
    /// ```
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NQ> {
        let p = &self.params;
        let t = &p.tractor;
        let mu = p.towed_masses();
        let sc: [(T, T); NT] = core::array::from_fn(|j| q[3 + j].sin_cos());
        let (s0, c0) = q[2].sin_cos();
        let mut m = SMatrix::<T, NQ, NQ>::zeros();
        let m_total = T::from(p.total_mass());
        let m0a0 = T::from(t.mass * t.com_offset);
        m[(0, 0)] = m_total;
        m[(1, 1)] = m_total;
        m[(0, 2)] = -m0a0 * s0;
        m[(1, 2)] = m0a0 * c0;
        m[(2, 2)] = T::from(t.yaw_inertia + t.mass * t.com_offset * t.com_offset);
        for j in 0..NT {
            let (sj, cj) = sc[j];
            let dj = p.trailers[j].hitch_length;
            m[(0, 3 + j)] = T::from(mu[j] * dj) * sj;
            m[(1, 3 + j)] = -T::from(mu[j] * dj) * cj;
            m[(3 + j, 3 + j)] = T::from(mu[j] * dj * dj + p.trailers[j].yaw_inertia);
            for k in j + 1..NT {
                let (sk, ck) = sc[k];
                // μ_max(j,k) = μ_k for k > j; cos(θ_j − θ_k) = cos θ_j cos θ_k + sin θ_j sin θ_k
                let w = T::from(mu[k] * dj * p.trailers[k].hitch_length);
                m[(3 + j, 3 + k)] = w * (cj * ck + sj * sk);
            }
        }
        for i in 0..NQ {
            for j in 0..i {
                m[(i, j)] = m[(j, i)];
            }
        }
        m
    }

    /// `C(q, q̇)` (eq. 1) in Christoffel form, by [`christoffel_coriolis`] of `M(q)`.
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, NQ>,
        q_dot: &SVector<T, NQ>,
    ) -> SMatrix<T, NQ, NQ> {
        christoffel_coriolis(|q| self.inertia_matrix(q), q, q_dot)
    }

    /// `C(q, q̇) q̇` of the same Christoffel `C`, by [`christoffel_coriolis_forces`]
    /// (`Ṁ q̇ − ∂T/∂q`, `N + 1` passes over `M`, no `N³` sum).
    fn coriolis_forces<T: Scalar>(
        &self,
        q: &SVector<T, NQ>,
        q_dot: &SVector<T, NQ>,
    ) -> SVector<T, NQ> {
        christoffel_coriolis_forces(|q| self.inertia_matrix(q), q, q_dot)
    }

    /// `B(q)` (eq. 1) from the virtual work `δW = F (cos θ₀ δx + sin θ₀ δy) + τ δθ₀`:
    /// `B = [[cos θ₀, 0], [sin θ₀, 0], [0, 1], [0, 0], …]`.
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, 2> {
        let (s0, c0) = q[2].sin_cos();
        let mut b = SMatrix::<T, NQ, 2>::zeros();
        b[(0, 0)] = c0;
        b[(1, 0)] = s0;
        b[(2, 1)] = T::one();
        b
    }

    /// `A(q)` (eq. 2), `M × NQ`. Row 0, the tractor's wheels do not slip sideways:
    /// `−sin θ₀ ẋ + cos θ₀ ẏ = 0`. Row `i`, nor do trailer `i`'s: `n_i · Ṗ_i = 0` with
    /// `Ṗ_i = [ẋ, ẏ] − Σ_{j≤i} d_j θ̇_j n_j`, i.e.
    /// `−sin θ_i ẋ + cos θ_i ẏ − Σ_{j<i} d_j cos(θ_i − θ_j) θ̇_j − d_i θ̇_i = 0`
    /// (full row rank: the `θ₁…θ_NT` block is lower triangular with `−d_i` on its diagonal).
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, M, NQ> {
        let p = &self.params;
        let sc: [(T, T); NT] = core::array::from_fn(|j| q[3 + j].sin_cos());
        let (s0, c0) = q[2].sin_cos();
        let mut a = SMatrix::<T, M, NQ>::zeros();
        a[(0, 0)] = -s0;
        a[(0, 1)] = c0;
        for i in 0..NT {
            let (si, ci) = sc[i];
            a[(1 + i, 0)] = -si;
            a[(1 + i, 1)] = ci;
            for (j, &(sj, cj)) in sc.iter().enumerate().take(i) {
                a[(1 + i, 3 + j)] = -T::from(p.trailers[j].hitch_length) * (ci * cj + si * sj);
            }
            a[(1 + i, 3 + i)] = -T::from(p.trailers[i].hitch_length);
        }
        a
    }

    /// `S(q)` (eqs. 3–4) by the on-axle recursion: with `v = [v₀, ω₀]`, `ẋ = v₀ cos θ₀`,
    /// `ẏ = v₀ sin θ₀`, `θ̇₀ = ω₀`, and for trailer `i = 1…NT`
    /// `θ̇_i = v_{i−1} sin(θ_{i−1} − θ_i) / d_i`, `v_i = v_{i−1} cos(θ_{i−1} − θ_i)`.
    /// Column 0 is that with `v₀ = 1`, `ω₀ = 0`; column 1 is `e_θ₀` (on-axle hitching: the
    /// trailers do not respond to the tractor's turn rate directly).
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, 2> {
        let p = &self.params;
        let (s0, c0) = q[2].sin_cos();
        let mut s = SMatrix::<T, NQ, 2>::zeros();
        s[(0, 0)] = c0;
        s[(1, 0)] = s0;
        s[(2, 1)] = T::one();
        let mut speed = T::one(); // v_{i−1} / v₀
        for i in 0..NT {
            let (sd, cd) = (q[2 + i] - q[3 + i]).sin_cos();
            s[(3 + i, 0)] = speed * sd * T::from(1.0 / p.trailers[i].hitch_length);
            speed *= cd;
        }
        s
    }
}
