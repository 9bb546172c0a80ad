//! [`UrdfDocument`]: a URDF file read once, with its warnings, from which every builder (the
//! WMR parameters, the rigid-body tree, the mobile manipulator) takes what it needs.

use std::fmt::Display;
use std::io::Read;
use std::path::Path;

use super::inertial::{LinkMass, link_masses};
use super::reader::{self, XmlFacts};
use super::warning::{UrdfWarning, condense};
use super::{UrdfError, UrdfOptions, UrdfWmr};
use crate::multibody::{MultibodyError, MultibodyModel, MultibodyOptions};

/// A URDF document, parsed once (`docs/urdf.md`): the robot's links and joints as urdfdom reads
/// them, each link's validated mass properties, where each element is in the file, and the
/// warnings of the reading.
///
/// ```
/// use pfaff_robots::urdf::UrdfDocument;
/// let text = r#"<robot name="r" xmlns:xacro="http://ros.org/wiki/xacro">
///   <link name="base"><contact/></link>
///   <link name="arm"><inertial><mass value="1"/>
///     <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/></inertial></link>
///   <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/></joint>
/// </robot>"#;
/// let doc = UrdfDocument::parse(text, "r.urdf").unwrap();
/// let lines: Vec<String> = doc.warnings().iter().map(|w| w.to_string()).collect();
/// assert_eq!(lines.len(), 2);
/// assert!(lines[0].starts_with("r.urdf:2: <contact> inside <link> of link 'base'"));
/// assert!(lines[1].starts_with("r.urdf:3: link 'arm': principal moments"));
/// let tree = doc.multibody(&Default::default()).unwrap();
/// assert_eq!(tree.coordinate_names(), ["j"]);
/// ```
#[derive(Debug, Clone)]
pub struct UrdfDocument {
    source: String,
    pub(crate) robot: urdf_rs::Robot,
    pub(crate) facts: XmlFacts,
    pub(crate) masses: Vec<LinkMass>,
    warnings: Vec<UrdfWarning>,
    /// Read by [`Self::load`]: the builders' errors then name the file (and line).
    from_file: bool,
}

impl UrdfDocument {
    /// Reads URDF `text`; `source_name` (a path, or e.g. `URDF text`) names it in every warning
    /// and error.
    ///
    /// Never panics: any text gives `Ok` or a typed error (`crates/robots/tests/it/fuzz_urdf.rs`).
    pub fn parse(text: &str, source_name: &str) -> Result<Self, UrdfError> {
        Self::read(text, source_name, false)
    }

    /// [`Self::parse`]; `from_file`: errors name the file ([`UrdfError::InFile`]).
    fn read(text: &str, source_name: &str, from_file: bool) -> Result<Self, UrdfError> {
        let parsed = reader::read(text, source_name)?;
        let mut warnings = parsed.warnings;
        let masses = link_masses(&parsed.robot, &parsed.facts, source_name, &mut warnings)
            .map_err(|e| {
                if from_file {
                    let line = error_line(&parsed.robot, &parsed.facts, &e);
                    e.in_file(source_name, line)
                } else {
                    e
                }
            })?;
        Ok(Self {
            source: source_name.to_owned(),
            robot: parsed.robot,
            facts: parsed.facts,
            masses,
            warnings: condense(warnings),
            from_file,
        })
    }

    /// Reads the URDF file at `path` (named by its path in messages): a regular file (not a
    /// directory, device or FIFO) of at most [`MAX_URDF_BYTES`], in UTF-8; anything else is
    /// [`UrdfError::Io`] naming the path and the reason.
    pub fn load(path: &Path) -> Result<Self, UrdfError> {
        let text = read_limited(path)?;
        Self::read(&text, &path.display().to_string(), true)
    }

    /// The file's path, or the name given to [`Self::parse`].
    pub fn source_name(&self) -> &str {
        &self.source
    }

    /// The `<robot name>` (empty if the file gives none, with a warning).
    pub fn robot_name(&self) -> &str {
        &self.robot.name
    }

    /// Every link's name, in file order.
    pub fn link_names(&self) -> Vec<&str> {
        self.robot.links.iter().map(|l| l.name.as_str()).collect()
    }

    /// Every joint's name, in file order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.robot.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// The reading's warnings (XML and URDF quirks, inertias used as given), one line each;
    /// the same kind more than [`super::REPEAT_LIMIT`] times is one warning with the count.
    /// Each builder's result repeats them with its own (see [`UrdfWmr::warnings`],
    /// [`MultibodyModel::warnings`]).
    pub fn warnings(&self) -> &[UrdfWarning] {
        &self.warnings
    }

    /// The spec S-4 WMR parameters ([`crate::urdf`]). Read by [`Self::load`], errors name the
    /// file and the line of the element at fault ([`UrdfError::InFile`]).
    pub fn wmr(&self, opts: &UrdfOptions) -> Result<UrdfWmr, UrdfError> {
        super::loader::build(self, opts).map_err(|e| self.locate(e))
    }

    /// `e` as [`UrdfError::InFile`] if this document was read from a file.
    pub(crate) fn locate(&self, e: UrdfError) -> UrdfError {
        if self.from_file {
            let line = error_line(&self.robot, &self.facts, &e);
            e.in_file(&self.source, line)
        } else {
            e
        }
    }

    /// Whether the document was read from a file ([`Self::load`]).
    pub(crate) fn is_file(&self) -> bool {
        self.from_file
    }

