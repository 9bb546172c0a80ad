//! The whole control step of [`crate::AdaptiveController`] — Lie derivatives at `θ̂`
//! (eq. 15), the control law (eqs. 14, 20), saturation, the regressor `W` (eq. 19) at the
//! applied input, the adaptation error (eq. 22 or spec S-7.2), the adaptive law (eq. 13) with
//! its Euler update and projection (spec S-6 step 5, S-7.1), and the `ζ` filter (S-7.2) — as
//! one function generic over the scalar.
//!
//! With `T = f64` it computes what [`crate::AdaptiveController::step`] with an
//! [`crate::AdRegressor`] computes (the tests check it to 1e-12); with a tracing scalar
//! (`pfaff_symbolic::Traced`) it records the step as one expression graph, from which pfaff
//! generates straight-line code (`pfaff export --what control`). Saturation and projection are
//! [`MinMax`] operations, not branches, so the trace holds for every state; the comparisons
//! that remain (the condition test on `D̂`, and the dead-zone, normalization or switching-σ
//! options where configured) are branches a trace records as conditions.
//!
//! No finiteness checks and no typed errors here (a generated function cannot return them):
//! the callers check the inputs and outputs, as the controller does.

use nalgebra::{SMatrix, SVector};
use num_dual::Dual;
use pfaff_model::{MinMax, OutputMap, ParameterizedModel, Scalar, linalg, split_state};

use crate::{AdaptationError, ControllerConfig, Modification};

/// The inputs of one control step: the measured state, the controller's state and the
/// reference sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInput<T: Scalar, const NX: usize, const K: usize, const P: usize> {
    /// Measured `x = [q; v]`.
    pub x: SVector<T, NX>,
    /// `θ̂` before the step.
    pub theta_hat: SVector<T, P>,
    /// `ζ` (spec S-7.2) before the step.
    pub zeta: SVector<T, K>,
    /// `ζ̇` before the step.
    pub zeta_dot: SVector<T, K>,
    /// `y_r`, `ẏ_r`, `ÿ_r` at this step.
    pub reference: [SVector<T, K>; 3],
    /// The controller period `dt`.
    pub dt: T,
}

/// The results of one control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput<T: Scalar, const K: usize, const P: usize> {
    /// `u_cmd = D̂⁻¹ (η − L_f²ĥ)` (eq. 14).
    pub ua_cmd: SVector<T, K>,
    /// The applied input `clip(u_cmd, ±u_max)`.
    pub ua_sat: SVector<T, K>,
    /// `θ̂̇` (eq. 13).
    pub theta_hat_dot: SVector<T, P>,
    /// `θ̂` after the Euler update and the projection.
    pub theta_hat_next: SVector<T, P>,
    /// `ζ` after the step (unchanged with [`AdaptationError::Paper`]).
    pub zeta_next: SVector<T, K>,
    /// `ζ̇` after the step (unchanged with [`AdaptationError::Paper`]).
    pub zeta_dot_next: SVector<T, K>,
    /// Whether `D̂` passed the controller's condition test (`‖D̂‖_F ‖D̂⁻¹‖_F ≤ max_condition`);
    /// when `false` the other fields are not to be used (the controller reports
    /// [`crate::ControlError::SingularDecoupling`] there).
    pub well_conditioned: bool,
}

/// One control step of [`crate::AdaptiveController`] with the AD regressor, generic over the
/// scalar (see the module documentation). `model` is evaluated at `θ̂` for the Lie
/// derivatives (eq. 15) and differentiated in `θ` for `W = J S ∂v̇/∂θ` (eq. 19).
#[inline(always)]
pub fn control_step_generic<
    T,
    Mdl,
    H,
    const N: usize,
    const K: usize,
    const P: usize,
    const NX: usize,
