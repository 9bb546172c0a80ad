//! The full model, eq. (1) itself in `q`-space with the constraint forces `λ`, against the
//! reduced model (5)–(8): a numerical check of the reduction that any
//! [`PfaffianSystem`] + [`Actuator`] can run.
//!
//! **Full model.** State `(q, q̇)`, `2N` numbers. Eq. (1) with the velocity constraints (2)
//! is an index-2 DAE in `(q, q̇, λ)`; it is index-reduced by differentiating (2) once, and
//! solved for `q̈` and `λ` by [`pfaff_model::constrained_acceleration_stabilized`]:
//!
//! ```text
//! M q̈ + C q̇ + G + d = B τ − Aᵀ λ,        A q̈ + Ȧ q̇ + 2α A q̇ = 0
//! ```
//!
//! (`α = 0` unless [`Stabilization::Baumgarte`]).
//!
//! **Stabilization** ([`Stabilization`]): by default, **projection** of `q̇` onto the
//! constraint manifold after every RK4 step, `q̇ ← q̇ − M⁻¹ Aᵀ (A M⁻¹ Aᵀ)⁻¹ A q̇`
//! ([`pfaff_model::project_velocity`], the closest admissible velocity in the kinetic-energy
//! metric). It leaves the RK4 stages untouched, so the step keeps its fourth order, and
//! removes the drift the step left. Baumgarte stabilization (`A q̈ + Ȧ q̇ + 2α A q̇ = 0`) and
//! no stabilization are available as options. Measured (docs/model.md, "Constraint forces and
//! the full model"; `examples/full_vs_reduced.rs`): with RK4, Baumgarte at `α = 10 s⁻¹` leaves a
//! larger drift than projection on every robot and step tried, and on the car and trailers a
//! larger one than no stabilization at all (its `2α A q̇` term also acts at the RK4 stages,
//! which are off the manifold); without stabilization the drift stays small over 100 s but
//! is not removed.
//!
//! The constraints of the robots here (WMR, car, trailers) are nonholonomic, so there is no
//! position-level invariant to drift; the position-level check is the comparison of `q` with
//! the reduced run.
//!
//! **Actuators.** `τ = K_u u_a − K_v v` (eq. 6) needs the pseudo-velocities; the full model
//! takes them from its own state, `v = (Sᵀ S)⁻¹ Sᵀ q̇` (exact when `A q̇ = 0`).
//!
//! **Reduced model.** `x = [q; v]`, `ẋ = f(x) + g(x) u_a + ξ(x, t)` of [`Reduced`] (eq. 8),
//! `ξ = [0; −M₂⁻¹ Sᵀ d]`.
//!
//! Both are integrated with the same classical RK4 and the same fixed step; the input is a
//! function `u_a(t, q, v)` evaluated at every stage of either run, so open- and closed-loop
//! inputs both work.

use nalgebra::SVector;
use pfaff_model::{
    Actuator, ControlAffine, Disturbance, PfaffianSystem, constrained_acceleration_stabilized,
    join_state, linalg, project_velocity, split_state,
};

use crate::{ControlError, Reduced};

/// How the full model keeps the velocity constraint `A q̇ = 0` (eq. 2) against integration
/// error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stabilization {
    /// None: only the differentiated constraint `A q̈ + Ȧ q̇ = 0`; `A q̇` drifts with the
    /// integration error.
    None,
    /// Baumgarte: `A q̈ + Ȧ q̇ + 2α A q̇ = 0`, a violation decays like `e^{−2α t}`; `alpha` in
    /// 1/s, finite and `≥ 0`.
    Baumgarte {
        /// The rate `α`, 1/s.
        alpha: f64,
    },
    /// Projection of `q̇` onto `A(q) q̇ = 0` in the kinetic-energy metric after every step
    /// ([`pfaff_model::project_velocity`]). The default.
    Projection,
}

/// Time step, horizon and stabilization of a full-model run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullModelConfig {
    /// RK4 step, s (`> 0`, finite).
    pub dt: f64,
    /// Horizon, s (`≥ 0`, finite); `round(t_end / dt)` steps are taken.
    pub t_end: f64,
    /// Constraint stabilization.
    pub stabilization: Stabilization,
}

impl FullModelConfig {
    /// Step `dt` and horizon `t_end`, with [`Stabilization::Projection`].
    pub fn new(dt: f64, t_end: f64) -> Self {
        Self {
            dt,
            t_end,
            stabilization: Stabilization::Projection,
        }
    }

