//! Rigid-body trees from URDF: joint-space dynamics `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ`,
//! forward kinematics, energies and the centre of mass, generic over the scalar
//! ([`pfaff_model::Scalar`]: `f64`, `Dual64`, nested duals) and allocation-free per call.
//!
//! The split follows Pinocchio's `Model`/`Data` (here the data are stack buffers inside each
//! call): [`MultibodyModel`] never changes; [`Multibody`] is a `Copy` handle that fixes the
//! number of coordinates `NV` at compile time. One algorithm per file, named after
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008): forward kinematics (`kinematics`,
//! §4.1), the composite-rigid-body algorithm (`crba`, §6.2), the recursive Newton–Euler
//! algorithm (`rnea`, §5.3), `energy`, `com`. All are written in ground (world) coordinates,
//! spatial vectors about the world origin.
//!
//! # What is read
//!
//! * links: names and `<inertial>` (mass, centre of mass `<origin>`, tensor);
//! * joints: name, type, parent, child, `<origin>` (`R = Rz(yaw) Ry(pitch) Rx(roll)`),
//!   `<axis>` (normalized), `<mimic joint multiplier offset>`.
//!
//! # Mapping decisions
//!
//! * **Fixed joints** are merged: the child link becomes part of the parent's body (masses,
//!   centres of mass and tensors composed in the body frame). Each movable joint starts a body.
//! * **Links without `<inertial>`** (and links of mass 0 with a zero tensor) are massless
//!   frames; they still have a frame ([`Multibody::frame_origins`]). A link of mass 0 with a
//!   tensor keeps its rotational inertia (as in Pinocchio), with a warning.
//! * **Mimic joints** follow their leader, `q_f = multiplier · q_leader + offset` (URDF
//!   defaults 1 and 0): the follower is a body with no coordinate of its own, its rate is
//!   `multiplier · q̇_leader`, and the dynamics are projected, `M = Jᵀ M_bodies J`,
//!   `τ = Jᵀ τ_bodies`. A leader that is missing, fixed, or itself a mimic follower is an error.
//! * **Locked joints** ([`MultibodyOptions::locked_joints`]) are held at the given value: they
//!   have no coordinate and their rate is 0. Like a fixed joint, a locked one merges its child
//!   link into the parent's body, placed at the joint's motion by the value (as Pinocchio's
//!   `buildReducedModel` does). A follower of a locked leader is locked at
//!   `multiplier · value + offset`.
//! * **Root**: the base link ([`MultibodyOptions::base_link`], or the unique root link) is
//!   either fixed ([`RootJoint::Fixed`]: the root body does not move; its mass counts for
//!   [`MultibodyModel::total_mass`] and [`Multibody::center_of_mass`] only) or on a planar
//!   joint ([`RootJoint::Planar`]: coordinates `root_x`, `root_y`, `root_yaw` place a planar
//!   frame at world `(x, y, 0)` rotated by `Rz(yaw)`; the base link frame is `offset` in that
//!   frame), or floating ([`RootJoint::Floating`]: `root_x`, `root_y`, `root_z`, `root_yaw`,
//!   `root_roll`, `root_pitch`, for rolling in 3D). Gravity is `g = 9.81 m/s²` by default
//!   ([`MultibodyModel::set_gravity`]) along −z of the root frame (world for a planar or
//!   floating root).
//! * **Coordinates** ([`MultibodyModel::coordinate_names`]): a planar or floating root's first, then
//!   the movable joints that are neither locked nor mimic followers, depth-first from the
//!   root, children in file order. A `continuous` joint is one angle (no wrap-around).
//!
//! # What is validated
//!
//! The one reader's checks ([`crate::urdf::UrdfDocument`], `docs/urdf.md`: errors naming file,
//! line, element and attribute), the URDF module's (duplicate names, missing links, kinematic
//! loops, a link with two parents, negative masses), plus: `floating`, `planar` and `spherical`
//! joints are rejected ([`MultibodyError::UnsupportedJoint`]); at most [`MAX_BODIES`] bodies.
//! Inertia tensors are used as given, as Pinocchio uses them (one that is not positive definite
//! is a warning); [`MultibodyModel::check_mass_matrix`] refuses an `M(q)` they make indefinite.
//! A movable joint without `<axis>` takes the URDF default `1 0 0`, as urdfdom does, with a
//! warning.
//!
//! # What is ignored
//!
//! `<visual>`, `<collision>`, `<material>`, `<gazebo>`, `<transmission>`, `<ros2_control>`,
//! joint `<limit>` (no clamping of `q`), `<dynamics>` (damping, friction), `<calibration>`,
//! `<safety_controller>`. xacro source is refused with [`crate::urdf::UrdfError::Xacro`] (expand it first), as
//! in the [WMR loader](crate::urdf).

mod com;
mod crba;
mod energy;
mod error;
mod from_urdf;
pub(crate) use from_urdf::{build as build_tree, from_document};
pub(crate) mod kinematics;
pub(crate) mod model;
mod rnea;
mod spatial;

use std::path::Path;

pub use error::MultibodyError;
pub use kinematics::FramePlacement;
pub use model::MultibodyModel;

use crate::urdf::UrdfDocument;

/// The largest number of bodies (movable joints plus the root body; a planar root counts 3)
/// the allocation-free per-call buffers hold.
pub const MAX_BODIES: usize = 64;

/// The default gravitational acceleration `g`, m/s², along −z of the root frame
/// ([`MultibodyModel::gravity`]; [`MultibodyModel::set_gravity`] changes it).
pub const GRAVITY: f64 = 9.81;

/// How the base link is attached to the world.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum RootJoint {
    /// The base does not move.
    #[default]
    Fixed,
    /// A planar joint: `(x, y, yaw)` place a planar frame at world `(x, y, 0)` rotated by
    /// `Rz(yaw)`; the base link frame is `offset` in the planar frame.
    Planar {
        /// The base link frame in the planar frame.
        offset: nalgebra::Isometry3<f64>,
    },
    /// A floating root for rolling in 3D: six coordinates `root_x`, `root_y`, `root_z`,
    /// `root_yaw`, `root_roll`, `root_pitch` place a frame at world `(x, y, z)` rotated by
    /// `Rz(yaw) Rx(roll) Ry(pitch)` (yaw about the world's vertical, then roll about the new
    /// `x`, then pitch about the newest `y`: the order of Meijaard et al. 2007 for a bicycle's
    /// rear frame); the base link frame is `offset` in that frame. The six are a chain of one
    /// prismatic or revolute joint each (massless bodies but the last), so every algorithm
    /// runs on them unchanged; `M(q)` is singular only where `cos(roll) = 0`.
    Floating {
        /// The base link frame in the floating frame.
        offset: nalgebra::Isometry3<f64>,
    },
}