>(
    model: &Mdl,
    output: &H,
    config: &ControllerConfig<K, P>,
    input: &StepInput<T, NX, K, P>,
) -> StepOutput<T, K, P>
where
    T: MinMax,
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, K>,
{
    let (q, v) = split_state::<T, N, K, NX>(&input.x);
    let th = &input.theta_hat;
    let c = |x: f64| T::from(x);
    let lift = |m: &SVector<f64, K>| m.map(T::from);

    // Lie derivatives at θ̂ by the mechanical engine (eqs. 11, 12, 15).
    let s = model.kinematics(&q);
    let a = model.drift_acceleration(th, &q, &v);
    let g = model.input_acceleration(th, &q);
    let mut js = SMatrix::<T, K, K>::zeros();
    let mut h = SVector::<T, K>::zeros();
    for k in 0..K {
        let qs = SVector::<Dual<T>, N>::from_fn(|i, _| Dual::new(q[i], s[(i, k)]));
        let hk = output.output(&qs);
        js.set_column(k, &hk.map(|d| d.eps));
        h = hk.map(|d| d.re);
    }
    if K == 0 {
        h = output.output(&q);
    }
    let lie_f_h = js * v;
    let q_dot = s * v;
    let qo = SVector::<Dual<T>, N>::from_fn(|i, _| Dual::new(q[i], q_dot[i]));
    let vo = v.map(Dual::from_re);
    let qdot_o = model.kinematics(&qo) * vo;
    let qi = SVector::<Dual<Dual<T>>, N>::from_fn(|i, _| Dual::new(qo[i], qdot_o[i]));
    let lie_f2_h = output.output(&qi).map(|d| d.eps.eps) + js * a;
    let d_hat = js * g;

    // e, ė, η (eq. 20), u_cmd (eq. 14).
    let gains = &config.gains;
    let (beta1, beta2, alpha) = (
        lift(gains.beta1()),
        lift(gains.beta2()),
        lift(gains.alpha()),
    );
    let [y_r, y_r_dot, y_r_ddot] = &input.reference;
    let e = h - y_r;
    let e_dot = lie_f_h - y_r_dot;
    let eta = y_r_ddot - beta1.component_mul(&e_dot) - beta2.component_mul(&e);
    let (d_inv, well_conditioned) = inverse_with_condition(&d_hat, config.max_condition);
    let ua_cmd = d_inv * (eta - lie_f2_h);
    let ua_sat = match &config.u_max {
        Some(m) => ua_cmd.zip_map(m, |u, m| u.max_of(c(-m)).min_of(c(m))),
        None => ua_cmd,
    };

    // W = J S Y at u_sat (eq. 19), Y = ∂v̇/∂θ at θ = 0 (v̇ is affine in θ).
    let qd = q.map(Dual::from_re);
    let vd = v.map(Dual::from_re);
    let mut w = SMatrix::<T, K, P>::zeros();
    for p in 0..P {
        let theta_p =
            SVector::<Dual<T>, P>::from_fn(|i, _| Dual::new(T::zero(), c(f64::from(i == p))));
        let ap = model.drift_acceleration(&theta_p, &qd, &vd);
        let gp = model.input_acceleration(&theta_p, &qd);
        let y_col = ap.map(|d| d.eps) + gp.map(|d| d.eps) * ua_sat;
        w.set_column(p, &(js * y_col));
    }

    // ε (eq. 22 or spec S-7.2), θ̂̇ (eq. 13), Euler + projection.
    let eps = match config.error {
        AdaptationError::Paper => e_dot + alpha.component_mul(&e),
        AdaptationError::SaturationAware => {
            (e_dot - input.zeta_dot) + alpha.component_mul(&(e - input.zeta))
        }
    };
    let theta_hat_dot = adaptation_rate(config, &w, &eps, th);
    let mut theta_hat_next = th + theta_hat_dot * input.dt;
    if let Some(p) = config.law.projection() {
        for i in 0..P {
            let (lo, hi) = (p.lower()[i], p.upper()[i]);
            if lo.is_finite() {
                theta_hat_next[i] = theta_hat_next[i].max_of(c(lo));
            }
            if hi.is_finite() {
                theta_hat_next[i] = theta_hat_next[i].min_of(c(hi));
            }
        }
    }

    // The ζ filter (spec S-7.2), one Euler step.
    let (mut zeta_next, mut zeta_dot_next) = (input.zeta, input.zeta_dot);
    if config.error == AdaptationError::SaturationAware {
        let zeta_ddot = d_hat * (ua_sat - ua_cmd)
            - beta1.component_mul(&input.zeta_dot)
            - beta2.component_mul(&input.zeta);
        zeta_next += input.zeta_dot * input.dt;
        zeta_dot_next += zeta_ddot * input.dt;
    }
    StepOutput {
        ua_cmd,
        ua_sat,
        theta_hat_dot,
        theta_hat_next,
        zeta_next,
        zeta_dot_next,
        well_conditioned,
    }
}