    /// The Baumgarte rate (0 unless [`Stabilization::Baumgarte`]).
    fn alpha(&self) -> f64 {
        match self.stabilization {
            Stabilization::Baumgarte { alpha } => alpha,
            Stabilization::None | Stabilization::Projection => 0.0,
        }
    }

    /// The number of steps, or [`ControlError::InvalidSetting`] naming the bad value.
    fn steps(&self) -> Result<usize, ControlError> {
        let bad = |name, value, requirement| ControlError::InvalidSetting {
            name,
            value,
            requirement,
        };
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(bad("dt", self.dt, "finite and > 0"));
        }
        if !(self.t_end.is_finite() && self.t_end >= 0.0) {
            return Err(bad("t_end", self.t_end, "finite and >= 0"));
        }
        let alpha = self.alpha();
        if !(alpha.is_finite() && alpha >= 0.0) {
            return Err(bad("alpha", alpha, "finite and >= 0"));
        }
        let steps = (self.t_end / self.dt).round();
        if steps > 1e8 {
            return Err(bad("t_end / dt", steps, "at most 1e8 steps"));
        }
        Ok(steps as usize)
    }
}

/// A full-model run: samples at `t_k = k dt`, `k = 0 … round(t_end/dt)`.
#[derive(Debug, Clone, PartialEq)]
pub struct FullModelRun {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// `q(t_k)`, each of length `N`.
    pub q: Vec<Vec<f64>>,
    /// `q̇(t_k)`, each of length `N`.
    pub q_dot: Vec<Vec<f64>>,
    /// `λ(t_k)` (eq. 1, sign as printed), each of length `M`: the constraint forces the
    /// integrator applies at the sample state under the input of that state.
    pub lambda: Vec<Vec<f64>>,
    /// The largest velocity-constraint violation `‖A(q) q̇‖₂` (eq. 2) along the run: over the
    /// samples, and with [`Stabilization::Projection`] over the end-of-step states *before*
    /// each projection (the drift one step leaves; the stored samples are projected).
    pub max_constraint_drift: f64,
}

/// A reduced-model run (eq. 8) on the same samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedRun {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// `q(t_k)`, each of length `N`.
    pub q: Vec<Vec<f64>>,
    /// Pseudo-velocities `v(t_k)`, each of length `K`.
    pub v: Vec<Vec<f64>>,
}

/// The full and the reduced run side by side, and how far apart they are.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The full model, eq. (1) in `q`-space.
    pub full: FullModelRun,
    /// The reduced model, eq. (8).
    pub reduced: ReducedRun,
    /// `max_k max_i |q_full − q_red|` (m or rad).
    pub max_q_difference: f64,
    /// `max_k max_i |q̇_full − S(q_red) v_red|` (m/s or rad/s).
    pub max_q_dot_difference: f64,
    /// The full run's `max ‖A q̇‖₂` (copied from [`FullModelRun::max_constraint_drift`]).
    pub max_constraint_drift: f64,
    /// `max_k max_j |λ_j|` along the full run.
    pub max_abs_lambda: f64,
}

/// `(Sᵀ S)⁻¹ Sᵀ q̇`: the pseudo-velocities of `q̇` (exact on the constraint manifold).
fn pseudo_velocities<Sys, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
) -> Option<SVector<f64, K>>
where
    Sys: PfaffianSystem<N, M, K>,
{
    let s = sys.null_space_basis(q);
    linalg::solve(&(s.transpose() * s), &(s.transpose() * q_dot))
}

fn non_finite_input<const R: usize>(
    what: &'static str,
    x: &SVector<f64, R>,
) -> Result<(), ControlError> {
    match x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(ControlError::NonFiniteInput { what, index, value }),
        None => Ok(()),
    }
}

