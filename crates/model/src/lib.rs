//! # pfaff-model
//!
//! Model traits for nonholonomic mechanical systems with Pfaffian constraints, after
//! Shojaei, Tarakameh & Mohammad Shahri (ISME2010), eqs. (1)–(8):
//!
//! ```text
//! M(q) q̈ + C(q, q̇) q̇ + d(t) = B(q) τ − Aᵀ(q) λ        (1)
//! A(q) q̇ = 0,   A S = 0,   q̇ = S(q) v                  (2)–(4)
//! ```
//!
//! A robot is a set of trait impls written once, generic over the [`Scalar`]:
//! [`PfaffianSystem`] (M, C, B, A, S), an [`Actuator`] (the DC motor of eq. 6), an
//! [`OutputMap`] `h(q)` (eq. 9), and optionally a [`ParameterizedModel`] (the reduced
//! dynamics linear in `θ`, for adaptive control). Dimensions are const generics: no heap
//! allocation per evaluation and no allocator bounds.
//!
//! The constraint forces `λ` of eq. (1) and the constrained acceleration `q̈` (for simulating
//! eq. (1) itself) are [`constraint_forces`] and [`constrained_acceleration`].
//!
//! The reduction formulas (5)/(7) are in [`reduction`]; `pfaff-control` supplies `Ṡ` by AD and
//! builds `f(x)`, `g(x)` (eq. 8), the Lie derivatives and the decoupling matrix.
//!
//! Equation numbers "eq. (N)" are the paper's; "spec S-k" is section S-k of the reconstructed
//! specification, `docs/model.md` in the pfaff repository (its first table maps each S-k to a
//! section there).

mod actuator;
mod christoffel;
mod constraint;
mod control_affine;
mod elimination;
mod error;
pub mod linalg;
mod null_space;
mod parameterized;
pub mod reduction;
mod regressor;
mod scalar;
mod system;

pub use actuator::{Actuator, DcMotor, DirectTorque};
pub use christoffel::{christoffel_coriolis, christoffel_coriolis_forces};
pub use constraint::{
    PIVOT_RATIO_TOLERANCE, constrained_acceleration, constrained_acceleration_stabilized,
    constraint_forces, project_velocity,
};
pub use control_affine::{
    ControlAffine, OnConfiguration, Output, OutputMap, join_state, split_state,
};
pub use elimination::{null_space_basis_by_elimination, null_space_by_elimination};
pub use error::{DependentVelocities, ModelError};
pub use null_space::{check_null_space_basis, orthonormal_null_space};
pub use parameterized::{AtTheta, ParameterizedModel, input_gain_accelerations};
pub use reduction::{NullSpacePattern, ReducedMatrices, StructuredReduction, reduce};
pub use regressor::Regressor;
pub use scalar::{DualNum, DualStruct, MinMax, Scalar, c, lift, lift_vec, real_part};
pub use system::{Disturbance, Holonomic, NoDisturbance, PfaffianSystem};

pub use nalgebra;
pub use num_dual;

/// The README example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
