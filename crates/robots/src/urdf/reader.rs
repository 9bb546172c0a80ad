//! The one URDF reader: the text is parsed once, by `quick-xml`, into a small element tree with
//! line numbers, and read from it as urdfdom (ROS, Pinocchio) reads it, into the
//! [`urdf_rs::Robot`] data model that every builder takes, with the facts urdf-rs's model
//! cannot hold (which joints wrote an `<axis>`, which links an `<inertial>`, lines) and the
//! warnings (`docs/urdf.md`).
//!
//! * **Errors** (the file is refused) only for what pfaff would read wrongly: XML that is not
//!   well-formed; a missing or malformed value in an attribute pfaff uses (names, joint types,
//!   parents and children, joint and inertial `<origin>`, `<axis>`, `<mass>`, `<inertia>`,
//!   `<mimic>`), naming file, line, element and attribute; xacro source (`<xacro:…>` elements,
//!   or a `${…}`/`$(…)` substitution in an attribute pfaff uses).
//! * **Warnings** (the thing is ignored, or the URDF default used) for everything else that is
//!   not plain URDF: unknown or misplaced elements, stray text, a second element where URDF
//!   reads the first, unknown attributes, malformed visual, collision, limit or dynamics data,
//!   substitutions in attributes, text or comments pfaff does not use.
//! * **Silently ignored**, as documented: what URDF defines and pfaff does not model
//!   (`<visual>`, `<collision>` beyond the wheels' cylinders, `<material>`, `<gazebo>`,
//!   `<transmission>`, `<ros2_control>`, `<sensor>`, `<limit>`, `<dynamics>`, `<calibration>`,
//!   `<safety_controller>`), namespace declarations (`xmlns:xacro` among them: xacro's own output
//!   keeps it), the XML declaration, processing instructions and the document type.

use std::collections::HashSet;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

use super::UrdfError;
use super::warning::UrdfWarning;

/// What the parsed robot does not say: whether an `<axis>` or `<inertial>` was written (urdf-rs's
/// model fills them with defaults) and where each link and joint is in the file.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub(crate) struct XmlFacts {
    /// Joints with an `<axis>` child.
    pub(crate) joints_with_axis: HashSet<String>,
    /// Links with an `<inertial>` child.
    pub(crate) links_with_inertial: HashSet<String>,
    /// The line of each `<link>`, by link index.
    pub(crate) link_line: Vec<usize>,
    /// The line of each `<joint>`, by joint index.
    pub(crate) joint_line: Vec<usize>,
    /// The line of each link's `<inertial>` (0 without one), by link index.
    pub(crate) inertial_line: Vec<usize>,
    /// The joints a `<transmission>` names (`<joint name="…">`), or a `<ros2_control>` block
    /// commands (`<joint name="…">` with a `<command_interface>`): the file's actuated joints.
    pub(crate) actuated_joints: Vec<String>,
}

/// The reader's result.
#[derive(Debug, Clone)]
pub(crate) struct Parsed {
    pub(crate) robot: urdf_rs::Robot,
    pub(crate) facts: XmlFacts,
    pub(crate) warnings: Vec<UrdfWarning>,
}

// ---------------------------------------------------------------------------------------------
// The element tree.

#[derive(Debug, Clone)]
struct Attr {
    key: String,
    value: String,
    line: usize,
    /// Why the value could not be unescaped (it is then the raw text).
    bad_escape: Option<String>,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    line: usize,
    attrs: Vec<Attr>,
    children: Vec<Node>,
}

#[derive(Debug, Clone)]
enum Node {
    Element(Element),
    Text { line: usize, text: String },
    Comment { line: usize, text: String },
}

impl Element {
    fn attr(&self, key: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.key == key)
    }

    fn elements(&self) -> impl Iterator<Item = &Element> {
        self.children.iter().filter_map(|n| match n {
            Node::Element(e) => Some(e),
            _ => None,
        })
    }
}

/// 1-based line of byte offset `at`, from the sorted offsets of the newlines.
fn line_of(newlines: &[usize], at: usize) -> usize {
    1 + newlines.partition_point(|&n| n < at)
}

fn xml_error(source: &str, line: usize, message: impl std::fmt::Display) -> UrdfError {
    UrdfError::Xml {
        source_name: source.to_owned(),
        line,
        message: message.to_string(),
    }
}

