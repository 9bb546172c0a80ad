//! The robust adaptive feedback-linearizing tracking controller, eqs. (13)–(22), with the
//! per-step algorithm of spec S-6 and the safeguards of spec S-7.

use nalgebra::{SMatrix, SVector};
use pfaff_model::{MinMax, OutputMap, ParameterizedModel, Regressor, Scalar, split_state};

use crate::{
    AdLie, AdaptiveLaw, ControlError, LieDerivatives, LieSource, MechanicalLie, Reference,
    ReferenceSample, TrackingGains, check_finite, invert_decoupling,
};

/// Which error drives the adaptive law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AdaptationError {
    /// `ε = ė + α e` (eq. 22), as printed.
    Paper,
    /// `ε = (ė − ζ̇) + α (e − ζ)` with `ζ̈ + β₁ ζ̇ + β₂ ζ = D̂ (u_sat − u_cmd)` (spec S-7.2): the
    /// saturation mismatch is filtered out of the error the gradient law sees.
    #[default]
    SaturationAware,
}

/// Controller settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig<const K: usize, const P: usize> {
    /// `β₁`, `β₂`, `α`.
    pub gains: TrackingGains<K>,
    /// The adaptive law.
    pub law: AdaptiveLaw<P>,
    /// Component-wise input limits `|u_a,i| ≤ u_max,i` (`None`: no saturation).
    pub u_max: Option<SVector<f64, K>>,
    /// The adaptation error.
    pub error: AdaptationError,
    /// Largest accepted Frobenius condition estimate of `D̂` before
    /// [`ControlError::SingularDecoupling`].
    pub max_condition: f64,
}

impl<const K: usize, const P: usize> ControllerConfig<K, P> {
    /// Validates `u_max` (finite, > 0) and `max_condition` (> 1).
    pub fn validate(&self) -> Result<(), ControlError> {
        if let Some(u) = &self.u_max
            && let Some((i, v)) = u
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(ControlError::InvalidGain {
                name: format!("u_max[{i}]"),
                reason: format!("{v} must be finite and > 0"),
            });
        }
        if self.max_condition.is_nan() || self.max_condition <= 1.0 {
            return Err(ControlError::InvalidGain {
                name: "max_condition".into(),
                reason: format!("{} must be > 1", self.max_condition),
            });
        }
        Ok(())
    }
}

/// Everything one control step computed (spec S-6 steps 2–5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlStep<const K: usize, const P: usize> {
    /// The reference at this step.
    pub reference: ReferenceSample<K>,
    /// `h`, `ẏ = L_f h`, `L_f²ĥ`, `D̂` at the measured state and `θ̂` (eq. 15).
    pub lie_hat: LieDerivatives<K, K>,
    /// `e = y − y_r`.
    pub e: SVector<f64, K>,
    /// `ė = ẏ − ẏ_r`.
    pub e_dot: SVector<f64, K>,
    /// `η` (eq. 20).
    pub eta: SVector<f64, K>,
    /// `u_cmd = D̂⁻¹ (η − L_f²ĥ)` (eq. 14).
    pub ua_cmd: SVector<f64, K>,
    /// The applied input, `clip(u_cmd, ±u_max)`.
    pub ua_sat: SVector<f64, K>,
    /// `W(x, u_sat)` (eq. 19).
    pub w: SMatrix<f64, K, P>,
    /// The error fed to the adaptive law (eq. 22, or spec S-7.2).
    pub eps: SVector<f64, K>,
    /// `θ̂̇` (eq. 13).
    pub theta_hat_dot: SVector<f64, P>,
}

/// The certainty-equivalence part (eqs. 14, 20): `e`, `ė`, `η`, `u_cmd` from the Lie
/// derivatives at `θ̂` and the reference, for any scalar.
#[inline(always)]
pub fn certainty_equivalence<T: Scalar, const K: usize>(
    gains: &TrackingGains<K>,
    lie_hat: &LieDerivatives<K, K, T>,
    d_hat_inv: &SMatrix<T, K, K>,
    r: &ReferenceSample<K, T>,
) -> (SVector<T, K>, SVector<T, K>, SVector<T, K>, SVector<T, K>) {
    let e = lie_hat.h - r.y;
    let e_dot = lie_hat.lie_f_h - r.y_dot;
    // η = ÿ_r + β₁ (ẏ_r − ẏ) + β₂ (y_r − y)  (eq. 20)
    let eta = r.y_ddot
        - gains.beta1().map(T::from).component_mul(&e_dot)
        - gains.beta2().map(T::from).component_mul(&e);
    let ua_cmd = d_hat_inv * (eta - lie_hat.lie_f2_h);
    (e, e_dot, eta, ua_cmd)
}

