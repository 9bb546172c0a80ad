//! Adaptive laws: eq. (13) `θ̂̇ = Γ Wᵀ E₁ − Γ Σ θ̂` and its robust modifications (spec S-7).

use nalgebra::{SMatrix, SVector};
use pfaff_model::MinMax;

use crate::ControlError;

/// The robust modification term of the adaptive law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Modification<const P: usize> {
    /// `σ = 0`: the unmodified gradient law (the comparison law of the paper's ref. \[11\]).
    None,
    /// σ-modification (eq. 13): `− Γ Σ θ̂`, `Σ = diag(σ)`; the paper uses `Σ = σ I`.
    Sigma(SVector<f64, P>),
    /// Leakage towards a prior `θ₀`: `− Γ Σ (θ̂ − θ₀)` (spec S-7.3). Unlike [`Self::Sigma`]
    /// it biases `θ̂` towards `θ₀`, not towards 0: for the WMR `θ̂ → 0` is the singular
    /// direction of `D̂` (`det D̂ = −2 k₁² L θ̂₁ θ̂₃`), a prior with `θ₀₁, θ₀₃ > 0` is not.
    LeakageToPrior {
        /// `diag(Σ)`.
        sigma: SVector<f64, P>,
        /// The prior `θ₀`.
        prior: SVector<f64, P>,
    },
    /// Switching σ (Ioannou): `− σ_s Γ θ̂` with `σ_s = 0` for `‖θ̂‖ ≤ M₀`,
    /// `σ₀ (‖θ̂‖/M₀ − 1)` for `M₀ < ‖θ̂‖ ≤ 2M₀`, `σ₀` beyond.
    SwitchingSigma {
        /// `σ₀ > 0`.
        sigma0: f64,
        /// `M₀ > 0`, a bound expected to exceed `‖θ‖`.
        threshold: f64,
    },
    /// e₁-modification (Narendra–Annaswamy): `− ν ‖E₁‖ Γ θ̂`.
    E1 {
        /// `ν > 0`.
        nu: f64,
    },
}

impl<const P: usize> Modification<P> {
    /// σ-modification with `Σ = σ I` (the paper's eq. 13).
    pub fn sigma(sigma: f64) -> Self {
        Self::Sigma(SVector::repeat(sigma))
    }

    /// Leakage towards a prior with `Σ = σ I`: eq. (13)'s σ-term centred at `prior`,
    /// `− Γ σ (θ̂ − θ₀)` (what the simulator's `recommended` controller uses, `θ₀ = θ̂(0)`).
    pub fn sigma_to_prior(sigma: f64, prior: SVector<f64, P>) -> Self {
        Self::LeakageToPrior {
            sigma: SVector::repeat(sigma),
            prior,
        }
    }

    /// The leakage vector `ℓ` such that `θ̂̇ = Γ (Wᵀ E₁ − ℓ)`, for any scalar (one
    /// implementation for the controller and its traced form).
    #[inline(always)]
    fn leakage<T: MinMax, const NY: usize>(
        &self,
        theta_hat: &SVector<T, P>,
        eps: &SVector<T, NY>,
    ) -> SVector<T, P> {
        let c = |x: f64| T::from(x);
        match self {
            Self::None => SVector::zeros(),
            Self::Sigma(s) => s.map(T::from).component_mul(theta_hat),
            Self::LeakageToPrior { sigma, prior } => sigma
                .map(T::from)
                .component_mul(&(theta_hat - prior.map(T::from))),
            Self::SwitchingSigma { sigma0, threshold } => {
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
            Self::E1 { nu } => theta_hat * (norm(eps.as_slice()) * *nu),
        }
    }

    fn validate(&self) -> Result<(), ControlError> {
        let bad = |name: &str, reason: &str| {
            Err(ControlError::InvalidGain {
                name: name.into(),
                reason: reason.into(),
            })
        };
        let nonneg = |v: &SVector<f64, P>| v.iter().all(|s| s.is_finite() && *s >= 0.0);
        match self {
            Self::None => Ok(()),
            Self::Sigma(s) if !nonneg(s) => bad("sigma", "every entry must be finite and >= 0"),
            Self::LeakageToPrior { sigma, prior } => {
                if let Some(i) = sigma.iter().position(|s| !(s.is_finite() && *s >= 0.0)) {
                    return Err(ControlError::InvalidGain {
                        name: format!("sigma[{i}]"),
                        reason: format!(
                            "{} must be finite and >= 0 (leakage to a prior)",
                            sigma[i]
                        ),
                    });
                }
                if let Some(i) = prior.iter().position(|p| !p.is_finite()) {
                    return Err(ControlError::InvalidGain {
                        name: format!("prior[{i}]"),
                        reason: format!("{} is not finite (leakage to a prior)", prior[i]),
                    });
                }
                Ok(())
            }
            Self::SwitchingSigma { sigma0, threshold }
                if !(*sigma0 > 0.0
                    && sigma0.is_finite()
                    && *threshold > 0.0
                    && threshold.is_finite()) =>
            {
                bad(
                    "switching sigma",
                    "sigma0 and the threshold M0 must be finite and > 0",
                )
            }
            Self::E1 { nu } if !(*nu > 0.0 && nu.is_finite()) => {
                bad("nu", "must be finite and > 0")
            }
            _ => Ok(()),
        }
    }
}

/// Box bounds on `θ̂`, applied after every update (spec S-7.1: keeps `θ̂₁`, `θ̂₃` away from
/// zero so that `D̂` stays invertible). Use `±∞` for unbounded entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxProjection<const P: usize> {
    lower: SVector<f64, P>,
    upper: SVector<f64, P>,
}

