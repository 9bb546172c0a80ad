//! The Lie-derivative engine specialized to the pseudo-velocity form of every reduced
//! mechanical system (eq. 8 with `q̇ = S(q) v`, `v̇ = a(q, v; θ) + G(q; θ) u`) and an output
//! `y = h(q)` (eq. 9). Same quantities as [`crate::lie_derivatives`], fewer dual passes:
//!
//! ```text
//! J S        : h seeded along the columns of S(q)          (K scalar passes)
//! L_f h      = J S v                                        (eq. 11)
//! L_f²h      = ∂(J S v)/∂q · S v + J S a                    (one nested pass for the first term)
//! D          = J S G                                        (eq. 12)
//! ```
//!
//! `J S` is returned too: the AD regressor `W = J S Y` (eq. 19) reuses it.
//!
//! For a model with straight-line kinematics ([`ParameterizedModel::INLINE_KINEMATICS`], the
//! WMR) the `f64` passes leave out the *structural* zeros of `S` (entries made from
//! `T::zero()`, found by one evaluation of `S(q)` in [`Structure`]) and the constant entries'
//! zero derivatives: their seeds carry no derivative part at all (num-dual's `DualVec` with an
//! absent derivative), where a `0.0` seed would still cost a product `x · 0.0` for every
//! operation along it (IEEE arithmetic does not let the optimizer drop `x · 0.0`). The values
//! are those of the dense passes, which other models and scalars (tracing, nested AD) take:
//! only terms `x · 0` with finite `x` are left out, so the two agree to the sign of a zero.

use std::any::TypeId;

use nalgebra::{Const, SMatrix, SVector, U1};
use num_dual::{Derivative, Dual, DualSVec, DualStruct};
use pfaff_model::{OutputMap, ParameterizedModel, Scalar};

use crate::LieDerivatives;
use crate::structure::Structure;

/// [`LieDerivatives`] and the output-velocity Jacobian `J S = ∂ẏ/∂v`, in the scalar `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MechanicalLie<const NY: usize, const K: usize, T = f64> {
    /// `h`, `L_f h`, `L_f²h`, `D`.
    pub lie: LieDerivatives<NY, K, T>,
    /// `J S` (`NY × K`).
    pub js: SMatrix<T, NY, K>,
}

/// `h`, `L_f h`, `L_f²h`, `D` and `J S` of a [`ParameterizedModel`] at `θ` with output `h(q)`,
/// at `x = [q; v]`, for any scalar `T`: the one mechanical engine, run with `f64` by
/// [`crate::AdaptiveController`] and traced by [`crate::control_step_generic`]. No finiteness
/// checks (see [`crate::lie_derivatives`] for the checked, fully general engine; both agree to
/// rounding, which the tests check). With `T = f64` and a model that declares
/// [`ParameterizedModel::INLINE_KINEMATICS`] the passes skip the structural zeros of `S` (see
/// the module docs); the values are the same.
#[inline(always)]
pub fn lie_derivatives_mechanical<
    T,
    Mdl,
    H,
    const N: usize,
    const K: usize,
    const P: usize,
    const NY: usize,
>(
    model: &Mdl,
    theta: &SVector<T, P>,
    output: &H,
    q: &SVector<T, N>,
    v: &SVector<T, K>,
) -> MechanicalLie<NY, K, T>
where
    T: Scalar,
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, NY>,
{
    if Mdl::INLINE_KINEMATICS && TypeId::of::<T>() == TypeId::of::<f64>() {
        // T is f64: the conversions below are the identity.
        let r = sparse_mechanical_lie::<Mdl, H, N, K, P, NY>(
            model,
            &theta.map(|x| x.re()),
            output,
            &q.map(|x| x.re()),
            &v.map(|x| x.re()),
        );
        return MechanicalLie {
            lie: LieDerivatives {
                h: r.lie.h.map(T::from),
                lie_f_h: r.lie.lie_f_h.map(T::from),
                lie_f2_h: r.lie.lie_f2_h.map(T::from),
                decoupling: r.lie.decoupling.map(T::from),
            },
            js: r.js.map(T::from),
        };
    }
    // The dense passes (every other model and scalar): every seed carries a derivative.
    let s = model.kinematics(q);
    let (a, g) = model.accelerations(theta, q, v);
    // J S, column by column (eq. 11: ẏ = J S v).
    let mut js = SMatrix::<T, NY, K>::zeros();
    let mut h = SVector::<T, NY>::zeros();
    for k in 0..K {
        let qs = SVector::<Dual<T>, N>::from_fn(|i, _| Dual::new(q[i], s[(i, k)]));
        let hk = output.output(&qs);
        js.set_column(k, &hk.map(|d| d.eps));
        h = hk.map(|d| d.re);
    }
    if K == 0 {
        h = output.output(q);
    }
    let lie_f_h = js * v;
    // ∂(J(q) S(q) v)/∂q · q̇: the outer dual moves q along q̇ = S v; inside, J S v at the moved
    // point is one more dual pass of h along S(q_outer) v.
    let q_dot = s * v;
    let qo = q.zip_map(&q_dot, Dual::new);
    // S(q_outer) v with v constant: value S v (= q̇) and derivative Ṡ v, two real products
    // (a dual product would also multiply the zero derivative parts of v).
    let so = model.kinematics(&qo);
    let sdot_v = so.map(|d| d.eps) * v;
    let qi = SVector::<Dual<Dual<T>>, N>::from_fn(|i, _| {
        Dual::new(qo[i], Dual::new(q_dot[i], sdot_v[i]))
    });
    let hi = output.output(&qi);
    let curvature = hi.map(|d| d.eps.eps);
    let lie_f2_h = curvature + js * a;
    MechanicalLie {
        lie: LieDerivatives {
            h,
            lie_f_h,
            lie_f2_h,
            decoupling: js * g,
        },
        js,
    }
}