fn element(
    tag: &BytesStart<'_>,
    at: usize,
    newlines: &[usize],
    source: &str,
) -> Result<Element, UrdfError> {
    let line = line_of(newlines, at);
    let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
    // The tag's text after `<`, to place each attribute on its own line.
    let raw = String::from_utf8_lossy(tag.as_ref()).into_owned();
    let mut attrs = Vec::new();
    for attr in tag.attributes() {
        let attr = attr.map_err(|e| xml_error(source, line, format!("in <{name}>: {e}")))?;
        let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let (value, bad_escape) = match attr.unescape_value() {
            Ok(v) => (v.into_owned(), None),
            Err(e) => (
                String::from_utf8_lossy(&attr.value).into_owned(),
                Some(e.to_string()),
            ),
        };
        let offset = raw.find(&format!("{key}=")).or_else(|| raw.find(&key));
        let newlines_before = offset.map_or(0, |o| raw[..o].matches('\n').count());
        attrs.push(Attr {
            key,
            value,
            line: line + newlines_before,
            bad_escape,
        });
    }
    Ok(Element {
        name,
        line,
        attrs,
        children: Vec::new(),
    })
}

/// Parses `text` into its top-level nodes; any XML error names its line.
fn parse_xml(text: &str, source: &str) -> Result<Vec<Node>, UrdfError> {
    let newlines: Vec<usize> = text
        .bytes()
        .enumerate()
        .filter(|&(_, b)| b == b'\n')
        .map(|(i, _)| i)
        .collect();
    let mut reader = Reader::from_str(text);
    let mut top: Vec<Node> = Vec::new();
    let mut stack: Vec<Element> = Vec::new();
    fn push(stack: &mut [Element], top: &mut Vec<Node>, node: Node) {
        match stack.last_mut() {
            Some(parent) => parent.children.push(node),
            None => top.push(node),
        }
    }
    loop {
        let at = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let pos = usize::try_from(reader.error_position()).unwrap_or(at);
            xml_error(source, line_of(&newlines, pos), e)
        })?;
        match event {
            Event::Start(tag) => stack.push(element(&tag, at, &newlines, source)?),
            Event::Empty(tag) => {
                let e = element(&tag, at, &newlines, source)?;
                push(&mut stack, &mut top, Node::Element(e));
            }
            Event::End(_) => {
                if let Some(done) = stack.pop() {
                    push(&mut stack, &mut top, Node::Element(done));
                }
            }
            Event::Text(t) => {
                let s = t.decode().map_or_else(
                    |_| String::from_utf8_lossy(t.as_ref()).into_owned(),
                    |c| c.into_owned(),
                );
                push(
                    &mut stack,
                    &mut top,
                    Node::Text {
                        line: line_of(&newlines, at + leading_ws(&s)),
                        text: s,
                    },
                );
            }
            Event::CData(t) => {
                let s = String::from_utf8_lossy(t.as_ref()).into_owned();
                push(
                    &mut stack,
                    &mut top,
                    Node::Text {
                        line: line_of(&newlines, at),
                        text: s,
                    },
                );
            }
            Event::GeneralRef(r) => {
                let s = format!("&{};", String::from_utf8_lossy(r.as_ref()));
                push(
                    &mut stack,
                    &mut top,
                    Node::Text {
                        line: line_of(&newlines, at),
                        text: s,
                    },
                );
            }
            Event::Comment(t) => {
                let s = String::from_utf8_lossy(t.as_ref()).into_owned();
                push(
                    &mut stack,
                    &mut top,
                    Node::Comment {
                        line: line_of(&newlines, at),
                        text: s,
                    },
                );
            }
            Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(open) = stack.last() {
        return Err(xml_error(
            source,
            open.line,
            format!("<{}> is never closed", open.name),
        ));
    }
    Ok(top)
}

/// Bytes of leading whitespace of `s` (a text event's line is that of its first character).
fn leading_ws(s: &str) -> usize {
    s.len() - s.trim_start().len()
}

// ---------------------------------------------------------------------------------------------
// Reading URDF from the element tree.

/// The first `${…}` or `$(…)` substitution in `value`, shortened for a message.
fn substitution(value: &str) -> Option<String> {
    let start = value.find("${").or_else(|| value.find("$("))?;
    let rest = &value[start..];
    let close = if rest.as_bytes()[1] == b'{' { '}' } else { ')' };
    let end = rest.find(close).map_or(rest.len(), |i| i + 1);
    // An unclosed substitution is shown up to its line's end.
    let shown = rest[..end].lines().next().unwrap_or_default();
    let mut out: String = shown.chars().take(60).collect();
    if shown.len() < end || shown.chars().count() > 60 {
        out.push('…');
    }
    Some(out)
}

/// Where an element sits, for messages: `<origin> of joint 'imu_joint'`.
fn place(element: &str, owner: &str) -> String {
    if owner.is_empty() {
        format!("<{element}>")
    } else {
        format!("<{element}> of {owner}")
    }
}

struct Walk<'a> {
    source: &'a str,
    warnings: Vec<UrdfWarning>,
}

