//! # pfaff
//!
//! A framework for nonholonomic mechanical systems with Pfaffian velocity constraints
//! `A(q) q̇ = 0`: model traits ([`model`]), forward-mode AD reduction, Lie derivatives and
//! decoupling matrix, and the robust adaptive feedback-linearizing tracking controller
//! ([`control`]) of Shojaei, Tarakameh & Mohammad Shahri (ISME2010), and robots ([`robots`]).
//!
//! This facade re-exports the three crates and holds the command-line tool's building blocks.

pub use pfaff_control as control;
pub use pfaff_model as model;
pub use pfaff_robots as robots;

pub mod cli;
mod error;
pub mod eval;
pub mod json;
pub mod paper;

pub use error::Error;

/// The paper's WMR with geometry and inertia from a URDF file (motor constants of eq. 52).
pub fn urdf_robot(path: &std::path::Path) -> Result<pfaff_robots::wmr::Wmr, Error> {
    Err(Error::InvalidArgument { what: "--urdf".into(), reason: format!("{}: URDF loading is not available yet", path.display()) })
}
