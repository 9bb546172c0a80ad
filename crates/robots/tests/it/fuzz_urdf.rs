//! Property-based fuzzing of the URDF reader (`UrdfDocument::parse`) and the two loaders on it
//! (`pfaff_robots::urdf::parse_wmr_urdf` and `MultibodyModel::from_urdf_str`): on any input they return `Ok` or a typed error, never
//! panic, and what they accept is physically meaningful (finite, positive masses...).
//!
//! Inputs, [`CASES`] each per target and run: arbitrary strings, arbitrary bytes (lossy UTF-8),
//! small URDFs assembled from random pieces (interesting numbers, dangling names, every joint
//! type), and the real files of `data/urdf/` and `data/robots/` mutated (`support/mutate.rs`);
//! the mobile-manipulator builder on the mutated TurtleBot3 manipulator.
//! Run: `cargo test -p pfaff-robots --test it fuzz_urdf -- --nocapture` (each target prints its
//! case count and time). The named `#[test]`s at the end are the minimal inputs of the faults
//! this fuzzing found, one per fault class.

#[path = "../support/mutate.rs"]
mod mutate;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use nalgebra::SVector;
use pfaff_robots::mobile_manipulator::{
    MobileManipulator, MobileManipulatorOptions, arm_joint_names,
};
use pfaff_robots::multibody::{MAX_BODIES, MultibodyModel, MultibodyOptions};
use pfaff_robots::urdf::{UrdfDocument, UrdfError, UrdfOptions, UrdfWmr, parse_wmr_urdf};
use pfaff_robots::wmr::WheelSpin;
use proptest::prelude::*;

/// Cases per target per run (issue 11: at least 10⁴).
const CASES: u32 = 10_000;

/// The real files, as a user would hand them over: pfaff's own, then corpus files that take the
/// reader's tolerant paths (unknown and misplaced elements, stray text, a 4-entry mesh scale,
/// the xacro namespace alone, inertias not positive definite, a blank line before the XML
/// declaration, commas in a number, `$(optenv …)` in an origin).
const FILES: [&str; 15] = [
    include_str!("../../../../data/robots/paper_wmr.urdf"),
    include_str!("../../../../data/urdf/turtlebot3_burger.urdf"),
    include_str!("../../../../data/urdf/turtlebot3_waffle_pi.urdf"),
    include_str!("../../../../data/urdf/turtlebot3_manipulation.urdf"),
    include_str!("../../../../data/urdf/turtlebot3_burger.urdf.xacro"),
    include_str!("../../../../data/urdf/turtlebot3_waffle_pi.urdf.xacro"),
    include_str!("../data/diff_drive.urdf"),
    include_str!("../data/diff_drive.urdf.xacro"),
    include_str!("../../../../tests/data/urdf-corpus/pybullet_data/racecar/racecar.urdf"),
    include_str!(
        "../../../../tests/data/urdf-corpus/pybullet_data/racecar/racecar_differential.urdf"
    ),
    include_str!("../../../../tests/data/urdf-corpus/pybullet_data/r2d2.urdf"),
    include_str!("../../../../tests/data/urdf-corpus/pybullet_data/differential/diff_ring.urdf"),
    include_str!("../../../../tests/data/urdf-corpus/pybullet_data/bicycle/bike.urdf"),
    include_str!("../../../../tests/data/urdf-corpus/pybullet_data/husky/husky.urdf"),
    include_str!(
        "../../../../tests/data/urdf-corpus/example-robot-data/tiago_description/robots/tiago_no_hand.urdf"
    ),
];

/// What the unmutated [`FILES`] give: `None` loads as a tree, `Some(what)` is refused with an
/// error whose message contains `what`.
const EXPECTED: [Option<&str>; 15] = [
    None,
    None,
    None,
    None,
    Some("is a xacro file"),
    Some("is a xacro file"),
    None,
    Some("is a xacro file"),
    None,
    None,
    None,
    None,
    Some("\"0.07,\" is not a number"),
    Some("$(optenv HUSKY_IMU_RPY"),
    None,
];

