//! The one URDF reader (`pfaff_robots::urdf::UrdfDocument`) on small hand-written files: what it
//! accepts as urdfdom does, what it warns about (one line, `FILE:LINE: message`), what it
//! refuses (naming file, line, element and attribute), and that the builders agree with the
//! entry points that read text themselves.

use pfaff_robots::mobile_manipulator::{
    MobileManipulator4, MobileManipulatorOptions, arm_joint_names, arm_joint_names_of,
};
use pfaff_robots::multibody::{MultibodyError, MultibodyModel, MultibodyOptions};
use pfaff_robots::urdf::{UrdfDocument, UrdfError, UrdfOptions, refuse_warnings};

/// A one-joint arm with `extra` inside `<robot>` and `link_extra` inside the arm link.
fn arm(extra: &str, link_extra: &str) -> String {
    format!(
        "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"arm\">\n<inertial>\
         <origin xyz=\"0.5 0 0\"/><mass value=\"2\"/><inertia ixx=\"0.01\" ixy=\"0\" \
         ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.02\"/></inertial>{link_extra}\n</link>\n\
         <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\
         </joint>\n{extra}</robot>\n"
    )
}

fn warnings(text: &str) -> Vec<String> {
    let doc = UrdfDocument::parse(text, "t.urdf").unwrap_or_else(|e| panic!("{e}"));
    doc.warnings().iter().map(ToString::to_string).collect()
}

#[test]
fn plain_urdf_reads_without_warnings_and_the_namespace_alone_is_not_xacro() {
    assert_eq!(warnings(&arm("", "")), Vec::<String>::new());
    let ns = arm("", "").replace(
        "<robot name=\"r\">",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">",
    );
    assert_eq!(warnings(&ns), Vec::<String>::new());
    // A blank line before the XML declaration (pybullet's diff_ring.urdf) is read.
    assert_eq!(
        warnings(&format!("\n<?xml version=\"1.0\"?>\n{}", arm("", ""))),
        Vec::<String>::new()
    );
}

#[test]
fn unknown_and_misplaced_elements_and_stray_text_are_warnings_naming_line_and_element() {
    let text = arm(
        "<gazebo reference=\"arm\"><plugin>$(arg ns)</plugin></gazebo>\n<frobnicate/>\n",
        "\n<contact><lateral_friction value=\"1\"/></contact>\nstray words\n\
         <collision><geometry><box size=\"1 1 1\"/><material name=\"m\"/></geometry></collision>",
    );
    let w = warnings(&text);
    assert_eq!(
        w,
        [
            "t.urdf:5: <contact> inside <link> of link 'arm' is not URDF there; ignored",
            "t.urdf:6: text \"stray words\" inside <link> of link 'arm' is not URDF; ignored",
            "t.urdf:7: <material> inside <geometry> of link 'arm' is not URDF there; ignored",
            "t.urdf:10: unexpanded xacro substitution $(arg ns) in the text of <plugin>; pfaff \
             does not use it",
            "t.urdf:11: <frobnicate> inside <robot> is not URDF there; ignored",
        ],
        "{w:#?}"
    );
}

