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

use nalgebra::{SMatrix, SVector};
use num_dual::Dual;
use pfaff_model::{OutputMap, ParameterizedModel, Scalar};

use crate::LieDerivatives;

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
/// rounding, which the tests check).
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
