//! A light second pass over the raw XML for facts urdf-rs drops (spec S-4 validation).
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
    fn malformed_is_a_parse_error() {
        assert!(matches!(
            scan("<robot><link name='a'></robot>"),
            Err(UrdfError::Parse { .. })
        ));
    }
}