/// The elements and attributes each URDF element may hold (urdfdom's vocabulary).
fn known_attrs(element: &str) -> &'static [&'static str] {
    match element {
        "robot" => &["name", "version"],
        "link" => &["name"],
        "joint" => &["name", "type"],
        "origin" => &["xyz", "rpy"],
        "mass" => &["value"],
        "inertia" => &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        "axis" => &["xyz"],
        "parent" | "child" => &["link"],
        "mimic" => &["joint", "multiplier", "offset"],
        "limit" => &["lower", "upper", "effort", "velocity"],
        "dynamics" => &["damping", "friction"],
        "calibration" => &["rising", "falling", "reference_position"],
        "safety_controller" => &[
            "soft_lower_limit",
            "soft_upper_limit",
            "k_position",
            "k_velocity",
        ],
        "visual" | "collision" | "material" => &["name"],
        "box" => &["size"],
        "cylinder" | "capsule" => &["radius", "length"],
        "sphere" => &["radius"],
        "mesh" => &["filename", "scale"],
        "color" => &["rgba"],
        "texture" => &["filename"],
        _ => &[],
    }
}

/// Opaque top-level elements: URDF (or ROS) defines them; pfaff reads nothing inside.
const OPAQUE: [&str; 5] = [
    "material",
    "gazebo",
    "transmission",
    "ros2_control",
    "sensor",
];

