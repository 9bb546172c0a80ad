//! Typed errors of the control crate.

use pfaff_model::ModelError;
use thiserror::Error;

/// What went wrong in the Lie-derivative engine, the controller or the adaptive law.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A state, input or parameter given is not finite.
    #[error("{what} has a non-finite entry at index {index}: {value}")]
    NonFiniteInput {
        /// Which argument.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A computed quantity is not finite (e.g. a singular `M₂` inside the model).
    #[error("{what} is not finite at this state")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },
    /// The decoupling matrix `D` (or `D̂`) is singular or too ill-conditioned to invert (eq. 12).
    #[error(
        "decoupling matrix {which} is singular: smallest singular value {sigma_min:e}, condition number {condition:e} (limit {limit:e})"
    )]
    SingularDecoupling {
        /// `D` or `D̂`.
        which: &'static str,
        /// Smallest singular value.
        sigma_min: f64,
        /// `σ_max / σ_min`.
        condition: f64,
        /// The largest condition number accepted.
        limit: f64,
    },
    /// An output channel does not have relative degree 2 (eq. 11).
    #[error("output channel {channel} has relative degree {found}, not 2 ({detail})")]
    RelativeDegree {
        /// The channel (0-based).
        channel: usize,
        /// The degree found: 1 if `L_g h_j ≠ 0`, 3 meaning "greater than 2" if the row of `D` vanishes.
        found: usize,
        /// Why.
        detail: String,
    },
    /// A gain or setting is invalid.
    #[error("invalid gain {name}: {reason}")]
    InvalidGain {
        /// Which gain (`alpha[1]`, `Gamma`…).
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// A model is not affine in `θ`, or a regressor does not satisfy the identity of eq. (19).
    #[error("regressor check failed at sample {sample}: {reason} (residual {residual:e})")]
    RegressorCheck {
        /// The failing random sample.
        sample: usize,
        /// What failed.
        reason: String,
        /// The size of the violation.
        residual: f64,
    },
    /// A setting (time step, horizon…) is out of its valid range.
    #[error("invalid setting {name} = {value}: must be {requirement}")]
    InvalidSetting {
        /// The setting's name (`dt`, `t_end`, `alpha`…).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The model failed at a state (non-finite matrices, singular `M(q)` or `A M⁻¹ Aᵀ`…).
    #[error("model error at t = {t}: {source}")]
    Model {
        /// The simulation time at which it failed.
        t: f64,
        /// What the model reported.
        source: ModelError,
    },
}