/// Options of [`MultibodyModel::from_urdf_str`] (defaults: the unique root link, fixed, no
/// locked joints).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MultibodyOptions {
    /// The base link; it must be a root of the tree (no parent joint). Default: the unique
    /// root link.
    pub base_link: Option<String>,
    /// How the base is attached to the world.
    pub root: RootJoint,
    /// Joints held at a value (name, value in rad or m); they get no coordinate.
    pub locked_joints: Vec<(String, f64)>,
}

/// A [`MultibodyModel`] with its number of coordinates `NV` fixed at compile time (from
/// [`MultibodyModel::with_dof`]): the handle every algorithm runs on, allocation-free for
/// `f64` and dual scalars.
#[derive(Clone, Copy, Debug)]
pub struct Multibody<'a, const NV: usize> {
    model: &'a MultibodyModel,
}

impl<'a, const NV: usize> Multibody<'a, NV> {
    /// The model this handle runs on.
    pub fn model(&self) -> &'a MultibodyModel {
        self.model
    }
}

impl MultibodyModel {
    /// Builds the tree from a document read once ([`UrdfDocument::multibody`]); the result's
    /// [`Self::warnings`] are the document's and the tree's.
    pub fn from_document(
        doc: &UrdfDocument,
        opts: &MultibodyOptions,
    ) -> Result<Self, MultibodyError> {
        from_urdf::from_document(doc, opts)
    }

    /// Reads URDF text as a rigid-body tree (see the [module docs](self)), named `URDF text`
    /// in messages: [`UrdfDocument::parse`] then [`Self::from_document`].
    ///
    /// Never panics: any text, including xacro source (refused with
    /// [`crate::urdf::UrdfError::Xacro`]), gives `Ok` or a typed error (`crates/robots/tests/it/fuzz_urdf.rs`).
    pub fn from_urdf_str(xml: &str, opts: &MultibodyOptions) -> Result<Self, MultibodyError> {
        let doc = UrdfDocument::parse(xml, crate::urdf::URDF_TEXT)?;
        Self::from_document(&doc, opts)
    }

    /// Reads the URDF file at `path` as a rigid-body tree (see the [module docs](self)):
    /// [`UrdfDocument::load`] then [`Self::from_document`].
    pub fn from_urdf_file(path: &Path, opts: &MultibodyOptions) -> Result<Self, MultibodyError> {
        let doc = UrdfDocument::load(path)?;
        Self::from_document(&doc, opts)
    }
}