impl Walk<'_> {
    fn warn(&mut self, line: usize, kind: impl Into<String>, message: impl Into<String>) {
        self.warnings
            .push(UrdfWarning::new(self.source, line, kind, message));
    }

    fn xacro_error(&self, line: usize, construct: String) -> UrdfError {
        UrdfError::Xacro {
            source_name: self.source.to_owned(),
            line,
            construct,
        }
    }

    /// A required attribute pfaff uses: present, no substitution, unescaped.
    fn used<'e>(&self, e: &'e Element, key: &str, owner: &str) -> Result<&'e str, UrdfError> {
        match self.used_opt(e, key, owner)? {
            Some(v) => Ok(v),
            None => Err(UrdfError::Element {
                source_name: self.source.to_owned(),
                line: e.line,
                element: place(&e.name, owner),
                reason: format!("attribute {key} is required"),
            }),
        }
    }

    /// An optional attribute pfaff uses.
    fn used_opt<'e>(
        &self,
        e: &'e Element,
        key: &str,
        owner: &str,
    ) -> Result<Option<&'e str>, UrdfError> {
        let Some(a) = e.attr(key) else {
            return Ok(None);
        };
        if let Some(s) = substitution(&a.value) {
            return Err(self.xacro_error(
                a.line,
                format!("{s} in attribute {key} of {}", place(&e.name, owner)),
            ));
        }
        if let Some(why) = &a.bad_escape {
            return Err(self.attr_error(e, a, owner, why.clone()));
        }
        Ok(Some(a.value.as_str()))
    }

    fn attr_error(&self, e: &Element, a: &Attr, owner: &str, reason: String) -> UrdfError {
        UrdfError::Attribute {
            source_name: self.source.to_owned(),
            line: a.line,
            element: place(&e.name, owner).into(),
            attribute: a.key.clone(),
            value: a.value.as_str().into(),
            reason,
        }
    }

    /// Numbers of a used attribute: `n` of them, separated by white space.
    fn numbers<const N: usize>(
        &self,
        e: &Element,
        key: &str,
        owner: &str,
    ) -> Result<Option<[f64; N]>, UrdfError> {
        if self.used_opt(e, key, owner)?.is_none() {
            return Ok(None);
        }
        let a = e.attr(key).expect("present");
        numbers_of::<N>(&a.value)
            .map(Some)
            .map_err(|reason| self.attr_error(e, a, owner, reason))
    }

    fn number(&self, e: &Element, key: &str, owner: &str) -> Result<Option<f64>, UrdfError> {
        Ok(self.numbers::<1>(e, key, owner)?.map(|[x]| x))
    }

    /// Unknown attributes of `e` (namespace declarations aside) and substitutions in the known
    /// ones pfaff does not read: warnings.
    fn check_attrs(&mut self, e: &Element, owner: &str, used: &[&str]) {
        let known = known_attrs(&e.name);
        for a in &e.attrs {
            if a.key == "xmlns" || a.key.starts_with("xmlns:") {
                continue;
            }
            if !known.contains(&a.key.as_str()) {
                self.warn(
                    a.line,
                    format!("unknown attribute {} of <{}>", a.key, e.name),
                    format!(
                        "attribute {}=\"{}\" of {} is not URDF; ignored",
                        a.key,
                        short(&a.value),
                        place(&e.name, owner)
                    ),
                );
            } else if !used.contains(&a.key.as_str())
                && let Some(s) = substitution(&a.value)
            {
                self.warn(
                    a.line,
                    "unexpanded xacro substitution where pfaff reads nothing",
                    format!(
                        "unexpanded xacro substitution {s} in attribute {} of {}; pfaff does \
                         not use it",
                        a.key,
                        place(&e.name, owner)
                    ),
                );
            }
        }
    }

    /// Text and comments inside `e`: stray text is a warning, and so is a substitution in a
    /// comment.
    fn check_text(&mut self, e: &Element, owner: &str) {
        for n in &e.children {
            match n {
                Node::Text { line, text } if !text.trim().is_empty() => self.warn(
                    *line,
                    format!("text inside <{}>", e.name),
                    format!(
                        "text \"{}\" inside {} is not URDF; ignored",
                        short(text.trim()),
                        place(&e.name, owner)
                    ),
                ),
                Node::Comment { line, text } => self.check_comment(*line, text),
                _ => {}
            }
        }
    }

    fn check_comment(&mut self, line: usize, text: &str) {
        if let Some(s) = substitution(text) {
            self.warn(
                line,
                "unexpanded xacro substitution in a comment",
                format!("unexpanded xacro substitution {s} in a comment; ignored"),
            );
        }
    }

    /// An element pfaff reads nothing from (`<gazebo>`, visuals, an unknown element): a
    /// `<xacro:…>` element anywhere inside is an error; substitutions in its attributes, text or
    /// comments are warnings.
    fn opaque(&mut self, e: &Element) -> Result<(), UrdfError> {
        if e.name.starts_with("xacro:") {
            return Err(self.xacro_error(e.line, format!("<{}> element", e.name)));
        }
        for a in &e.attrs {
            if let Some(s) = substitution(&a.value) {
                self.warn(
                    a.line,
                    "unexpanded xacro substitution where pfaff reads nothing",
                    format!(
                        "unexpanded xacro substitution {s} in attribute {} of <{}>; pfaff does \
                         not use it",
                        a.key, e.name
                    ),
                );
            }
        }
        for n in &e.children {
            match n {
                Node::Element(c) => self.opaque(c)?,
                Node::Text { line, text } => {
                    if let Some(s) = substitution(text) {
                        self.warn(
                            *line,
                            "unexpanded xacro substitution where pfaff reads nothing",
                            format!(
                                "unexpanded xacro substitution {s} in the text of <{}>; pfaff \
                                 does not use it",
                                e.name
                            ),
                        );
                    }
                }
                Node::Comment { line, text } => self.check_comment(*line, text),
            }
        }
        Ok(())
    }

    /// A child element URDF does not have here: ignored with a warning (after the xacro check).
    fn unknown(&mut self, child: &Element, parent: &Element, owner: &str) -> Result<(), UrdfError> {
        self.opaque(child)?;
        self.warn(
            child.line,
            format!("<{}> inside <{}>", child.name, parent.name),
            format!(
                "<{}> inside {} is not URDF there; ignored",
                child.name,
                place(&parent.name, owner)
            ),
        );
        Ok(())
    }

    /// A second `<origin>` (…) where URDF reads the first: ignored with a warning.
    fn duplicate(
        &mut self,
        child: &Element,
        parent: &Element,
        owner: &str,
    ) -> Result<(), UrdfError> {
        self.opaque(child)?;
        self.warn(
            child.line,
            format!("second <{}> inside <{}>", child.name, parent.name),
            format!(
                "a second <{}> inside {}; URDF reads the first, this one is ignored",
                child.name,
                place(&parent.name, owner)
            ),
        );
        Ok(())
    }

    /// The children of `e` by name, the first of each of `single` kept and later ones warned
    /// about; children not in `single` or `many` are unknown (warned). Text and comments are
    /// checked.
    fn children<'e>(
        &mut self,
        e: &'e Element,
        owner: &str,
        single: &[&str],
        many: &[&str],
    ) -> Result<Vec<&'e Element>, UrdfError> {
        self.check_text(e, owner);
        let mut out: Vec<&Element> = Vec::new();
        for c in e.elements() {
            if c.name.starts_with("xacro:") {
                return Err(self.xacro_error(c.line, format!("<{}> element", c.name)));
            }
            if single.contains(&c.name.as_str()) {
                if out.iter().any(|o| o.name == c.name) {
                    self.duplicate(c, e, owner)?;
                } else {
                    out.push(c);
                }
            } else if many.contains(&c.name.as_str()) {
                out.push(c);
            } else {
                self.unknown(c, e, owner)?;
            }
        }
        Ok(out)
    }

    fn pose(&mut self, o: Option<&Element>, owner: &str) -> Result<urdf_rs::Pose, UrdfError> {
        let Some(o) = o else {
            return Ok(urdf_rs::Pose::default());
        };
        self.check_attrs(o, owner, &["xyz", "rpy"]);
        self.check_text(o, owner);
        for c in o.elements() {
            self.unknown(c, o, owner)?;
        }
        // In file order, so the first fault written is the one reported.
        for a in &o.attrs {
            if a.key == "xyz" || a.key == "rpy" {
                self.numbers::<3>(o, &a.key, owner)?;
            }
        }
        let xyz = self.numbers::<3>(o, "xyz", owner)?.unwrap_or_default();
        let rpy = self.numbers::<3>(o, "rpy", owner)?.unwrap_or_default();
        Ok(urdf_rs::Pose {
            xyz: urdf_rs::Vec3(xyz),
            rpy: urdf_rs::Vec3(rpy),
        })
    }

    /// A leaf element pfaff reads attributes from: unknown attributes, children and text warned.
    fn leaf(&mut self, e: &Element, owner: &str, used: &[&str]) -> Result<(), UrdfError> {
        self.check_attrs(e, owner, used);
        self.check_text(e, owner);
        for c in e.elements() {
            self.unknown(c, e, owner)?;
        }
        Ok(())
    }

    fn inertial(&mut self, e: &Element, owner: &str) -> Result<urdf_rs::Inertial, UrdfError> {
        self.check_attrs(e, owner, &[]);
        let kids = self.children(e, owner, &["origin", "mass", "inertia"], &[])?;
        let find = |n: &str| kids.iter().copied().find(|c| c.name == n);
        let origin = self.pose(find("origin"), owner)?;
        let missing = |what: &str| UrdfError::Element {
            source_name: self.source.to_owned(),
            line: e.line,
            element: place("inertial", owner),
            reason: format!("no <{what}> element (URDF requires it)"),
        };
        let mass_el = find("mass").ok_or_else(|| missing("mass"))?;
        self.leaf(mass_el, owner, &["value"])?;
        self.used(mass_el, "value", owner)?;
        let mass = self.number(mass_el, "value", owner)?.unwrap_or_default();
        let inertia_el = find("inertia").ok_or_else(|| missing("inertia"))?;
        let names = known_attrs("inertia");
        self.leaf(inertia_el, owner, names)?;
        let mut v = [0.0; 6];
        for (slot, key) in v.iter_mut().zip(names) {
            self.used(inertia_el, key, owner)?;
            *slot = self.number(inertia_el, key, owner)?.unwrap_or_default();
        }
        Ok(urdf_rs::Inertial {
            origin,
            mass: urdf_rs::Mass { value: mass },
            inertia: urdf_rs::Inertia {
                ixx: v[0],
                ixy: v[1],
                ixz: v[2],
                iyy: v[3],
                iyz: v[4],
                izz: v[5],
            },
        })
    }

    /// A `<visual>` or `<collision>`: pfaff reads only the collision cylinders (the WMR's
    /// wheels). Anything malformed drops the element with a warning, as urdfdom drops it.
    fn shape(&mut self, e: &Element, owner: &str) -> Result<Option<urdf_rs::Collision>, UrdfError> {
        self.check_attrs(e, owner, &[]);
        let many: &[&str] = &[];
        let kids = if e.name == "visual" {
            self.children(e, owner, &["origin", "geometry", "material"], many)?
        } else {
            self.children(e, owner, &["origin", "geometry"], many)?
        };
        let what = format!("the <{}> of {owner}", e.name);
        let mut problems: Vec<(usize, String)> = Vec::new();
        let mut origin = urdf_rs::Pose::default();
        let mut geometry = None;
        for c in &kids {
            match c.name.as_str() {
                "origin" => {
                    self.check_attrs(c, owner, &[]);
                    self.check_text(c, owner);
                    for (key, slot) in [("xyz", &mut origin.xyz), ("rpy", &mut origin.rpy)] {
                        if let Some(a) = c.attr(key) {
                            match numbers_of::<3>(&a.value) {
                                Ok(v) => slot.0 = v,
                                Err(r) => problems.push((a.line, format!("origin {key}: {r}"))),
                            }
                        }
                    }
                }
                "geometry" => geometry = self.geometry(c, owner, &mut problems)?,
                "material" => self.material(c, owner)?,
                _ => {}
            }
        }
        if geometry.is_none() && problems.is_empty() {
            problems.push((e.line, "no <geometry> (URDF requires one)".to_owned()));
        }
        if !problems.is_empty() {
            let (line, reason) = problems.swap_remove(0);
            self.warn(
                line,
                format!("malformed <{}>", e.name),
                format!("{what}: {reason}; that <{}> is ignored", e.name),
            );
            return Ok(None);
        }
        let name = e.attr("name").map(|a| a.value.clone());
        Ok(geometry.map(|geometry| urdf_rs::Collision {
            name,
            origin,
            geometry,
        }))
    }

    fn geometry(
        &mut self,
        g: &Element,
        owner: &str,
        problems: &mut Vec<(usize, String)>,
    ) -> Result<Option<urdf_rs::Geometry>, UrdfError> {
        self.check_attrs(g, owner, &[]);
        self.check_text(g, owner);
        const SHAPES: [&str; 5] = ["box", "cylinder", "sphere", "mesh", "capsule"];
        let mut shape = None;
        for c in g.elements() {
            if c.name.starts_with("xacro:") {
                return Err(self.xacro_error(c.line, format!("<{}> element", c.name)));
            }
            if SHAPES.contains(&c.name.as_str()) && shape.is_none() {
                shape = Some(c);
            } else if SHAPES.contains(&c.name.as_str()) {
                self.duplicate(c, g, owner)?;
            } else {
                self.unknown(c, g, owner)?;
            }
        }
        let Some(s) = shape else {
            problems.push((
                g.line,
                "<geometry> holds no box, cylinder, sphere or mesh".into(),
            ));
            return Ok(None);
        };
        self.check_attrs(s, owner, &[]);
        self.check_text(s, owner);
        for c in s.elements() {
            self.unknown(c, s, owner)?;
        }
        let num = |key: &str, problems: &mut Vec<(usize, String)>| -> Option<f64> {
            match s.attr(key) {
                None => {
                    problems.push((s.line, format!("<{}> has no {key}", s.name)));
                    None
                }
                Some(a) => match numbers_of::<1>(&a.value) {
                    Ok([x]) => Some(x),
                    Err(r) => {
                        problems.push((
                            a.line,
                            format!("<{}> {key}=\"{}\": {r}", s.name, short(&a.value)),
                        ));
                        None
                    }
                },
            }
        };
        let geometry = match s.name.as_str() {
            "box" => match s.attr("size").map(|a| (a, numbers_of::<3>(&a.value))) {
                Some((_, Ok(v))) => Some(urdf_rs::Geometry::Box {
                    size: urdf_rs::Vec3(v),
                }),
                Some((a, Err(r))) => {
                    problems.push((a.line, format!("<box> size=\"{}\": {r}", short(&a.value))));
                    None
                }
                None => {
                    problems.push((s.line, "<box> has no size".into()));
                    None
                }
            },
            "cylinder" | "capsule" => {
                let (r, l) = (num("radius", problems), num("length", problems));
                match (r, l) {
                    (Some(radius), Some(length)) if s.name == "cylinder" => {
                        Some(urdf_rs::Geometry::Cylinder { radius, length })
                    }
                    (Some(radius), Some(length)) => {
                        Some(urdf_rs::Geometry::Capsule { radius, length })
                    }
                    _ => None,
                }
            }
            "sphere" => num("radius", problems).map(|radius| urdf_rs::Geometry::Sphere { radius }),
            _ => {
                let filename = s.attr("filename").map(|a| a.value.clone());
                let scale = match s.attr("scale") {
                    None => Ok(None),
                    Some(a) => numbers_of::<3>(&a.value)
                        .map(|v| Some(urdf_rs::Vec3(v)))
                        .map_err(|r| {
                            (a.line, format!("<mesh> scale=\"{}\": {r}", short(&a.value)))
                        }),
                };
                match (filename, scale) {
                    (_, Err(p)) => {
                        problems.push(p);
                        None
                    }
                    (None, _) => {
                        problems.push((s.line, "<mesh> has no filename".into()));
                        None
                    }
                    (Some(filename), Ok(scale)) => {
                        Some(urdf_rs::Geometry::Mesh { filename, scale })
                    }
                }
            }
        };
        Ok(geometry)
    }

    /// A `<material>` in a visual: read nothing, check its shape.
    fn material(&mut self, m: &Element, owner: &str) -> Result<(), UrdfError> {
        self.check_attrs(m, owner, &[]);
        let kids = self.children(m, owner, &["color", "texture"], &[])?;
        for c in kids {
            self.leaf(c, owner, &[])?;
            if let Some(a) = c.attr("rgba")
                && let Err(r) = numbers_of::<4>(&a.value)
            {
                self.warn(
                    a.line,
                    "malformed material color",
                    format!(
                        "material color rgba=\"{}\" of {owner}: {r}; ignored",
                        short(&a.value)
                    ),
                );
            }
        }
        Ok(())
    }

    /// An element of a joint that pfaff does not use (`<limit>`, `<dynamics>`, ...): its
    /// numbers checked, malformed ones warned about.
    fn unused_numbers(&mut self, e: &Element, owner: &str) -> Result<(), UrdfError> {
        self.leaf(e, owner, &[])?;
        for a in &e.attrs {
            if known_attrs(&e.name).contains(&a.key.as_str())
                && substitution(&a.value).is_none()
                && let Err(r) = numbers_of::<1>(&a.value)
            {
                self.warn(
                    a.line,
                    format!("malformed <{}>", e.name),
                    format!(
                        "{} attribute {}=\"{}\": {r}; pfaff does not use it",
                        place(&e.name, owner),
                        a.key,
                        short(&a.value)
                    ),
                );
            }
        }
        Ok(())
    }

    fn link(&mut self, e: &Element) -> Result<(urdf_rs::Link, Option<usize>), UrdfError> {
        let name = self.used(e, "name", "")?.to_owned();
        let owner = format!("link '{name}'");
        self.check_attrs(e, &owner, &["name"]);
        let kids = self.children(e, &owner, &["inertial"], &["visual", "collision"])?;
        let mut link = urdf_rs::Link {
            name,
            inertial: urdf_rs::Inertial::default(),
            visual: Vec::new(),
            collision: Vec::new(),
        };
        let mut inertial_line = None;
        for c in kids {
            match c.name.as_str() {
                "inertial" => {
                    link.inertial = self.inertial(c, &owner)?;
                    inertial_line = Some(c.line);
                }
                "visual" => {
                    // Checked for the warnings; pfaff keeps no visual.
                    self.shape(c, &owner)?;
                }
                _ => {
                    if let Some(col) = self.shape(c, &owner)? {
                        link.collision.push(col);
                    }
                }
            }
        }
        Ok((link, inertial_line))
    }

    fn joint(&mut self, e: &Element) -> Result<(urdf_rs::Joint, bool), UrdfError> {
        let name = self.used(e, "name", "")?.to_owned();
        let owner = format!("joint '{name}'");
        self.check_attrs(e, &owner, &["name", "type"]);
        let kind = self.used(e, "type", &owner)?;
        use urdf_rs::JointType as J;
        let joint_type = match kind {
            "revolute" => J::Revolute,
            "continuous" => J::Continuous,
            "prismatic" => J::Prismatic,
            "fixed" => J::Fixed,
            "floating" => J::Floating,
            "planar" => J::Planar,
            "spherical" => J::Spherical,
            _ => {
                let a = e.attr("type").expect("present");
                return Err(self.attr_error(
                    e,
                    a,
                    "",
                    "not a URDF joint type (revolute, continuous, prismatic, fixed, floating, \
                     planar)"
                        .into(),
                ));
            }
        };
        let kids = self.children(
            e,
            &owner,
            &[
                "origin",
                "parent",
                "child",
                "axis",
                "limit",
                "dynamics",
                "mimic",
                "calibration",
                "safety_controller",
            ],
            &[],
        )?;
        let find = |n: &str| kids.iter().copied().find(|c| c.name == n);
        let origin = self.pose(find("origin"), &owner)?;
        let link_of = |w: &mut Self, what: &str| -> Result<urdf_rs::LinkName, UrdfError> {
            let el = find(what).ok_or_else(|| UrdfError::Element {
                source_name: w.source.to_owned(),
                line: e.line,
                element: format!("joint '{name}'"),
                reason: format!("no <{what}> element (URDF requires one)"),
            })?;
            w.leaf(el, &owner, &["link"])?;
            Ok(urdf_rs::LinkName {
                link: w.used(el, "link", &owner)?.to_owned(),
            })
        };
        let parent = link_of(self, "parent")?;
        let child = link_of(self, "child")?;
        let mut axis = urdf_rs::Axis::default();
        let has_axis = match find("axis") {
            Some(a) => {
                self.leaf(a, &owner, &["xyz"])?;
                if let Some(v) = self.numbers::<3>(a, "xyz", &owner)? {
                    axis.xyz = urdf_rs::Vec3(v);
                }
                true
            }
            None => false,
        };
        let mimic = match find("mimic") {
            Some(m) => {
                self.leaf(m, &owner, &["joint", "multiplier", "offset"])?;
                Some(urdf_rs::Mimic {
                    joint: self.used(m, "joint", &owner)?.to_owned(),
                    multiplier: self.number(m, "multiplier", &owner)?,
                    offset: self.number(m, "offset", &owner)?,
                })
            }
            None => None,
        };
        let mut limit = urdf_rs::JointLimit::default();
        match find("limit") {
            Some(l) => {
                self.unused_numbers(l, &owner)?;
                let get = |k: &str| l.attr(k).and_then(|a| numbers_of::<1>(&a.value).ok());
                limit.lower = get("lower").map_or(0.0, |[x]| x);
                limit.upper = get("upper").map_or(0.0, |[x]| x);
                limit.effort = get("effort").map_or(0.0, |[x]| x);
                limit.velocity = get("velocity").map_or(0.0, |[x]| x);
                if let (Some([lower]), Some([upper])) = (get("lower"), get("upper"))
                    && lower > upper
                    && matches!(joint_type, J::Revolute | J::Prismatic)
                {
                    self.warn(
                        l.line,
                        "joint limits reversed",
                        format!(
                            "<limit> of {owner}: lower {lower} > upper {upper} (URDF requires \
                             lower <= upper; pfaff does not use limits)"
                        ),
                    );
                }
            }
            None if matches!(joint_type, J::Revolute | J::Prismatic) => self.warn(
                e.line,
                "joint without <limit>",
                format!(
                    "{owner} is {kind} without <limit> (URDF requires one; pfaff does not use \
                     limits)"
                ),
            ),
            None => {}
        }
        for other in ["dynamics", "calibration", "safety_controller"] {
            if let Some(x) = find(other) {
                self.unused_numbers(x, &owner)?;
            }
        }
        Ok((
            urdf_rs::Joint {
                name,
                joint_type,
                origin,
                parent,
                child,
                axis,
                limit,
                calibration: None,
                dynamics: None,
                mimic,
                safety_controller: None,
            },
            has_axis,
        ))
    }

    fn robot(&mut self, top: &[Node]) -> Result<Parsed, UrdfError> {
        let mut robot_el = None;
        for n in top {
            match n {
                Node::Element(e) if e.name == "robot" && robot_el.is_none() => robot_el = Some(e),
                Node::Element(e) => {
                    self.opaque(e)?;
                    self.warn(
                        e.line,
                        "element outside <robot>",
                        format!("<{}> outside <robot>; ignored", e.name),
                    );
                }
                Node::Text { line, text } if !text.trim().is_empty() => self.warn(
                    *line,
                    "text outside <robot>",
                    format!("text \"{}\" outside <robot>; ignored", short(text.trim())),
                ),
                Node::Comment { line, text } => self.check_comment(*line, text),
                Node::Text { .. } => {}
            }
        }
        let Some(r) = robot_el else {
            return Err(UrdfError::Element {
                source_name: self.source.to_owned(),
                line: 1,
                element: "<robot>".into(),
                reason: "no <robot> element: not a URDF document".into(),
            });
        };
        self.check_attrs(r, "", &["name"]);
        let name = match self.used_opt(r, "name", "")? {
            Some(n) => n.to_owned(),
            None => {
                self.warn(
                    r.line,
                    "robot without name",
                    "<robot> has no name attribute (URDF requires one)",
                );
                String::new()
            }
        };
        self.check_text(r, "");
        let mut facts = XmlFacts::default();
        let mut links = Vec::new();
        let mut joints = Vec::new();
        for c in r.elements() {
            match c.name.as_str() {
                "link" => {
                    let (link, inertial_line) = self.link(c)?;
                    if inertial_line.is_some() {
                        facts.links_with_inertial.insert(link.name.clone());
                    }
                    facts.link_line.push(c.line);
                    facts.inertial_line.push(inertial_line.unwrap_or(c.line));
                    links.push(link);
                }
                "joint" => {
                    let (joint, has_axis) = self.joint(c)?;
                    if has_axis {
                        facts.joints_with_axis.insert(joint.name.clone());
                    }
                    facts.joint_line.push(c.line);
                    joints.push(joint);
                }
                n if OPAQUE.contains(&n) => {
                    // Read nothing else, but which joints the file says are driven.
                    if n == "transmission" || n == "ros2_control" {
                        for j in c.elements().filter(|j| j.name == "joint") {
                            let commanded = n == "transmission"
                                || j.elements().any(|i| i.name == "command_interface");
                            if let Some(a) = j.attr("name")
                                && commanded
                                && !facts.actuated_joints.contains(&a.value)
                            {
                                facts.actuated_joints.push(a.value.clone());
                            }
                        }
                    }
                    self.opaque(c)?
                }
                _ => self.unknown(c, r, "")?,
            }
        }
        Ok(Parsed {
            robot: urdf_rs::Robot {
                name,
                version: None,
                links,
                joints,
                materials: Vec::new(),
            },
            facts,
            warnings: Vec::new(),
        })
    }
}

