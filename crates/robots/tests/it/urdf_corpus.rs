//! Every file of the URDF corpus (`tests/data/urdf-corpus/`, real robots from the PyPI packages
//! `pybullet` and `example-robot-data`, see its README) read by the one reader and built as a
//! rigid-body tree, so `cargo test` alone checks loading, the warning lines and the refusals.
//!
//! The reference is Pinocchio 4.1.0 (`pin`, urdfdom), run by
//! `scripts/urdf_corpus/pinocchio_compare.py`: which files it loads, and its number of
//! velocities minus the file's mimic joints (which pfaff reduces to their leaders). The dynamics
//! themselves are compared with Pinocchio's by `python/tests/test_urdf_corpus.py`.

use std::path::{Path, PathBuf};

use pfaff_robots::multibody::{MultibodyError, MultibodyModel, MultibodyOptions};
use pfaff_robots::urdf::{UrdfDocument, UrdfError};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf-corpus")
}

/// The corpus files, from `SOURCES.txt`.
fn files() -> Vec<String> {
    let sources = std::fs::read_to_string(corpus().join("SOURCES.txt")).unwrap();
    sources
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().nth(1))
        .filter(|f| f.ends_with(".urdf"))
        .map(str::to_owned)
        .collect()
}

/// Files Pinocchio loads, with its `nv` minus the mimic followers (pfaff's coordinates).
const PINOCCHIO_LOADS: [(&str, usize); 28] = [
    ("pybullet_data/racecar/racecar.urdf", 6),
    ("pybullet_data/racecar/racecar_differential.urdf", 14),
    ("pybullet_data/r2d2.urdf", 8),
    ("pybullet_data/kuka_iiwa/model.urdf", 7),
    ("pybullet_data/franka_panda/panda.urdf", 9 - 1),
    ("pybullet_data/xarm/xarm6_with_gripper.urdf", 12 - 5),
    ("pybullet_data/quadruped/minitaur.urdf", 16),
    ("pybullet_data/laikago/laikago_toes.urdf", 12),
    ("pybullet_data/differential/diff_ring.urdf", 5),
    ("pybullet_data/cartpole.urdf", 2),
    ("pybullet_data/aliengo/aliengo.urdf", 12),
    ("pybullet_data/mini_cheetah/mini_cheetah.urdf", 12),
    ("pybullet_data/pendulum5.urdf", 5),
    ("example-robot-data/tiago_description/robots/tiago.urdf", 48),
    (
        "example-robot-data/tiago_description/robots/tiago_no_hand.urdf",
        12,
    ),
    ("example-robot-data/pr2_description/urdf/pr2.urdf", 30 - 10),
    (
        "example-robot-data/talos_data/robots/talos_reduced.urdf",
        32,
    ),
    ("example-robot-data/ur_description/urdf/ur5_robot.urdf", 6),
    (
        "example-robot-data/panda_description/urdf/panda.urdf",
        9 - 1,
    ),
    ("example-robot-data/solo_description/robots/solo12.urdf", 12),
    (
        "example-robot-data/anymal_b_simple_description/robots/anymal.urdf",
        12,
    ),
    (
        "example-robot-data/baxter_description/urdf/baxter.urdf",
        19 - 2,
    ),
    ("example-robot-data/icub_description/robots/icub.urdf", 32),
    (
        "example-robot-data/romeo_description/urdf/romeo_small.urdf",
        31,
    ),
    (
        "example-robot-data/double_pendulum_description/urdf/double_pendulum_continuous.urdf",
        2,
    ),
    (
        "example-robot-data/kinova_description/robots/kinova.urdf",
        6,
    ),
    (
        "example-robot-data/allegro_hand_description/urdf/allegro_right_hand.urdf",
        16,
    ),
    ("example-robot-data/z1_description/urdf/z1.urdf", 7),
];

fn build(rel: &str) -> Result<(UrdfDocument, MultibodyModel), MultibodyError> {
    let doc = UrdfDocument::load(&corpus().join(rel))?;
    let model = MultibodyModel::from_document(&doc, &MultibodyOptions::default())?;
    Ok((doc, model))
}

#[test]
fn the_corpus_has_at_least_20_files_and_every_wheeled_one() {
    let all = files();
    assert!(all.len() >= 20, "{}", all.len());
    for wheeled in [
        "racecar/racecar.urdf",
        "racecar/racecar_differential.urdf",
        "husky/husky.urdf",
        "r2d2.urdf",
        "tiago.urdf",
        "tiago_no_hand.urdf",
        "pr2.urdf",
    ] {
        assert!(all.iter().any(|f| f.ends_with(wheeled)), "{wheeled}");
    }
    for (f, _) in PINOCCHIO_LOADS {
        assert!(all.iter().any(|a| a == f), "{f} not in SOURCES.txt");
    }
}

