//! Regressors by AD (`W = J S Y`, `Y = ∂v̇/∂θ`, eq. 19) and checkers for models and
//! user-supplied regressors.
//!
//! Two seedings of the same forward-mode derivative, equal to the last bit on finite inputs
//! (the tests check it), for two kinds of model:
//!
//! * [`AdRegressor`] ([`acceleration_jacobian`]): one scalar dual pass per `θ_p`, every
//!   quantity with a derivative part (`0.0` on `q`, `v` and the other `θ_i`). For models that
//!   factorize matrices (`M₂⁻¹` by [`pfaff_model::linalg::solve`]: the car, the trailers, the
//!   mobile manipulator): the fastest there.
//! * [`SparseAdRegressor`] ([`acceleration_jacobian_sparse`]): one pass per `θ_p` in which only
//!   `θ_p` carries a derivative; the others have none at all (`None` in num-dual's `DualVec`),
//!   so once inlined the optimizer emits derivative arithmetic only along `θ_p`'s own path
//!   through the model. For models that are a few closed-form expressions in `θ` (the paper's
//!   WMR): there it does what a hand-written regressor does. On models with loops and
//!   factorizations the absent/present tests stay at run time, and it is slower (measured: the
//!   car's 30-s run 0.06 s with [`AdRegressor`], 0.15 s with this one).

use nalgebra::{SMatrix, SVector};
use num_dual::{Derivative, Dual, Dual64, DualSVec64};
use pfaff_model::{
    AtTheta, OnConfiguration, OutputMap, ParameterizedModel, Regressor, Scalar, split_state,
};

use crate::{ControlError, lie_derivatives};

/// An AD regressor type: the struct (`model`, `output`), `new`, and [`Regressor`] through the
/// given `Y = ∂v̇/∂θ` function (evaluated at `θ = 0`: `Y` does not depend on `θ` for an affine
/// model), times `J S`, taken from the controller when it has it.
macro_rules! ad_regressor {
    ($(#[$doc:meta])* $name:ident, $new_doc:literal, $jacobian:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy)]
        pub struct $name<'a, Mdl, H, const N: usize> {
            /// The model.
            pub model: &'a Mdl,
            /// The output map.
            pub output: &'a H,
        }

        impl<'a, Mdl, H, const N: usize> $name<'a, Mdl, H, N> {
            #[doc = $new_doc]
            pub fn new(model: &'a Mdl, output: &'a H) -> Self {
                Self { model, output }
            }
        }

        impl<Mdl, H, const N: usize, const K: usize, const P: usize, const NX: usize>
            Regressor<NX, K, K, P> for $name<'_, Mdl, H, N>
        where
            Mdl: ParameterizedModel<N, K, P>,
            H: OutputMap<N, K>,
        {
            #[inline(always)]
            fn regressor(
                &self,
                x: &SVector<f64, NX>,
                ua: &SVector<f64, K>,
            ) -> SMatrix<f64, K, P> {
                let (q, _) = split_state::<f64, N, K, NX>(x);
                let js =
                    output_velocity_jacobian::<Mdl, H, N, K, P, K>(self.model, self.output, &q);
                self.regressor_with_output_jacobian(x, ua, &js)
            }

            #[inline(always)]
            fn regressor_with_output_jacobian(
                &self,
                x: &SVector<f64, NX>,
                ua: &SVector<f64, K>,
                js: &SMatrix<f64, K, K>,
            ) -> SMatrix<f64, K, P> {
                let (q, v) = split_state::<f64, N, K, NX>(x);
                let (_, y) = $jacobian(self.model, &q, &v, ua, &SVector::<f64, P>::zeros());
                js * y
            }
        }
    };
}

ad_regressor!(
    /// `W(x, u_a) = J S Y` with `Y = ∂v̇/∂θ` (eq. 19, spec S-3 recipe), both by forward-mode AD,
    /// from a [`ParameterizedModel`] and an output `h(q)`, with scalar passes
    /// ([`acceleration_jacobian`]). Exact when `v̇` is affine in `θ` (check with
    /// [`check_affine_in_theta`]).
    AdRegressor,
    "The AD regressor of `model` with output `output`.",
    acceleration_jacobian
);

ad_regressor!(
    /// [`AdRegressor`] with sparse seeding ([`acceleration_jacobian_sparse`]): the same `W`,
    /// faster for models that are a few closed-form expressions in `θ` (the paper's WMR), slower
    /// for models that factorize matrices (see the module documentation).
    SparseAdRegressor,
    "The sparse-seeded AD regressor of `model` with output `output`.",
    acceleration_jacobian_sparse
);

