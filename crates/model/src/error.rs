//! Typed errors of the model crate.

use thiserror::Error;

/// What is wrong with a model, a parameter or a matrix.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A physical parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: must be {requirement}")]
    InvalidParameter {
        /// The parameter's name as in the docs (e.g. `r`, `k1`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// `A(q) S(q) ≠ 0`.
    #[error("A(q) S(q) is not zero: max |(A S)_ij| = {residual:e} > tolerance {tolerance:e}")]
    NotInNullSpace {
        /// Largest absolute entry of `A S`.
        residual: f64,
        /// The tolerance used.
        tolerance: f64,
    },
    /// A matrix that must have full rank does not.
    #[error(
        "{matrix} is rank deficient: smallest singular value {sigma_min:e} <= tolerance {tolerance:e}"
    )]
    RankDeficient {
        /// Which matrix (`S(q)`, `A(q)`, `M2`…).
        matrix: &'static str,
        /// Its smallest singular value.
        sigma_min: f64,
        /// The tolerance used.
        tolerance: f64,
    },
    /// A value that must be finite is not.
    #[error("{what} is not finite")]
    NonFinite {
        /// What was not finite.
        what: &'static str,
    },
    /// A matrix that must be symmetric positive definite is not, numerically: its Cholesky
    /// factorization failed (`pivot_ratio = 0`), or the ratio of its smallest to its largest
    /// squared Cholesky pivot is at most `tolerance` (a condition-number estimate beyond
    /// `1 / tolerance`). Raised for `M(q)` and for `A M⁻¹ Aᵀ` (eq. 1 solved for `λ`).
    #[error(
        "{matrix} is singular or not positive definite: Cholesky pivot ratio {pivot_ratio:e} <= tolerance {tolerance:e}"
    )]
    NotPositiveDefinite {
        /// Which matrix (`M(q)`, `A M⁻¹ Aᵀ`).
        matrix: &'static str,
        /// `min Lᵢᵢ² / max Lᵢᵢ²` of its Cholesky factor `L`, or 0 if the factorization failed.
        pivot_ratio: f64,
        /// The smallest ratio accepted.
        tolerance: f64,
    },
    /// The numerical linear algebra back-end failed.
    #[error("singular value decomposition of {matrix} did not converge")]
    NoConvergence {
        /// Which matrix.
        matrix: &'static str,
    },
    /// The velocities chosen as independent for `S(q)` by elimination
    /// ([`crate::null_space_by_elimination`]) are not a valid choice.
    #[error("invalid choice of independent velocities: {reason}")]
    IndependentVelocities {
        /// What is wrong with it.
        reason: String,
    },
    /// `A_d`, the columns of `A(q)` of the dependent coordinates, is singular: the chosen
    /// velocities are not independent there, so `S = [I; −A_d⁻¹ A_i]` does not exist.
    #[error(
        "the velocities of coordinates {:?} are not independent{}: the columns {:?} of A(q) (the dependent coordinates) are singular; choose other independent velocities",
        .0.independent,
        .0.configuration.as_ref().map(|q| format!(" at q = {q:?}")).unwrap_or_default(),
        .0.dependent
    )]
    DependentVelocitiesSingular(Box<DependentVelocities>),
}

/// What [`ModelError::DependentVelocitiesSingular`] names.
#[derive(Debug, Clone, PartialEq)]
pub struct DependentVelocities {
    /// The coordinates chosen as independent (in `v` order).
    pub independent: Vec<usize>,
    /// The others.
    pub dependent: Vec<usize>,
    /// The configuration `q`, where known.
    pub configuration: Option<Vec<f64>>,
}