#[test]
fn every_file_pinocchio_loads_loads_with_its_coordinates_and_one_line_warnings() {
    for (rel, nv) in PINOCCHIO_LOADS {
        let (doc, model) = build(rel).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!(model.nv(), nv, "{rel}: {:?}", model.coordinate_names());
        let prefix = format!("{}:", corpus().join(rel).display());
        for w in model.warnings() {
            assert!(!w.contains('\n'), "{w}");
            let rest = w.strip_prefix(&prefix).unwrap_or_else(|| panic!("{w}"));
            let (line, message) = rest.split_once(": ").unwrap_or_else(|| panic!("{w}"));
            let line: usize = line.parse().unwrap_or_else(|_| panic!("no line in {w}"));
            assert!(line >= 1 && !message.is_empty(), "{w}");
        }
        // The document's warnings are among the model's (which adds the tree's own).
        for w in doc.warnings() {
            assert!(model.warnings().contains(&w.to_string()), "{rel}: {w}");
        }
    }
}

#[test]
fn the_files_pinocchio_refuses_are_refused_naming_file_line_element_and_attribute() {
    let msg = |rel: &str| {
        build(rel)
            .err()
            .unwrap_or_else(|| panic!("{rel} loads"))
            .to_string()
    };
    let bike = msg("pybullet_data/bicycle/bike.urdf");
    assert!(
        bike.ends_with(
            "bike.urdf:103: <origin> of joint 'handlebar_to_frontwheel' attribute \
             xyz=\"0.07, 0, -0.69\": entry 1 \"0.07,\" is not a number (URDF separates numbers \
             by spaces, not commas)"
        ),
        "{bike}"
    );
    let husky = msg("pybullet_data/husky/husky.urdf");
    assert!(
        husky.contains("husky.urdf is a xacro file (line 97: $(optenv HUSKY_IMU_RPY 0 -1.5708 3.1416) in attribute rpy of <origin> of joint 'imu_joint')"),
        "{husky}"
    );
    // Spherical joints (urdfdom has none either; pfaff's trees have no spherical joint).
    let humanoid = msg("pybullet_data/humanoid/humanoid.urdf");
    assert!(
        humanoid.contains("joint 'chest' is spherical"),
        "{humanoid}"
    );
    // xacro's output of a file whose robot holds nothing: no name (urdfdom's refusal), no link.
    let ur3 = build("example-robot-data/ur_description/urdf/ur3.urdf").unwrap_err();
    assert!(
        matches!(ur3.kind(), MultibodyError::Urdf(UrdfError::NoBaseLink)),
        "{ur3:?}"
    );
}

#[test]
fn the_known_quirks_are_warnings_with_their_lines() {
    let lines = |rel: &str| -> Vec<String> {
        let (doc, _) = build(rel).unwrap();
        doc.warnings().iter().map(|w| w.to_string()).collect()
    };
    let has = |all: &[String], needle: &str| {
        assert!(
            all.iter().any(|w| w.contains(needle)),
            "{needle} not in {all:#?}"
        )
    };
    // The racecar: stray text inside <collision>, a <material> inside <geometry>.
    let racecar = lines("pybullet_data/racecar/racecar.urdf");
    has(
        &racecar,
        "racecar.urdf:64: text \"robot\" inside <collision> of link 'left_rear_wheel' is not URDF; ignored",
    );
    // racecar_differential: a 4-entry mesh scale drops that visual with a warning.
    let diff = lines("pybullet_data/racecar/racecar_differential.urdf");
    has(
        &diff,
        "racecar_differential.urdf:16: the <visual> of link 'chassis': <mesh> scale=\"1 1 1 1\": \
         4 entries, 3 expected; that <visual> is ignored",
    );
    // TIAGo's antennas: eigenvalue −3.5e-8 kg m², used as given with one warning each.
    let tiago = lines("example-robot-data/tiago_description/robots/tiago.urdf");
    has(
        &tiago,
        "link 'base_antenna_left_link': inertia tensor is not positive definite (smallest \
         eigenvalue -3.535e-8 kg m²)",
    );
    // PR2: hundreds of gazebo blocks say nothing; the same quirk many times is one line.
    let pr2 = lines("example-robot-data/pr2_description/urdf/pr2.urdf");
    has(&pr2, "more like it, at lines");
    assert!(pr2.len() <= 6, "{pr2:#?}");
}