#[test]
fn malformed_data_pfaff_does_not_use_is_a_warning_and_what_it_uses_an_error() {
    // A 4-entry mesh scale in a visual: warned, the visual dropped.
    let visual = arm(
        "",
        "<visual><geometry><mesh filename=\"a.stl\" scale=\"1 1 1 1\"/></geometry></visual>",
    );
    let w = warnings(&visual);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with(
            "t.urdf:4: the <visual> of link 'arm': <mesh> scale=\"1 1 1 1\": 4 entries, 3 expected"
        ),
        "{}",
        w[0]
    );
    // A malformed joint limit (pfaff does not use limits): a warning.
    let limit = arm("", "").replace("lower=\"-1\"", "lower=\"-1,\"");
    assert!(warnings(&limit)[0].contains("attribute lower=\"-1,\": \"-1,\" is not a number"));
    // Commas in a joint origin (pfaff uses it): refused, naming file, line, element, attribute.
    let origin = arm("", "").replace("<axis", "<origin xyz=\"0.07, 0, -0.69\"/>\n<axis");
    let e = UrdfDocument::parse(&origin, "t.urdf").unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.urdf:6: <origin> of joint 'j' attribute xyz=\"0.07, 0, -0.69\": entry 1 \"0.07,\" is \
         not a number (URDF separates numbers by spaces, not commas)"
    );
    assert!(matches!(e, UrdfError::Attribute { line: 6, .. }), "{e:?}");
    // A substitution in a used attribute is xacro; in a visual a warning.
    let used = arm("", "").replace("value=\"2\"", "value=\"${m}\"");
    let e = UrdfDocument::parse(&used, "t.urdf").unwrap_err();
    assert!(
        e.to_string().starts_with(
            "t.urdf is a xacro file (line 4: ${m} in attribute value of <mass> of link 'arm')"
        ),
        "{e}"
    );
    let unused = arm(
        "",
        "<visual><origin xyz=\"${x} 0 0\"/><geometry><box size=\"1 1 1\"/></geometry></visual>",
    );
    let w = warnings(&unused);
    assert!(
        w.iter().any(|w| w.contains("origin xyz: entry 1 \"${x}\"")),
        "{w:?}"
    );
    // A <xacro:…> element anywhere is xacro.
    let element = arm("<gazebo><xacro:insert_block name=\"b\"/></gazebo>\n", "");
    assert!(matches!(
        UrdfDocument::parse(&element, "t.urdf"),
        Err(UrdfError::Xacro { line: 7, .. })
    ));
    // Not well-formed XML: the line where the parser stopped.
    let broken = arm("", "").replace("</link>\n<joint", "</lnk>\n<joint");
    let e = UrdfDocument::parse(&broken, "t.urdf").unwrap_err();
    assert!(
        e.to_string().starts_with("t.urdf:5: not well-formed XML"),
        "{e}"
    );
}

#[test]
fn what_urdf_requires_of_used_elements_is_an_error_naming_it() {
    let no_mass = arm("", "").replace("<mass value=\"2\"/>", "");
    let e = UrdfDocument::parse(&no_mass, "t.urdf").unwrap_err();
    assert_eq!(
        e.to_string(),
        "t.urdf:4: <inertial> of link 'arm': no <mass> element (URDF requires it)"
    );
    let no_type = arm("", "").replace(" type=\"revolute\"", "");
    let e = UrdfDocument::parse(&no_type, "t.urdf").unwrap_err();
    assert!(e.to_string().contains("attribute type is required"), "{e}");
    let bad_type = arm("", "").replace("type=\"revolute\"", "type=\"hinge\"");
    let e = UrdfDocument::parse(&bad_type, "t.urdf").unwrap_err();
    assert!(
        e.to_string()
            .contains("type=\"hinge\": not a URDF joint type"),
        "{e}"
    );
}

#[test]
fn repeated_quirks_are_one_line_with_the_count() {
    let many: String = (0..200)
        .map(|i| format!("<link name=\"x{i}\"><contact/></link>\n"))
        .collect();
    let text = format!("<robot name=\"r\">\n{many}</robot>");
    let w = warnings(&text);
    assert_eq!(w.len(), 1, "{w:#?}");
    assert!(
        w[0].starts_with("t.urdf:2: <contact> inside <link> of link 'x0' is not URDF there; ignored (and 199 more like it, at lines 3, 4, 5,"),
        "{}",
        w[0]
    );
}

