//! Issue 21, the URDF rows: nothing a file gives is silently changed or dropped. Bounded reads
//! that refuse devices, errors naming the file and line, a tricycle refused as a differential
//! drive (or taken with its joints fixed when asked), reversed limits warned about, a mass-0
//! tensor counted, the `xmlns:xacro` declaration alone accepted, and the mobile manipulator's
//! wheel averaging measured. Reference values come from the files' numbers by hand.

use std::path::{Path, PathBuf};

use pfaff_robots::mobile_manipulator::{MobileManipulator4, MobileManipulatorOptions};
use pfaff_robots::multibody::{MultibodyError, MultibodyModel, MultibodyOptions};
use pfaff_robots::urdf::{MAX_URDF_BYTES, UrdfDocument, UrdfError, UrdfOptions};

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// A file of `text` in a fresh directory under the target directory.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("urdf_input_{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
#[cfg(unix)]
fn devices_and_fifos_are_refused_before_reading() {
    let e = UrdfDocument::load(Path::new("/dev/zero")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "cannot read URDF file /dev/zero: is not a regular file (a device, FIFO or socket); \
         pfaff reads URDF from files"
    );
    let dir = temp_file("dir_marker", "");
    let e = UrdfDocument::load(dir.parent().unwrap()).unwrap_err();
    assert!(
        e.to_string().ends_with("is a directory, not a URDF file"),
        "{e}"
    );
}

#[test]
fn a_file_over_the_limit_is_refused_naming_the_limit() {
    let path = temp_file("big.urdf", "");
    // Sparse: one byte more than the limit, without writing 64 MiB.
    std::fs::File::options()
        .write(true)
        .open(&path)
        .unwrap()
        .set_len(MAX_URDF_BYTES + 1)
        .unwrap();
    let e = UrdfDocument::load(&path).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("is larger than 64 MiB, the largest URDF file pfaff reads"),
        "{e}"
    );
    assert_eq!(MAX_URDF_BYTES, 64 * 1024 * 1024);
}

#[test]
fn content_errors_name_the_file_and_the_line() {
    let text = "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"a\"/>\n</robot>\n";
    let path = temp_file("dup.urdf", text);
    let shown = path.display().to_string();
    let e = UrdfDocument::load(&path)
        .unwrap()
        .wmr(&UrdfOptions::default())
        .unwrap_err();
    assert_eq!(e.to_string(), format!("{shown}:3: duplicate link name 'a'"));
    assert!(matches!(e.kind(), UrdfError::DuplicateLink { name } if name == "a"));
    let m = MultibodyModel::from_urdf_file(&path, &MultibodyOptions::default()).unwrap_err();
    assert_eq!(m.to_string(), format!("{shown}:3: duplicate link name 'a'"));
    // A tree error of the multibody builder's own, and a mass refused while reading.
    let spherical = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n\
        <joint name=\"ball\" type=\"spherical\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
        </robot>\n";
    let path = temp_file("ball.urdf", spherical);
    let m = MultibodyModel::from_urdf_file(&path, &MultibodyOptions::default()).unwrap_err();
    assert!(
        m.to_string()
            .starts_with(&format!("{}:4: joint 'ball' is spherical", path.display())),
        "{m}"
    );
    assert!(matches!(m.kind(), MultibodyError::UnsupportedJoint { .. }));
    let negative = "<robot name=\"r\">\n<link name=\"a\">\n<inertial><mass value=\"-1\"/>\
        <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n\
        </robot>\n";
    let path = temp_file("neg.urdf", negative);
    let e = UrdfDocument::load(&path).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:2: link 'a' has mass -1, must be positive",
            path.display()
        )
    );
    // Text given directly keeps the bare error.
    let e = UrdfDocument::parse(text, "URDF text")
        .unwrap()
        .wmr(&UrdfOptions::default())
        .unwrap_err();
    assert_eq!(e, UrdfError::DuplicateLink { name: "a".into() });
}

#[test]
fn a_truncated_file_names_file_line_and_the_unclosed_element() {
    let full = std::fs::read_to_string(repo("data/urdf/turtlebot3_burger.urdf")).unwrap();
    let cut: String = full.lines().take(60).collect::<Vec<_>>().join("\n");
    let path = temp_file("cut.urdf", &cut);
    let e = UrdfDocument::load(&path).unwrap_err();
    // Line 58 of the file opens the base link's <inertial>, which the cut leaves open.
    assert_eq!(
        e.to_string(),
        format!(
            "{}:58: not well-formed XML: <inertial> is never closed",
            path.display()
        )
    );
}

#[test]
fn the_xacro_namespace_declaration_alone_is_not_xacro() {
    let full = std::fs::read_to_string(repo("data/urdf/turtlebot3_burger.urdf")).unwrap();
    let with_ns = full.replacen(
        "<robot name=\"turtlebot3_burger\">",
        "<robot name=\"turtlebot3_burger\" xmlns:xacro=\"http://ros.org/wiki/xacro\">",
        1,
    );
    assert_ne!(with_ns, full, "the declaration was added");
    let a = UrdfDocument::parse(&full, "f.urdf").unwrap();
    let b = UrdfDocument::parse(&with_ns, "f.urdf").unwrap();
    let opts = UrdfOptions::default();
    assert_eq!(a.wmr(&opts).unwrap(), b.wmr(&opts).unwrap());
    assert_eq!(a.warnings(), b.warnings());
}