impl<const P: usize> BoxProjection<P> {
    /// Bounds `lower ≤ θ̂ ≤ upper`; `lower_i ≤ upper_i`, no NaN.
    pub fn new(lower: SVector<f64, P>, upper: SVector<f64, P>) -> Result<Self, ControlError> {
        for i in 0..P {
            if lower[i].is_nan() || upper[i].is_nan() || lower[i] > upper[i] {
                return Err(ControlError::InvalidGain {
                    name: format!("projection[{i}]"),
                    reason: format!("need lower <= upper, got [{}, {}]", lower[i], upper[i]),
                });
            }
        }
        Ok(Self { lower, upper })
    }

    /// Only lower bounds (floors) on the listed entries, e.g. `[(0, 0.01), (2, 0.01)]`.
    pub fn floors(floors: &[(usize, f64)]) -> Result<Self, ControlError> {
        let mut lower = SVector::repeat(f64::NEG_INFINITY);
        for &(i, f) in floors {
            if i >= P {
                return Err(ControlError::InvalidGain {
                    name: format!("projection[{i}]"),
                    reason: format!("index out of range (P = {P})"),
                });
            }
            lower[i] = f;
        }
        Self::new(lower, SVector::repeat(f64::INFINITY))
    }

    /// Clamps `θ̂` into the box. A NaN entry stays NaN (it is not replaced by a bound).
    #[inline(always)]
    pub fn apply(&self, theta_hat: &SVector<f64, P>) -> SVector<f64, P> {
        theta_hat.zip_zip_map(&self.lower, &self.upper, |t, lo, hi| {
            t.max_of(lo).min_of(hi)
        })
    }

    /// The lower bounds.
    pub fn lower(&self) -> &SVector<f64, P> {
        &self.lower
    }
    /// The upper bounds.
    pub fn upper(&self) -> &SVector<f64, P> {
        &self.upper
    }
}

/// The adaptive law `θ̂̇ = Γ (Wᵀ E₁ − ℓ(θ̂, E₁))` (eq. 13 with a [`Modification`]), optional
/// dead-zone, normalization and projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveLaw<const P: usize> {
    gamma: SMatrix<f64, P, P>,
    /// `diag(Γ)` when `Γ` is diagonal (the multiplication is then `P` products, not `P²`).
    gamma_diagonal: Option<SVector<f64, P>>,
    modification: Modification<P>,
    projection: Option<BoxProjection<P>>,
    dead_zone: Option<f64>,
    normalization: Option<f64>,
    /// The per-step form, derived from the fields above by [`Self::specialize`] whenever one
    /// of them is set, so that `rate` and `update` test one flag instead of every option.
    fast: FastLaw<P>,
}

