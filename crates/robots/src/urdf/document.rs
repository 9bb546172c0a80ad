//! [`UrdfDocument`]: a URDF file read once, with its warnings, from which every builder (the
//! WMR parameters, the rigid-body tree, the mobile manipulator) takes what it needs.

use std::fmt::Display;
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
}

impl UrdfDocument {
    /// Reads URDF `text`; `source_name` (a path, or e.g. `URDF text`) names it in every warning
    /// and error.
    ///
    /// Never panics: any text gives `Ok` or a typed error (`crates/robots/tests/it/fuzz_urdf.rs`).
    pub fn parse(text: &str, source_name: &str) -> Result<Self, UrdfError> {
        let parsed = reader::read(text, source_name)?;
        let mut warnings = parsed.warnings;
        let masses = link_masses(&parsed.robot, &parsed.facts, source_name, &mut warnings)?;
        Ok(Self {
            source: source_name.to_owned(),
            robot: parsed.robot,
            facts: parsed.facts,
            masses,
            warnings: condense(warnings),
        })
    }

    /// Reads the URDF file at `path` (named by its path in messages).
    pub fn load(path: &Path) -> Result<Self, UrdfError> {
        let text = std::fs::read_to_string(path).map_err(|e| UrdfError::Io {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
        Self::parse(&text, &path.display().to_string())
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

    /// The spec S-4 WMR parameters ([`crate::urdf`]).
    pub fn wmr(&self, opts: &UrdfOptions) -> Result<UrdfWmr, UrdfError> {
        super::loader::build(self, opts)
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
