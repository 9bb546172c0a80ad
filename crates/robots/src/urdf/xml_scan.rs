//! Light passes over the raw XML: the xacro check run before parsing, and facts urdf-rs drops
//! (spec S-4 validation).
//!
//! urdf-rs fills a missing `<axis>` with `1 0 0` and a missing `<inertial>` with zeros, so the
//! parsed [`urdf_rs::Robot`] cannot tell "absent" from "given". This pass records, for the
//! top-level `<joint>` and `<link>` elements of `<robot>` (the ones urdf-rs reads), whether they
//! hold an `<axis>` or an `<inertial>` child. Elements nested elsewhere (inside `xacro:macro`,
//! `<gazebo>`...) are not seen by urdf-rs and are skipped here too.

use std::collections::HashSet;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

use super::UrdfError;

/// What the raw XML says that the parsed robot does not.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub(crate) struct XmlFacts {
    /// Joints with an `<axis>` child.
    pub(crate) joints_with_axis: HashSet<String>,
    /// Links with an `<inertial>` child.
    pub(crate) links_with_inertial: HashSet<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Link,
    Joint,
}

fn parse_error(e: impl std::fmt::Display) -> UrdfError {
    UrdfError::Parse {
        message: e.to_string(),
    }
}

/// The `name` attribute of a tag, unescaped.
fn name_of(tag: &BytesStart<'_>, reader: &Reader<&[u8]>) -> Result<Option<String>, UrdfError> {
    for attr in tag.attributes() {
        let attr = attr.map_err(parse_error)?;
        if attr.key.as_ref() == b"name" {
            let value = attr
                .decode_and_unescape_value(reader.decoder())
                .map_err(parse_error)?;
            return Ok(Some(value.into_owned()));
        }
    }
    Ok(None)
}

