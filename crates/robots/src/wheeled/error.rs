//! The wheeled-robot builder's error type.

use crate::multibody::MultibodyError;

/// Why a URDF file could not be read as a wheeled robot on a planar root
/// ([`super::WheeledModel`]). Every variant names the joint, link or wheels at fault; read from
/// a file, the error is [`WheelError::InFile`] with the file and line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WheelError {
    /// The rigid-body tree could not be built (parse error, floating joint, loop, …).
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
    /// An error about the content of a file: the file, the line of the element at fault (0
    /// where none is named), and the error.
    #[error("{}", if *line == 0 { format!("{source_name}: {error}") } else { format!("{source_name}:{line}: {error}") })]
    InFile {
        /// The file's path.
        source_name: String,
        /// The 1-based line of the joint or link at fault, 0 if none.
        line: usize,
        /// The error.
        error: Box<WheelError>,
    },
    /// No joint is a wheel.
    #[error(
        "no wheels: no continuous joint with a horizontal axis carries a link with a collision \
         cylinder or sphere (continuous joints: {continuous:?}); name them with --wheels, and give \
         radii with --wheel-radius NAME=R where the file has only meshes"
    )]
    NoWheels {
        /// The continuous joints of the file (with a coordinate).
        continuous: Vec<String>,
    },
    /// A joint named in the options does not exist (or has no coordinate: fixed, locked, mimic).
    #[error("{option}: joint '{joint}' is not a movable joint of the file (movable: {movable:?})")]
    UnknownJoint {
        /// The option (`--wheels`, `--wheel-radius`, `--locked`, `--actuated`).
        option: &'static str,
        /// The name given.
        joint: String,
        /// The movable joints there are.
        movable: Vec<String>,
    },
    /// A joint listed twice in one option.
    #[error("{option}: joint '{joint}' is listed twice")]
    Duplicate {
        /// The option.
        option: &'static str,
        /// The joint.
        joint: String,
    },
    /// A wheel joint that is not `continuous` (a wheel turns without limit).
    #[error("wheel joint '{joint}' is {kind}, not continuous")]
    NotContinuous {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A wheel's spin axis is not horizontal at `q = 0` (a castor's swivel, or a tilted wheel:
    /// rolling in 3D is not modelled here).
    #[error(
        "wheel joint '{joint}': its spin axis is {tilt_deg:.3}° from horizontal at q = 0 (at most \
         {tolerance_deg:.3}° is taken as horizontal); a vertical axis is a swivel, not a wheel"
    )]
    AxisNotHorizontal {
        /// The joint.
        joint: String,
        /// The axis' angle to the horizontal plane, degrees.
        tilt_deg: f64,
        /// The tolerance, degrees.
        tolerance_deg: f64,
    },
    /// A movable joint between the root and a wheel whose axis is not vertical: it would tilt
    /// the wheel.
    #[error(
        "wheel joint '{wheel}' is carried by joint '{joint}', whose axis is not vertical at q = 0 \
         ({tilt_deg:.3}° from vertical): it would tilt the wheel off the ground plane; lock it \
         with --locked {joint}"
    )]
    TiltingCarrier {
        /// The wheel joint.
        wheel: String,
        /// The carrying joint.
        joint: String,
        /// Its axis' angle to the vertical, degrees.
        tilt_deg: f64,
    },
    /// A wheel whose link has no collision cylinder or sphere and no radius was given.
    #[error(
        "wheel joint '{joint}': link '{link}' has no collision cylinder or sphere to give its \
         radius; give it with --wheel-radius {joint}=R"
    )]
    NoRadius {
        /// The joint.
        joint: String,
        /// Its child link.
        link: String,
    },
    /// A radius that is not positive and finite.
    #[error("wheel joint '{joint}': radius {radius} is not a positive finite number")]
    BadRadius {
        /// The joint.
        joint: String,
        /// The radius.
        radius: f64,
    },
    /// The wheels' lowest points are not on one horizontal plane at `q = 0`.
    #[error(
        "the wheels' lowest points are not on one horizontal plane at q = 0 (tolerance \
         {tolerance:e} m): {}",
        heights.iter().map(|(w, h)| format!("'{w}' {h:+.6} m")).collect::<Vec<_>>().join(", ")
    )]
    NotOnOnePlane {
        /// Each wheel's lowest point, height above the lowest of them, m.
        heights: Vec<(String, f64)>,
        /// The tolerance, m.
        tolerance: f64,
    },
    /// More coordinates than the documented limit.
    #[error("{n} coordinates, at most {max} are supported (lock joints with --locked)")]
    TooManyCoordinates {
        /// Coordinates of the model.
        n: usize,
        /// [`super::MAX_COORDINATES`].
        max: usize,
    },
    /// The rolling constraints leave no motion at all.
    #[error(
        "the rolling constraints of wheels {wheels:?} leave no motion: rank {rank} of {n} \
         coordinates"
    )]
    NoMotion {
        /// The wheels.
        wheels: Vec<String>,
        /// The rank of the rows at a generic configuration.
        rank: usize,
        /// The number of coordinates.
        n: usize,
    },
    /// [`super::WheeledModel::sized`] asked for other sizes than the robot's.
    #[error("the robot has N, M, K = {have:?}; sizes {asked:?} were asked for")]
    Sizes {
        /// `[N, M, K]` of the robot.
        have: [usize; 3],
        /// `[N, M, K]` asked for.
        asked: [usize; 3],
    },
    /// A linkage (`--ackermann`, `--parallel`) that cannot be made: the hinges do not steer
    /// wheels, there is no rear axle, a hinge is on it.
    #[error("{option} {leader},{follower}: {reason}")]
    Linkage {
        /// `--ackermann` or `--parallel`.
        option: &'static str,
        /// The leading hinge.
        leader: String,
        /// The following hinge.
        follower: String,
        /// Why the linkage cannot be made.
        reason: String,
    },
    /// The inputs do not make a controllable model: their count is not `K`, or their
    /// velocities are not independent.
    #[error("inputs: {reason}")]
    Inputs {
        /// What is wrong.
        reason: String,
    },
    /// The output asked for (or the default one) does not fit.
    #[error("output: {reason}")]
    Output {
        /// What is wrong.
        reason: String,
    },
}

impl WheelError {
    /// The error without the file it is about.
    pub fn kind(&self) -> &WheelError {
        match self {
            Self::InFile { error, .. } => error.kind(),
            other => other,
        }
    }
}