/// [`CASES`], or `PFAFF_FUZZ_CASES` from the environment for a longer hunt.
fn config() -> ProptestConfig {
    let cases = std::env::var("PFAFF_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CASES);
    ProptestConfig {
        cases,
        // Failures are minimised and reported; the named regression tests below keep them.
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// What an accepted WMR must satisfy: every parameter finite, `r`, `b`, `m_C`, `m_w` positive,
/// `I_w`, `I_m`, `I_C` not negative; turning it into `WmrParams` must not panic either.
fn check_wmr(w: &UrdfWmr) {
    for (name, v) in [("r", w.r), ("b", w.b), ("m_c", w.m_c), ("m_w", w.m_w)] {
        assert!(v.is_finite() && v > 0.0, "{name} = {v}");
    }
    for (name, v) in [("i_c", w.i_c), ("i_w", w.i_w), ("i_m", w.i_m)] {
        assert!(v.is_finite() && v >= 0.0, "{name} = {v}");
    }
    assert!(w.d.is_finite(), "d = {}", w.d);
    assert!(w.total_mass().is_finite());
    let _ = w.to_params(1.0, 1.0, WheelSpin::Included);
    let _ = w.summary();
}

/// The mass matrix at `q = 0` of an accepted tree with `NV` coordinates must be finite.
fn mass_matrix_finite<const NV: usize>(m: &MultibodyModel) {
    let mb = m.with_dof::<NV>().expect("nv matches");
    let q = SVector::<f64, NV>::zeros();
    let mm = mb.mass_matrix(&q);
    assert!(mm.iter().all(|x| x.is_finite()), "M(0) = {mm}");
    let g = mb.gravity(&q);
    assert!(g.iter().all(|x| x.is_finite()), "G(0) = {g}");
}

/// What an accepted tree must satisfy: finite non-negative total mass, at most
/// [`MAX_BODIES`] bodies, names for every coordinate, and (for up to 6 coordinates) a finite
/// `M(0)` and `G(0)`.
fn check_multibody(m: &MultibodyModel) {
    let mass = m.total_mass();
    assert!(mass.is_finite() && mass >= 0.0, "total mass {mass}");
    assert!(m.body_count() <= MAX_BODIES);
    assert_eq!(m.coordinate_names().len(), m.nv());
    match m.nv() {
        1 => mass_matrix_finite::<1>(m),
        2 => mass_matrix_finite::<2>(m),
        3 => mass_matrix_finite::<3>(m),
        4 => mass_matrix_finite::<4>(m),
        5 => mass_matrix_finite::<5>(m),
        6 => mass_matrix_finite::<6>(m),
        _ => {}
    }
}

/// Runs both loaders on `xml` and checks their results; counts accepted inputs.
fn both_loaders(xml: &str, accepted: &AtomicUsize) {
    match parse_wmr_urdf(xml, &UrdfOptions::default()) {
        Ok(w) => {
            check_wmr(&w);
            accepted.fetch_add(1, Ordering::Relaxed);
        }
        Err(e) => assert!(!e.to_string().is_empty(), "empty message for {e:?}"),
    }
    match MultibodyModel::from_urdf_str(xml, &MultibodyOptions::default()) {
        Ok(m) => {
            check_multibody(&m);
            accepted.fetch_add(1, Ordering::Relaxed);
        }
        Err(e) => assert!(!e.to_string().is_empty(), "empty message for {e:?}"),
    }
}

/// Runs `CASES` inputs of `strategy` through both loaders (panics are caught, minimised and
/// reported by proptest) and prints the count, how many were accepted and the time.
fn fuzz<S: Strategy>(name: &str, strategy: S, to_xml: impl Fn(S::Value) -> String) {
    let accepted = AtomicUsize::new(0);
    let cases = AtomicUsize::new(0);
    let start = Instant::now();
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let result = runner.run(&strategy, |v| {
        cases.fetch_add(1, Ordering::Relaxed);
        both_loaders(&to_xml(v), &accepted);
        Ok(())
    });
    eprintln!(
        "fuzz_urdf {name}: {} inputs x 2 loaders ({} accepted), {:.2} s",
        cases.load(Ordering::Relaxed),
        accepted.load(Ordering::Relaxed),
        start.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

/// A number as a URDF file might hold it: ordinary, extreme, or not a number at all.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => "-?[0-9]{1,2}(\\.[0-9]{1,3})?",
        2 => proptest::sample::select(&mutate::BAD_NUMBERS[..]).prop_map(str::to_owned),
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
    ]
}

fn triple() -> impl Strategy<Value = String> {
    (number(), number(), number()).prop_map(|(a, b, c)| format!("{a} {b} {c}"))
}

const NAMES: [&str; 6] = ["base", "body", "wheel_l", "wheel_r", "arm", "nowhere"];

fn name() -> impl Strategy<Value = &'static str> {
    proptest::sample::select(&NAMES[..])
}

fn link() -> impl Strategy<Value = String> {
    let inertial =
        (triple(), number(), proptest::collection::vec(number(), 6)).prop_map(|(xyz, m, i)| {
            format!(
                "<inertial><origin xyz=\"{xyz}\"/><mass value=\"{m}\"/><inertia ixx=\"{}\" \
                 ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>",
                i[0], i[1], i[2], i[3], i[4], i[5]
            )
        });
    let collision = number().prop_map(|r| {
        format!(
            "<collision><geometry><cylinder radius=\"{r}\" length=\"0.02\"/></geometry></collision>"
        )
    });
    (
        name(),
        proptest::option::of(inertial),
        proptest::option::of(collision),
    )
        .prop_map(|(n, i, c)| {
            format!(
                "<link name=\"{n}\">{}{}</link>",
                i.unwrap_or_default(),
                c.unwrap_or_default()
            )
        })
}

fn joint() -> impl Strategy<Value = String> {
    let kind = proptest::sample::select(
        &[
            "fixed",
            "continuous",
            "revolute",
            "prismatic",
            "floating",
            "planar",
            "spherical",
            "hinge",
        ][..],
    );
    (
        0..4usize,
        kind,
        name(),
        name(),
        triple(),
        triple(),
        proptest::option::of(triple()),
        proptest::option::of((0..4usize, number())),
    )
        .prop_map(|(k, kind, p, c, xyz, rpy, axis, mimic)| {
            let axis = axis
                .map(|a| format!("<axis xyz=\"{a}\"/>"))
                .unwrap_or_default();
            let mimic = mimic
                .map(|(m, f)| format!("<mimic joint=\"j{m}\" multiplier=\"{f}\"/>"))
                .unwrap_or_default();
            format!(
                "<joint name=\"j{k}\" type=\"{kind}\"><parent link=\"{p}\"/><child link=\"{c}\"/>\
                 <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>{axis}{mimic}\
                 <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
            )
        })
}

/// A small URDF of random links and joints.
fn assembled() -> impl Strategy<Value = String> {
    (
        proptest::collection::vec(link(), 0..6),
        proptest::collection::vec(joint(), 0..6),
    )
        .prop_map(|(links, joints)| {
            format!(
                "<?xml version=\"1.0\"?>\n<robot name=\"fuzz\">\n{}\n{}\n</robot>\n",
                links.join("\n"),
                joints.join("\n")
            )
        })
}

#[test]
fn arbitrary_strings() {
    fuzz("arbitrary strings", any::<String>(), |s| s);
}

#[test]
fn arbitrary_bytes() {
    let bytes = proptest::collection::vec(any::<u8>(), 0..2048);
    fuzz("arbitrary bytes", bytes, |b| {
        String::from_utf8_lossy(&b).into_owned()
    });
}

#[test]
fn xml_shaped_strings() {
    let shape = "<robot( name=\"[a-z]{0,2}\")?>(<(link|joint|inertial|mass|origin|axis|parent|child|\
                 collision|geometry|cylinder)( [a-z]{1,6}=\"[-0-9a-z. ]{0,8}\"){0,3}/?>|\
                 </[a-z]{1,8}>){0,12}(</robot>)?";
    fuzz("XML-shaped strings", shape, |s| s);
}

#[test]
fn assembled_urdfs() {
    fuzz("assembled URDFs", assembled(), |s| s);
}

#[test]
fn mutated_real_files() {
    let input = (0..FILES.len(), mutate::mutations());
    fuzz("mutated real files", input, |(k, ms)| {
        mutate::apply(FILES[k], &ms)
    });
}

/// The mobile-manipulator builder (WMR loader + multibody loader + arm selection) on mutated
/// copies of the TurtleBot3 manipulator: `Ok` or a typed error; a 4-joint arm builds the
/// `N = 7` model, whose wheel radius and half track are finite and positive.
#[test]
fn mutated_manipulator_as_mobile_manipulator() {
    let opts = MobileManipulatorOptions::default();
    let (cases, accepted) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let start = Instant::now();
    let result = proptest::test_runner::TestRunner::new(config()).run(&mutate::mutations(), |ms| {
        cases.fetch_add(1, Ordering::Relaxed);
        let xml = mutate::apply(FILES[3], &ms);
        match arm_joint_names(&xml, &opts) {
            Ok(arm) if arm.len() == 4 => {
                if let Ok(mm) = MobileManipulator::<7, 6, 9>::from_urdf_str(&xml, &opts) {
                    let (r, b) = (mm.wheel_radius(), mm.half_track());
                    assert!(
                        r.is_finite() && r > 0.0 && b.is_finite() && b > 0.0,
                        "{r} {b}"
                    );
                    accepted.fetch_add(1, Ordering::Relaxed);
                }
            }
            Ok(_) => {}
            Err(e) => assert!(!e.to_string().is_empty()),
        }
        Ok(())
    });
    eprintln!(
        "fuzz_urdf mobile manipulator (mutated): {} inputs ({} built), {:.2} s",
        cases.load(Ordering::Relaxed),
        accepted.load(Ordering::Relaxed),
        start.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("mobile manipulator: {e}");
    }
}

#[test]
fn the_unmutated_files_load_or_are_refused_as_expected() {
    for (k, (xml, expected)) in FILES.iter().zip(EXPECTED).enumerate() {
        let mb = MultibodyModel::from_urdf_str(xml, &MultibodyOptions::default());
        let doc = UrdfDocument::parse(xml, "URDF text");
        match expected {
            Some(what) => {
                let e = mb.expect_err("refused").to_string();
                assert!(e.contains(what), "file {k}: {e}");
                assert!(doc.is_err(), "file {k}");
            }
            None => {
                check_multibody(&mb.unwrap_or_else(|e| panic!("file {k}: {e}")));
                assert!(doc.is_ok(), "file {k}");
            }
        }
    }
    // pfaff's own files are two-wheel robots (the manipulator carries an arm, which the WMR
    // reading leaves out only when asked); the expanded TurtleBot3 files keep xacro's
    // `$(find …)` in a comment, their only warning.
    for (k, xml) in FILES
        .iter()
        .enumerate()
        .take(7)
        .filter(|(k, _)| ![4, 5].contains(k))
    {
        let opts = UrdfOptions {
            ignore_other_joints: k == 3,
            ..UrdfOptions::default()
        };
        let wmr = parse_wmr_urdf(xml, &opts);
        let wmr = wmr.unwrap_or_else(|e| panic!("file {k}: {e}"));
        check_wmr(&wmr);
        for w in &wmr.warnings {
            assert!(
                w.message.starts_with(
                    "unexpanded xacro substitution $(find turtlebot3_description) in a comment"
                ),
                "file {k}: {w}"
            );
        }
    }
}

/// The reader alone on the corpus-derived mutations: `Ok` (its warnings one line each, naming
/// the text) or a typed error with a message.
#[test]
fn mutated_files_through_the_reader_alone() {
    let (cases, accepted) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let start = Instant::now();
    let input = (0..FILES.len(), mutate::mutations());
    let result = proptest::test_runner::TestRunner::new(config()).run(&input, |(k, ms)| {
        cases.fetch_add(1, Ordering::Relaxed);
        match UrdfDocument::parse(&mutate::apply(FILES[k], &ms), "f.urdf") {
            Ok(doc) => {
                for w in doc.warnings() {
                    let line = w.to_string();
                    assert!(
                        line.starts_with("f.urdf:") && !line.contains('\n'),
                        "{line}"
                    );
                }
                accepted.fetch_add(1, Ordering::Relaxed);
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        }
        Ok(())
    });
    eprintln!(
        "fuzz_urdf reader (mutated): {} inputs ({} read), {:.2} s",
        cases.load(Ordering::Relaxed),
        accepted.load(Ordering::Relaxed),
        start.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("reader: {e}");
    }
}

// Regression tests, one per fault class the fuzzing found (minimal inputs).

/// A two-wheel robot whose joint origin `x` and wheel axis are given.
fn two_wheels(base_x: &str, axis: &str) -> String {
    let wheel = |side: &str, y: &str| {
        format!(
            "<joint name=\"{side}_joint\" type=\"continuous\"><parent link=\"base\"/>\
             <child link=\"{side}\"/><origin xyz=\"0 {y} 0\"/><axis xyz=\"{axis}\"/></joint>\
             <link name=\"{side}\"><collision><geometry><cylinder radius=\"0.1\" length=\"0.02\"/>\
             </geometry></collision><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" \
             ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        )
    };
    format!(
        "<robot name=\"r\"><link name=\"base\"><inertial><origin xyz=\"{base_x} 0 0\"/>\
         <mass value=\"2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" \
         izz=\"1\"/></inertial></link>{}{}</robot>",
        wheel("right", "-0.2"),
        wheel("left", "0.2")
    )
}

/// Fault class "finite but huge numbers": `1e308` in an origin (found as a mutation of the
/// Waffle Pi file) gave an infinite `I_C` from the WMR loader and a NaN mass matrix from the
/// multibody loader; a huge axis component overflowed the norm and normalised to the zero
/// axis. Now both loaders answer [`UrdfError::TooLarge`] naming the owner and the field.
#[test]
fn regression_huge_finite_numbers_are_too_large_not_infinite_inertia() {
    let sane = two_wheels("0.1", "0 1 0");
    check_wmr(&parse_wmr_urdf(&sane, &UrdfOptions::default()).expect("the sane robot loads"));
    for (xml, owner, field) in [
        (two_wheels("1e308", "0 1 0"), "base", "inertial origin xyz"),
        (two_wheels("0.1", "0 1e308 0"), "right_joint", "axis xyz"),
    ] {
        let e = parse_wmr_urdf(&xml, &UrdfOptions::default()).unwrap_err();
        assert!(
            matches!(&e, UrdfError::TooLarge { owner: o, field: f, value, .. }
                if o == owner && *f == field && *value == 1e308),
            "{e:?}"
        );
        let e = MultibodyModel::from_urdf_str(&xml, &MultibodyOptions::default()).unwrap_err();
        assert!(
            e.to_string().contains("beyond the largest magnitude"),
            "{e}"
        );
    }
    // A joint origin (the Waffle Pi case) and the wheel radius, in both loaders.
    let joint = sane.replacen("xyz=\"0 -0.2 0\"", "xyz=\"1e308 -0.2 0\"", 1);
    let e = parse_wmr_urdf(&joint, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            UrdfError::TooLarge {
                field: "origin xyz",
                ..
            }
        ),
        "{e:?}"
    );
    let radius = sane.replace("radius=\"0.1\"", "radius=\"1e10\"");
    let e = parse_wmr_urdf(&radius, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            UrdfError::TooLarge {
                field: "cylinder radius",
                ..
            }
        ),
        "{e:?}"
    );
}

/// A mutation of the Burger file (CI, proptest) cut `$(find turtlebot3_description)` in a
/// comment before its `)`: the warning quoted the unclosed substitution to the comment's end,
/// across lines, so `pfaff: warning: …` spanned three. The quote now stops at the line's end,
/// marked `…`, and no warning holds a line break or other control character.
#[test]
fn regression_an_unclosed_substitution_in_a_comment_is_quoted_on_one_line() {
    let xml = "<robot name=\"r\">\n  <!-- $(find turtlebot3_descripti\n  burger\">\n \
               <!-- \t x -->\n  <link name=\"a\"/>\n</robot>\n";
    let doc = UrdfDocument::parse(xml, "f.urdf").expect("a comment is not an error");
    let w: Vec<String> = doc.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(
        w,
        [
            "f.urdf:2: unexpanded xacro substitution $(find turtlebot3_descripti… in a comment; \
          ignored"
        ]
    );
    // Text quoted from an element's body: tabs and line breaks become spaces.
    let xml = "<robot name=\"r\">\n  <link name=\"a\">x\ty\r\nz</link>\n</robot>\n";
    let doc = UrdfDocument::parse(xml, "f.urdf").expect("stray text is not an error");
    let w: Vec<String> = doc.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("text \"x y  z\" inside <link>"), "{}", w[0]);
}