/// What one control step computes before the state update (spec S-6 steps 2–4), in the
/// scalar `T`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Equations<T, const K: usize, const P: usize> {
    pub(crate) lie_hat: LieDerivatives<K, K, T>,
    pub(crate) e: SVector<T, K>,
    pub(crate) e_dot: SVector<T, K>,
    pub(crate) eta: SVector<T, K>,
    pub(crate) ua_cmd: SVector<T, K>,
    pub(crate) ua_sat: SVector<T, K>,
    pub(crate) w: SMatrix<T, K, P>,
    pub(crate) eps: SVector<T, K>,
    pub(crate) theta_hat_dot: SVector<T, P>,
}

/// The one implementation of the control step's equations, shared by
/// [`AdaptiveController`] (`T = f64`) and [`crate::control_step_generic`] (any scalar, traced
/// for generated code): from the Lie derivatives at `θ̂` and `J S` (`mech`: eqs. 11, 12, 15,
/// from the controller's [`LieSource`] or the mechanical engine), `e`, `ė`, `η` and
/// `u_cmd = D̂⁻¹ (η − L_f²ĥ)` (eqs. 14, 20), the saturation `clip(u_cmd, ±u_max)`, `W` at the
/// applied input (eq. 19), the adaptation error (eq. 22 or spec S-7.2) and `θ̂̇` (eq. 13).
///
/// The caller supplies the three numerical kernels that differ between a checked `f64` loop
/// and a traceable step: `invert` (`D̂⁻¹`, or the caller's error), `regress` (`W` from `u_sat`
/// and `J S`: the user's [`Regressor`] or AD in the step's scalar) and `rate` (the adaptive
/// law's rate: [`AdaptiveLaw::rate`] or [`AdaptiveLaw::rate_generic`]).
#[inline(always)]
#[expect(
    clippy::too_many_arguments,
    reason = "the step's inputs and its three kernels"
)]
pub(crate) fn step_equations<T, E, const K: usize, const P: usize>(
    mech: MechanicalLie<K, K, T>,
    config: &ControllerConfig<K, P>,
    theta_hat: &SVector<T, P>,
    (zeta, zeta_dot): (&SVector<T, K>, &SVector<T, K>),
    reference: &ReferenceSample<K, T>,
    invert: impl FnOnce(&SMatrix<T, K, K>) -> Result<SMatrix<T, K, K>, E>,
    regress: impl FnOnce(&SVector<T, K>, &SMatrix<T, K, K>) -> SMatrix<T, K, P>,
    rate: impl FnOnce(&SMatrix<T, K, P>, &SVector<T, K>, &SVector<T, P>) -> SVector<T, P>,
) -> Result<Equations<T, K, P>, E>
where
    T: MinMax,
{
    let lie_hat = mech.lie;
    let d_hat_inv = invert(&lie_hat.decoupling)?;
    let (e, e_dot, eta, ua_cmd) =
        certainty_equivalence(&config.gains, &lie_hat, &d_hat_inv, reference);
    // clip(u_cmd, ±u_max): `MinMax` keeps a NaN (refused by the f64 caller's finiteness test).
    let ua_sat = match &config.u_max {
        Some(u) => ua_cmd.zip_map(u, |c, m| c.max_of(T::from(-m)).min_of(T::from(m))),
        None => ua_cmd,
    };
    let w = regress(&ua_sat, &mech.js);
    let alpha = config.gains.alpha().map(T::from);
    let eps = match config.error {
        AdaptationError::Paper => e_dot + alpha.component_mul(&e),
        AdaptationError::SaturationAware => (e_dot - zeta_dot) + alpha.component_mul(&(e - zeta)),
    };
    let theta_hat_dot = rate(&w, &eps, theta_hat);
    Ok(Equations {
        lie_hat,
        e,
        e_dot,
        eta,
        ua_cmd,
        ua_sat,
        w,
        eps,
        theta_hat_dot,
    })
}