/// A dual number with one direction whose derivative may be absent (`None`: no derivative
/// arithmetic at all along it).
type Sparse<T> = DualSVec<T, 1>;

#[inline(always)]
fn seed<T: Scalar>(d: T) -> Derivative<T, Const<1>, U1> {
    Derivative::some(SVector::<T, 1>::new(d))
}

#[inline(always)]
fn seeded<T: Scalar>(x: T, d: Option<T>) -> Sparse<T> {
    match d {
        Some(d) => Sparse::new(x, seed(d)),
        None => Sparse::from_re(x),
    }
}

#[inline(always)]
fn derivative<T: Scalar>(d: &Sparse<T>) -> Option<T> {
    d.eps.0.map(|e| e[0])
}

/// `Σ_k a_k b_k` over the present `a_k` (in order of `k`); `None` if none is.
#[inline(always)]
fn sparse_dot<T: Scalar, const K: usize>(
    a: impl Fn(usize) -> Option<T>,
    b: impl Fn(usize) -> T,
) -> Option<T> {
    let mut acc: Option<T> = None;
    for k in 0..K {
        if let Some(ak) = a(k) {
            let t = ak * b(k);
            acc = Some(match acc {
                None => t,
                Some(s) => s + t,
            });
        }
    }
    acc
}