#[test]
fn a_tricycle_is_not_a_differential_drive() {
    let path = repo("tests/data/tricycle.urdf");
    let doc = UrdfDocument::load(&path).unwrap();
    let e = doc.wmr(&UrdfOptions::default()).unwrap_err();
    // The fixture's masses: fork 0.7 + front wheel 1.2 kg of 16 + 2·1.2 + 0.7 + 1.2 = 20.3 kg.
    match &e {
        UrdfError::NotDifferentialDrive {
            joints,
            links,
            mass,
            total_mass,
            ..
        } => {
            assert_eq!(joints, &["steering_joint", "front_wheel_joint"]);
            assert_eq!(links, &["fork", "front_wheel"]);
            assert!((mass - 1.9).abs() < 1e-12, "{mass}");
            assert!((total_mass - 20.3).abs() < 1e-12, "{total_mass}");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .contains("(1.900 kg of 20.300 kg), which the WMR model does not have"),
        "{e}"
    );
    // Taken with both joints fixed, when asked: everything is counted, each joint warned about.
    let fixed = UrdfOptions {
        fixed_joints: vec!["steering_joint".into(), "front_wheel_joint".into()],
        ..UrdfOptions::default()
    };
    let wmr = doc.wmr(&fixed).unwrap();
    assert!((wmr.total_mass() - 20.3).abs() < 1e-12);
    assert!((wmr.m_c - 17.9).abs() < 1e-12);
    // The chassis' centre of mass: (16·0.2 + 0.7·0.5 + 1.2·0.5) / 17.9 ahead of the axle.
    assert!(
        (wmr.d - (16.0 * 0.2 + 1.9 * 0.5) / 17.9).abs() < 1e-12,
        "{}",
        wmr.d
    );
    let fixed_lines: Vec<String> = wmr
        .warnings
        .iter()
        .map(ToString::to_string)
        .filter(|w| w.contains("taken as fixed"))
        .collect();
    assert_eq!(fixed_lines.len(), 2, "{fixed_lines:#?}");
    assert!(fixed_lines[0].contains(":49: revolute joint 'steering_joint' taken as fixed at 0"));
    // Only one of the two: the front wheel hangs from the chassis as a third wheel candidate.
    let one = UrdfOptions {
        fixed_joints: vec!["steering_joint".into()],
        ..UrdfOptions::default()
    };
    assert!(matches!(
        doc.wmr(&one).unwrap_err().kind(),
        UrdfError::WheelJointsNotFound { .. }
    ));
    for (name, reason) in [
        ("nope", "does not exist"),
        ("rear_left_wheel_joint", "is named as a drive wheel"),
    ] {
        let opts = UrdfOptions {
            fixed_joints: vec![name.into()],
            left_wheel_joint: Some("rear_left_wheel_joint".into()),
            right_wheel_joint: Some("rear_right_wheel_joint".into()),
            ..UrdfOptions::default()
        };
        let e = doc.wmr(&opts).unwrap_err();
        assert!(
            matches!(e.kind(), UrdfError::InvalidFixedJoint { joint, reason: r } if joint == name && r == reason),
            "{e:?}"
        );
    }
}

#[test]
fn reversed_limits_are_warned_about() {
    let text = r#"<robot name="r">
  <link name="a"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>
  <link name="b"/>
</robot>"#;
    let doc = UrdfDocument::parse(text, "t.urdf").unwrap();
    let lines: Vec<String> = doc.warnings().iter().map(ToString::to_string).collect();
    assert_eq!(
        lines,
        [
            "t.urdf:4: <limit> of joint 'j': lower 1 > upper -1 (URDF requires lower <= upper; \
          pfaff does not use limits)"
        ]
    );
    let ok = text.replace("lower=\"1\" upper=\"-1\"", "lower=\"-1\" upper=\"1\"");
    assert!(
        UrdfDocument::parse(&ok, "t.urdf")
            .unwrap()
            .warnings()
            .is_empty()
    );
}

#[test]
fn a_mass_zero_link_keeps_its_tensor_in_the_mass_matrix() {
    // One revolute joint about z carrying a link of mass 0 and izz = 2: M = [[2]] (the kinetic
    // energy of a pure rotational inertia, ½ izz q̇²).
    let text = r#"<robot name="r">
  <link name="a"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <link name="b"><inertial><origin xyz="0.3 0 0"/><mass value="0"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="2"/></inertial></link>
</robot>"#;
    let model = MultibodyModel::from_urdf_str(text, &MultibodyOptions::default()).unwrap();
    let mb = model.with_dof::<1>().unwrap();
    let q = nalgebra::SVector::<f64, 1>::new(0.4);
    let m = mb.mass_matrix(&q);
    assert!((m[(0, 0)] - 2.0).abs() < 1e-12, "{m}");
    assert!(mb.gravity(&q)[0].abs() < 1e-12);
}

#[test]
fn the_manipulator_wheels_are_averaged_about_their_spin_axis_by_half_iyy_minus_ixx() {
    let text = std::fs::read_to_string(repo("data/urdf/turtlebot3_manipulation.urdf")).unwrap();
    let mm =
        MobileManipulator4::from_urdf_str(&text, &MobileManipulatorOptions::default()).unwrap();
    // The file's wheel tensor (spin axis z of the wheel frame): ixx = 1.1175580e-05,
    // iyy = 1.1192413e-05, |ixz| = 5.9381719e-09. Averaging over a turn about z sets ixx and
    // iyy to their mean and the products to 0: the largest change is (iyy − ixx) / 2.
    let want = (1.1192413e-05 - 1.1175580e-05) / 2.0;
    assert!(
        (mm.wheel_asymmetry() - want).abs() < 1e-15,
        "{} vs {want}",
        mm.wheel_asymmetry()
    );
    assert!((want - 8.4165e-9).abs() < 1e-13);
}
