//! A tractor towing `NT` trailers hitched on-axle (beyond the paper, whose robot is the WMR;
//! the paper's eqs. (1)–(12) apply unchanged, with `N = NT + 3`, `M = NT + 1`, `K = 2`).
//!
//! [`NTrailer`] holds `M`, `C`, `B`, `A`, `S` for any `NT`; the aliases [`NTrailer1`] …
//! [`NTrailer10`] fix the sizes (`n = 4 … 13`). [`TractorLookAhead`] is the output.
//!
//! # The decoupling matrix and its singular set (derived by hand)
//!
//! `h(q) = [x + L cos θ₀, y + L sin θ₀]` depends on `x, y, θ₀` only, and the first three
//! rows of `S` are `[[cos θ₀, 0], [sin θ₀, 0], [0, 1]]`, so (eqs. 11–12)
//!
//! ```text
//! J S = [[cos θ₀, −L sin θ₀], [sin θ₀, L cos θ₀]],   det(J S) = L
//! B₂ = Sᵀ B K_u = K_u        (Sᵀ B = I: the trailer rows of B are zero)
//! D  = J S M₂⁻¹ B₂,          det D = L det K_u / det M₂
//! ```
//!
//! `M₂ = Sᵀ M S` is positive definite (`M` is, `S` has full rank), so `D` is singular exactly
//! on `{L = 0}`, whatever the trailer angles. In closed form, `M₂` is diagonal: its
//! off-diagonal entry is row `θ₀` of `M` times `S e₀`, `−m₀ a₀ sin θ₀ cos θ₀ + m₀ a₀ cos θ₀ sin θ₀ = 0`
//! (no trailer term: `M_θ₀θj = 0`), and, from the kinetic energy at `v = [1, 0]` (each axle
//! moves at `v_i = π_i`, `π₀ = 1`, `π_i = π_{i−1} cos(θ_{i−1} − θ_i)`),
//!
//! ```text
//! M₂ = diag(m_eff, J₀ + m₀ a₀²),   m_eff = m₀ + Σ_i (m_i π_i² + J_i (π_{i−1} sin(θ_{i−1} − θ_i) / d_i)²)
//! det D = L det K_u / (m_eff (J₀ + m₀ a₀²))
//! ```
//!
//! At the aligned configuration (all `θ_i = θ₀`) `m_eff = m₀ + Σ m_i`.
//!
//! # Example
//!
//! ```rust
//! use nalgebra::{SVector, Vector2};
//! use pfaff_control::{Reduced, decoupling_diagnostic, lie_derivatives, relative_degree};
//! use pfaff_model::{DirectTorque, OnConfiguration, join_state};
//! use pfaff_robots::trailers::{NTrailer2, NTrailerParams};
//!
//! let robot = NTrailer2::new(NTrailerParams::TYPICAL)?; // m₀ = 30, J₀ = 1.5, a₀ = 0.2, m_i = 10
//! let output = robot.look_ahead(0.3); // L = 0.3 m
//! let out = OnConfiguration(&output);
//! let reduced = Reduced::new(&robot, &DirectTorque);
//! let q = SVector::<f64, 5>::new(1.0, -1.0, 0.4, 0.4, 0.4); // aligned
//! let x = join_state::<f64, 5, 2, 7>(&q, &Vector2::new(0.8, -0.2));
//! assert_eq!(relative_degree(&reduced, &out, &x, 1e-9)?, [2, 2]);
//! let lie = lie_derivatives(&reduced, &out, &x)?;
//! // det D = L / ((m₀ + m₁ + m₂)(J₀ + m₀ a₀²)) = 0.3 / (50 · 2.7)
//! let det = decoupling_diagnostic(&lie.decoupling).determinant;
//! assert!((det - 0.3 / 135.0).abs() < 1e-15);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod model;
mod output;
mod params;

pub use model::NTrailer;
pub use output::TractorLookAhead;
pub use params::{NTrailerParams, TractorParams, TrailerParams};

/// A tractor with 1 trailer: `q ∈ ℝ⁴`, 2 constraints.
pub type NTrailer1 = NTrailer<1, 4, 2>;
/// A tractor with 2 trailers: `q ∈ ℝ⁵`, 3 constraints.
pub type NTrailer2 = NTrailer<2, 5, 3>;
/// A tractor with 3 trailers: `q ∈ ℝ⁶`, 4 constraints.
pub type NTrailer3 = NTrailer<3, 6, 4>;
/// A tractor with 4 trailers: `q ∈ ℝ⁷`, 5 constraints.
pub type NTrailer4 = NTrailer<4, 7, 5>;
/// A tractor with 5 trailers: `q ∈ ℝ⁸`, 6 constraints.
pub type NTrailer5 = NTrailer<5, 8, 6>;
/// A tractor with 6 trailers: `q ∈ ℝ⁹`, 7 constraints.
pub type NTrailer6 = NTrailer<6, 9, 7>;
/// A tractor with 7 trailers: `q ∈ ℝ¹⁰`, 8 constraints.
pub type NTrailer7 = NTrailer<7, 10, 8>;
/// A tractor with 8 trailers: `q ∈ ℝ¹¹`, 9 constraints.
pub type NTrailer8 = NTrailer<8, 11, 9>;
/// A tractor with 9 trailers: `q ∈ ℝ¹²`, 10 constraints.
pub type NTrailer9 = NTrailer<9, 12, 10>;
/// A tractor with 10 trailers: `q ∈ ℝ¹³`, 11 constraints.
pub type NTrailer10 = NTrailer<10, 13, 11>;