/// One Euler step of the saturation filter `ζ̈ + β₁ ζ̇ + β₂ ζ = D̂ (u_sat − u_cmd)` (spec
/// S-7.2), for any scalar: `(ζ + dt ζ̇, ζ̇ + dt ζ̈)`.
#[inline(always)]
pub(crate) fn zeta_step<T: Scalar, const K: usize>(
    gains: &TrackingGains<K>,
    d_hat: &SMatrix<T, K, K>,
    (ua_sat, ua_cmd): (&SVector<T, K>, &SVector<T, K>),
    (zeta, zeta_dot): (&SVector<T, K>, &SVector<T, K>),
    dt: T,
) -> (SVector<T, K>, SVector<T, K>) {
    let zeta_ddot = d_hat * (ua_sat - ua_cmd)
        - gains.beta1().map(T::from).component_mul(zeta_dot)
        - gains.beta2().map(T::from).component_mul(zeta);
    (zeta + zeta_dot * dt, zeta_dot + zeta_ddot * dt)
}

/// The adaptive tracking controller of eq. (13) for a [`ParameterizedModel`] with output
/// `h(q)` and a [`Regressor`], state `x = [q; v]` (`NX = N + K`).
///
/// The Lie derivatives at `θ̂` (eq. 15) come from `L`, a [`LieSource`]: by default [`AdLie`]
/// (forward AD on the model and output); [`Self::with_lie_source`] sets another (generated
/// code for a robot fixed at build time).
///
/// State: `θ̂` and the saturation filter `(ζ, ζ̇)`. [`Self::step`] performs spec S-6 steps 2–5
/// (measure → control → W at the applied input → error → `θ̂` update and projection) and
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct AdaptiveController<
    'a,
    Mdl,
    H,
    Reg,
    const N: usize,
    const K: usize,
    const P: usize,
    const NX: usize,
    L = AdLie,
> {
    model: &'a Mdl,
    output: &'a H,
    regressor: Reg,
    lie: L,
    config: ControllerConfig<K, P>,
    theta_hat: SVector<f64, P>,
    zeta: SVector<f64, K>,
    zeta_dot: SVector<f64, K>,
}

impl<'a, Mdl, H, Reg, const N: usize, const K: usize, const P: usize, const NX: usize>
    AdaptiveController<'a, Mdl, H, Reg, N, K, P, NX>
where
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, K>,
    Reg: Regressor<NX, K, K, P>,
{
    /// A controller starting from `θ̂(0) = theta_hat0`. Settings are validated; an initial
    /// estimate outside the law's projection box is an error (it is not silently projected).
    pub fn new(
        model: &'a Mdl,
        output: &'a H,
        regressor: Reg,
        config: ControllerConfig<K, P>,
        theta_hat0: SVector<f64, P>,
    ) -> Result<Self, ControlError> {
        const { assert!(NX == N + K, "state size must be N + K") };
        config.validate()?;
        check_finite("theta_hat0", &theta_hat0)?;
        if let Some(p) = config.law.projection()
            && p.apply(&theta_hat0) != theta_hat0
        {
            return Err(ControlError::InvalidGain {
                name: "theta_hat0".into(),
                reason: "the initial estimate lies outside the projection box".into(),
            });
        }
        Ok(Self {
            model,
            output,
            regressor,
            lie: AdLie,
            config,
            theta_hat: theta_hat0,
            zeta: SVector::zeros(),
            zeta_dot: SVector::zeros(),
        })
    }

    /// A controller resuming from a state: `θ̂` and the saturation filter `(ζ, ζ̇)` (e.g. of
    /// another implementation of the same step). The checks of [`Self::new`], and `ζ`, `ζ̇`
    /// must be finite.
    pub fn with_state(
        model: &'a Mdl,
        output: &'a H,
        regressor: Reg,
        config: ControllerConfig<K, P>,
        theta_hat: SVector<f64, P>,
        zeta: SVector<f64, K>,
        zeta_dot: SVector<f64, K>,
    ) -> Result<Self, ControlError> {
        check_finite("zeta", &zeta)?;
        check_finite("zeta_dot", &zeta_dot)?;
        let mut c = Self::new(model, output, regressor, config, theta_hat)?;
        c.zeta = zeta;
        c.zeta_dot = zeta_dot;
        Ok(c)
    }
}

impl<'a, Mdl, H, Reg, const N: usize, const K: usize, const P: usize, const NX: usize, L>
    AdaptiveController<'a, Mdl, H, Reg, N, K, P, NX, L>
