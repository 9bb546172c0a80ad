//! The URDF loader's error type (spec S-4 geometry extraction).

use std::path::PathBuf;

/// `FILE:LINE: error`, or `FILE: error` without a line.
fn at(source: &str, line: usize, error: &UrdfError) -> String {
    if line == 0 {
        format!("{source}: {error}")
    } else {
        format!("{source}:{line}: {error}")
    }
}

/// `'a', 'b'`.
fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl UrdfError {
    /// The error itself, without the file it is about ([`UrdfError::InFile`] unwrapped).
    pub fn kind(&self) -> &UrdfError {
        match self {
            Self::InFile { error, .. } => error.kind(),
            other => other,
        }
    }

    /// Whether the message names the file already.
    pub(crate) fn names_source(&self) -> bool {
        matches!(
            self,
            Self::Io { .. }
                | Self::Xml { .. }
                | Self::Attribute { .. }
                | Self::Element { .. }
                | Self::Strict { .. }
                | Self::Xacro { .. }
                | Self::InFile { .. }
                | Self::NotDifferentialDrive { .. }
        )
    }

    /// This error as [`UrdfError::InFile`] about `source` at `line` (0: no line), unless it
    /// names its file already.
    pub(crate) fn in_file(self, source: &str, line: usize) -> Self {
        if self.names_source() {
            self
        } else {
            Self::InFile {
                source_name: source.to_owned(),
                line,
                error: Box::new(self),
            }
        }
    }
}