/// Simulates eq. (1) itself: `(q, q̇)` with `q̈` and `λ` from
/// [`pfaff_model::constrained_acceleration_stabilized`] and the stabilization of
/// `config.stabilization`,
/// `τ = actuator.torque(u_a, v)` with `v = (Sᵀ S)⁻¹ Sᵀ q̇`, `u_a = input(t, q, v)`, the
/// disturbance `d(t, q, q̇)` on the left of eq. (1), classical RK4 with step `config.dt`.
///
/// # Errors
///
/// [`ControlError::InvalidSetting`] for a bad `dt`, `t_end` or Baumgarte `alpha`;
/// [`ControlError::NonFiniteInput`] for a non-finite `q0` or `q_dot0`;
/// [`ControlError::Model`] (with the time) if `M`, `A M⁻¹ Aᵀ` is singular or a model matrix or
/// the input is not finite along the run; [`ControlError::NonFinite`] if `Sᵀ S` is singular
/// or the state stops being finite.
pub fn simulate_full_model<Sys, Act, Dist, U, const N: usize, const M: usize, const K: usize>(
    sys: &Sys,
    actuator: &Act,
    disturbance: &Dist,
    q0: &SVector<f64, N>,
    q_dot0: &SVector<f64, N>,
    input: U,
    config: &FullModelConfig,
) -> Result<FullModelRun, ControlError>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    Dist: Disturbance<N>,
    U: Fn(f64, &SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    let steps = config.steps()?;
    non_finite_input("q0", q0)?;
    non_finite_input("q_dot0", q_dot0)?;
    let dt = config.dt;
    // (q̈, λ) at (t, q, q̇).
    let accel = |t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>| {
        let v = pseudo_velocities::<Sys, N, M, K>(sys, q, qd)
            .ok_or(ControlError::NonFinite { what: "(S^T S)^-1" })?;
        let u = input(t, q, &v);
        let tau = actuator.torque(&u, &v);
        let d = disturbance.disturbance(t, q, qd);
        constrained_acceleration_stabilized(sys, q, qd, &tau, &d, config.alpha())
            .map_err(|source| ControlError::Model { t, source })
    };
    let drift = |q: &SVector<f64, N>, qd: &SVector<f64, N>| (sys.constraint_matrix(q) * qd).norm();

    let mut run = FullModelRun {
        t: Vec::with_capacity(steps + 1),
        q: Vec::with_capacity(steps + 1),
        q_dot: Vec::with_capacity(steps + 1),
        lambda: Vec::with_capacity(steps + 1),
        max_constraint_drift: 0.0,
    };
    let (mut q, mut qd) = (*q0, *q_dot0);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let (a1, lambda) = accel(t, &q, &qd)?;
        run.t.push(t);
        run.q.push(q.iter().copied().collect());
        run.q_dot.push(qd.iter().copied().collect());
        run.lambda.push(lambda.iter().copied().collect());
        run.max_constraint_drift = run.max_constraint_drift.max(drift(&q, &qd));
        if k == steps {
            break;
        }
        let h = 0.5 * dt;
        let (q2, qd2) = (q + qd * h, qd + a1 * h);
        let (a2, _) = accel(t + h, &q2, &qd2)?;
        let (q3, qd3) = (q + qd2 * h, qd + a2 * h);
        let (a3, _) = accel(t + h, &q3, &qd3)?;
        let (q4, qd4) = (q + qd3 * dt, qd + a3 * dt);
        let (a4, _) = accel(t + dt, &q4, &qd4)?;
        q += (qd + qd2 * 2.0 + qd3 * 2.0 + qd4) * (dt / 6.0);
        qd += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        if !(q.iter().chain(qd.iter()).all(|x| x.is_finite())) {
            return Err(ControlError::NonFinite {
                what: "full-model state (q, q_dot)",
            });
        }
        if config.stabilization == Stabilization::Projection {
            run.max_constraint_drift = run.max_constraint_drift.max(drift(&q, &qd));
            qd = project_velocity(sys, &q, &qd)
                .map_err(|source| ControlError::Model { t: t + dt, source })?;
        }
    }
    Ok(run)
}

/// Simulates the reduced model (eq. 8) of [`Reduced`] on `x = [q; v]` (`NX = N + K`, checked
/// at compile time): `ẋ = f(x) + g(x) u_a + ξ(x, t)`, `ξ = [0; −M₂⁻¹ Sᵀ d(t, q, S v)]`,
/// `u_a = input(t, q, v)`, the same RK4 and step as [`simulate_full_model`].
///
/// # Errors
///
/// [`ControlError::InvalidSetting`], [`ControlError::NonFiniteInput`] as
/// [`simulate_full_model`]; [`ControlError::NonFinite`] if the state stops being finite
/// (e.g. a singular `M₂`).
pub fn simulate_reduced<
    Sys,
    Act,
    Dist,
    U,
    const N: usize,
    const M: usize,
    const K: usize,
    const NX: usize,