/// `v̇` and `Y = ∂v̇/∂θ` (`K × P`) at `(q, v, u_a; θ)` (eq. 19: `W = J S Y`), for any scalar
/// `T`: one scalar dual pass per `θ_p` with `θ` seeded along the unit directions. The
/// controller's [`AdRegressor`] runs it with `f64`, [`crate::control_step_generic`] with the
/// step's scalar (a tracing one for generated code).
#[inline(always)]
pub fn acceleration_jacobian<T, Mdl, const N: usize, const K: usize, const P: usize>(
    model: &Mdl,
    q: &SVector<T, N>,
    v: &SVector<T, K>,
    ua: &SVector<T, K>,
    theta: &SVector<T, P>,
) -> (SVector<T, K>, SMatrix<T, K, P>)
where
    T: Scalar,
    Mdl: ParameterizedModel<N, K, P>,
{
    let qd = q.map(Dual::from_re);
    let vd = v.map(Dual::from_re);
    let mut y = SMatrix::<T, K, P>::zeros();
    let mut vdot_re = SVector::<T, K>::zeros();
    for p in 0..P {
        let th = SVector::<Dual<T>, P>::from_fn(|i, _| {
            Dual::new(theta[i], T::from(if i == p { 1.0 } else { 0.0 }))
        });
        // v̇ = a + G u with u constant: the θ-derivative of G u is (∂G/∂θ_p) u, a real
        // matrix-vector product (a dual one would also multiply the zero derivative parts
        // of u, which the optimizer must keep: 0 · x is not 0 for every float x).
        let a = model.drift_acceleration(&th, &qd, &vd);
        let g = model.input_acceleration(&th, &qd);
        let (g_re, g_eps) = (g.map(|d| d.re), g.map(|d| d.eps));
        y.set_column(p, &(a.map(|d| d.eps) + g_eps * ua));
        vdot_re = a.map(|d| d.re) + g_re * ua;
    }
    (vdot_re, y)
}

/// `Y = ∂v̇/∂θ` (`K × P`) at `(q, v, u_a)` and `v̇` itself, like [`acceleration_jacobian`], with
/// sparse seeding: one pass per `θ_p` in which only `θ_p` carries a derivative.
///
/// `q`, `v`, `u_a` and the other `θ_i` enter with the derivative part *absent* (`None` in
/// num-dual's `DualVec` of width 1), not `0.0`. With everything inlined the optimizer sees
/// which operands carry a derivative and emits arithmetic only along `θ_p`'s path through the
/// model (for the WMR, a product or two per column). With a derivative of `0.0` on the
/// constants, `x · 0.0` has to be computed (it is not `0` for every float `x`): on the WMR
/// step that was about half of the regressor's arithmetic, and this seeding took the whole AD
/// step from 1.33× to 1.22× the hand-written closed form (`bench_report`). The derivative
/// values are the same as [`acceleration_jacobian`]'s (the same products, minus the ones with
/// a zero factor).
#[inline(always)]
pub fn acceleration_jacobian_sparse<Mdl, const N: usize, const K: usize, const P: usize>(
    model: &Mdl,
    q: &SVector<f64, N>,
    v: &SVector<f64, K>,
    ua: &SVector<f64, K>,
    theta: &SVector<f64, P>,
) -> (SVector<f64, K>, SMatrix<f64, K, P>)
where
    Mdl: ParameterizedModel<N, K, P>,
{
    let qd = q.map(DualSVec64::<1>::from_re);
    let vd = v.map(DualSVec64::<1>::from_re);
    let ud = ua.map(DualSVec64::<1>::from_re);
    let eps = |d: &DualSVec64<1>| d.eps.0.map_or(0.0, |e| e[0]);
    let mut y = SMatrix::<f64, K, P>::zeros();
    for p in 0..P {
        let th = SVector::<DualSVec64<1>, P>::from_fn(|i, _| {
            if i == p {
                DualSVec64::new(theta[i], Derivative::some(SVector::<f64, 1>::new(1.0)))
            } else {
                DualSVec64::from_re(theta[i])
            }
        });
        // v̇ = a + G u, the product written out: nalgebra's generic matrix product on this
        // type was not inlined (measured: 2.5× the whole WMR step).
        let a = model.drift_acceleration(&th, &qd, &vd);
        let g = model.input_acceleration(&th, &qd);
        for k in 0..K {
            let mut vdot_k = a[k];
            for j in 0..K {
                vdot_k += g[(k, j)] * ud[j];
            }
            y[(k, p)] = eps(&vdot_k);
        }
    }
    let vdot = model.drift_acceleration(theta, q, v) + model.input_acceleration(theta, q) * ua;
    (vdot, y)
}