/// Why a URDF file could not be turned into WMR parameters (spec S-4).
///
/// Every variant names the link or joint at fault. Parse errors of the underlying XML/URDF
/// parser are carried as plain messages, so no dependency's error type is part of this API.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read URDF file {}: {message}", path.display())]
    Io {
        /// The path given.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The text is not well-formed XML or not a URDF document (a required element or
    /// attribute is missing, a number does not parse, an unknown joint type...).
    #[error("cannot parse URDF: {message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
    /// The text is not well-formed XML (an unclosed or mismatched tag, a duplicate attribute,
    /// a stray `<`...).
    #[error("{source_name}:{line}: not well-formed XML: {message}")]
    Xml {
        /// The file's path, or `URDF text`.
        source_name: String,
        /// The 1-based line where the XML parser stopped.
        line: usize,
        /// The XML parser's message.
        message: String,
    },
    /// An attribute pfaff uses holds a value it cannot read (a number with commas, a word
    /// where a number belongs, three entries expected and four given, an unknown joint type).
    #[error("{source_name}:{line}: {element} attribute {attribute}=\"{value}\": {reason}")]
    Attribute {
        /// The file's path, or `URDF text`.
        source_name: String,
        /// The 1-based line of the attribute.
        line: usize,
        /// The element and its owner, e.g. `<origin> of joint 'frame_joint'`.
        element: Box<str>,
        /// The attribute's name.
        attribute: String,
        /// The value as written.
        value: Box<str>,
        /// What is wrong with it.
        reason: String,
    },
    /// An element pfaff uses lacks what URDF requires of it (a link or joint without a name,
    /// a joint without `<parent>`, an `<inertial>` without `<mass>`, no `<robot>` at all).
    #[error("{source_name}:{line}: {element}: {reason}")]
    Element {
        /// The file's path, or `URDF text`.
        source_name: String,
        /// The 1-based line of the element.
        line: usize,
        /// The element, e.g. `<inertial> of link 'arm'`.
        element: String,
        /// What is missing.
        reason: String,
    },
    /// Reading with `strict`: a warning (see [`super::UrdfWarning`]), which strict reading turns
    /// into an error.
    #[error("{warning} (strict: every warning is an error)")]
    Strict {
        /// The warning's line, `FILE:LINE: message`.
        warning: String,
    },
    /// The text is xacro source, not URDF: it holds a `<xacro:…>` element, or a `${…}`/`$(…)`
    /// substitution in an attribute pfaff uses. The loaders do not expand xacro (macros,
    /// includes, properties and arguments would be silently dropped or kept as literal text),
    /// so the file must be expanded first. The namespace declaration `xmlns:xacro` alone is not
    /// xacro: xacro's own output keeps it.
    #[error(
        "{source_name} is a xacro file (line {line}: {construct}); expand it first: \
         `xacro in.urdf.xacro > out.urdf`"
    )]
    Xacro {
        /// The file's path, or `URDF text` for text given directly.
        source_name: String,
        /// The 1-based line of the first xacro construct found.
        line: usize,
        /// That construct, e.g. `<xacro:macro>` or `${namespace} in attribute name`.
        construct: String,
    },
    /// An error about the content of a file read by [`super::UrdfDocument::load`]: the file,
    /// the line of the element at fault (0 where no element is at fault), and the error
    /// ([`UrdfError::kind`] unwraps it). Errors that name their file already (XML, attribute,
    /// element, xacro, strict, I/O) are never wrapped.
    #[error("{}", at(source_name, *line, error))]
    InFile {
        /// The file's path.
        source_name: String,
        /// The 1-based line of the element at fault, 0 if none.
        line: usize,
        /// The error.
        error: Box<UrdfError>,
    },
    /// The file holds more than a differential drive: movable joints other than the two drive
    /// wheels, which the spec S-4 WMR model does not have. Reading it as the WMR would drop
    /// them and the links below them; [`super::UrdfOptions::fixed_joints`] takes them as fixed
    /// at position 0 instead, when asked for.
    #[error(
        "{source_name}: more than a differential drive: joint(s) {} move link(s) {} \
         ({mass:.3} kg of {total_mass:.3} kg), which the WMR model does not have; to run it as a \
         differential drive make them fixed joints in a copy of the file (`pfaff urdf \
         {source_name} --fixed-joints {}` shows what that reads), or use `pfaff dynamics` for \
         the whole tree",
        quoted(joints), quoted(links), joints.join(",")
    )]
    NotDifferentialDrive {
        /// The file's path, or `URDF text`.
        source_name: String,
        /// The movable joints other than the wheels.
        joints: Vec<String>,
        /// The links they move.
        links: Vec<String>,
        /// The mass of those links, kg.
        mass: f64,
        /// The mass of every link of the file, kg.
        total_mass: f64,
    },
    /// A joint named in [`super::UrdfOptions::fixed_joints`] does not exist, is fixed already,
    /// or is a drive wheel.
    #[error("fixed joint '{joint}' {reason}")]
    InvalidFixedJoint {
        /// The name given.
        joint: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An option has an invalid value.
    #[error("invalid option {name} = {value}: {requirement}")]
    InvalidOption {
        /// The option's field name in `UrdfOptions`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// Two `<link>` elements share a name.
    #[error("duplicate link name '{name}'")]
    DuplicateLink {
        /// The repeated name.
        name: String,
    },
    /// Two `<joint>` elements share a name.
    #[error("duplicate joint name '{name}'")]
    DuplicateJoint {
        /// The repeated name.
        name: String,
    },
    /// A joint's `<parent>` or `<child>` names a link that is not in the file.
    #[error("joint '{joint}' refers to link '{link}', which does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of more than one joint: the file is not a tree.
    #[error("link '{link}' is the child of several joints: {joints:?}")]
    MultipleParents {
        /// The link.
        link: String,
        /// The joints that have it as child.
        joints: Vec<String>,
    },
    /// Some links form a closed loop (a joint chain that never reaches a root).
    #[error("links {links:?} form a kinematic loop")]
    KinematicLoop {
        /// The links on or below the loop.
        links: Vec<String>,
    },
    /// No link is a root (the file has no links, or every link is some joint's child).
    #[error("no base link: no link is free of a parent joint")]
    NoBaseLink,
    /// More than one link has no parent joint and no base link was chosen.
    #[error("ambiguous base: several root links {candidates:?}; choose one with base_link")]
    AmbiguousBase {
        /// The root links.
        candidates: Vec<String>,
    },
    /// The base link chosen in the options does not exist.
    #[error("base link '{link}' does not exist")]
    BaseLinkNotFound {
        /// The name given.
        link: String,
    },
    /// A number the loader uses (origin, axis, mass, inertia, radius) is NaN or infinite.
    #[error("{owner}: {field} is not finite")]
    NonFinite {
        /// The link or joint holding it.
        owner: String,
        /// Which value (e.g. `origin xyz`, `mass`).
        field: &'static str,
    },
    /// A length, mass, inertia or axis component (or a mimic factor) is finite but larger in
    /// size than [`super::MAX_MAGNITUDE`]: the mass properties and matrices composed from it
    /// would overflow to infinity or NaN.
    #[error("{owner}: {field} has {value:e}, beyond the largest magnitude accepted, {limit:e}")]
    TooLarge {
        /// The link or joint holding it.
        owner: String,
        /// Which value (e.g. `origin xyz`, `mass`).
        field: &'static str,
        /// The value found.
        value: f64,
        /// [`super::MAX_MAGNITUDE`].
        limit: f64,
    },
    /// A link's `<inertial><mass>` is negative (chassis), or not positive (wheel).
    #[error("link '{link}' has mass {mass}, must be positive")]
    NonPositiveMass {
        /// The link.
        link: String,
        /// The mass found.
        mass: f64,
    },
    /// A link with positive mass has an inertia tensor that is not positive definite.
    #[error(
        "link '{link}': inertia tensor is not positive definite (smallest eigenvalue {min_eigenvalue:e})"
    )]
    InertiaNotPositiveDefinite {
        /// The link.
        link: String,
        /// The tensor's smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// An inertia the WMR model needs positive (`I_C` > 0, `I_w`, `I_m` ≥ 0, spec S-4) is not:
    /// tensors that are not positive definite, used as given, make the WMR's `M(q)` indefinite.
    #[error(
        "{quantity} = {value:.3e} kg m² must be {requirement}: the inertia of link(s) {links:?}, \
         used as given, is not positive definite"
    )]
    WmrInertiaNotPositive {
        /// `i_c`, `i_w` or `i_m`.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// `> 0` or `>= 0`.
        requirement: &'static str,
        /// The links aggregated into it.
        links: Vec<String>,
    },
    /// The links rigidly attached to the base have no mass in total (`m_C` would be 0).
    #[error("the chassis (links fixed to '{base}') has no mass")]
    NoChassisMass {
        /// The base link.
        base: String,
    },
    /// Auto-detection needs exactly two continuous joints on the chassis whose child link has
    /// a collision cylinder.
    #[error(
        "need exactly two wheel joints (continuous, child with a collision cylinder), found {found:?}"
    )]
    WheelJointsNotFound {
        /// The candidates found.
        found: Vec<String>,
    },
    /// A wheel joint named in the options does not exist.
    #[error("wheel joint '{name}' does not exist")]
    WheelJointNotFound {
        /// The name given.
        name: String,
    },
    /// A wheel joint is not of type `continuous`.
    #[error("wheel joint '{joint}' is {kind}, must be continuous")]
    WheelJointNotContinuous {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A wheel joint's parent is not part of the chassis (not fixed to the base).
    #[error("wheel joint '{joint}' hangs from link '{parent}', which is not fixed to the base")]
    WheelNotOnChassis {
        /// The joint.
        joint: String,
        /// Its parent link.
        parent: String,
    },
    /// The same joint was named as both wheels.
    #[error("joint '{joint}' is named as both the right and the left wheel")]
    SameWheelJoint {
        /// The joint.
        joint: String,
    },
    /// A wheel joint has no `<axis>` element (urdf-rs would silently use `1 0 0`).
    #[error("wheel joint '{joint}' has no <axis> element")]
    MissingAxis {
        /// The joint.
        joint: String,
    },
    /// A wheel joint's axis is the zero vector.
    #[error("wheel joint '{joint}' has a zero axis")]
    DegenerateAxis {
        /// The joint.
        joint: String,
    },
    /// A wheel link has no `<collision>` cylinder, the only source of the wheel radius `r`.
    #[error("wheel link '{link}' has no <collision><geometry><cylinder>")]
    NoCollisionCylinder {
        /// The wheel link.
        link: String,
    },
    /// A wheel link has several collision cylinders of different radii.
    #[error("wheel link '{link}' has collision cylinders of different radii {radii:?}")]
    AmbiguousCollisionCylinder {
        /// The wheel link.
        link: String,
        /// The radii found.
        radii: Vec<f64>,
    },
    /// A wheel's collision cylinder radius is not positive.
    #[error("wheel link '{link}' has cylinder radius {radius}, must be positive")]
    NonPositiveRadius {
        /// The wheel link.
        link: String,
        /// The radius found.
        radius: f64,
    },
    /// The two wheel joints are at the same place (`b = 0`).
    #[error("wheel joints '{right}' and '{left}' coincide")]
    WheelsCoincide {
        /// The right wheel joint.
        right: String,
        /// The left wheel joint.
        left: String,
    },
    /// The line joining the wheel joints is not along the base's lateral `y` axis, so the
    /// base's `x` axis is not the driving direction the model assumes.
    #[error("axle '{right}'–'{left}' is {angle_rad} rad off the base's y axis")]
    AxleNotLateral {
        /// The right wheel joint.
        right: String,
        /// The left wheel joint.
        left: String,
        /// Angle between the axle line and the base `y` axis, rad.
        angle_rad: f64,
    },
    /// The joint named as the right wheel is on the left (larger `y`), or vice versa.
    #[error("wheel joint '{right}' named right is left of '{left}' (x forward, y left)")]
    WheelsSwapped {
        /// The joint named right.
        right: String,
        /// The joint named left.
        left: String,
    },
    /// The wheel spin axes are not (anti)parallel to each other and to the axle line.
    #[error("wheel joints '{right}' and '{left}' are not coaxial: {angle_rad} rad off the axle")]
    NotCoaxial {
        /// The right wheel joint.
        right: String,
        /// The left wheel joint.
        left: String,
        /// Largest angle between a spin axis and the axle line, rad.
        angle_rad: f64,
    },
    /// The two wheels differ in a quantity the model takes as common (`r`, `m_w`, `I_w`, `I_m`).
    #[error("wheels '{right}' and '{left}' differ in {quantity}: {right_value} vs {left_value}")]
    WheelMismatch {
        /// The right wheel link.
        right: String,
        /// The left wheel link.
        left: String,
        /// The quantity (`r`, `m_w`, `i_w`, `i_m`).
        quantity: &'static str,
        /// Its value on the right wheel.
        right_value: f64,
        /// Its value on the left wheel.
        left_value: f64,
    },
}