/// What [`AdaptiveLaw::rate`] and [`AdaptiveLaw::update`] need per step, decided once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FastLaw<const P: usize> {
    /// The law is eq. (13) itself: diagonal `Γ`, no dead-zone, no normalization, and the
    /// modification is `None` or a σ-term (`Sigma`, `LeakageToPrior`). Then
    /// `θ̂̇ = diag(Γ) ∘ (Wᵀ E₁ − σ ∘ (θ̂ − θ₀))` with the same operations, in the same order,
    /// as the general path (bit-identical results).
    plain: bool,
    /// `diag(Γ)` (meaningful when `plain`).
    gamma: SVector<f64, P>,
    /// `σ` (when `plain`; zero for [`Modification::None`], which is then not multiplied).
    sigma: SVector<f64, P>,
    /// Which σ-term: 0 none, 1 `σ ∘ θ̂`, 2 `σ ∘ (θ̂ − θ₀)`.
    leak: u8,
    /// `θ₀` for leakage to a prior.
    prior: SVector<f64, P>,
    /// The projection has a finite lower / upper bound on some entry (an infinite bound
    /// clamps nothing, so a box without finite upper bounds skips that half).
    lower: bool,
    upper: bool,
}

impl<const P: usize> AdaptiveLaw<P> {
    /// A law with adaptation gain `Γ` (symmetric positive definite, else
    /// [`ControlError::InvalidGain`]) and the given modification.
    pub fn new(
        gamma: SMatrix<f64, P, P>,
        modification: Modification<P>,
    ) -> Result<Self, ControlError> {
        if gamma.iter().any(|g| !g.is_finite()) {
            return Err(ControlError::InvalidGain {
                name: "Gamma".into(),
                reason: "has a non-finite entry".into(),
            });
        }
        if (gamma - gamma.transpose()).amax() > 1e-12 * gamma.amax() {
            return Err(ControlError::InvalidGain {
                name: "Gamma".into(),
                reason: "must be symmetric".into(),
            });
        }
        if gamma.cholesky().is_none() {
            return Err(ControlError::InvalidGain {
                name: "Gamma".into(),
                reason: "must be positive definite".into(),
            });
        }
        modification.validate()?;
        let is_diagonal = (0..P).all(|i| (0..P).all(|j| i == j || gamma[(i, j)] == 0.0));
        let gamma_diagonal = is_diagonal.then(|| gamma.diagonal());
        Ok(Self {
            gamma,
            gamma_diagonal,
            modification,
            projection: None,
            dead_zone: None,
            normalization: None,
            fast: FastLaw {
                plain: false,
                gamma: SVector::zeros(),
                sigma: SVector::zeros(),
                leak: 0,
                prior: SVector::zeros(),
                lower: false,
                upper: false,
            },
        }
        .specialize())
    }

    /// Re-derives the per-step form [`FastLaw`] from the settings.
    fn specialize(mut self) -> Self {
        let (leak, sigma, prior) = match &self.modification {
            Modification::None => (0, SVector::zeros(), SVector::zeros()),
            Modification::Sigma(s) => (1, *s, SVector::zeros()),
            Modification::LeakageToPrior { sigma, prior } => (2, *sigma, *prior),
            _ => (u8::MAX, SVector::zeros(), SVector::zeros()),
        };
        let plain = leak != u8::MAX
            && self.gamma_diagonal.is_some()
            && self.dead_zone.is_none()
            && self.normalization.is_none();
        let (lower, upper) = match &self.projection {
            Some(p) => (
                p.lower.iter().any(|l| *l != f64::NEG_INFINITY),
                p.upper.iter().any(|u| *u != f64::INFINITY),
            ),
            None => (false, false),
        };
        self.fast = FastLaw {
            plain,
            gamma: self.gamma_diagonal.unwrap_or_else(SVector::zeros),
            sigma,
            leak,
            prior,
            lower,
            upper,
        };
        self
    }

    /// `Γ = diag(gamma)`.
    pub fn diagonal(
        gamma: SVector<f64, P>,
        modification: Modification<P>,
    ) -> Result<Self, ControlError> {
        Self::new(SMatrix::from_diagonal(&gamma), modification)
    }

    /// Adds box projection after every update.
    pub fn with_projection(mut self, projection: BoxProjection<P>) -> Self {
        self.projection = Some(projection);
        self.specialize()
    }