where
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, K>,
    Reg: Regressor<NX, K, K, P>,
    L: LieSource<Mdl, H, N, K, P>,
{
    /// The same controller (settings and state) with its Lie derivatives at `θ̂` taken from
    /// `lie` instead (e.g. generated code for a robot fixed at build time); everything else in
    /// the step is unchanged.
    pub fn with_lie_source<L2: LieSource<Mdl, H, N, K, P>>(
        self,
        lie: L2,
    ) -> AdaptiveController<'a, Mdl, H, Reg, N, K, P, NX, L2> {
        AdaptiveController {
            model: self.model,
            output: self.output,
            regressor: self.regressor,
            lie,
            config: self.config,
            theta_hat: self.theta_hat,
            zeta: self.zeta,
            zeta_dot: self.zeta_dot,
        }
    }

    /// The source of the Lie derivatives at `θ̂`.
    pub fn lie_source(&self) -> &L {
        &self.lie
    }

    /// `θ̂`.
    pub fn theta_hat(&self) -> &SVector<f64, P> {
        &self.theta_hat
    }

    /// The saturation filter state `(ζ, ζ̇)` (spec S-7.2).
    pub fn zeta(&self) -> (&SVector<f64, K>, &SVector<f64, K>) {
        (&self.zeta, &self.zeta_dot)
    }

    /// The settings.
    pub fn config(&self) -> &ControllerConfig<K, P> {
        &self.config
    }

    /// Evaluates one step at measured state `xm` without changing the controller's state.
    #[inline(always)]
    pub fn evaluate<R: Reference<K>>(
        &self,
        t: f64,
        xm: &SVector<f64, NX>,
        reference: &R,
    ) -> Result<ControlStep<K, P>, ControlError> {
        let mut unused = (self.theta_hat, self.zeta, self.zeta_dot);
        self.run(t, xm, reference, None, &mut unused)
    }

    /// One controller period of length `dt` (finite and > 0, else [`ControlError::InvalidGain`]
    /// naming `dt`, with the state unchanged): [`Self::evaluate`], then `θ̂ ← θ̂ + dt θ̂̇` with
    /// projection, and (sat-aware) one Euler step of the `ζ` filter. The returned `ua_sat` is
    /// to be held over the period (zero-order hold).
    #[inline(always)]
    pub fn step<R: Reference<K>>(
        &mut self,
        t: f64,
        xm: &SVector<f64, NX>,
        reference: &R,
        dt: f64,
    ) -> Result<ControlStep<K, P>, ControlError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid_period(dt));
        }
        let mut next = (self.theta_hat, self.zeta, self.zeta_dot);
        let result = self.run(t, xm, reference, Some(dt), &mut next);
        (self.theta_hat, self.zeta, self.zeta_dot) = next;
        result
    }

    /// [`Self::evaluate`], and with `dt` the state after the period written to `next` (left
    /// as it is on an error). The step is built once, as the last expression, so that it is
    /// written straight into the caller's result: building it first and updating the state
    /// from it afterwards made the optimizer copy the ~400-byte step once more (a `memcpy`
    /// of 376 bytes, measured: 70 of ~920 instructions per WMR step, and a store-forwarding
    /// stall on top).
    #[inline(always)]
    fn run<R: Reference<K>>(
        &self,
        t: f64,
        xm: &SVector<f64, NX>,
        reference: &R,
        dt: Option<f64>,
        next: &mut (SVector<f64, P>, SVector<f64, K>, SVector<f64, K>),
    ) -> Result<ControlStep<K, P>, ControlError> {
        if !all_finite([xm.as_slice()]) {
            return failed(non_finite_input("measured state", xm));
        }
        let r = reference.sample(t);
        let (q, v) = split_state::<f64, N, K, NX>(xm);
        let law = &self.config.law;
        let mech = self
            .lie
            .mechanical_lie(self.model, self.output, &self.theta_hat, &q, &v);
        let eq = match step_equations::<f64, ControlError, K, P>(
            mech,
            &self.config,
            &self.theta_hat,
            (&self.zeta, &self.zeta_dot),
            &r,
            // The three kernels are forced inline. Left to itself, LLVM kept the inversion and
            // the rate as calls on the step's critical path (arguments and results through
            // memory, every live register spilled around them): the WMR step took ≈ 10 % longer
            // (`examples/casadi_pair.rs`, 2026-12-24). Inlining changes no arithmetic.
            #[inline(always)]
            |d| invert_decoupling_hot(d, "D_hat", self.config.max_condition),
            #[inline(always)]
            |ua_sat, js| {
                self.regressor
                    .regressor_with_output_jacobian(xm, ua_sat, js)
            },
            #[inline(always)]
            |w, eps, th| law.rate(w, eps, th),
        ) {
            Ok(eq) => eq,
            Err(e) => return failed(e),
        };
        // One test for u_cmd (an infinite one would be clipped to a finite u_sat), θ̂̇ and W
        // (W only where a finite θ̂̇ does not already prove it finite); the error names the
        // first of them that is not finite.
        let finite = if law.rate_reflects_every_regressor_entry() {
            all_finite([eq.ua_cmd.as_slice(), eq.theta_hat_dot.as_slice()])
        } else {
            all_finite([
                eq.ua_cmd.as_slice(),
                eq.theta_hat_dot.as_slice(),
                eq.w.as_slice(),
            ])
        };
        if !finite {
            return failed(ControlError::NonFinite {
                what: if all_finite([eq.ua_cmd.as_slice()]) {
                    "adaptation rate theta_hat_dot (or W)"
                } else {
                    "ua_cmd"
                },
            });
        }
        if let Some(dt) = dt {
            next.0 = law.update(&self.theta_hat, &eq.theta_hat_dot, dt);
            if self.config.error == AdaptationError::SaturationAware {
                (next.1, next.2) = zeta_step(
                    &self.config.gains,
                    &eq.lie_hat.decoupling,
                    (&eq.ua_sat, &eq.ua_cmd),
                    (&self.zeta, &self.zeta_dot),
                    dt,
                );
            }
        }
        Ok(ControlStep {
            reference: r,
            lie_hat: eq.lie_hat,
            e: eq.e,
            e_dot: eq.e_dot,
            eta: eq.eta,
            ua_cmd: eq.ua_cmd,
            ua_sat: eq.ua_sat,
            w: eq.w,
            eps: eq.eps,
            theta_hat_dot: eq.theta_hat_dot,
        })
    }
}

