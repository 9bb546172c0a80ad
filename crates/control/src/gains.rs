//! Tracking gains `β₁`, `β₂` (eq. 20), the filter `α` (eq. 22), the SPR condition on
//! `T_j(s)` (eq. 23) and the KYP matrices (eqs. 24–30).

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use crate::ControlError;

/// Per-channel gains: `η_j = ÿ_rj + β₁ⱼ (ẏ_rj − ẏ_j) + β₂ⱼ (y_rj − y_j)` (eq. 20) and
/// `ε_j = ė_j + α_j e_j` (eq. 22). Valid only if `T_j(s) = (s + α_j)/(s² + β₁ⱼ s + β₂ⱼ)` is
/// strictly positive real: `β₁ⱼ, β₂ⱼ > 0` and `0 < α_j < β₁ⱼ` (spec S-3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingGains<const NY: usize> {
    beta1: SVector<f64, NY>,
    beta2: SVector<f64, NY>,
    alpha: SVector<f64, NY>,
}

impl<const NY: usize> TrackingGains<NY> {
    /// Validated gains, or [`ControlError::InvalidGain`] naming the channel and the condition.
    pub fn new(
        beta1: SVector<f64, NY>,
        beta2: SVector<f64, NY>,
        alpha: SVector<f64, NY>,
    ) -> Result<Self, ControlError> {
        for j in 0..NY {
            let (b1, b2, a) = (beta1[j], beta2[j], alpha[j]);
            let bad = |name: &str, reason: String| ControlError::InvalidGain {
                name: format!("{name}[{j}]"),
                reason,
            };
            if !(b1.is_finite() && b1 > 0.0) {
                return Err(bad("beta1", format!("{b1} must be finite and > 0")));
            }
            if !(b2.is_finite() && b2 > 0.0) {
                return Err(bad("beta2", format!("{b2} must be finite and > 0")));
            }
            if !(a.is_finite() && a > 0.0 && a < b1) {
                return Err(bad(
                    "alpha",
                    format!(
                        "{a}: T(s) = (s + alpha)/(s^2 + beta1 s + beta2) is SPR iff 0 < alpha < beta1 = {b1}"
                    ),
                ));
            }
        }
        Ok(Self {
            beta1,
            beta2,
            alpha,
        })
    }

    /// The same gains on every channel.
    pub fn uniform(beta1: f64, beta2: f64, alpha: f64) -> Result<Self, ControlError> {
        Self::new(
            SVector::repeat(beta1),
            SVector::repeat(beta2),
            SVector::repeat(alpha),
        )
    }

    /// The spec's gains (S-6): `β₁ = 6`, `β₂ = 9`, `α = 3` on every channel.
    pub fn paper() -> Self {
        Self {
            beta1: SVector::repeat(6.0),
            beta2: SVector::repeat(9.0),
            alpha: SVector::repeat(3.0),
        }
    }

    /// `β₁` (eq. 20), the velocity-error gain.
    pub fn beta1(&self) -> &SVector<f64, NY> {
        &self.beta1
    }
    /// `β₂` (eq. 20), the position-error gain.
    pub fn beta2(&self) -> &SVector<f64, NY> {
        &self.beta2
    }
    /// `α` (eq. 22), the filter zero.
    pub fn alpha(&self) -> &SVector<f64, NY> {
        &self.alpha
    }

    /// `A_j = [[0, 1], [−β₂ⱼ, −β₁ⱼ]]`, `B_j = [0; 1]`, `C_j = [α_j, 1]` (eqs. 25–26).
    pub fn channel_realization(
        &self,
        j: usize,
    ) -> (Matrix2<f64>, Vector2<f64>, SMatrix<f64, 1, 2>) {
        (
            Matrix2::new(0.0, 1.0, -self.beta2[j], -self.beta1[j]),
            Vector2::new(0.0, 1.0),
            SMatrix::<f64, 1, 2>::new(self.alpha[j], 1.0),
        )
    }

    /// The KYP pair of channel `j` (eq. 24) by solving `A_jᵀ P + P A_j = −Q_j` numerically for
    /// `Q_j = diag(2 α β₂, 2 (β₁ − α))` and checking `P_j B_j = C_jᵀ`.
    pub fn kyp(&self, j: usize) -> Result<Kyp, ControlError> {
        let (a, b, c) = self.channel_realization(j);
        let (al, b1, b2) = (self.alpha[j], self.beta1[j], self.beta2[j]);
        let q = Matrix2::new(2.0 * al * b2, 0.0, 0.0, 2.0 * (b1 - al));
        let p = solve_lyapunov(&a, &q).ok_or_else(|| ControlError::InvalidGain {
            name: format!("channel {j}"),
            reason: "Lyapunov equation A^T P + P A = -Q has no unique solution".into(),
        })?;
        let residual = (p * b - c.transpose()).amax();
        if residual > 1e-9 * (1.0 + p.amax()) {
            return Err(ControlError::InvalidGain {
                name: format!("channel {j}"),
                reason: format!("KYP condition P B = C^T fails by {residual:e}"),
            });
        }
        Ok(Kyp { p, q })
    }

    /// The closed-form KYP solution of spec S-3: `P = [[α β₁ + β₂, α], [α, 1]]`,
    /// `Q = diag(2 α β₂, 2 (β₁ − α))`.
    pub fn kyp_closed_form(&self, j: usize) -> Kyp {
        let (al, b1, b2) = (self.alpha[j], self.beta1[j], self.beta2[j]);
        Kyp {
            p: Matrix2::new(al * b1 + b2, al, al, 1.0),
            q: Matrix2::new(2.0 * al * b2, 0.0, 0.0, 2.0 * (b1 - al)),
        }
    }
}

/// The KYP matrices of one channel, eq. (24): `AᵀP + PA = −Q`, `PB = Cᵀ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kyp {
    /// `P_j = P_jᵀ > 0`.
    pub p: Matrix2<f64>,
    /// `Q_j = Q_jᵀ > 0`.
    pub q: Matrix2<f64>,
}

/// Solves the continuous Lyapunov equation `Aᵀ P + P A = −Q` for `P` (2 × 2) through its
/// Kronecker form `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec P = −vec Q`; `None` if that system is singular
/// (eigenvalues of `A` summing to zero).
pub fn solve_lyapunov(a: &Matrix2<f64>, q: &Matrix2<f64>) -> Option<Matrix2<f64>> {
    let at = a.transpose();
    let eye = Matrix2::<f64>::identity();
    let kron = |x: &Matrix2<f64>, y: &Matrix2<f64>| {
        SMatrix::<f64, 4, 4>::from_fn(|r, c| x[(r / 2, c / 2)] * y[(r % 2, c % 2)])
    };
    let lhs = kron(&eye, &at) + kron(&at, &eye);
    let rhs = -SVector::<f64, 4>::from_column_slice(q.as_slice());
    let vec_p = lhs.lu().solve(&rhs)?;
    let p = Matrix2::from_column_slice(vec_p.as_slice());
    Some((p + p.transpose()) * 0.5)
}
