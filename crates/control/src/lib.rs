//! # pfaff-control
//!
//! Forward-mode AD over the model traits of `pfaff-model`, and the tracking controller of
//! Shojaei, Tarakameh & Mohammad Shahri (ISME2010):
//!
//! * [`Reduced`]: any [`pfaff_model::PfaffianSystem`] with an actuator as the companion form
//!   `ẋ = f(x) + g(x) u` (eqs. 5–8), `Ṡ` by AD;
//! * [`lie_derivatives`]: `L_f h`, `L_f²h` and the decoupling matrix `D = L_g L_f h`
//!   (eqs. 11–12) for any control-affine system, in one outer AD pass; [`relative_degree`],
//!   [`decoupling_diagnostic`], [`invert_decoupling`].

mod error;
mod lie;
mod mechanical;
pub mod seeds;

pub use error::ControlError;
pub use lie::{
    DecouplingDiagnostic, LieDerivatives, check_finite, decoupling_diagnostic, invert_decoupling,
    lie_derivatives, lie_derivatives_unchecked, lie_f_h_generic, lie_g_h, relative_degree,
};
pub use mechanical::{Reduced, null_space_basis_dot, reduced_matrices};