#[test]
fn inertias_as_real_files_have_them_are_used_as_given_and_strict_refuses_them() {
    // The xy block [[0.01, 0.03], [0.03, 0.02]] has eigenvalues 0.015 ± √(0.005² + 0.03²) =
    // 0.015 ± 0.030414 (by hand): −0.015414 < 0, not positive definite.
    let bad = arm("", "").replace("ixy=\"0\"", "ixy=\"0.03\"");
    let doc = UrdfDocument::parse(&bad, "t.urdf").unwrap();
    assert_eq!(doc.warnings().len(), 1);
    let w = doc.warnings()[0].to_string();
    assert!(
        w.starts_with("t.urdf:4: link 'arm': inertia tensor is not positive definite (smallest eigenvalue -1.541e-2 kg m²)"),
        "{w}"
    );
    let model = doc.multibody(&MultibodyOptions::default()).unwrap();
    assert_eq!(model.warnings(), std::slice::from_ref(&w));
    assert!(matches!(
        refuse_warnings(doc.warnings()),
        Err(UrdfError::Strict { warning }) if warning == w
    ));
    assert_eq!(refuse_warnings::<String>(&[]), Ok(()));
    // One revolute joint about z: M = izz + m·0.5² whatever the tensor's xy block; with
    // izz = 0.02, M = 0.02 + 2·0.25 = 0.52 > 0 and the check passes.
    let mb = model.with_dof::<1>().unwrap();
    let m = mb.mass_matrix(&nalgebra::SVector::<f64, 1>::zeros());
    assert!((m[(0, 0)] - 0.52).abs() < 1e-12, "{m}");
    let dm = nalgebra::DMatrix::from_column_slice(1, 1, m.as_slice());
    assert_eq!(model.check_mass_matrix(&doc, &dm), Ok(vec![]));
    // izz negative enough to make M indefinite: the error names the link.
    let neg = arm("", "").replace("izz=\"0.02\"", "izz=\"-0.6\"");
    let doc = UrdfDocument::parse(&neg, "t.urdf").unwrap();
    let model = doc.multibody(&MultibodyOptions::default()).unwrap();
    let m = model
        .with_dof::<1>()
        .unwrap()
        .mass_matrix(&nalgebra::SVector::<f64, 1>::zeros());
    // −0.6 + 0.5 = −0.1.
    assert!((m[(0, 0)] + 0.1).abs() < 1e-12, "{m}");
    let dm = nalgebra::DMatrix::from_column_slice(1, 1, m.as_slice());
    let e = model.check_mass_matrix(&doc, &dm).unwrap_err();
    assert!(
        matches!(&e, MultibodyError::MassMatrixNotPositiveDefinite { links, .. } if links == &["arm"]),
        "{e:?}"
    );
    assert!(
        e.to_string().starts_with(
            "t.urdf:3: M(q) is not positive definite at this state (smallest eigenvalue -1.000e-1)"
        ),
        "{e}"
    );
    // A massless link on a movable joint: M singular, a warning naming the coordinate.
    let massless = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n<joint name=\"j\" \
                    type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/></joint></robot>";
    let doc = UrdfDocument::parse(massless, "t.urdf").unwrap();
    let model = doc.multibody(&MultibodyOptions::default()).unwrap();
    let w = model
        .check_mass_matrix(&doc, &nalgebra::DMatrix::zeros(1, 1))
        .unwrap();
    assert_eq!(w.len(), 1);
    assert_eq!(
        w[0].to_string(),
        "t.urdf:2: M(q) is singular at this state (smallest eigenvalue 0.000e0); coordinate(s) 'j' move no mass or inertia"
    );
}

#[test]
fn a_missing_axis_is_the_urdf_default_with_a_warning() {
    let text = arm("", "").replace("<axis xyz=\"0 0 1\"/>", "");
    let doc = UrdfDocument::parse(&text, "t.urdf").unwrap();
    let model = doc.multibody(&MultibodyOptions::default()).unwrap();
    assert_eq!(
        model.warnings(),
        ["t.urdf:6: joint 'j' has no <axis>; the URDF default 1 0 0 is used"]
    );
    // About x the arm (centre on the x axis, ixx = 0.01) has M = ixx = 0.01.
    let m = model
        .with_dof::<1>()
        .unwrap()
        .mass_matrix(&nalgebra::SVector::<f64, 1>::zeros());
    assert!((m[(0, 0)] - 0.01).abs() < 1e-12, "{m}");
}