/// The error for a controller period `dt` that is not finite and positive (it would make `θ̂`
/// and `ζ` non-finite or run them backwards).
#[cold]
#[inline(never)]
fn invalid_period(dt: f64) -> ControlError {
    ControlError::InvalidGain {
        name: "dt".into(),
        reason: format!("the controller period {dt} must be finite and > 0"),
    }
}

/// Whether every value of the slices is finite: `|x| < ∞` per entry (false for `±∞` and NaN),
/// the answers combined by `&`, one branch for all. The comparisons are independent and the
/// `&` is a tree of one-cycle mask operations, so the test adds little latency after the last
/// value it reads (`θ̂̇`, at the end of the step's dependency chain). It replaced `Σ x · 0 == 0`
/// (fewer instructions, but a chain of dependent additions): the WMR step at fixed inputs took
/// ≈ 3.5 ns less, ≈ 1.5 ns with `θ̂` carried (`examples/casadi_pair.rs`, 2026-12-24).
#[inline(always)]
fn all_finite<const S: usize>(slices: [&[f64]; S]) -> bool {
    let mut ok = true;
    for chunk in slices {
        for v in chunk {
            ok &= v.abs() < f64::INFINITY;
        }
    }
    ok
}

/// `Err(e)`, out of line. Every error exit of [`AdaptiveController::evaluate`] goes through
/// here so that the result is written by a call, not by stores the optimizer would merge with
/// the `Ok` path's: that merge built the ~400-byte step in a staging area and copied it (two
/// extra moves, ~90 instructions per WMR step).
#[cold]
#[inline(never)]
fn failed<const K: usize, const P: usize>(
    e: ControlError,
) -> Result<ControlStep<K, P>, ControlError> {
    Err(e)
}

/// The [`check_finite`] error for a vector known to hold a non-finite entry (the cold path of
/// [`AdaptiveController::evaluate`]).
#[cold]
#[inline(never)]
fn non_finite_input<const R: usize>(what: &'static str, x: &SVector<f64, R>) -> ControlError {
    match check_finite(what, x) {
        Err(e) => e,
        // Unreachable for the callers (they checked), but never panic: report a generic error.
        Ok(()) => ControlError::NonFinite { what },
    }
}

