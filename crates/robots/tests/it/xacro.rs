//! xacro source given to the URDF loaders is refused with [`UrdfError::Xacro`], whose message
//! says to expand it first; the expansion of the same file loads.
//!
//! Inputs: `tests/data/diff_drive.urdf.xacro` (written for these tests; its properties give
//! `r = 0.05`, half-separation `b = 0.15`, chassis 2.0 kg with its centre 0.05 m behind the
//! axle, wheels 0.2 kg) with its xacro 2.1.1 expansion `diff_drive.urdf`, and the real ROBOTIS
//! TurtleBot3 files `data/urdf/turtlebot3_*.urdf.xacro`.

use std::path::{Path, PathBuf};

use pfaff_robots::multibody::{MultibodyError, MultibodyModel, MultibodyOptions};
use pfaff_robots::urdf::{UrdfError, UrdfOptions, load_wmr_urdf, parse_wmr_urdf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn real(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/urdf")
        .join(name)
}

fn assert_xacro_error(e: &UrdfError, source: &str, line: usize, construct: &str) {
    match e {
        UrdfError::Xacro {
            source_name,
            line: l,
            construct: c,
        } => {
            assert!(source_name.ends_with(source), "{source_name}");
            assert_eq!(*l, line, "{e}");
            assert!(c.contains(construct), "{c}");
        }
        other => panic!("expected UrdfError::Xacro, got {other:?}"),
    }
    let msg = e.to_string();
    assert!(msg.contains("is a xacro file"), "{msg}");
    assert!(msg.contains("expand it first"), "{msg}");
    assert!(msg.contains("xacro in.urdf.xacro > out.urdf"), "{msg}");
}

#[test]
fn wmr_loader_refuses_a_xacro_file_naming_path_and_line() {
    let e = load_wmr_urdf(&data("diff_drive.urdf.xacro"), &UrdfOptions::default()).unwrap_err();
    // Line 8 declares the namespace (not xacro by itself: xacro's output keeps it); line 9 holds
    // the first `<xacro:arg>`.
    assert_xacro_error(&e, "diff_drive.urdf.xacro", 9, "<xacro:arg> element");
}

#[test]
fn multibody_loader_refuses_a_xacro_file_naming_path_and_line() {
    let opts = MultibodyOptions::default();
    let e = MultibodyModel::from_urdf_file(&data("diff_drive.urdf.xacro"), &opts).unwrap_err();
    let MultibodyError::Urdf(e) = e else {
        panic!("expected a wrapped UrdfError, got {e:?}");
    };
    assert_xacro_error(&e, "diff_drive.urdf.xacro", 9, "<xacro:arg> element");
}

#[test]
fn string_entry_points_refuse_xacro_without_a_namespace_declaration() {
    // Namespace declaration stripped: the `<xacro:…>` elements and `${…}` still give it away.
    let text = std::fs::read_to_string(data("diff_drive.urdf.xacro")).unwrap();
    let text = text.replace(" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"", "");
    let e = parse_wmr_urdf(&text, &UrdfOptions::default()).unwrap_err();
    assert_xacro_error(&e, "URDF text", 9, "<xacro:arg> element");
    // Only a substitution left (what a half-expanded file looks like).
    let only_subst = "<robot name='r'>\n<link name='${prefix}base'/>\n</robot>";
    let e = parse_wmr_urdf(only_subst, &UrdfOptions::default()).unwrap_err();
    assert_xacro_error(&e, "URDF text", 2, "${prefix} in attribute name of <link>");
    let e = MultibodyModel::from_urdf_str(only_subst, &MultibodyOptions::default()).unwrap_err();
    assert!(
        matches!(e, MultibodyError::Urdf(UrdfError::Xacro { line: 2, .. })),
        "{e:?}"
    );
}

#[test]
fn the_expansion_loads_with_the_values_its_properties_give() {
    let wmr = load_wmr_urdf(&data("diff_drive.urdf"), &UrdfOptions::default()).unwrap();
    // From the xacro properties: wheel_radius 0.05, wheel_separation 0.30, masses 2.0 / 0.2,
    // chassis inertial origin x = -0.05 with the axle at x = 0.
    for (got, want) in [
        (wmr.r, 0.05),
        (wmr.b, 0.15),
        (wmr.d, -0.05),
        (wmr.m_c, 2.0),
        (wmr.m_w, 0.2),
        (wmr.i_c, 0.025),
    ] {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    let mb = MultibodyModel::from_urdf_file(&data("diff_drive.urdf"), &MultibodyOptions::default())
        .unwrap();
    assert_eq!(mb.nv(), 2);
    assert!((mb.total_mass() - 2.4).abs() < 1e-12);
}

#[test]
fn the_real_turtlebot3_sources_are_xacro_and_their_expansions_load() {
    for robot in ["turtlebot3_burger", "turtlebot3_waffle_pi"] {
        let src = real(&format!("{robot}.urdf.xacro"));
        let e = load_wmr_urdf(&src, &UrdfOptions::default()).unwrap_err();
        assert!(matches!(e, UrdfError::Xacro { .. }), "{robot}: {e:?}");
        assert!(e.to_string().contains("expand it first"), "{e}");
        let expanded = load_wmr_urdf(&real(&format!("{robot}.urdf")), &UrdfOptions::default());
        assert!(expanded.is_ok(), "{robot}: {expanded:?}");
    }
}
