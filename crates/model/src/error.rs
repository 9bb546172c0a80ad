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
    /// The numerical linear algebra back-end failed.
    #[error("singular value decomposition of {matrix} did not converge")]
    NoConvergence {
        /// Which matrix.
        matrix: &'static str,
    },
}