#[test]
fn padding_adds_coordinates_that_move_nothing() {
    let doc = UrdfDocument::parse(&arm("", ""), "t.urdf").unwrap();
    let model = doc.multibody(&MultibodyOptions::default()).unwrap();
    let padded = model.with_padding(4).unwrap();
    assert_eq!(
        padded.coordinate_names(),
        ["j", "padding_0", "padding_1", "padding_2"]
    );
    let q = nalgebra::SVector::<f64, 4>::new(0.3, 1.0, -2.0, 5.0);
    let v = nalgebra::SVector::<f64, 4>::new(1.5, 3.0, 1.0, -1.0);
    let mb = padded.with_dof::<4>().unwrap();
    let one = model.with_dof::<1>().unwrap();
    let (q1, v1) = (
        nalgebra::SVector::<f64, 1>::new(0.3),
        nalgebra::SVector::<f64, 1>::new(1.5),
    );
    let (m, m1) = (mb.mass_matrix(&q), one.mass_matrix(&q1));
    assert_eq!(m[(0, 0)], m1[(0, 0)]);
    assert_eq!(m.iter().filter(|x| **x != 0.0).count(), 1, "{m}");
    assert_eq!(mb.coriolis(&q, &v)[0], one.coriolis(&q1, &v1)[0]);
    assert_eq!(mb.gravity(&q)[0], one.gravity(&q1)[0]);
    assert!(matches!(
        model.with_padding(0),
        Err(MultibodyError::DofMismatch { .. })
    ));
}

#[test]
fn builders_from_one_document_equal_the_text_entry_points() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/urdf/turtlebot3_manipulation.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = UrdfDocument::parse(&text, "URDF text").unwrap();
    let opts = MobileManipulatorOptions::default();
    assert_eq!(
        arm_joint_names_of(&doc, &opts).unwrap(),
        arm_joint_names(&text, &opts).unwrap()
    );
    let a = MobileManipulator4::from_document(&doc, &opts).unwrap();
    let b = MobileManipulator4::from_urdf_str(&text, &opts).unwrap();
    assert_eq!(a.tree_model(), b.tree_model());
    assert_eq!(a.warnings(), b.warnings());
    // The arm is more than a differential drive: the WMR reading leaves it out when asked.
    let base_only = UrdfOptions {
        ignore_other_joints: true,
        ..UrdfOptions::default()
    };
    let wmr = doc.wmr(&base_only).unwrap();
    assert_eq!(
        wmr,
        pfaff_robots::urdf::parse_wmr_urdf(&text, &base_only).unwrap()
    );
    let tree = MultibodyModel::from_document(&doc, &MultibodyOptions::default()).unwrap();
    assert_eq!(
        tree,
        MultibodyModel::from_urdf_str(&text, &MultibodyOptions::default()).unwrap()
    );
}

/// The measurement of `docs/urdf.md` ("Parsed once, measured"), not a check: the one reader
/// against what each load did before (urdf-rs's parse plus two quick-xml passes, the xacro check
/// and the facts scan), on real files. Run:
/// `cargo test -p pfaff-robots --release --test it parse_time -- --ignored --nocapture`.
#[test]
#[ignore = "a timing, run by hand"]
fn parse_time_of_the_one_reader_against_urdf_rs_and_two_scans() {
    use std::time::Instant;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let before = |text: &str| -> usize {
        let mut n = 0;
        for _ in 0..2 {
            let mut r = quick_xml::Reader::from_str(text);
            loop {
                match r.read_event() {
                    Ok(quick_xml::events::Event::Eof) | Err(_) => break,
                    Ok(quick_xml::events::Event::Start(t) | quick_xml::events::Event::Empty(t)) => {
                        n += t.attributes().count()
                    }
                    _ => {}
                }
            }
        }
        n + urdf_rs::read_from_string(text).map_or(0, |r| r.links.len())
    };
    for rel in [
        "data/urdf/turtlebot3_manipulation.urdf",
        "tests/data/urdf-corpus/example-robot-data/pr2_description/urdf/pr2.urdf",
        "tests/data/urdf-corpus/example-robot-data/tiago_description/robots/tiago.urdf",
    ] {
        let text = std::fs::read_to_string(root.join(rel)).unwrap();
        let reps = 100;
        let t = Instant::now();
        let mut k = 0;
        for _ in 0..reps {
            k += before(&text);
        }
        let old = t.elapsed().as_secs_f64() / f64::from(reps);
        let t = Instant::now();
        for _ in 0..reps {
            k += UrdfDocument::parse(&text, "x").map_or(0, |d| d.link_names().len());
        }
        let new = t.elapsed().as_secs_f64() / f64::from(reps);
        eprintln!(
            "{rel} ({} KB): urdf-rs + 2 scans {:.2} ms, one reader {:.2} ms ({k})",
            text.len() / 1024,
            old * 1e3,
            new * 1e3
        );
    }
}
