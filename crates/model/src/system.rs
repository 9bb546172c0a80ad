//! The mechanical system of eqs. (1)–(4): `M(q) q̈ + C(q, q̇) q̇ + G(q, q̇) + d(t) = B(q) τ − Aᵀ(q) λ`,
//! `A(q) q̇ = 0`, `A S = 0`, `q̇ = S(q) v`.
//!
//! The paper's eq. (1) is this form with `G = 0`; the known generalized forces `G` (gravity,
//! springs, known viscous friction) default to zero, so a robot that does not override
//! [`PfaffianSystem::generalized_forces`] is exactly the paper's system.

use nalgebra::{SMatrix, SVector};

use crate::Scalar;

/// A mechanical system with Pfaffian velocity constraints, eqs. (1)–(4).
///
/// `N` generalized coordinates `q`, `M` independent constraints `A(q) q̇ = 0`, and
/// `K = N − M` pseudo-velocities `v` (eq. 4), which is also the number of inputs.
/// Every method is generic over the scalar so the same code runs with `f64` and with dual
/// numbers; write it once, with concrete sizes, e.g. `impl PfaffianSystem<3, 1, 2> for Wmr`.
///
/// Derivatives of these matrices (`Ṡ`, the Lie derivatives, the decoupling matrix) are
/// computed by `pfaff-control` with forward-mode AD; robot authors never write them.
pub trait PfaffianSystem<const N: usize, const M: usize, const K: usize> {
    /// `true` if [`Self::coriolis_matrix`] is the Christoffel matrix of
    /// [`Self::inertia_matrix`] (as [`crate::christoffel_coriolis`] builds it), so that
    /// `C(q, q̇) q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q` (eq. 1 from the kinetic energy `½ q̇ᵀ M q̇`).
    ///
    /// The reduction then takes `Sᵀ C q̇` (eqs. 5, 7) from `K + 1` directional derivatives of
    /// `M(q)` (along `q̇` and along each column of `S`) instead of forming `C`, whose
    /// Christoffel form costs `N` passes over `M` and `N³` products: the reduced dynamics of a
    /// robot with a dense `M` then cost `O(K N²)`, not `O(N³)`. The motion is the same (the
    /// vector `C q̇` is the same). Default `false`: the reduction uses
    /// [`Self::bias_forces`], whatever the robot computes there.
    const CORIOLIS_IS_CHRISTOFFEL: bool = false;

    /// Inertia matrix `M(q)` (eq. 1), symmetric positive definite, `N × N`.
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N>;