/// `J S` (`NY × K`) at `q`: `h` seeded along the columns of `S(q)`.
#[inline(always)]
pub fn output_velocity_jacobian<
    Mdl,
    H,
    const N: usize,
    const K: usize,
    const P: usize,
    const NY: usize,
>(
    model: &Mdl,
    output: &H,
    q: &SVector<f64, N>,
) -> SMatrix<f64, NY, K>
where
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, NY>,
{
    let s = model.kinematics(q);
    let mut js = SMatrix::<f64, NY, K>::zeros();
    for k in 0..K {
        let qs = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], s[(i, k)]));
        js.set_column(k, &output.output(&qs).map(|d| d.eps));
    }
    js
}

/// One random test point for the checkers: state, input, true and estimated `θ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressorSample<const NX: usize, const K: usize, const P: usize> {
    /// `x = [q; v]`.
    pub x: SVector<f64, NX>,
    /// `u_a`.
    pub ua: SVector<f64, K>,
    /// `θ`.
    pub theta: SVector<f64, P>,
    /// `θ̂`.
    pub theta_hat: SVector<f64, P>,
}

/// Checks on each sample that `v̇(q, v, u_a; θ)` is affine in `θ`: `∂v̇/∂θ` is the same at `θ`
/// and `θ̂`, and `v̇(θ) − v̇(θ̂) = Y (θ − θ̂)`. Returns [`ControlError::RegressorCheck`] naming the
/// first failing sample; `tol` is relative to the size of `v̇`.
pub fn check_affine_in_theta<Mdl, const N: usize, const K: usize, const P: usize, const NX: usize>(
    model: &Mdl,
    samples: &[RegressorSample<NX, K, P>],
    tol: f64,
) -> Result<(), ControlError>
where
    Mdl: ParameterizedModel<N, K, P>,
{
    for (i, s) in samples.iter().enumerate() {
        let (q, v) = split_state::<f64, N, K, NX>(&s.x);
        let (a1, y1) = acceleration_jacobian(model, &q, &v, &s.ua, &s.theta);
        let (a2, y2) = acceleration_jacobian(model, &q, &v, &s.ua, &s.theta_hat);
        let scale = 1.0 + a1.amax().max(a2.amax()) + y1.amax();
        let jac = (y1 - y2).amax();
        if jac.is_nan() || jac > tol * scale {
            return Err(ControlError::RegressorCheck { sample: i, reason: "dv/dtheta differs between theta and theta_hat: the model is not affine in theta".into(), residual: jac });
        }
        let lin = (a1 - a2 - y1 * (s.theta - s.theta_hat)).amax();
        if lin.is_nan() || lin > tol * scale {
            return Err(ControlError::RegressorCheck {
                sample: i,
                reason: "vdot(theta) - vdot(theta_hat) != Y (theta - theta_hat)".into(),
                residual: lin,
            });
        }
    }
    Ok(())
}

/// Checks a regressor against eq. (19) on each sample:
/// `(L_f²h(θ) − L_f²h(θ̂)) + (D(θ) − D(θ̂)) u_a = W(x, u_a) (θ − θ̂)`, with both sides from the
/// Lie-derivative engine on the model at `θ` and at `θ̂`. [`ControlError::RegressorCheck`]
/// names the first failing sample; `tol` is relative to the size of the terms.
pub fn check_regressor<
    Mdl,
    H,
    Reg,
    const N: usize,
    const K: usize,
    const P: usize,
    const NX: usize,
>(
    model: &Mdl,
    output: &H,
    regressor: &Reg,
    samples: &[RegressorSample<NX, K, P>],
    tol: f64,
) -> Result<(), ControlError>
where
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, K>,
    Reg: Regressor<NX, K, K, P>,
{
    let out = OnConfiguration(output);
    for (i, s) in samples.iter().enumerate() {
        let at = |th: SVector<f64, P>| {
            lie_derivatives(&AtTheta::<Mdl, N, P>::new(model, th), &out, &s.x)
        };
        let (l1, l2) = (at(s.theta)?, at(s.theta_hat)?);
        let lhs = (l1.lie_f2_h - l2.lie_f2_h) + (l1.decoupling - l2.decoupling) * s.ua;
        let w = regressor.regressor(&s.x, &s.ua);
        let rhs = w * (s.theta - s.theta_hat);
        let scale = 1.0 + l1.lie_f2_h.amax() + (l1.decoupling * s.ua).amax() + rhs.amax();
        let residual = (lhs - rhs).amax();
        if residual.is_nan() || residual > tol * scale {
            return Err(ControlError::RegressorCheck {
                sample: i,
                reason: "(Lf2h - Lf2h_hat) + (D - D_hat) ua != W (theta - theta_hat)".into(),
                residual,
            });
        }
    }
    Ok(())
}