/// The `f64` engine: [`lie_derivatives_mechanical`]'s dense passes without the structural zeros of `S`
/// and without the zero derivatives of its constant entries.
///
/// Only the passes through the output map `h` use absent derivatives; `S(q)` and `Ṡ` are
/// evaluated with plain duals (a model's kinematics may run loops, and a loop the optimizer
/// does not unroll would test each absent derivative at run time).
#[inline(always)]
fn sparse_mechanical_lie<Mdl, H, const N: usize, const K: usize, const P: usize, const NY: usize>(
    model: &Mdl,
    theta: &SVector<f64, P>,
    output: &H,
    q: &SVector<f64, N>,
    v: &SVector<f64, K>,
) -> MechanicalLie<NY, K, f64>
where
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, NY>,
{
    // S(q) and which entries are structural zeros (known at compile time once inlined).
    let pattern = model.kinematics(&q.map(Structure::variable));
    let s = pattern.map(|x| x.re());
    let present = |i: usize, k: usize| (!pattern[(i, k)].is_structural_zero()).then(|| s[(i, k)]);
    let (a, g) = model.accelerations(theta, q, v);
    // J S, column by column (eq. 11: ẏ = J S v), h seeded along S_k's present entries.
    let mut js = SMatrix::<Option<f64>, NY, K>::from_element(None);
    let mut h = SVector::<f64, NY>::zeros();
    for k in 0..K {
        let qs = SVector::<Sparse<f64>, N>::from_fn(|i, _| seeded(q[i], present(i, k)));
        let hk = output.output(&qs);
        for r in 0..NY {
            js[(r, k)] = derivative(&hk[r]);
        }
        h = hk.map(|d| d.re);
    }
    if K == 0 {
        h = output.output(q);
    }
    let lie_f_h = SVector::<f64, NY>::from_fn(|r, _| {
        sparse_dot::<f64, K>(|k| js[(r, k)], |k| v[k]).unwrap_or(0.0)
    });
    // q̇ = S v over the present entries; then S(q + ε q̇) gives Ṡ v over the entries of S
    // that vary (one dual pass of S, as in the dense engine: S's own code may run loops,
    // where absent derivatives would cost a test per operation).
    let q_dot = SVector::<Option<f64>, N>::from_fn(|i, _| {
        sparse_dot::<f64, K>(|k| present(i, k), |k| v[k])
    });
    let qd = SVector::<Dual<f64>, N>::from_fn(|i, _| Dual::new(q[i], q_dot[i].unwrap_or(0.0)));
    let so = model.kinematics(&qd);
    let sdot_v = SVector::<Option<f64>, N>::from_fn(|i, _| {
        sparse_dot::<f64, K>(
            |k| pattern[(i, k)].varies().then(|| so[(i, k)].eps),
            |k| v[k],
        )
    });
    let qo = SVector::<Sparse<f64>, N>::from_fn(|i, _| seeded(q[i], q_dot[i]));
    // ∂(J S v)/∂q · q̇ + J Ṡ v: the outer dual moves q along q̇, the inner one along S(q_outer) v
    // (value q̇, derivative Ṡ v).
    let qi = SVector::<Dual<Sparse<f64>>, N>::from_fn(|i, _| {
        Dual::new(qo[i], seeded(q_dot[i].unwrap_or(0.0), sdot_v[i]))
    });
    let hi = output.output(&qi);
    let lie_f2_h = SVector::<f64, NY>::from_fn(|r, _| {
        let curvature = derivative(&hi[r].eps);
        let ja = sparse_dot::<f64, K>(|k| js[(r, k)], |k| a[k]);
        match (curvature, ja) {
            (Some(c), Some(x)) => c + x,
            (c, x) => c.or(x).unwrap_or(0.0),
        }
    });
    let decoupling = SMatrix::<f64, NY, K>::from_fn(|r, c| {
        sparse_dot::<f64, K>(|k| js[(r, k)], |k| g[(k, c)]).unwrap_or(0.0)
    });
    MechanicalLie {
        lie: LieDerivatives {
            h,
            lie_f_h,
            lie_f2_h,
            decoupling,
        },
        // `+ 0.0` changes no value (only −0 becomes +0). It is there because on the WMR the
        // first column of J S *is* `(cos φ, sin φ)`: without it the optimizer lets `sincos`
        // write straight into the caller's result and then reloads the pair with one 16-byte
        // load from two 8-byte stores, which store forwarding cannot serve (measured: the
        // engine 1.39× the closed form with the stall, 1.12× without, in `bench_report`).
        js: js.map(|x| x.map_or(0.0, |v| v + 0.0)),
    }
}

/// Where a controller takes `h`, `L_f h`, `L_f²h`, `D` at `θ̂` (eqs. 11, 12, 15) and `J S` (for
/// the regressor `W = J S Y`, eq. 19) from: by default the AD engine ([`AdLie`]); for a robot
/// fixed at build time, generated straight-line code (`pfaff::generated::GeneratedMmLie` for
/// the embedded mobile manipulator). [`crate::AdaptiveController::with_lie_source`] sets it.
///
/// An implementation must return what [`lie_derivatives_mechanical`] returns for `model` and
/// `output` at `(θ̂, q, v)` (to rounding); both are passed so that a source can fall back to
/// the engine where its own code does not apply.
pub trait LieSource<Mdl, H, const N: usize, const K: usize, const P: usize> {
    /// `h, L_f h, L_f²h, D` and `J S` at `θ̂`, `x = [q; v]`.
    fn mechanical_lie(
        &self,
        model: &Mdl,
        output: &H,
        theta_hat: &SVector<f64, P>,
        q: &SVector<f64, N>,
        v: &SVector<f64, K>,
    ) -> MechanicalLie<K, K>;
}

/// The default [`LieSource`]: [`lie_derivatives_mechanical`] on the model and output (forward
/// AD, any robot).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AdLie;

impl<Mdl, H, const N: usize, const K: usize, const P: usize> LieSource<Mdl, H, N, K, P> for AdLie
where
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, K>,
{
    #[inline(always)]
    fn mechanical_lie(
        &self,
        model: &Mdl,
        output: &H,
        theta_hat: &SVector<f64, P>,
        q: &SVector<f64, N>,
        v: &SVector<f64, K>,
    ) -> MechanicalLie<K, K> {
        lie_derivatives_mechanical::<f64, Mdl, H, N, K, P, K>(model, theta_hat, output, q, v)
    }
}