    /// Adds a dead-zone: no adaptation while `‖E₁‖ ≤ eps0` (`eps0 ≥ 0`).
    pub fn with_dead_zone(mut self, eps0: f64) -> Result<Self, ControlError> {
        if !(eps0.is_finite() && eps0 >= 0.0) {
            return Err(ControlError::InvalidGain {
                name: "dead_zone".into(),
                reason: format!("{eps0} must be finite and >= 0"),
            });
        }
        self.dead_zone = Some(eps0);
        Ok(self.specialize())
    }

    /// Normalizes the gradient term: `Γ Wᵀ E₁ / (1 + ν ‖W‖²_F)` (`ν > 0`).
    pub fn with_normalization(mut self, nu: f64) -> Result<Self, ControlError> {
        if !(nu.is_finite() && nu > 0.0) {
            return Err(ControlError::InvalidGain {
                name: "normalization".into(),
                reason: format!("{nu} must be finite and > 0"),
            });
        }
        self.normalization = Some(nu);
        Ok(self.specialize())
    }

    /// `Γ`.
    pub fn gamma(&self) -> &SMatrix<f64, P, P> {
        &self.gamma
    }
    /// The modification.
    pub fn modification(&self) -> &Modification<P> {
        &self.modification
    }
    /// The projection, if any.
    pub fn projection(&self) -> Option<&BoxProjection<P>> {
        self.projection.as_ref()
    }
    /// The dead-zone radius `ε₀`, if any.
    pub fn dead_zone(&self) -> Option<f64> {
        self.dead_zone
    }
    /// The normalization gain `ν`, if any.
    pub fn normalization(&self) -> Option<f64> {
        self.normalization
    }

    /// `θ̂̇` (eq. 13): `Γ (Wᵀ E₁ − ℓ)`, or 0 inside the dead-zone. [`Self::rate_generic`] with
    /// `f64`, through a thin specialisation for eq. (13) as printed (diagonal `Γ`, a σ-term or
    /// none, no dead-zone or normalization: decided once at construction), which performs the
    /// same operations in the same order (bit-identical; a proptest below checks it) without
    /// testing the options per step.
    #[inline(always)]
    pub fn rate<const NY: usize>(
        &self,
        w: &SMatrix<f64, NY, P>,
        eps: &SVector<f64, NY>,
        theta_hat: &SVector<f64, P>,
    ) -> SVector<f64, P> {
        let fast = &self.fast;
        if fast.plain {
            let grad = w.transpose() * eps;
            let r = match fast.leak {
                0 => grad,
                1 => grad - fast.sigma.component_mul(theta_hat),
                _ => grad - fast.sigma.component_mul(&(theta_hat - fast.prior)),
            };
            return fast.gamma.component_mul(&r);
        }
        self.rate_generic(w, eps, theta_hat)
    }

    /// `θ̂̇ = Γ (Wᵀ E₁ − ℓ)` (eq. 13 with the law's modification, dead-zone and normalization)
    /// for any scalar: the one implementation of the adaptive law's rate, run with `f64` by
    /// [`Self::rate`] and traced by [`crate::control_step_generic`]. The dead-zone is a
    /// comparison on the value of `‖E₁‖` (a branch a trace records as a condition).
    #[inline]
    pub fn rate_generic<T: MinMax, const NY: usize>(
        &self,
        w: &SMatrix<T, NY, P>,
        eps: &SVector<T, NY>,
        theta_hat: &SVector<T, P>,
    ) -> SVector<T, P> {
        if let Some(eps0) = self.dead_zone
            && norm(eps.as_slice()) <= T::from(eps0)
        {
            return SVector::zeros();
        }
        let mut grad = w.transpose() * eps;
        if let Some(nu) = self.normalization {
            grad /= T::one() + T::from(nu) * sum_sq(w.as_slice());
        }
        let r = grad - self.modification.leakage(theta_hat, eps);
        match &self.gamma_diagonal {
            Some(d) => SVector::from_fn(|i, _| r[i] * d[i]),
            None => self.gamma.map(T::from) * r,
        }
    }

    /// Whether every non-finite entry of `W` makes [`Self::rate`] non-finite, so that a finite
    /// rate proves a finite `W`. True for eq. (13) as printed (the `plain` form): each rate
    /// entry is `γ_p (Σ_k W_kp ε_k − ℓ_p)` with `γ_p > 0` finite (`Γ` diagonal, positive
    /// definite), and a NaN or infinite `W_kp` gives NaN or `±∞` in that sum whatever
    /// `ε_k` is (`∞ · 0` is NaN). False with a dead-zone (the rate is `0` without reading `W`)
    /// and for the other options, which are not analysed: the caller then tests `W` itself.
    #[inline(always)]
    pub(crate) fn rate_reflects_every_regressor_entry(&self) -> bool {
        self.fast.plain
    }

