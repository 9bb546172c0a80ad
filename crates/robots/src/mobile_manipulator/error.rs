//! Why a mobile manipulator could not be built from a URDF.

use crate::multibody::MultibodyError;
use crate::urdf::UrdfError;

/// Why a [`super::MobileManipulator`] could not be built. Every variant names what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MobileManipulatorError {
    /// The base (wheels, `r`, `b`) could not be read, as the WMR loader reads it.
    #[error("mobile-manipulator base: {0}")]
    Base(#[from] UrdfError),
    /// The rigid-body tree could not be built.
    #[error("mobile-manipulator tree: {0}")]
    Tree(#[from] MultibodyError),
    /// An arm joint named in the options does not exist in the file.
    #[error("arm joint '{name}' does not exist; movable joints: {available:?}")]
    UnknownArmJoint {
        /// The name given.
        name: String,
        /// The movable joints of the file.
        available: Vec<String>,
    },
    /// An arm joint named in the options cannot be an arm coordinate.
    #[error("joint '{name}' cannot be an arm joint: {reason}")]
    NotAnArmJoint {
        /// The name given.
        name: String,
        /// Why (a wheel, fixed, a mimic follower, listed twice).
        reason: String,
    },
    /// The number of arm joints does not match the type's sizes.
    #[error("the URDF gives {found} arm joints {names:?}, the model type expects {expected}")]
    ArmSize {
        /// Arm joints the type holds (`N − 3`).
        expected: usize,
        /// Arm joints found.
        found: usize,
        /// Their names.
        names: Vec<String>,
    },
    /// An option has an invalid value.
    #[error("invalid option {name} = {value}: {requirement}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The end-effector link does not exist or is not below the arm.
    #[error("end-effector link '{link}': {reason}")]
    EndEffector {
        /// The link name.
        link: String,
        /// What is wrong.
        reason: String,
    },
}