/// [`invert_decoupling`] for the control loop: the same result up to rounding, the same
/// acceptance test (`‖D‖_F ‖D⁻¹‖_F ≤ max_condition` after scaling) and, on every path that is
/// not plainly accepted, exactly [`invert_decoupling`]'s answer, because it is called there.
///
/// The difference is the scaling: `D` is scaled by the power of two `2⁻ᵉ` just below its
/// largest entry instead of by the entry itself. Multiplying by a power of two is exact, so
/// the two divisions per entry (`D / s`, then `D̂⁻¹ / s`) become multiplications that are
/// off the critical path; on the WMR step this removed ~60 % of the inversion's time. A
/// `2 × 2` `D` whose `‖D‖²_F` lies in [`UNSCALED_NORM_SQ`] is not scaled at all (the same
/// test on `D` itself), which also takes the scaling off the critical path.
#[inline(always)]
fn invert_decoupling_hot<const K: usize>(
    d: &SMatrix<f64, K, K>,
    which: &'static str,
    max_condition: f64,
) -> Result<SMatrix<f64, K, K>, ControlError> {
    // K = 2 with ‖D‖²_F in [2⁻⁵⁰⁰, 2⁵⁰⁰] (every D̂ of the robots here): no product below can
    // overflow, and a determinant that passes the test is normal, so D is inverted as it is.
    // Scaling by a power of two is exact, so it would change the rounding only of products
    // that are subnormal in one of the two forms; it would lengthen the step's critical path
    // (the largest entry, its exponent, the scaled copy: the WMR step went from 181 to 147
    // cycles in `llvm-mca`'s model of one step, and measured ~2 ns, 2.5 %, faster). A NaN
    // norm fails the range test and takes the scaled path, which reports it.
    if K == 2
        && (UNSCALED_NORM_SQ.0..=UNSCALED_NORM_SQ.1).contains(&d.norm_squared())
        && let Some(inv) = inverse2_accepted(d, max_condition)
    {
        return Ok(inv);
    }
    // The exponent of the largest |entry|, by plain comparisons (one `maxsd` each: `amax`'s
    // NaN handling was 29 instructions for the 2 × 2 D̂, an integer maximum of the bit
    // patterns 39 without 64-bit vector compares). A NaN entry is passed over here, but it
    // makes `det`/`norm_sq` (K = 2) or the inverse and its norm NaN, which the tests below
    // do not accept, so it reaches the general path like an infinite one (exponent 0x7ff).
    let largest = d
        .iter()
        .fold(0.0_f64, |m, x| if x.abs() > m { x.abs() } else { m });
    let exponent = (largest.to_bits() >> 52) & 0x7ff;
    // Normal, finite scales with an exactly representable normal 2^-e (else: the general path,
    // which also reports a zero or non-finite D).
    if (1..0x7fe).contains(&exponent) {
        let down = f64::from_bits((0x7fe - exponent) << 52);
        let unit = d * down;
        if K == 2 {
            if let Some(inv_unit) = inverse2_accepted(&unit, max_condition) {
                return Ok(inv_unit * down);
            }
        } else if let Some(inv_unit) = unit.try_inverse() {
            let cond_sq = unit.norm_squared() * inv_unit.norm_squared();
            if cond_sq <= max_condition * max_condition {
                return Ok(inv_unit * down);
            }
        }
    }
    invert_decoupling_cold(d, which, max_condition)
}

/// The range of `‖D‖²_F` in which [`invert_decoupling_hot`] inverts a `2 × 2` `D` unscaled:
/// `[2⁻⁵⁰⁰, 2⁵⁰⁰]`, so every entry is below `2²⁵⁰` (no product overflows) and an accepted
/// `|det D| ≥ ‖D‖²_F / max_condition` is either normal or refused by the `MIN_POSITIVE` test.
const UNSCALED_NORM_SQ: (f64, f64) = (
    f64::from_bits((1023 - 500) << 52),
    f64::from_bits((1023 + 500) << 52),
);