    /// One explicit-Euler update `θ̂ + dt θ̂̇`, then the projection (spec S-6 step 5).
    /// [`Self::update_generic`] with `f64`, specialised to the finite halves of the box
    /// (decided at construction; an infinite bound clamps nothing, a NaN entry stays NaN
    /// either way).
    #[inline(always)]
    pub fn update(
        &self,
        theta_hat: &SVector<f64, P>,
        rate: &SVector<f64, P>,
        dt: f64,
    ) -> SVector<f64, P> {
        let next = theta_hat + rate * dt;
        match &self.projection {
            Some(p) => match (self.fast.lower, self.fast.upper) {
                (true, false) => next.zip_map(&p.lower, |t, lo| t.max_of(lo)),
                (false, false) => next,
                _ => p.apply(&next),
            },
            None => next,
        }
    }

    /// [`Self::update`] for any scalar: `θ̂ + dt θ̂̇`, each entry clamped to its finite bounds by
    /// [`MinMax`] operations (a trace records `max`/`min` nodes, not branches).
    #[inline]
    pub fn update_generic<T: MinMax>(
        &self,
        theta_hat: &SVector<T, P>,
        rate: &SVector<T, P>,
        dt: T,
    ) -> SVector<T, P> {
        let mut next = theta_hat + rate * dt;
        if let Some(p) = &self.projection {
            for i in 0..P {
                let (lo, hi) = (p.lower[i], p.upper[i]);
                if lo.is_finite() {
                    next[i] = next[i].max_of(T::from(lo));
                }
                if hi.is_finite() {
                    next[i] = next[i].min_of(T::from(hi));
                }
            }
        }
        next
    }
}

/// `√(Σ xᵢ²)` for any scalar, summed in order.
#[inline(always)]
fn norm<T: MinMax>(x: &[T]) -> T {
    sum_sq(x).sqrt()
}