/// `θ̂̇ = Γ (Wᵀ ε − ℓ)` of [`crate::AdaptiveLaw::rate`] (eq. 13 with the law's
/// modification, dead-zone and normalization), generic over the scalar.
fn adaptation_rate<T: MinMax, const K: usize, const P: usize>(
    config: &ControllerConfig<K, P>,
    w: &SMatrix<T, K, P>,
    eps: &SVector<T, K>,
    theta_hat: &SVector<T, P>,
) -> SVector<T, P> {
    let law = &config.law;
    let c = |x: f64| T::from(x);
    let norm = |x: &[T]| x.iter().fold(T::zero(), |s, v| s + *v * *v).sqrt();
    if let Some(eps0) = law.dead_zone()
        && norm(eps.as_slice()) <= c(eps0)
    {
        return SVector::zeros();
    }
    let mut grad = w.transpose() * eps;
    if let Some(nu) = law.normalization() {
        let w2 = w.iter().fold(T::zero(), |s, v| s + *v * *v);
        grad /= T::one() + c(nu) * w2;
    }
    let leak = match law.modification() {
        Modification::None => SVector::zeros(),
        Modification::Sigma(s) => s.map(T::from).component_mul(theta_hat),
        Modification::LeakageToPrior { sigma, prior } => sigma
            .map(T::from)
            .component_mul(&(theta_hat - prior.map(T::from))),
        Modification::SwitchingSigma { sigma0, threshold } => {
            let n = norm(theta_hat.as_slice());
            let s = if n <= c(*threshold) {
                T::zero()
            } else if n <= c(2.0 * threshold) {
                (n / *threshold - 1.0) * *sigma0
            } else {
                c(*sigma0)
            };
            theta_hat * s
        }
        Modification::E1 { nu } => theta_hat * (norm(eps.as_slice()) * *nu),
    };
    let r = grad - leak;
    let gamma = law.gamma();
    let diagonal = (0..P).all(|i| (0..P).all(|j| i == j || gamma[(i, j)] == 0.0));
    if diagonal {
        SVector::from_fn(|i, _| r[i] * gamma[(i, i)])
    } else {
        gamma.map(T::from) * r
    }
}

/// `D⁻¹` and whether `‖D‖²_F ‖D⁻¹‖²_F ≤ max_condition²` (the controller's acceptance test).
/// `K = 1, 2` by the adjugate (no branch), larger `K` by [`linalg::solve`] (its pivot choices
/// are branches a trace records).
fn inverse_with_condition<T: MinMax, const K: usize>(
    d: &SMatrix<T, K, K>,
    max_condition: f64,
) -> (SMatrix<T, K, K>, bool) {
    let inv = match K {
        1 => SMatrix::from_fn(|_, _| d[(0, 0)].recip()),
        2 => {
            let r = (d[(0, 0)] * d[(1, 1)] - d[(0, 1)] * d[(1, 0)]).recip();
            let adj = [[d[(1, 1)], -d[(0, 1)]], [-d[(1, 0)], d[(0, 0)]]];
            SMatrix::from_fn(|i, j| adj[i][j] * r)
        }
        _ => match linalg::solve(d, &SMatrix::<T, K, K>::identity()) {
            Some(inv) => inv,
            None => return (SMatrix::zeros(), false),
        },
    };
    let sq = |m: &SMatrix<T, K, K>| m.iter().fold(T::zero(), |s, v| s + *v * *v);
    let cond_sq = sq(d) * sq(&inv);
    (inv, cond_sq <= T::from(max_condition * max_condition))
}