    /// Coriolis/centripetal matrix `C(q, q̇)` (eq. 1), `N × N`. Any factorization with the same
    /// vector `C q̇` gives the same motion; the Christoffel form makes `Ṁ − 2C` skew-symmetric
    /// (see [`crate::christoffel_coriolis`]).
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        q_dot: &SVector<T, N>,
    ) -> SMatrix<T, N, N>;

    /// The Coriolis/centripetal forces `C(q, q̇) q̇` (eq. 1), `N`-vector.
    ///
    /// The default is [`Self::coriolis_matrix`] times `q̇`. A robot that can compute the
    /// product directly (recursive Newton–Euler, one pass instead of the `N` passes of the
    /// Christoffel form) overrides it; the drift of eq. (8) needs only this product
    /// (`C₂ v = Sᵀ (M Ṡ v + C q̇)`, `q̇ = S v`), the matrix is needed only where `C₂` itself
    /// is asked for.
    #[inline(always)]
    fn coriolis_forces<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        q_dot: &SVector<T, N>,
    ) -> SVector<T, N> {
        self.coriolis_matrix(q, q_dot) * q_dot
    }

    /// The velocity-dependent and known forces together, `C(q, q̇) q̇ + G(q, q̇)` (eq. 1
    /// extended), `N`-vector: the default is [`Self::coriolis_forces`] plus
    /// [`Self::generalized_forces`]; a robot whose inverse dynamics gives both in one pass
    /// (RNEA with `q̈ = 0` and gravity) overrides it.
    #[inline(always)]
    fn bias_forces<T: Scalar>(&self, q: &SVector<T, N>, q_dot: &SVector<T, N>) -> SVector<T, N> {
        self.coriolis_forces(q, q_dot) + self.generalized_forces(q, q_dot)
    }

    /// Input matrix `B(q)` (eq. 1), `N × K`, mapping actuator torques `τ` to generalized forces.
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K>;

    /// Constraint matrix `A(q)` (eq. 2), `M × N`, full row rank.
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, M, N>;

    /// Null-space basis `S(q)` (eqs. 3–4), `N × K`, full column rank with `A(q) S(q) = 0`.
    ///
    /// The default is `S` by elimination from [`Self::constraint_matrix`]
    /// ([`crate::null_space_by_elimination`], generic over the scalar, so AD works through it)
    /// with the velocities of [`Self::independent_velocities`] as the pseudo-velocities: a robot
    /// author who has only `A(q)` need not write `S`. Where those velocities are not
    /// independent (singular `A_d`) the default is NaN, which every engine refuses as a
    /// non-finite result; [`crate::null_space_basis_by_elimination`] gives the typed error
    /// naming `q`.
    #[inline]
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        crate::null_space_by_elimination(&self.constraint_matrix(q), &self.independent_velocities())
            .unwrap_or_else(|_| SMatrix::repeat(T::from(f64::NAN)))
    }

    /// The coordinates whose velocities are the pseudo-velocities `v` of the default
    /// [`Self::null_space_basis`] (in `v` order). Default: the last `K` coordinates.
    #[inline]
    fn independent_velocities(&self) -> [usize; K] {
        core::array::from_fn(|k| N - K.min(N) + k)
    }

    /// `M₂ = Sᵀ M S`, `Sᵀ (M Ṡ v + C(q, q̇) q̇ + G)` and `B̄₁ = Sᵀ B` (eqs. 5, 7, with
    /// `q̇ = S v`, eq. 4) at `(q, v)` from what the robot knows of its own `S` (eqs. 3–4): its
    /// unit columns ([`crate::reduction::NullSpacePattern`]), a closed-form `Ṡ v`, one
    /// inverse-dynamics pass for `M Ṡ v + C q̇ + G`. The same values as the dense reduction
    /// up to rounding.
    ///
    /// Default `None`: the reduction forms them densely from [`Self::inertia_matrix`],
    /// [`Self::bias_forces`], [`Self::input_matrix`] and `S`, `Ṡ` by AD. Read by
    /// `pfaff_control::UnknownInputGains`.
    #[inline(always)]
    fn structured_reduction<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> Option<crate::reduction::StructuredReduction<T, K>> {
        let _ = (q, v);
        None
    }

    /// [`Self::structured_reduction`] for `M₂` and `B̄₁` only (eqs. 5, 7: the input
    /// acceleration `M₂⁻¹ B₂` of eq. 8 needs no velocity), with `forces` zero. Default `None`.
    #[inline(always)]
    fn structured_inertia_input<T: Scalar>(
        &self,
        q: &SVector<T, N>,
    ) -> Option<crate::reduction::StructuredReduction<T, K>> {
        let _ = q;
        None
    }

    /// Known generalized forces `G(q, q̇)` of eq. (1) extended, `N`-vector, on the left-hand
    /// side: `M q̈ + C q̇ + G + d = B τ − Aᵀ λ`. Gravity `∂V/∂q`, springs, known viscous
    /// friction. The paper's form is `G = 0`, the default.
    ///
    /// The reduction carries it as `G₂ = Sᵀ G` (eqs. 5, 7), and the drift of eq. (8) becomes
    /// `−M₂⁻¹ (C₂ v + G₂)`.
    #[inline(always)]
    fn generalized_forces<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        q_dot: &SVector<T, N>,
    ) -> SVector<T, N> {
        let _ = (q, q_dot);
        SVector::zeros()
    }
}

/// The disturbance `d(t)` of eq. (1): unmodeled dynamics and friction, as generalized forces.
///
/// Plant-side only (the controller never sees it), so it is evaluated in `f64`.
pub trait Disturbance<const N: usize> {
    /// `d(t, q, q̇)`, an `N`-vector of generalized forces.
    fn disturbance(&self, t: f64, q: &SVector<f64, N>, q_dot: &SVector<f64, N>) -> SVector<f64, N>;
}

/// No disturbance: `d(t) = 0`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoDisturbance;

impl<const N: usize> Disturbance<N> for NoDisturbance {
    fn disturbance(
        &self,
        _t: f64,
        _q: &SVector<f64, N>,
        _q_dot: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        SVector::zeros()
    }
}

/// Holonomic constraints `h(q) = 0` among a [`PfaffianSystem`]'s rows: each gradient
/// `∂h_i/∂q` is a row of `A(q)` (eq. 2) or in its row space, so the velocity constraint
/// `A(q) q̇ = 0` holds `ḣ = 0`, and `h` itself says where the configuration must stay (rolling
/// in 3D: a wheel's contact height).
///
/// With it, a linearization can eliminate dependent coordinates through `h(q) = 0` (the
/// bicycle's pitch), and a simulation can project `q` back onto `h = 0` against drift.
pub trait Holonomic<const N: usize, const H: usize> {
    /// `h(q)`, `H`-vector, zero on the constraint manifold.
    fn holonomic_constraints<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, H>;
}