/// `U⁻¹` of a `2 × 2` matrix `U` (the scaled `D̂`, whose largest entry lies in `[1, 2)`, or
/// `D̂` itself when `‖D̂‖²_F` lies in [`UNSCALED_NORM_SQ`]), if it
/// passes [`invert_decoupling`]'s condition test with room to spare; `None` sends the caller
/// to the reference path, which then gives its exact answer (including every error).
///
/// For `K = 2` the adjugate has the same Frobenius norm as `U`, so
/// `‖U‖_F ‖U⁻¹‖_F = ‖U‖²_F / |det U|` and the test `≤ max_condition` needs one product, no
/// second norm; the inverse is the adjugate times one reciprocal (nalgebra's `try_inverse`
/// divides each entry). Accepted only when `|det U|` is a normal number and the estimate is
/// below the limit by a relative `1e-12`, far more than the rounding of either computation,
/// so an input is never accepted here that the reference would reject.
#[inline(always)]
fn inverse2_accepted<const K: usize>(
    u: &SMatrix<f64, K, K>,
    max_condition: f64,
) -> Option<SMatrix<f64, K, K>> {
    let (a, b, c, d) = (u[(0, 0)], u[(0, 1)], u[(1, 0)], u[(1, 1)]);
    let det = a * d - c * b;
    let norm_sq = u.norm_squared();
    let abs_det = det.abs();
    // A NaN entry (which `amax` may pass over) makes `det` or `norm_sq` NaN: not accepted.
    if abs_det >= f64::MIN_POSITIVE && norm_sq <= (max_condition * (1.0 - 1e-12)) * abs_det {
        let r = 1.0 / det;
        let mut inv = SMatrix::<f64, K, K>::zeros();
        inv[(0, 0)] = d * r;
        inv[(0, 1)] = -b * r;
        inv[(1, 0)] = -c * r;
        inv[(1, 1)] = a * r;
        Some(inv)
    } else {
        None
    }
}

#[cold]
#[inline(never)]
fn invert_decoupling_cold<const K: usize>(
    d: &SMatrix<f64, K, K>,
    which: &'static str,
    max_condition: f64,
) -> Result<SMatrix<f64, K, K>, ControlError> {
    invert_decoupling(d, which, max_condition)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    /// The loop's inversion against the reference [`invert_decoupling`]: the same inverse to
    /// rounding on well-posed inputs across scales, and the identical error on every input
    /// that is not plainly accepted (zero, singular, ill-conditioned, non-finite, subnormal).
    #[test]
    fn hot_inversion_matches_the_reference() {
        let base = Matrix2::new(1.0, 0.3, 0.2, -0.8);
        // Both edges of the unscaled range `UNSCALED_NORM_SQ`: ‖base‖²_F = 1.77, so the scales
        // 2⁻²⁵⁰ and 2²⁴⁹ put ‖D‖²_F just inside it, 2⁻²⁵¹ and 2²⁵⁰ just outside.
        let edges = [
            2f64.powi(-251),
            2f64.powi(-250),
            2f64.powi(249),
            2f64.powi(250),
        ];
        let scales = [1e-300, 1e-200, 1e-20, 3e-3, 1.0, 7.0, 1e20, 1e200, 1e300];
        for scale in scales.into_iter().chain(edges) {
            let d = base * scale;
            let a = invert_decoupling_hot(&d, "D", 1e12).unwrap();
            let b = invert_decoupling(&d, "D", 1e12).unwrap();
            assert!(
                (a - b).amax() <= 4.0 * f64::EPSILON * b.amax(),
                "scale {scale}"
            );
            // And it is an inverse (independent of both implementations).
            assert!(
                (a * d - Matrix2::identity()).amax() < 1e-14,
                "scale {scale}"
            );
        }
        let rejected = [
            Matrix2::zeros(),
            Matrix2::new(1.0, 2.0, 2.0, 4.0),
            Matrix2::new(1.0, 0.0, 0.0, 1e-13),
            Matrix2::new(f64::NAN, 0.0, 0.0, 1.0),
            Matrix2::new(f64::INFINITY, 0.0, 0.0, 1.0),
            Matrix2::new(1e-310, 0.0, 0.0, 2e-310),
        ];
        for d in rejected {
            let a = invert_decoupling_hot(&d, "D", 1e12);
            let b = invert_decoupling(&d, "D", 1e12);
            match (a, b) {
                (Err(ea), Err(eb)) => assert_eq!(format!("{ea:?}"), format!("{eb:?}")),
                // (A subnormal D is "accepted" by the reference with an infinite inverse; the
                // controller then reports the non-finite u_cmd. Same answer from both.)
                (Ok(ia), Ok(ib)) => assert!(
                    ia.iter()
                        .zip(ib.iter())
                        .all(|(x, y)| x == y || (x - y).abs() <= 4.0 * f64::EPSILON * y.abs()),
                    "{d}: {ia} vs {ib}"
                ),
                (a, b) => panic!("{d}: hot {a:?} vs reference {b:?}"),
            }
        }
    }
}