/// Scans `xml` for `<axis>` in top-level joints and `<inertial>` in top-level links.
pub(crate) fn scan(xml: &str) -> Result<XmlFacts, UrdfError> {
    let mut reader = Reader::from_str(xml);
    let mut facts = XmlFacts::default();
    // Number of open elements; `<robot>` is depth 0 → its children open at depth 1.
    let mut depth = 0usize;
    let mut current: Option<(Kind, String)> = None;
    loop {
        let event = reader.read_event().map_err(parse_error)?;
        let (tag, is_start) = match &event {
            Event::Start(tag) => (tag, true),
            Event::Empty(tag) => (tag, false),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                if depth <= 1 {
                    current = None;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let local = tag.local_name();
        match depth {
            1 => {
                let kind = match local.as_ref() {
                    b"link" => Some(Kind::Link),
                    b"joint" => Some(Kind::Joint),
                    _ => None,
                };
                current = match (kind, is_start) {
                    (Some(kind), true) => name_of(tag, &reader)?.map(|name| (kind, name)),
                    _ => None,
                };
            }
            2 => match (&current, local.as_ref()) {
                (Some((Kind::Joint, name)), b"axis") => {
                    facts.joints_with_axis.insert(name.clone());
                }
                (Some((Kind::Link, name)), b"inertial") => {
                    facts.links_with_inertial.insert(name.clone());
                }
                _ => {}
            },
            _ => {}
        }
        if is_start {
            depth += 1;
        }
    }
    Ok(facts)
}

/// The first xacro construct in `tag`, if any: a `xacro:` element, a declaration of the xacro
/// namespace, or a `${…}`/`$(…)` substitution in an attribute value.
fn xacro_in_tag(tag: &BytesStart<'_>) -> Option<String> {
    let element = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
    if element.starts_with("xacro:") {
        return Some(format!("<{element}> element"));
    }
    for attr in tag.attributes().with_checks(false).map_while(Result::ok) {
        let key = attr.key.as_ref();
        let value = attr.value.as_ref();
        let key_text = String::from_utf8_lossy(key);
        let declares_xacro = key == b"xmlns:xacro"
            || (key.starts_with(b"xmlns") && value.windows(10).any(|w| w == b"wiki/xacro"));
        if declares_xacro {
            return Some(format!("{key_text} declared on <{element}>"));
        }
        let start = value.windows(2).position(|w| w == b"${" || w == b"$(");
        if let Some(start) = start {
            let rest = &value[start..];
            let close = if rest[1] == b'{' { b'}' } else { b')' };
            let end = rest
                .iter()
                .position(|&b| b == close)
                .map_or(rest.len(), |i| i + 1)
                .min(60);
            let text = String::from_utf8_lossy(&rest[..end]);
            return Some(format!("{text} in attribute {key_text} of <{element}>"));
        }
    }
    None
}

/// The first xacro construct in `xml` as (1-based line, description), scanning elements and
/// attributes only (comments and text are skipped, as xacro keeps `$(…)` in comments). The
/// scan stops quietly at the first XML error: the URDF parser then reports it.
pub(crate) fn find_xacro(xml: &str) -> Option<(usize, String)> {
    let mut reader = Reader::from_str(xml);
    loop {
        let at = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let tag = match reader.read_event() {
            Ok(Event::Start(tag) | Event::Empty(tag)) => tag,
            Ok(Event::Eof) | Err(_) => return None,
            Ok(_) => continue,
        };
        if let Some(construct) = xacro_in_tag(&tag) {
            let before = xml.get(..at.min(xml.len())).unwrap_or(xml);
            let line = 1 + before.bytes().filter(|&b| b == b'\n').count();
            return Some((line, construct));
        }
    }
}

/// [`UrdfError::Xacro`] if `xml` is xacro source ([`find_xacro`]); `source_name` names it.
pub(crate) fn reject_xacro(xml: &str, source_name: &str) -> Result<(), UrdfError> {
    match find_xacro(xml) {
        Some((line, construct)) => Err(UrdfError::Xacro {
            source_name: source_name.to_owned(),
            line,
            construct,
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sees_axis_and_inertial_only_where_given() {
        let xml = r#"<?xml version="1.0"?>
            <robot name="t" xmlns:xacro="http://ros.org/wiki/xacro">
              <!-- <joint name="commented"><axis xyz="0 1 0"/></joint> -->
              <xacro:macro name="m"><joint name="in_macro"><axis xyz="0 1 0"/></joint></xacro:macro>
              <link name="a"><inertial><mass value="1"/></inertial></link>
              <link name="b"/>
              <link name="c"><visual/></link>
              <joint name="j1" type="continuous"><axis xyz="0 1 0"/></joint>
              <joint name="j2" type="continuous"><origin xyz="0 0 0"/></joint>
              <joint name="${ns}j3" type="continuous"><axis xyz="0 0 1"></axis></joint>
            </robot>"#;
        let facts = scan(xml).expect("well-formed");
        let joints: HashSet<String> = ["j1", "${ns}j3"].map(String::from).into();
        let links: HashSet<String> = ["a"].map(String::from).into();
        assert_eq!(facts.joints_with_axis, joints);
        assert_eq!(facts.links_with_inertial, links);
    }

    #[test]
    fn finds_each_kind_of_xacro_construct_with_its_line() {
        let ns = "<robot name='r'\n xmlns:xacro='http://www.ros.org/wiki/xacro'><link name='a'/></robot>";
        let (line, what) = find_xacro(ns).expect("namespace");
        assert_eq!(line, 1);
        assert!(what.contains("xmlns:xacro declared on <robot>"), "{what}");
        // Any prefix bound to the xacro namespace URI counts.
        let other = "<robot xmlns:x='http://ros.org/wiki/xacro'/>";
        assert!(
            find_xacro(other)
                .expect("other prefix")
                .1
                .contains("xmlns:x")
        );
        let element =
            "<robot name='r'>\n<link name='a'/>\n  <xacro:include filename='b.xacro'/></robot>";
        assert_eq!(
            find_xacro(element),
            Some((3, "<xacro:include> element".to_owned()))
        );
        let subst = "<robot name='r'><link name='a'/>\n<joint name='j' type='fixed'>\n\
                     <origin xyz='0 ${w/2} 0'/></joint></robot>";
        assert_eq!(
            find_xacro(subst),
            Some((3, "${w/2} in attribute xyz of <origin>".to_owned()))
        );
        let arg = "<robot name='$(arg robot_name)'/>";
        assert!(
            find_xacro(arg)
                .expect("arg")
                .1
                .starts_with("$(arg robot_name)")
        );
    }

    #[test]
    fn plain_urdf_and_comments_are_not_xacro() {
        // xacro output keeps `$(find …)` in comments; a lone `$` or `{` is not a substitution.
        let xml = "<?xml version='1.0'?>\n<!-- <xacro:include filename='$(find p)/x'/> -->\n\
                   <robot name='r'><link name='cost$ {a}'/></robot>";
        assert_eq!(find_xacro(xml), None);
        // Malformed XML is left to the parser, which names the fault.
        assert_eq!(find_xacro("<robot><link name='a'></robot>"), None);
        assert_eq!(reject_xacro("<robot/>", "x.urdf"), Ok(()));
    }

    #[test]
    fn malformed_is_a_parse_error() {
        assert!(matches!(
            scan("<robot><link name='a'></robot>"),
            Err(UrdfError::Parse { .. })
        ));
    }
}