    /// The rigid-body tree ([`crate::multibody`]).
    pub fn multibody(&self, opts: &MultibodyOptions) -> Result<MultibodyModel, MultibodyError> {
        crate::multibody::from_document(self, opts)
    }

    /// The 1-based line of a joint, by index (0 if unknown).
    pub(crate) fn joint_line(&self, j: usize) -> usize {
        self.facts.joint_line.get(j).copied().unwrap_or(0)
    }

    /// The 1-based line of a link, by index (0 if unknown).
    pub(crate) fn link_line(&self, l: usize) -> usize {
        self.facts.link_line.get(l).copied().unwrap_or(0)
    }

    /// A warning about this document.
    pub(crate) fn warning(
        &self,
        line: usize,
        kind: impl Into<String>,
        message: impl Into<String>,
    ) -> UrdfWarning {
        UrdfWarning::new(&self.source, line, kind, message)
    }

    /// This document's warnings followed by `more`, condensed together.
    pub(crate) fn with_warnings(&self, more: Vec<UrdfWarning>) -> Vec<UrdfWarning> {
        let mut all = self.warnings.clone();
        all.extend(more);
        condense(all)
    }
}

/// The line of the element an error is about (0 where none is named): the second of two
/// links or joints of one name, the joint or link named otherwise.
pub(crate) fn error_line(robot: &urdf_rs::Robot, facts: &XmlFacts, e: &UrdfError) -> usize {
    let link = |name: &str| {
        robot
            .links
            .iter()
            .position(|l| l.name == name)
            .and_then(|i| facts.link_line.get(i).copied())
    };
    let joint = |name: &str| {
        robot
            .joints
            .iter()
            .position(|j| j.name == name)
            .and_then(|i| facts.joint_line.get(i).copied())
    };
    let second = |lines: Vec<usize>| lines.get(1).copied();
    use UrdfError as E;
    let found = match e {
        E::DuplicateLink { name } => second(
            robot
                .links
                .iter()
                .zip(&facts.link_line)
                .filter(|(l, _)| &l.name == name)
                .map(|(_, &n)| n)
                .collect(),
        ),
        E::DuplicateJoint { name } => second(
            robot
                .joints
                .iter()
                .zip(&facts.joint_line)
                .filter(|(j, _)| &j.name == name)
                .map(|(_, &n)| n)
                .collect(),
        ),
        E::MissingLink { joint: j, .. }
        | E::WheelJointNotContinuous { joint: j, .. }
        | E::WheelNotOnChassis { joint: j, .. }
        | E::SameWheelJoint { joint: j }
        | E::MissingAxis { joint: j }
        | E::DegenerateAxis { joint: j }
        | E::WheelsCoincide { right: j, .. }
        | E::AxleNotLateral { right: j, .. }
        | E::WheelsSwapped { right: j, .. }
        | E::NotCoaxial { right: j, .. } => joint(j),
        E::MultipleParents { link: l, .. }
        | E::NonPositiveMass { link: l, .. }
        | E::InertiaNotPositiveDefinite { link: l, .. }
        | E::NoChassisMass { base: l }
        | E::NoCollisionCylinder { link: l }
        | E::AmbiguousCollisionCylinder { link: l, .. }
        | E::NonPositiveRadius { link: l, .. }
        | E::WheelMismatch { right: l, .. } => link(l),
        E::KinematicLoop { links } | E::WmrInertiaNotPositive { links, .. } => {
            links.first().and_then(|l| link(l))
        }
        E::NonFinite { owner, .. } | E::TooLarge { owner, .. } => {
            link(owner).or_else(|| joint(owner))
        }
        _ => None,
    };
    found.unwrap_or(0)
}

/// The largest URDF file [`UrdfDocument::load`] reads: 64 MiB (the largest file of the corpus,
/// PR2's, is 129 KB).
pub const MAX_URDF_BYTES: u64 = 64 << 20;

/// The text of the file at `path`: a regular file of at most [`MAX_URDF_BYTES`], in UTF-8.
/// Devices and FIFOs (`/dev/zero`, a pipe that never ends) are refused before reading, and the
/// read stops one byte past the limit whatever the metadata said.
fn read_limited(path: &Path) -> Result<String, UrdfError> {
    let io = |message: String| UrdfError::Io {
        path: path.to_owned(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| io(e.to_string()))?;
    if meta.is_dir() {
        return Err(io("is a directory, not a URDF file".into()));
    }
    if !meta.is_file() {
        return Err(io(
            "is not a regular file (a device, FIFO or socket); pfaff reads URDF from files".into(),
        ));
    }
    let too_big = || {
        io(format!(
            "is larger than {} MiB, the largest URDF file pfaff reads",
            MAX_URDF_BYTES >> 20
        ))
    };
    if meta.len() > MAX_URDF_BYTES {
        return Err(too_big());
    }
    let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let mut bytes = Vec::new();
    file.take(MAX_URDF_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_URDF_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|e| {
        io(format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Strict reading: `Ok` if there is no warning, else [`UrdfError::Strict`] with the first one
/// (`pfaff urdf --strict`, `pfaff dynamics --strict`). Takes [`UrdfWarning`]s or their lines.
pub fn refuse_warnings<W: Display>(warnings: &[W]) -> Result<(), UrdfError> {
    match warnings.first() {
        Some(w) => Err(UrdfError::Strict {
            warning: w.to_string(),
        }),
        None => Ok(()),
    }
}