>(
    sys: &Sys,
    actuator: &Act,
    disturbance: &Dist,
    q0: &SVector<f64, N>,
    v0: &SVector<f64, K>,
    input: U,
    config: &FullModelConfig,
) -> Result<ReducedRun, ControlError>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    Dist: Disturbance<N>,
    U: Fn(f64, &SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    const { assert!(NX == N + K, "NX = N + K") };
    let steps = config.steps()?;
    non_finite_input("q0", q0)?;
    non_finite_input("v0", v0)?;
    let dt = config.dt;
    let reduced = Reduced::<Sys, Act, N, M, K>::new(sys, actuator);
    let rhs = |t: f64, x: &SVector<f64, NX>| -> Result<SVector<f64, NX>, ControlError> {
        let (q, v) = split_state::<f64, N, K, NX>(x);
        let u = input(t, &q, &v);
        non_finite_input("input u_a", &u)?;
        let qd = sys.null_space_basis(&q) * v;
        let d = disturbance.disturbance(t, &q, &qd);
        let xi = reduced
            .disturbance_field(x, &d)
            .ok_or(ControlError::NonFinite { what: "M2^-1 d2" })?;
        Ok(reduced.drift(x) + reduced.input_fields(x) * u + xi)
    };
    let mut run = ReducedRun {
        t: Vec::with_capacity(steps + 1),
        q: Vec::with_capacity(steps + 1),
        v: Vec::with_capacity(steps + 1),
    };
    let mut x: SVector<f64, NX> = join_state(q0, v0);
    for k in 0..=steps {
        let t = k as f64 * dt;
        run.t.push(t);
        run.q.push(x.fixed_rows::<N>(0).iter().copied().collect());
        run.v.push(x.fixed_rows::<K>(N).iter().copied().collect());
        if k == steps {
            break;
        }
        let h = 0.5 * dt;
        let k1 = rhs(t, &x)?;
        let k2 = rhs(t + h, &(x + k1 * h))?;
        let k3 = rhs(t + h, &(x + k2 * h))?;
        let k4 = rhs(t + dt, &(x + k3 * dt))?;
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFinite {
                what: "reduced state [q; v]",
            });
        }
    }
    Ok(run)
}

/// Runs the full model from `(q0, S(q0) v0)` and the reduced model from `[q0; v0]` under the
/// same input `u_a(t, q, v)`, disturbance, step and horizon, and reports how far apart they
/// are (see [`Comparison`]). Agreement to the integration error checks the reduction
/// (5)–(8) against eq. (1) itself.
///
/// # Errors
///
/// As [`simulate_full_model`] and [`simulate_reduced`].
pub fn compare_full_and_reduced<
    Sys,
    Act,
    Dist,
    U,
    const N: usize,
    const M: usize,
    const K: usize,
    const NX: usize,
>(
    sys: &Sys,
    actuator: &Act,
    disturbance: &Dist,
    q0: &SVector<f64, N>,
    v0: &SVector<f64, K>,
    input: U,
    config: &FullModelConfig,
) -> Result<Comparison, ControlError>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    Dist: Disturbance<N>,
    U: Fn(f64, &SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    non_finite_input("v0", v0)?;
    non_finite_input("q0", q0)?;
    let q_dot0 = sys.null_space_basis(q0) * v0;
    let full = simulate_full_model(sys, actuator, disturbance, q0, &q_dot0, &input, config)?;
    let reduced = simulate_reduced::<Sys, Act, Dist, _, N, M, K, NX>(
        sys,
        actuator,
        disturbance,
        q0,
        v0,
        &input,
        config,
    )?;
    let max_abs_diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let mut max_q_difference = 0.0_f64;
    let mut max_q_dot_difference = 0.0_f64;
    for k in 0..full.t.len() {
        max_q_difference = max_q_difference.max(max_abs_diff(&full.q[k], &reduced.q[k]));
        let q_red = SVector::<f64, N>::from_column_slice(&reduced.q[k]);
        let v_red = SVector::<f64, K>::from_column_slice(&reduced.v[k]);
        let qd_red = sys.null_space_basis(&q_red) * v_red;
        max_q_dot_difference =
            max_q_dot_difference.max(max_abs_diff(&full.q_dot[k], qd_red.as_slice()));
    }
    let max_abs_lambda = full
        .lambda
        .iter()
        .flatten()
        .fold(0.0_f64, |m, l| m.max(l.abs()));
    Ok(Comparison {
        max_constraint_drift: full.max_constraint_drift,
        max_q_difference,
        max_q_dot_difference,
        max_abs_lambda,
        full,
        reduced,
    })
}
