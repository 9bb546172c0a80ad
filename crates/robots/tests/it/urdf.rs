//! The URDF loader (spec S-4 geometry) against the paper's robot (eq. 52), the two real
//! TurtleBot3 descriptions, and small malformed files.
//!
//! Reference values come from the spec (eq. 52, `docs/model.md`) or from hand computations on
//! the files' numbers written out below, never from the code under test.

use std::path::{Path, PathBuf};

use pfaff_robots::urdf::{
    IgnoredKind, UrdfError, UrdfOptions, UrdfWmr, load_wmr_urdf, parse_wmr_urdf,
};
use pfaff_robots::wmr::{WheelSpin, WmrParams};

const TOL: f64 = 1e-12;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A real TurtleBot3 file from the repository's own fixtures, `data/urdf/` (see its
/// README for the source and licence), found from this crate's manifest directory. A missing
/// file fails the test.
fn real_urdf(file: &str) -> PathBuf {
    let path = repo_root().join("data/urdf").join(file);
    assert!(
        path.is_file(),
        "fixture {} is missing from the repository",
        path.display()
    );
    path
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn load(path: &Path) -> UrdfWmr {
    load_wmr_urdf(path, &UrdfOptions::default())
        .unwrap_or_else(|e| panic!("{} does not load: {e}", path.display()))
}

// ---------------------------------------------------------------------------------------------
// The paper's robot, data/robots/paper_wmr.urdf (derivation in the file's header comment).

#[test]
fn paper_urdf_gives_the_paper_parameters() {
    let wmr = load(&repo_root().join("data/robots/paper_wmr.urdf"));
    let p = wmr
        .to_params(7.2, 2.6, WheelSpin::Neglected)
        .expect("valid");
    let q = WmrParams::PAPER;
    let fields = [
        ("r", p.r, q.r),
        ("b", p.b, q.b),
        ("d", p.d, q.d),
        ("m_w", p.m_w, q.m_w),
        ("m_c", p.m_c, q.m_c),
        ("i_w", p.i_w, q.i_w),
        ("i_m", p.i_m, q.i_m),
        ("i_c", p.i_c, q.i_c),
        ("k1", p.k1, q.k1),
        ("k2", p.k2, q.k2),
    ];
    for (name, got, want) in fields {
        assert!(close(got, want, TOL), "{name}: {got} vs eq. (52) {want}");
    }
    assert_eq!(p.wheel_spin, q.wheel_spin);
    // Spec S-4 totals with eq. (52): m = 36 + 2 = 38; I = 15.625 + 36·0.09 + 2·0.5625 + 2·0.0025.
    assert!(close(wmr.total_mass(), 38.0, TOL));
    assert!(close(wmr.total_inertia(), 19.995, TOL));
    assert_eq!(wmr.wheel_joints, ["wheel_right_joint", "wheel_left_joint"]);

    let diag = &wmr.diagnostics;
    let mut chassis = diag.chassis_links.clone();
    chassis.sort();
    assert_eq!(
        chassis,
        [
            "base_footprint",
            "base_link",
            "battery_link",
            "caster_link",
            "laser_link"
        ]
    );
    assert_eq!(diag.base_link, "base_footprint");
    assert_eq!(
        diag.wheel_links,
        [
            vec!["wheel_right_link".to_owned()],
            vec!["wheel_left_link".to_owned()]
        ]
    );
    // Hand values (file header): P_C = (0.3, 0, 0.15 + 0.075), P₀ = (0, 0, 0.15).
    assert!(close(diag.com_lateral_offset, 0.0, TOL));
    assert!(close(diag.com_height_above_axle, 0.075, TOL));
    assert!(diag.ignored.is_empty(), "{:?}", diag.ignored);
    assert_eq!(diag.ignored_mass, 0.0);
    assert!(diag.warnings.is_empty(), "{:?}", diag.warnings);
    // Both axes are Rx(−π/2)·z = +y: positive rotation rolls forward.
    assert_eq!(diag.forward_sign, [1.0, 1.0]);
}

#[test]
fn summary_json_has_exactly_the_agreed_keys() {
    let wmr = load(&repo_root().join("data/robots/paper_wmr.urdf"));
    let json = serde_json::to_value(wmr.summary()).expect("serializes");
    let obj = json.as_object().expect("an object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut want = [
        "r",
        "b",
        "d",
        "m_c",
        "m_w",
        "i_c",
        "i_w",
        "i_m",
        "m",
        "i",
        "wheel_joints",
        "diagnostics",
        "warnings",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(
        json["wheel_joints"],
        serde_json::json!(["wheel_right_joint", "wheel_left_joint"])
    );
    assert!((json["m"].as_f64().unwrap_or(f64::NAN) - 38.0).abs() < TOL);
    assert!((json["i"].as_f64().unwrap_or(f64::NAN) - 19.995).abs() < TOL);
    assert!((json["r"].as_f64().unwrap_or(f64::NAN) - 0.15).abs() < TOL);
    assert!(json["diagnostics"].is_object());
}

// ---------------------------------------------------------------------------------------------
// The real TurtleBot3 files.

#[test]
fn turtlebot3_burger_loads_with_hand_checked_values() {
    let wmr = load(&real_urdf("turtlebot3_burger.urdf"));
    assert_eq!(wmr.wheel_joints, ["wheel_right_joint", "wheel_left_joint"]);
    // Wheels: collision cylinder radius 0.033; origins (0, ∓0.080, 0.023) → b = 0.08.
    assert!(close(wmr.r, 0.033, TOL));
    assert!(close(wmr.b, 0.08, TOL));
    assert!(close(wmr.m_w, 2.8498940e-02, TOL));
    // I_w: axis z of the wheel frame → izz.
    assert!(close(wmr.i_w, 2.0712558e-05, 1e-15));
    // I_m: the base vertical in the wheel frame (rpy −1.57 about x) is v = (0, −sin 1.57, cos 1.57),
    // so I_m = vᵀ I v = s² iyy + c² izz − 2 s c iyz.
    let (s, c) = 1.57f64.sin_cos();
    let (iyy, izz, iyz) = (1.1192413e-05, 2.0712558e-05, -1.4400107e-11);
    assert!(close(
        wmr.i_m,
        s * s * iyy + c * c * izz - 2.0 * s * c * iyz,
        1e-15
    ));

    // Chassis by hand, in base_footprint (x forward): the base_link 0.010 above it, and the
    // links fixed to base_link with an <inertial> (all with inertial origin 0):
    //   base_link         m = 0.82573504 at x = 0
    //   caster_back_link  m = 0.005      at x = −0.081 (joint origin)
    //   base_scan         m = 0.114      at x = −0.032
    // imu_link and base_footprint have no <inertial>. All at y = 0.
    let masses = [8.2573504e-01, 0.005, 0.114];
    let xs = [0.0, -0.081, -0.032];
    let m_c = masses[0] + masses[1] + masses[2];
    let x_c = (masses[0] * xs[0] + masses[1] * xs[1] + masses[2] * xs[2]) / m_c;
    assert!(close(wmr.m_c, m_c, TOL));
    assert!(close(m_c, 0.94473504, TOL));
    // The axle midpoint is at x = 0, so d = x_C ≈ −0.00429 (the COM is slightly behind the axle).
    assert!(close(wmr.d, x_c, TOL));
    assert!(close(x_c, -0.004_290_091_748_899, 1e-14));
    // I_C: own yaw moments (base izz, caster and lidar 0.001 each; the caster's rotation does
    // not matter, its tensor is isotropic) plus Σ m (x − x_C)², all y = 0.
    let own = 2.0064271e-03 + 0.001 + 0.001;
    let steiner: f64 = masses
        .iter()
        .zip(xs)
        .map(|(m, x)| m * (x - x_c) * (x - x_c))
        .sum();
    assert!(close(wmr.i_c, own + steiner, TOL));

    let diag = &wmr.diagnostics;
    assert_eq!(diag.base_link, "base_footprint");
    assert_eq!(diag.chassis_links.len(), 5, "{:?}", diag.chassis_links);
    assert!(close(diag.com_lateral_offset, 0.0, TOL));
    assert!(diag.ignored.is_empty());
    // rpy −1.57 instead of −π/2: the spin axis is 8·10⁻⁴ rad off the axle, within tolerance.
    assert!(close(
        diag.axis_misalignment_rad,
        std::f64::consts::FRAC_PI_2 - 1.57,
        1e-9
    ));
    assert_eq!(diag.forward_sign, [1.0, 1.0]);
    eprintln!("Burger: {wmr:#?}");
}

#[test]
fn turtlebot3_waffle_pi_loads_with_plausible_values() {
    let wmr = load(&real_urdf("turtlebot3_waffle_pi.urdf"));
    assert_eq!(wmr.wheel_joints, ["wheel_right_joint", "wheel_left_joint"]);
    assert!(close(wmr.r, 0.033, TOL));
    assert!(close(wmr.b, 0.144, TOL));
    assert!(close(wmr.m_w, 2.8498940e-02, TOL));
    // base 1.3729096 + two casters 0.005 + lidar 0.114; the camera links have no <inertial>.
    let m_c = 1.3729096 + 0.005 + 0.005 + 0.114;
    assert!(close(wmr.m_c, m_c, TOL));
    // x_C = (2·0.005·(−0.177) + 0.114·(−0.064)) / m_C; casters at y = ±0.064 cancel.
    let x_c = (2.0 * 0.005 * -0.177 + 0.114 * -0.064) / m_c;
    assert!(close(wmr.d, x_c, TOL));
    assert!(close(wmr.diagnostics.com_lateral_offset, 0.0, TOL));
    // I_C: own yaw moments (base izz; casters and lidar 0.001 each, isotropic) plus
    // Σ m ((x − x_C)² + y²) with the casters at y = ±0.064.
    let parts = [
        (1.3729096, 0.0, 0.0),
        (0.005, -0.177, -0.064),
        (0.005, -0.177, 0.064),
        (0.114, -0.064, 0.0),
    ];
    let steiner: f64 = parts
        .iter()
        .map(|(m, x, y)| m * ((x - x_c) * (x - x_c) + y * y))
        .sum();
    assert!(close(wmr.i_c, 1.4612727e-02 + 0.003 + steiner, TOL));
    assert!(wmr.to_params(1.0, 0.1, WheelSpin::Included).is_ok());
    assert_eq!(
        wmr.diagnostics.chassis_links.len(),
        9,
        "{:?}",
        wmr.diagnostics.chassis_links
    );
    eprintln!("Waffle Pi: {wmr:#?}");
}

#[test]
fn missing_file_is_an_io_error() {
    let err = load_wmr_urdf(
        Path::new("/nonexistent/robot.urdf"),
        &UrdfOptions::default(),
    );
    assert!(matches!(err, Err(UrdfError::Io { .. })), "{err:?}");
}

// ---------------------------------------------------------------------------------------------
// Small inline robots: a 10 kg base (izz 1) and two wheels at y = ∓0.2, radius 0.1, 0.5 kg,
// tensor diag(0.01, 0.01, 0.02) with spin axis z, joints rolled by −π/2 as on the TurtleBot.

const BASE: &str = r#"<link name="base"><inertial><origin xyz="0 0 0"/><mass value="10"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#;

const ROLL: &str = "-1.5707963267948966 0 0";

fn wheel(side: &str, y: f64, rpy: &str, axis: Option<&str>, radius: f64) -> String {
    let axis = axis
        .map(|a| format!(r#"<axis xyz="{a}"/>"#))
        .unwrap_or_default();
    format!(
        r#"<joint name="wheel_{side}_joint" type="continuous">
             <parent link="base"/><child link="wheel_{side}_link"/>
             <origin xyz="0 {y} 0" rpy="{rpy}"/>{axis}
           </joint>
           <link name="wheel_{side}_link">
             <collision><geometry><cylinder radius="{radius}" length="0.02"/></geometry></collision>
             <inertial><mass value="0.5"/>
               <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/></inertial>
           </link>"#
    )
}

fn right() -> String {
    wheel("right", -0.2, ROLL, Some("0 0 1"), 0.1)
}

fn left() -> String {
    wheel("left", 0.2, ROLL, Some("0 0 1"), 0.1)
}

fn robot(parts: &[&str]) -> String {
    format!(
        r#"<?xml version="1.0"?><robot name="t">{}</robot>"#,
        parts.concat()
    )
}

fn parse(parts: &[&str]) -> Result<UrdfWmr, UrdfError> {
    parse_wmr_urdf(&robot(parts), &UrdfOptions::default())
}

fn fixed_link(name: &str, inertial: &str) -> String {
    format!(
        r#"<joint name="{name}_joint" type="fixed"><parent link="base"/><child link="{name}"/>
           <origin xyz="0.1 0 0"/></joint><link name="{name}">{inertial}</link>"#
    )
}

#[test]
fn minimal_robot_by_hand() {
    let wmr = parse(&[BASE, &right(), &left()]).expect("loads");
    // Hand: r 0.1, b 0.2, d 0 (base COM on the axle), m_C 10, I_C 1, m_w 0.5,
    // I_w = izz = 0.02, I_m = iyy = 0.01 (the vertical is −y in the wheel frame).
    let want = [0.1, 0.2, 0.0, 10.0, 1.0, 0.5, 0.02, 0.01];
    let got = [
        wmr.r, wmr.b, wmr.d, wmr.m_c, wmr.i_c, wmr.m_w, wmr.i_w, wmr.i_m,
    ];
    for (g, w) in got.iter().zip(want) {
        assert!(close(*g, w, TOL), "{got:?} vs {want:?}");
    }
    assert_eq!(wmr.wheel_joints, ["wheel_right_joint", "wheel_left_joint"]);
}

#[test]
fn order_in_file_does_not_decide_right_and_left() {
    // Left wheel written first, and a right wheel whose axis is flipped (−z → −y): still
    // coaxial; its positive rotation rolls backward.
    let flipped = wheel("right", -0.2, ROLL, Some("0 0 -1"), 0.1);
    let wmr = parse(&[&left(), BASE, &flipped]).expect("loads");
    assert_eq!(wmr.wheel_joints, ["wheel_right_joint", "wheel_left_joint"]);
    assert_eq!(wmr.diagnostics.forward_sign, [-1.0, 1.0]);
}

#[test]
fn lateral_com_offset_is_reported() {
    let base = BASE.replace(r#"<origin xyz="0 0 0"/>"#, r#"<origin xyz="0.1 0.05 0"/>"#);
    let wmr = parse(&[&base, &right(), &left()]).expect("loads");
    assert!(close(wmr.d, 0.1, TOL));
    assert!(close(wmr.diagnostics.com_lateral_offset, 0.05, TOL));
    // I_C is about the COM itself: the base's own izz.
    assert!(close(wmr.i_c, 1.0, TOL));
}

#[test]
fn movable_non_wheel_joints_are_listed_with_their_mass() {
    // A swivel caster: continuous swivel (no cylinder on the fork) + a caster wheel with a
    // cylinder below it. Neither joint is a drive-wheel candidate (the caster wheel does not
    // hang from the chassis).
    let caster = r#"
      <joint name="swivel" type="continuous"><parent link="base"/><child link="fork"/>
        <origin xyz="-0.3 0 0"/><axis xyz="0 0 1"/></joint>
      <link name="fork"><inertial><mass value="0.2"/>
        <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
      <joint name="caster_axle" type="continuous"><parent link="fork"/><child link="caster"/>
        <origin xyz="-0.02 0 -0.05" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
      <link name="caster"><collision><geometry><cylinder radius="0.03" length="0.01"/></geometry>
        </collision><inertial><mass value="0.1"/>
        <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>"#;
    let massless = fixed_link(
        "imu",
        r#"<inertial><mass value="0"/>
        <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>"#,
    );
    // Refused unless asked (more than a differential drive), naming the joints and the mass.
    let xml = robot(&[BASE, &right(), &left(), caster, &massless]);
    let err = parse_wmr_urdf(&xml, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&err, UrdfError::NotDifferentialDrive { joints, links, mass, .. }
            if joints == &["swivel", "caster_axle"] && links == &["fork", "caster"]
                && close(*mass, 0.3, TOL)),
        "{err:?}"
    );
    let opts = UrdfOptions {
        ignore_other_joints: true,
        ..UrdfOptions::default()
    };
    let wmr = parse_wmr_urdf(&xml, &opts).expect("loads when asked to leave them out");
    let diag = &wmr.diagnostics;
    let ignored: Vec<(IgnoredKind, &str)> = diag
        .ignored
        .iter()
        .map(|i| (i.kind, i.name.as_str()))
        .collect();
    assert_eq!(
        ignored,
        [
            (IgnoredKind::Joint, "swivel"),
            (IgnoredKind::Joint, "caster_axle"),
            (IgnoredKind::Link, "fork"),
            (IgnoredKind::Link, "caster")
        ]
    );
    assert!(
        diag.ignored[3].reason.contains("swivel"),
        "{}",
        diag.ignored[3].reason
    );
    assert!(close(diag.ignored_mass, 0.3, TOL));
    assert_eq!(diag.zero_mass_links, ["imu"]);
    assert!(diag.chassis_links.iter().any(|l| l == "imu"));
    assert!(close(wmr.m_c, 10.0, TOL), "ignored masses are not in m_C");
}

#[test]
fn named_wheel_joints() {
    let opts = UrdfOptions {
        right_wheel_joint: Some("wheel_right_joint".into()),
        left_wheel_joint: Some("wheel_left_joint".into()),
        ..UrdfOptions::default()
    };
    let xml = robot(&[BASE, &right(), &left()]);
    assert!(parse_wmr_urdf(&xml, &opts).is_ok());
    // One named: the other is the remaining candidate.
    let opts = UrdfOptions {
        left_wheel_joint: Some("wheel_left_joint".into()),
        ..UrdfOptions::default()
    };
    let wmr = parse_wmr_urdf(&xml, &opts).expect("loads");
    assert_eq!(wmr.wheel_joints, ["wheel_right_joint", "wheel_left_joint"]);
    // Swapped names.
    let opts = UrdfOptions {
        right_wheel_joint: Some("wheel_left_joint".into()),
        left_wheel_joint: Some("wheel_right_joint".into()),
        ..UrdfOptions::default()
    };
    let err = parse_wmr_urdf(&xml, &opts);
    assert!(
        matches!(&err, Err(UrdfError::WheelsSwapped { right, left })
            if right == "wheel_left_joint" && left == "wheel_right_joint"),
        "{err:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Malformed inputs → the right typed error.

#[test]
fn malformed_xml_is_an_error_naming_its_line() {
    let err = parse_wmr_urdf(
        "<robot name='t'>\n<link name='a'>\n</robot>",
        &UrdfOptions::default(),
    );
    assert!(
        matches!(err, Err(UrdfError::Xml { line: 3, .. })),
        "{err:?}"
    );
    let err = parse_wmr_urdf("not xml at all", &UrdfOptions::default());
    assert!(
        matches!(&err, Err(UrdfError::Element { reason, .. }) if reason.contains("no <robot>")),
        "{err:?}"
    );
}

#[test]
fn joint_to_a_missing_link() {
    let ghost =
        r#"<joint name="j" type="fixed"><parent link="base"/><child link="ghost"/></joint>"#;
    let err = parse(&[BASE, &right(), &left(), ghost]);
    assert!(
        matches!(&err, Err(UrdfError::MissingLink { joint, link }) if joint == "j" && link == "ghost"),
        "{err:?}"
    );
}

#[test]
fn wheel_joint_without_axis() {
    // urdf-rs would read the missing axis as x, which here is even along the axle after the
    // roll; the loader must still refuse it.
    let no_axis = wheel("left", 0.2, ROLL, None, 0.1);
    let err = parse(&[BASE, &right(), &no_axis]);
    assert!(
        matches!(&err, Err(UrdfError::MissingAxis { joint }) if joint == "wheel_left_joint"),
        "{err:?}"
    );
}

#[test]
fn negative_mass() {
    let bad = fixed_link(
        "battery",
        r#"<inertial><mass value="-1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    );
    let err = parse(&[BASE, &right(), &left(), &bad]);
    assert!(
        matches!(&err, Err(UrdfError::NonPositiveMass { link, mass }) if link == "battery" && *mass == -1.0),
        "{err:?}"
    );
}

#[test]
fn inertia_not_positive_definite_is_used_as_given_with_one_warning() {
    // [[1, 2], [2, 1]] in the x–y block has eigenvalues 3 and −1; izz = 1 is what I_C takes.
    let bad = fixed_link(
        "battery",
        r#"<inertial><mass value="1"/>
        <inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    );
    let good = bad.replace("ixy=\"2\"", "ixy=\"0\"");
    let wmr = parse(&[BASE, &right(), &left(), &bad]).unwrap();
    let reference = parse(&[BASE, &right(), &left(), &good]).unwrap();
    // The off-diagonal xy entry does not enter the yaw inertia: same parameters.
    assert_eq!(wmr.i_c, reference.i_c);
    assert_eq!(wmr.warnings.len(), 1, "{:?}", wmr.warnings);
    let w = wmr.warnings[0].to_string();
    assert!(
        w.contains("link 'battery': inertia tensor is not positive definite (smallest eigenvalue -1.000e0 kg m²)"),
        "{w}"
    );
    assert!(reference.warnings.is_empty(), "{:?}", reference.warnings);
}

#[test]
fn three_candidate_wheels_or_none() {
    let third = wheel("middle", 0.0, ROLL, Some("0 0 1"), 0.1);
    let err = parse(&[BASE, &right(), &left(), &third]);
    assert!(
        matches!(&err, Err(UrdfError::WheelJointsNotFound { found })
            if found == &["wheel_right_joint", "wheel_left_joint", "wheel_middle_joint"]),
        "{err:?}"
    );
    let err = parse(&[BASE]);
    assert!(
        matches!(&err, Err(UrdfError::WheelJointsNotFound { found }) if found.is_empty()),
        "{err:?}"
    );
}

#[test]
fn non_coaxial_wheels() {
    // Left spin axis toed in: (0.1, 0, 1) in the wheel frame → (0.1, 1, 0)/|·| in the base,
    // atan(0.1) ≈ 0.0997 rad off the axle.
    let toed = wheel("left", 0.2, ROLL, Some("0.1 0 1"), 0.1);
    let err = parse(&[BASE, &right(), &toed]);
    assert!(
        matches!(&err, Err(UrdfError::NotCoaxial { right, left, angle_rad })
            if right == "wheel_right_joint" && left == "wheel_left_joint"
                && (angle_rad - 0.1f64.atan()).abs() < 1e-12),
        "{err:?}"
    );
    // Without the roll, axis z is vertical: 90° off.
    let vertical = wheel("left", 0.2, "0 0 0", Some("0 0 1"), 0.1);
    assert!(matches!(
        parse(&[BASE, &right(), &vertical]),
        Err(UrdfError::NotCoaxial { .. })
    ));
}

#[test]
fn named_wheel_joint_that_does_not_exist() {
    let opts = UrdfOptions {
        right_wheel_joint: Some("wheel_rigth_joint".into()),
        ..UrdfOptions::default()
    };
    let err = parse_wmr_urdf(&robot(&[BASE, &right(), &left()]), &opts);
    assert!(
        matches!(&err, Err(UrdfError::WheelJointNotFound { name }) if name == "wheel_rigth_joint"),
        "{err:?}"
    );
}

#[test]
fn named_wheel_joint_that_is_not_continuous() {
    let opts = UrdfOptions {
        left_wheel_joint: Some("battery_joint".into()),
        ..UrdfOptions::default()
    };
    let battery = fixed_link("battery", "");
    let err = parse_wmr_urdf(&robot(&[BASE, &right(), &left(), &battery]), &opts);
    assert!(
        matches!(&err, Err(UrdfError::WheelJointNotContinuous { joint, kind })
            if joint == "battery_joint" && kind == "fixed"),
        "{err:?}"
    );
}

#[test]
fn other_wheel_errors() {
    // Wheel radius only from a collision cylinder.
    let boxed = left().replace(
        r#"<cylinder radius="0.1" length="0.02"/>"#,
        r#"<box size="0.2 0.2 0.02"/>"#,
    );
    let opts = UrdfOptions {
        left_wheel_joint: Some("wheel_left_joint".into()),
        ..UrdfOptions::default()
    };
    let err = parse_wmr_urdf(&robot(&[BASE, &right(), &boxed]), &opts);
    assert!(
        matches!(&err, Err(UrdfError::NoCollisionCylinder { link }) if link == "wheel_left_link"),
        "{err:?}"
    );
    // Different radii.
    let big = wheel("left", 0.2, ROLL, Some("0 0 1"), 0.11);
    let err = parse(&[BASE, &right(), &big]);
    assert!(
        matches!(&err, Err(UrdfError::WheelMismatch { quantity: "r", .. })),
        "{err:?}"
    );
    // Axle along x: the base x axis is not the driving direction.
    let ahead = wheel("left", 0.0, ROLL, Some("0 0 1"), 0.1)
        .replace(r#"xyz="0 0 0""#, r#"xyz="0.4 -0.2 0""#);
    let err = parse(&[BASE, &right(), &ahead]);
    assert!(
        matches!(&err, Err(UrdfError::AxleNotLateral { .. })),
        "{err:?}"
    );
}

#[test]
fn structural_errors() {
    // Two roots.
    let err = parse(&[BASE, &right(), &left(), r#"<link name="stray"/>"#]);
    assert!(
        matches!(&err, Err(UrdfError::AmbiguousBase { candidates }) if candidates.len() == 2),
        "{err:?}"
    );
    // Choosing the base resolves it; the stray link is then listed as ignored.
    let opts = UrdfOptions {
        base_link: Some("base".into()),
        ..UrdfOptions::default()
    };
    let xml = robot(&[BASE, &right(), &left(), r#"<link name="stray"/>"#]);
    let wmr = parse_wmr_urdf(&xml, &opts).expect("loads with base chosen");
    assert_eq!(wmr.diagnostics.ignored.len(), 1);
    // Duplicate link.
    let err = parse(&[BASE, BASE, &right(), &left()]);
    assert!(
        matches!(&err, Err(UrdfError::DuplicateLink { name }) if name == "base"),
        "{err:?}"
    );
    // Massless chassis.
    let err = parse(&[r#"<link name="base"/>"#, &right(), &left()]);
    assert!(
        matches!(&err, Err(UrdfError::NoChassisMass { base }) if base == "base"),
        "{err:?}"
    );
}
