//! The multibody loader's error type.

#[cfg(doc)]
use crate::urdf::UrdfDocument;
use crate::urdf::UrdfError;

impl MultibodyError {
    /// The error itself, without the file it is about ([`MultibodyError::InFile`] and
    /// [`UrdfError::InFile`] unwrapped, the latter as [`MultibodyError::Urdf`]).
    pub fn kind(&self) -> MultibodyError {
        match self {
            Self::InFile { error, .. } => error.kind(),
            Self::Urdf(u) => Self::Urdf(u.kind().clone()),
            other => other.clone(),
        }
    }
}

/// Why a URDF file could not be turned into a [`super::MultibodyModel`], or a model into a
/// [`super::Multibody`] of a given size.
///
/// Every variant names the joint or link at fault. The checks shared with the WMR loader
/// (parse errors, duplicate names, missing links, loops, two parents, masses, inertia tensors)
/// are reported as the wrapped [`UrdfError`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MultibodyError {
    /// A check shared with the URDF WMR loader failed (parse error, missing link, kinematic
    /// loop, link with two parents, negative mass, inertia not positive definite, ...).
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// An error about the content of a file read by [`UrdfDocument::load`]: the file, the line
    /// of the joint or link at fault (0 where none is named), and the error
    /// ([`MultibodyError::kind`] unwraps it).
    #[error("{}", if *line == 0 { format!("{source_name}: {error}") } else { format!("{source_name}:{line}: {error}") })]
    InFile {
        /// The file's path.
        source_name: String,
        /// The 1-based line of the joint or link at fault, 0 if none.
        line: usize,
        /// The error.
        error: Box<MultibodyError>,
    },
    /// A joint type the tree algorithms do not model (`floating`, `planar`, `spherical`).
    #[error(
        "joint '{joint}' is {kind}: only fixed, revolute, continuous and prismatic joints are supported"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: &'static str,
    },
    /// A movable joint has no `<axis>` element. No longer returned by the readers: the URDF
    /// default `1 0 0` is used with a warning, as urdfdom uses it.
    #[error("movable joint '{joint}' has no <axis> element")]
    MissingAxis {
        /// The joint.
        joint: String,
    },
    /// A movable joint's axis is the zero vector or not finite.
    #[error("joint '{joint}' has a zero or non-finite axis")]
    DegenerateAxis {
        /// The joint.
        joint: String,
    },
    /// The base link chosen in the options has a parent joint: the tree cannot be rooted there.
    #[error("base link '{link}' is the child of joint '{joint}'; the base must be a root link")]
    BaseNotRoot {
        /// The base link.
        link: String,
        /// Its parent joint.
        joint: String,
    },
    /// Some links are not connected to the base (the file holds several trees).
    #[error("links {links:?} are not connected to the base link")]
    Disconnected {
        /// The links outside the base's tree.
        links: Vec<String>,
    },
    /// A joint named in `locked_joints` does not exist.
    #[error("locked joint '{joint}' does not exist")]
    UnknownLockedJoint {
        /// The name given.
        joint: String,
    },
    /// A joint named in `locked_joints` is fixed (nothing to lock).
    #[error("locked joint '{joint}' is fixed, not movable")]
    LockedJointNotMovable {
        /// The joint.
        joint: String,
    },
    /// A locked joint's value is not finite.
    #[error("locked joint '{joint}' has a non-finite value")]
    NonFiniteLockedValue {
        /// The joint.
        joint: String,
    },
    /// A `<mimic joint="...">` names a joint that is not in the file.
    #[error("joint '{joint}' mimics '{leader}', which does not exist")]
    MimicLeaderNotFound {
        /// The follower joint.
        joint: String,
        /// The leader named.
        leader: String,
    },
    /// A mimic leader is itself a mimic follower, or is not a movable joint.
    #[error("joint '{joint}' mimics '{leader}', which is not an independent movable joint")]
    InvalidMimicLeader {
        /// The follower joint.
        joint: String,
        /// The leader named.
        leader: String,
    },
    /// A mimic multiplier or offset is not finite.
    #[error("joint '{joint}': mimic multiplier or offset is not finite")]
    NonFiniteMimic {
        /// The follower joint.
        joint: String,
    },
    /// More bodies than the fixed per-call buffers hold.
    #[error("{count} bodies, at most {max} are supported")]
    TooManyBodies {
        /// Bodies the model would need.
        count: usize,
        /// [`super::MAX_BODIES`].
        max: usize,
    },
    /// `M(q)` at the state evaluated is not positive definite: an inertia tensor that is not
    /// positive definite, used as given (as Pinocchio uses it), makes the tree's kinetic energy
    /// negative for some velocity. Names the links of the bodies at fault.
    #[error(
        "{source_name}:{line}: M(q) is not positive definite at this state (smallest eigenvalue \
         {min_eigenvalue:.3e}): the inertia of link(s) {links:?} is not positive definite"
    )]
    MassMatrixNotPositiveDefinite {
        /// The file's path, or `URDF text`.
        source_name: String,
        /// The line of the first link named.
        line: usize,
        /// `M`'s smallest eigenvalue.
        min_eigenvalue: f64,
        /// The links of the bodies whose inertia is not positive semi-definite.
        links: Vec<String>,
    },
    /// `with_dof::<NV>()` called with `NV` different from the model's number of coordinates.
    #[error("the model has {nv} coordinates, {requested} were requested")]
    DofMismatch {
        /// The model's `nv()`.
        nv: usize,
        /// The `NV` asked for.
        requested: usize,
    },
    /// [`super::Multibody::frame_placements`] given a buffer whose length is not the number
    /// of links ([`super::MultibodyModel::link_names`]).
    #[error("the model has {links} link frames, the buffer holds {given}")]
    FrameBufferSize {
        /// The number of links.
        links: usize,
        /// The buffer's length.
        given: usize,
    },
    /// [`super::MultibodyModel::set_gravity`] given a value that is not finite.
    #[error("gravity must be finite, got {value}")]
    NonFiniteGravity {
        /// The value given.
        value: f64,
    },
}