/// `Σ xᵢ²` for any scalar, summed in order.
#[inline(always)]
fn sum_sq<T: MinMax>(x: &[T]) -> T {
    x.iter().fold(T::zero(), |s, v| s + *v * *v)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix1x2, Vector1, Vector2};

    use super::*;

    /// `Γ = diag(2, 0.5)`, `W = [3, −1]`, `ε = 0.5`, `θ̂ = [1, 4]`, `θ₀ = [2, 1]`, `σ = 0.2`.
    fn data() -> (AdaptiveLaw<2>, Matrix1x2<f64>, Vector1<f64>, Vector2<f64>) {
        let law = AdaptiveLaw::diagonal(
            Vector2::new(2.0, 0.5),
            Modification::sigma_to_prior(0.2, Vector2::new(2.0, 1.0)),
        )
        .unwrap();
        (
            law,
            Matrix1x2::new(3.0, -1.0),
            Vector1::new(0.5),
            Vector2::new(1.0, 4.0),
        )
    }

    #[test]
    fn sigma_to_prior_rate_and_update_by_hand() {
        let (law, w, eps, th) = data();
        // Wᵀε = [1.5, −0.5]; σ (θ̂ − θ₀) = 0.2 [−1, 3] = [−0.2, 0.6];
        // Γ (Wᵀε − ℓ) = [2 · 1.7, 0.5 · (−1.1)] = [3.4, −0.55].
        let rate = law.rate(&w, &eps, &th);
        assert!((rate - Vector2::new(3.4, -0.55)).amax() < 1e-15, "{rate}");
        // Euler with dt = 0.1: [1.34, 3.945]; a floor 3.95 on θ̂₂ lifts it to 3.95.
        let floored = law.with_projection(BoxProjection::floors(&[(1, 3.95)]).unwrap());
        let next = floored.update(&th, &rate, 0.1);
        assert!((next - Vector2::new(1.34, 3.95)).amax() < 1e-15, "{next}");
        let free = law.update(&th, &rate, 0.1);
        assert!((free - Vector2::new(1.34, 3.945)).amax() < 1e-15, "{free}");
        // σ-modification (centre 0) at the same point: ℓ = [0.2, 0.8], rate [2.6, −0.65].
        let sigma = AdaptiveLaw::diagonal(Vector2::new(2.0, 0.5), Modification::sigma(0.2))
            .unwrap()
            .rate(&w, &eps, &th);
        assert!((sigma - Vector2::new(2.6, -0.65)).amax() < 1e-15, "{sigma}");
    }

    #[test]
    fn sigma_to_prior_vanishes_at_the_prior() {
        let (law, w, eps, _) = data();
        let at_prior = law.rate(&w, &eps, &Vector2::new(2.0, 1.0));
        // Only Γ Wᵀε = [3, −0.25] remains.
        assert!(
            (at_prior - Vector2::new(3.0, -0.25)).amax() < 1e-15,
            "{at_prior}"
        );
    }

    #[test]
    fn sigma_to_prior_rejects_bad_entries_by_index() {
        let gamma = Vector2::new(1.0, 1.0);
        let name = |m: Modification<2>| match AdaptiveLaw::diagonal(gamma, m) {
            Err(ControlError::InvalidGain { name, .. }) => name,
            other => panic!("expected InvalidGain, got {other:?}"),
        };
        assert_eq!(
            name(Modification::sigma_to_prior(-0.1, Vector2::zeros())),
            "sigma[0]"
        );
        assert_eq!(
            name(Modification::LeakageToPrior {
                sigma: Vector2::new(0.1, f64::NAN),
                prior: Vector2::zeros(),
            }),
            "sigma[1]"
        );
        assert_eq!(
            name(Modification::sigma_to_prior(
                0.1,
                Vector2::new(1.0, f64::INFINITY)
            )),
            "prior[1]"
        );
        assert!(
            AdaptiveLaw::diagonal(gamma, Modification::sigma_to_prior(0.0, Vector2::zeros()))
                .is_ok()
        );
    }

    use proptest::prelude::*;

    proptest! {
        /// The per-step forms decided at construction (`FastLaw`) give exactly what the general
        /// code gives: `rate` for each σ-term with a diagonal `Γ`, and `update` with floors
        /// only and with a full box (NaN entries included: they stay NaN on both paths).
        #[test]
        fn fast_paths_equal_the_general_ones_bit_for_bit(
            g in prop::array::uniform3(0.01..10.0_f64),
            sigma in prop::array::uniform3(0.0..1.0_f64),
            prior in prop::array::uniform3(-5.0..5.0_f64),
            th in prop::array::uniform3(-5.0..5.0_f64),
            w in prop::array::uniform6(-50.0..50.0_f64),
            eps in prop::array::uniform2(-5.0..5.0_f64),
            rate in prop::array::uniform3(-100.0..100.0_f64),
            nan_entry in 0..4_usize,
        ) {
            let v3 = |a: [f64; 3]| nalgebra::Vector3::from(a);
            let w = nalgebra::Matrix2x3::from_row_slice(&w);
            let (eps, th) = (Vector2::from(eps), v3(th));
            for m in [
                Modification::None,
                Modification::Sigma(v3(sigma)),
                Modification::LeakageToPrior { sigma: v3(sigma), prior: v3(prior) },
            ] {
                let law = AdaptiveLaw::diagonal(v3(g), m).unwrap();
                prop_assert!(law.fast.plain);
                let (fast, general) = (law.rate(&w, &eps, &th), law.rate_generic(&w, &eps, &th));
                prop_assert_eq!(fast.map(f64::to_bits), general.map(f64::to_bits));
            }
            let mut rate = v3(rate);
            if nan_entry < 3 {
                rate[nan_entry] = f64::NAN;
            }
            let floors = BoxProjection::floors(&[(0, 0.01), (2, -0.5)]).unwrap();
            let full = BoxProjection::new(v3([-1.0, 0.0, -2.0]), v3([1.0, f64::INFINITY, 3.0]))
                .unwrap();
            for proj in [floors, full] {
                let law = AdaptiveLaw::diagonal(v3(g), Modification::None)
                    .unwrap()
                    .with_projection(proj);
                let fast = law.update(&th, &rate, 0.02);
                let general = proj.apply(&(th + rate * 0.02));
                prop_assert_eq!(fast.map(f64::to_bits), general.map(f64::to_bits));
            }
        }
    }
}
