//! Reduced dynamics written linearly in an unknown parameter vector `θ` (eqs. 19, 50).

use nalgebra::{SMatrix, SVector};

use crate::{ControlAffine, Scalar, join_state, split_state};

/// Reduced dynamics with the unknown parameters `θ` (`P` of them) made explicit:
/// `q̇ = S(q) v`, `v̇ = a(q, v; θ) + G(q; θ) u_a`, where `a = −M₂⁻¹ (C₂ v + G₂)` (`G₂ = Sᵀ G` the reduced known forces, zero in the paper's form) and
/// `G = M₂⁻¹ B₂` (the input acceleration; not the generalized forces `G(q, q̇)` of eq. 1)
/// (eq. 8 with `f(x, θ)`, `g(x, θ)`).
///
/// The controller evaluates `L_f²ĥ` and `D̂` (eq. 15) through this at `θ̂`; the AD regressor
/// differentiates `v̇` with respect to `θ` (`Y = ∂v̇/∂θ`, `W = J S Y`, eq. 19). For the
/// adaptive law to be exact, `v̇` must be affine in `θ` (checked by `pfaff-control`).
pub trait ParameterizedModel<const N: usize, const K: usize, const P: usize> {
    /// `true` if [`Self::kinematics`] is short straight-line code (no loops, no solves) whose
    /// zero entries are written as `T::zero()`, like the WMR's `[[cos φ, 0], [sin φ, 0],
    /// [0, 1]]`. Once it is inlined the optimizer then knows which entries are zero, and
    /// `pfaff-control`'s `f64` Lie engine leaves them out of its derivative passes (the same
    /// values, fewer products `x · 0`). Default `false`: for kinematics computed by loops the
    /// pattern would be tested at run time, which costs more than it saves (measured 1.1–1.2×
    /// slower on the mobile manipulator and on a castor robot).
    const INLINE_KINEMATICS: bool = false;
    /// `S(q)` (eq. 4).
    fn kinematics<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K>;
    /// Drift acceleration `a(q, v; θ) = −M₂⁻¹ (C₂ v + G₂)` (eq. 8; `G₂ = 0` in the paper).
    fn drift_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, P>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> SVector<T, K>;
    /// Input acceleration `G(q; θ) = M₂⁻¹ B₂` (eq. 8), `K × K`.
    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, P>,
        q: &SVector<T, N>,
    ) -> SMatrix<T, K, K>;

    /// Both accelerations at once, `(a(q, v; θ), G(q; θ))`: the default calls
    /// [`Self::drift_acceleration`] and [`Self::input_acceleration`]; a model whose two share
    /// their expensive part (`M₂` and its factorization) overrides it to compute that once.
    /// The Lie engine of `pfaff-control` asks for this.
    #[inline(always)]
    fn accelerations<T: Scalar>(
        &self,
        theta: &SVector<T, P>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> (SVector<T, K>, SMatrix<T, K, K>) {
        (
            self.drift_acceleration(theta, q, v),
            self.input_acceleration(theta, q),
        )
    }
}

/// The accelerations of a model whose per-channel input gains `θ` are unknown,
/// `v̇ = −M₂⁻¹ (C₂ v + G₂) + diag(θ) M₂⁻¹ B₂ u` (eq. 8), from `M₂`, the bias `C₂ v + G₂` and
/// `B₂`, with one `L D Lᵀ` factorization of the SPD `M₂` ([`crate::linalg::Ldlt`]) for both
/// solves: `(a, G)` as [`ParameterizedModel::accelerations`] returns them. NaN in every entry
/// where `M₂` is not positive definite.
#[inline(always)]
pub fn input_gain_accelerations<T: Scalar, const K: usize>(
    theta: &SVector<T, K>,
    m2: &SMatrix<T, K, K>,
    bias: &SVector<T, K>,
    b2: &SMatrix<T, K, K>,
) -> (SVector<T, K>, SMatrix<T, K, K>) {
    match crate::linalg::Ldlt::new(m2) {
        Some(f) => {
            let g = f.solve(b2);
            (
                -f.solve(bias),
                SMatrix::from_fn(|i, j| theta[i] * g[(i, j)]),
            )
        }
        None => (
            SVector::from_element(T::from(f64::NAN)),
            SMatrix::from_element(T::from(f64::NAN)),
        ),
    }
}

/// A [`ParameterizedModel`] frozen at one parameter vector (e.g. `θ̂`), as a [`ControlAffine`]
/// system on `x = [q; v]` (`NX = N + K`). `N` is the configuration size.
#[derive(Debug, Clone, Copy)]
pub struct AtTheta<'a, Mdl, const N: usize, const P: usize> {
    /// The model.
    pub model: &'a Mdl,
    /// The parameter vector it is evaluated at.
    pub theta: SVector<f64, P>,
}

impl<'a, Mdl, const N: usize, const P: usize> AtTheta<'a, Mdl, N, P> {
    /// `model` at `theta`.
    pub fn new(model: &'a Mdl, theta: SVector<f64, P>) -> Self {
        Self { model, theta }
    }
}

impl<Mdl, const N: usize, const K: usize, const P: usize, const NX: usize> ControlAffine<NX, K>
    for AtTheta<'_, Mdl, N, P>
where
    Mdl: ParameterizedModel<N, K, P>,
{
    #[inline(always)]
    fn drift<T: Scalar>(&self, x: &SVector<T, NX>) -> SVector<T, NX> {
        let (q, v) = split_state::<T, N, K, NX>(x);
        let theta = self.theta.map(T::from);
        let q_dot = self.model.kinematics(&q) * v;
        let v_dot = self.model.drift_acceleration(&theta, &q, &v);
        join_state(&q_dot, &v_dot)
    }

    #[inline(always)]
    fn input_fields<T: Scalar>(&self, x: &SVector<T, NX>) -> SMatrix<T, NX, K> {
        let (q, _v) = split_state::<T, N, K, NX>(x);
        let theta = self.theta.map(T::from);
        let g = self.model.input_acceleration(&theta, &q);
        let mut out = SMatrix::<T, NX, K>::zeros();
        out.fixed_rows_mut::<K>(N).copy_from(&g);
        out
    }
}