/// At most 40 characters of `s`, for messages.
fn short(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push('…');
    }
    out.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// Exactly `N` numbers separated by white space, or why not.
fn numbers_of<const N: usize>(value: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    if parts.len() != N {
        let comma = if value.contains(',') {
            " (URDF separates numbers by spaces, not commas)"
        } else {
            ""
        };
        return Err(format!("{} entries, {N} expected{comma}", parts.len()));
    }
    let mut out = [0.0; N];
    for (i, (slot, p)) in out.iter_mut().zip(&parts).enumerate() {
        *slot = p.parse::<f64>().map_err(|_| {
            let comma = if p.contains(',') {
                " (URDF separates numbers by spaces, not commas)"
            } else {
                ""
            };
            if N == 1 {
                format!("\"{p}\" is not a number{comma}")
            } else {
                format!("entry {} \"{p}\" is not a number{comma}", i + 1)
            }
        })?;
    }
    Ok(out)
}

/// Reads URDF `text` (named `source` in messages) once.
pub(crate) fn read(text: &str, source: &str) -> Result<Parsed, UrdfError> {
    let top = parse_xml(text, source)?;
    let mut walk = Walk {
        source,
        warnings: Vec::new(),
    };
    let mut parsed = walk.robot(&top)?;
    parsed.warnings = walk.warnings;
    Ok(parsed)
}
