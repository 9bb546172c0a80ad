//! Wheels from any URDF (`pfaff_robots::wheeled`): the wheels found, the rows of `A(q)` derived
//! from the tree, redundant rows removed and named, what the constraints leave, and bad input.
//!
//! Reference values are hand kinematics, independent of the code under test: pure rolling
//! motions written from the geometry (the WMR loader's `r` and `b`, a separate code path, for
//! the TurtleBot3 files; the numbers of the castor file's header), which every row of `A(q)`
//! must annihilate, and the counts that follow from the robots' layout.

use std::path::{Path, PathBuf};

use pfaff_robots::urdf::UrdfDocument;
use pfaff_robots::wheeled::{RowKind, WheelError, WheelOptions, WheeledModel};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn load(path: &str, opts: &WheelOptions) -> Result<WheeledModel, WheelError> {
    let doc = UrdfDocument::load(&repo(path)).expect("reads");
    WheeledModel::from_document(&doc, opts)
}

fn text(xml: &str, opts: &WheelOptions) -> Result<WheeledModel, WheelError> {
    let dir = std::env::temp_dir().join(format!("pfaff-wheeled-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("r{}.urdf", xml.len()));
    std::fs::write(&file, xml).unwrap();
    let doc = UrdfDocument::load(&file).expect("reads");
    WheeledModel::from_document(&doc, opts)
}

fn max_abs(v: &nalgebra::DVector<f64>) -> f64 {
    v.amax()
}

/// A differential drive's rolling motion: root at the axle midpoint, heading ψ, forward speed
/// `v`, yaw rate `w`; both wheels' spin axes along +y (left at +b, right at −b).
fn diff_drive_q_dot(psi: f64, v: f64, w: f64, r: f64, b: f64) -> [f64; 5] {
    [
        v * psi.cos(),
        v * psi.sin(),
        w,
        (v - b * w) / r,
        (v + b * w) / r,
    ]
}

#[test]
fn the_turtlebot3_files_are_differential_drives_whose_rolling_motions_satisfy_every_row() {
    for file in [
        "data/urdf/turtlebot3_burger.urdf",
        "data/urdf/turtlebot3_waffle_pi.urdf",
    ] {
        let m = load(file, &WheelOptions::default()).unwrap();
        assert_eq!((m.n(), m.m(), m.k()), (5, 3, 2), "{file}");
        assert_eq!(
            m.coordinate_names(),
            [
                "root_x",
                "root_y",
                "root_yaw",
                "wheel_left_joint",
                "wheel_right_joint"
            ]
        );
        let rows: Vec<(String, RowKind)> =
            m.rows().into_iter().map(|r| (r.wheel, r.kind)).collect();
        assert_eq!(
            rows,
            [
                ("wheel_left_joint".into(), RowKind::Lateral),
                ("wheel_left_joint".into(), RowKind::Rolling),
                ("wheel_right_joint".into(), RowKind::Rolling),
            ]
        );
        let removed = m.removed_rows();
        assert_eq!(removed.len(), 1);
        assert_eq!(
            (
                removed[0].wheel.as_str(),
                removed[0].kind,
                removed[0].reason.as_str()
            ),
            (
                "wheel_right_joint",
                RowKind::Lateral,
                "the same as the lateral row of 'wheel_left_joint'"
            )
        );
        assert_eq!(m.independent(), Some(&[3usize, 4][..]));
        // r and b from the WMR loader (its own reading of the same file).
        let wmr = UrdfDocument::load(&repo(file))
            .unwrap()
            .wmr(&Default::default())
            .unwrap();
        for (i, &(psi, v, w)) in [(0.3, 0.2, -0.7), (-2.1, -0.15, 1.3), (1.0, 0.0, 2.0)]
            .iter()
            .enumerate()
        {
            let q = [0.4 * i as f64, -0.3, psi, 1.7 * i as f64, -0.9];
            let a = m.constraint_matrix(&q).unwrap();
            let qd = nalgebra::DVector::from_row_slice(&diff_drive_q_dot(psi, v, w, wmr.r, wmr.b));
            let res = &a * &qd;
            assert!(max_abs(&res) < 1e-12, "{file} at {q:?}: A q̇ = {res}");
            // A slipping motion is refused: sideways (lateral row) and spinning in place.
            let mut slide = qd.clone();
            slide[0] -= psi.sin() * 0.1;
            slide[1] += psi.cos() * 0.1;
            assert!((&a * &slide)[0].abs() > 0.09, "{file}");
            let mut spin = qd.clone();
            spin[3] += 1.0;
            assert!(
                ((&a * &spin)[1] + wmr.r).abs() < 1e-12,
                "{file}: rolling row −r φ̇"
            );
        }
    }
}

#[test]
fn the_mobile_manipulator_keeps_its_arm_joints_as_free_coordinates() {
    let m = load(
        "data/urdf/turtlebot3_manipulation.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    // 3 root + 2 wheels + 4 arm joints + the gripper (its twin is a mimic follower).
    assert_eq!((m.n(), m.m(), m.k()), (10, 3, 7));
    assert_eq!(m.actuated().len(), 7);
    assert_eq!(m.independent().map(<[usize]>::len), Some(7));
    // Locking the gripper drops its coordinate and nothing else.
    let opts = WheelOptions {
        locked: vec!["gripper_left_joint".into()],
        ..WheelOptions::default()
    };
    let m = load("data/urdf/turtlebot3_manipulation.urdf", &opts).unwrap();
    assert_eq!((m.n(), m.m(), m.k()), (9, 3, 6));
}

#[test]
fn castors_add_coordinates_and_rows_but_no_pseudo_velocities() {
    let m = load(
        "tests/data/castor_diff_drive.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    // 3 root + 2 drive wheels + 2 × (swivel + castor wheel); rows: 1 lateral + 2 rolling of
    // the axle, 2 per castor.
    assert_eq!((m.n(), m.m(), m.k()), (9, 7, 2));
    let castor: Vec<(&str, bool)> = m
        .wheels()
        .iter()
        .map(|w| (w.joint.as_str(), w.castor))
        .collect();
    assert_eq!(
        castor,
        [
            ("left_wheel_joint", false),
            ("right_wheel_joint", false),
            ("left_castor_joint", true),
            ("right_castor_joint", true),
        ]
    );
    // By default the drive wheels are the actuated joints, and their rates are independent.
    let names: Vec<&str> = m
        .actuated()
        .iter()
        .map(|&c| m.coordinate_names()[c].as_str())
        .collect();
    assert_eq!(names, ["left_wheel_joint", "right_wheel_joint"]);
    assert!(m.independent().is_some());
    assert_eq!(m.report().base_mobility, 2);
    for w in m.wheels() {
        assert!(
            (w.contact_point[2] + 0.05).abs() < 1e-12,
            "{}: {:?}",
            w.joint,
            w.contact_point
        );
    }
    // Driving straight ahead at v with the castors trailing (swivels at 0): castor wheels roll
    // at v / 0.025, swivels still; coordinates in file order (root, left wheel, right wheel,
    // left swivel, left castor, right swivel, right castor).
    let order: Vec<&str> = m.coordinate_names().iter().map(String::as_str).collect();
    assert_eq!(
        order,
        [
            "root_x",
            "root_y",
            "root_yaw",
            "left_wheel_joint",
            "right_wheel_joint",
            "left_swivel_joint",
            "left_castor_joint",
            "right_swivel_joint",
            "right_castor_joint"
        ]
    );
    let (psi, v): (f64, f64) = (0.8, 0.3);
    let q = [1.0, 2.0, psi, 0.3, -1.2, 0.0, 2.0, 0.0, -0.4];
    let qd = nalgebra::DVector::from_row_slice(&[
        v * psi.cos(),
        v * psi.sin(),
        0.0,
        v / 0.05,
        v / 0.05,
        0.0,
        v / 0.025,
        0.0,
        v / 0.025,
    ]);
    let a = m.constraint_matrix(&q).unwrap();
    assert!(max_abs(&(&a * &qd)) < 1e-12, "{}", &a * &qd);
    // Turning in place at w with the castors turned 90° (swivel +π/2 on the left wheel's
    // side): the castor wheels' contacts move on circles; check the left castor's rows by
    // hand. Contact at swivel + Rz(ψ + β)(−0.03, 0) with β = π/2; its velocity w ẑ × p plus
    // the swivel's own rate.
    let w = 0.5;
    let psi = 0.0;
    let beta = std::f64::consts::FRAC_PI_2;
    let q = [0.0, 0.0, psi, 0.0, 0.0, beta, 0.0, 0.0, 0.0];
    let a = m.constraint_matrix(&q).unwrap();
    // Left castor: swivel at s = (−0.2, 0.1), wheel centre c = s + Rz(β)(−0.03, 0) = (−0.2, 0.07).
    // Base yaw w moves c at w ẑ × c = w (−0.07, −0.2). The castor wheel's spin axis is
    // Rz(β) ŷ = (−1, 0); forward f = a × ẑ = (0, 1). Its lateral velocity a·ċ must vanish:
    // a·ċ = −(−0.07 w + swivel part). The swivel at rate σ moves c by σ ẑ × (c − s) =
    // σ (0, −0.03)·… — solve by hand: ċ = w ẑ × c + (w + σ) ẑ × (c − s) − w ẑ × (c − s)
    //   = w (−0.07, −0.2) + σ ẑ × (0, −0.03) = (−0.07 w + 0.03 σ, −0.2 w).
    // Lateral (a = (−1, 0)): 0.07 w − 0.03 σ = 0 → σ = 7 w / 3. Rolling: f·ċ = −0.2 w = r φ̇.
    let sigma = 7.0 * w / 3.0;
    let phi_dot = -0.2 * w / 0.025;
    let mut qd = nalgebra::DVector::zeros(9);
    qd[2] = w;
    qd[5] = sigma;
    qd[6] = phi_dot;
    let rows: Vec<(String, RowKind)> = m.rows().into_iter().map(|r| (r.wheel, r.kind)).collect();
    for (i, (wheel, kind)) in rows.iter().enumerate() {
        if wheel == "left_castor_joint" {
            let got: f64 = (0..9).map(|c| a[(i, c)] * qd[c]).sum();
            assert!(
                got.abs() < 1e-12,
                "{kind:?} row of the left castor: {got:e}"
            );
        }
    }
}

#[test]
fn four_fixed_wheels_on_two_axles_leave_only_straight_motion() {
    let m = load(
        "tests/data/urdf-corpus/pybullet_data/r2d2.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    assert_eq!(m.wheels().len(), 4);
    // Two lateral rows (one per axle, the other two the same) and four rolling rows.
    assert_eq!(m.m(), 6);
    assert_eq!(m.removed_rows().len(), 2);
    let r = m.report();
    assert_eq!(r.base_mobility, 1);
    assert!(
        r.notes
            .iter()
            .any(|n| n.starts_with("only straight motion of the root is left (rank 6 of 11)")),
        "{:?}",
        r.notes
    );
}

#[test]
fn two_steering_hinges_without_a_linkage_are_detected() {
    let m = load(
        "tests/data/urdf-corpus/pybullet_data/racecar/racecar.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    assert_eq!((m.n(), m.m(), m.k()), (9, 7, 2));
    let r = m.report();
    // At a generic configuration the three axles' lateral rows lock the root; at q = 0 (both
    // hinges straight) the front ones coincide.
    assert_eq!(r.base_mobility, 0);
    assert_eq!(r.constraints.rank_at_zero, 6);
    assert!(
        r.notes[0].starts_with("at q = 0 the rows have rank 6 < M = 7"),
        "{:?}",
        r.notes
    );
    assert!(
        r.notes[1].starts_with("the root cannot move at a generic configuration"),
        "{:?}",
        r.notes
    );
}

#[test]
fn a_differential_gear_is_no_wheel_and_its_side_gears_carry_the_rear_wheels() {
    let m = load(
        "tests/data/urdf-corpus/pybullet_data/racecar/racecar_differential.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    let wheels: Vec<(&str, &str)> = m
        .wheels()
        .iter()
        .map(|w| (w.joint.as_str(), w.link.as_str()))
        .collect();
    assert_eq!(
        wheels,
        [
            ("left_front_wheel_joint", "left_front_wheel"),
            ("right_front_wheel_joint", "right_front_wheel"),
            ("diff_sideA_ring", "left_rear_wheel"),
            ("diff_sideB_ring", "right_rear_wheel"),
        ]
    );
    assert_eq!(m.wheels()[2].carried_by, ["diff_ring_chassis"]);
}

const BASE: &str = r#"<robot name="t">
  <link name="base"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="w1"><inertial><mass value="0.1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <link name="w2"><inertial><mass value="0.1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    GEOMETRY2</link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="w1"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j2" type="continuous"><parent link="base"/><child link="w2"/><origin xyz="0 -0.2 Z2"/><axis xyz="AXIS2"/></joint>
</robot>
"#;

fn robot(geometry2: &str, z2: &str, axis2: &str) -> String {
    BASE.replace("GEOMETRY2", geometry2)
        .replace("Z2", z2)
        .replace("AXIS2", axis2)
}

const CYL: &str = r#"<collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision>"#;

#[test]
fn bad_wheels_are_typed_errors_naming_the_file_the_line_and_the_joint() {
    let ok = robot(CYL, "0", "0 1 0");
    assert_eq!(text(&ok, &WheelOptions::default()).unwrap().m(), 3);
    // Not on one plane: the second wheel 5 mm higher. Named, an error; found automatically,
    // it is not a wheel (a gear or pulley inside the body), which a note says.
    let named = WheelOptions {
        wheels: vec!["j1".into(), "j2".into()],
        ..WheelOptions::default()
    };
    let e = text(&robot(CYL, "0.005", "0 1 0"), &named).unwrap_err();
    let s = e.to_string();
    assert!(
        matches!(e.kind(), WheelError::NotOnOnePlane { .. }),
        "{e:?}"
    );
    assert!(
        s.contains("'j1' +0.000000 m, 'j2' +0.005000 m") && s.contains(".urdf:8: "),
        "{s}"
    );
    let m = text(&robot(CYL, "0.005", "0 1 0"), &WheelOptions::default()).unwrap();
    assert_eq!(m.wheels().len(), 1);
    assert!(
        m.report().notes[0].starts_with(
            "continuous joint 'j2' (link 'w2', r = 0.1 m) is not taken as a wheel: its lowest \
             point is 0.005000 m above"
        ),
        "{:?}",
        m.report().notes
    );
    // A wheel named with a vertical axis.
    let e = text(&robot(CYL, "0", "0 0 1"), &named).unwrap_err();
    assert!(
        matches!(e.kind(), WheelError::AxisNotHorizontal { joint, .. } if joint == "j2"),
        "{e:?}"
    );
    assert!(e.to_string().contains("90.000° from horizontal"), "{e}");
    // A wheel named whose link has only a mesh, and the same with --wheel-radius.
    let mesh = r#"<collision><geometry><mesh filename="w.stl"/></geometry></collision>"#;
    let e = text(&robot(mesh, "0", "0 1 0"), &named).unwrap_err();
    assert!(
        matches!(e.kind(), WheelError::NoRadius { joint, .. } if joint == "j2"),
        "{e:?}"
    );
    assert!(e.to_string().contains("--wheel-radius j2=R"), "{e}");
    let given = WheelOptions {
        wheel_radius: vec![("j2".into(), 0.1)],
        ..named.clone()
    };
    assert_eq!(text(&robot(mesh, "0", "0 1 0"), &given).unwrap().m(), 3);
    let bad = WheelOptions {
        wheel_radius: vec![("j2".into(), -0.1)],
        ..named.clone()
    };
    let e = text(&robot(mesh, "0", "0 1 0"), &bad).unwrap_err();
    assert!(matches!(e.kind(), WheelError::BadRadius { .. }), "{e:?}");
    // No wheels at all: both joints fixed.
    let fixed = robot(CYL, "0", "0 1 0").replace("continuous", "fixed");
    let e = text(&fixed, &WheelOptions::default()).unwrap_err();
    assert!(matches!(e.kind(), WheelError::NoWheels { .. }), "{e:?}");
    // Options naming joints that are not there.
    let e = text(
        &ok,
        &WheelOptions {
            wheels: vec!["nope".into()],
            ..WheelOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("--wheels: joint 'nope' is not a movable joint"),
        "{e}"
    );
    let e = text(
        &ok,
        &WheelOptions {
            actuated: vec!["j1".into(), "j1".into()],
            ..WheelOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("--actuated: joint 'j1' is listed twice"),
        "{e}"
    );
    // A floating joint and a loop: the tree's own errors, naming the joint and the file.
    let floating = ok.replace(
        r#"name="j2" type="continuous""#,
        r#"name="j2" type="floating""#,
    );
    let e = text(&floating, &WheelOptions::default()).unwrap_err();
    assert!(e.to_string().contains("joint 'j2' is floating"), "{e}");
    assert!(e.to_string().contains(".urdf:"), "{e}");
    let looped = ok.replace(
        "</robot>",
        r#"<joint name="j3" type="fixed"><parent link="w1"/><child link="w2"/></joint></robot>"#,
    );
    let e = text(&looped, &WheelOptions::default()).unwrap_err();
    assert!(e.to_string().contains(".urdf:"), "{e}");
}

#[test]
fn a_tricycle_has_one_root_mobility_and_needs_its_inputs_named() {
    let m = load("tests/data/tricycle.urdf", &WheelOptions::default()).unwrap();
    assert_eq!((m.n(), m.m(), m.k()), (7, 5, 2));
    let r = m.report();
    assert_eq!(r.base_mobility, 1);
    // The default rule actuates the three wheels and the steering hinge: four for K = 2.
    assert_eq!(m.actuated().len(), 4);
    assert!(r.independent.is_none());
    assert!(
        r.notes
            .iter()
            .any(|n| n.starts_with("4 actuated joints for K = 2")),
        "{:?}",
        r.notes
    );
    // Named, one rear wheel and the steering hinge: the rear wheel sets the speed, the hinge
    // the curvature, so their rates are independent away from the singular steering angle.
    let opts = WheelOptions {
        actuated: vec!["rear_left_wheel_joint".into(), "steering_joint".into()],
        ..WheelOptions::default()
    };
    let m = load("tests/data/tricycle.urdf", &opts).unwrap();
    assert!(m.independent().is_some(), "{:?}", m.report().notes);
}

/// The TurtleBot3 files read as wheeled robots against the WMR loader + `Wmr` (κ = 1: wheel
/// spin included, which the tree has) on the same file, at the same physical states, with
/// `τ = u` on both sides. Same idealisations: wheel axes horizontal, wheels axisymmetric.
#[test]
fn the_turtlebot3_files_equal_the_wmr_model() {
    use nalgebra::{Matrix2, SVector};
    use pfaff_control::{Reduced, lie_derivatives};
    use pfaff_model::{DirectTorque, OnConfiguration, OutputMap, PfaffianSystem};
    use pfaff_robots::wheeled::WheeledOutput;
    use pfaff_robots::wmr::{LookAhead, WheelSpin, Wmr};
    for file in [
        "data/urdf/turtlebot3_burger.urdf",
        "data/urdf/turtlebot3_waffle_pi.urdf",
    ] {
        let m = load(file, &WheelOptions::default()).unwrap();
        let sys = m.sized::<5, 3, 2>().unwrap();
        let l = 0.1;
        let out = WheeledOutput::<5, 2>::new(&sys, m.default_output(l).unwrap()).unwrap();
        let doc = UrdfDocument::load(&repo(file)).unwrap();
        let mut p = doc
            .wmr(&Default::default())
            .unwrap()
            .to_params(1.0, 0.0, WheelSpin::Included)
            .unwrap();
        // The one idealisation that differs: the WMR loader takes I_m about the vertical at
        // q = 0 (about the wheel link's y), the tree averages the wheel about its spin axis
        // (link z), so I_m = (ixx + iyy)/2, from the file's numbers (a change of 8.4e-9 kg m²
        // for the Burger).
        let raw = urdf_rs::read_file(repo(file)).unwrap();
        let wheel = raw
            .links
            .iter()
            .find(|l| l.name == "wheel_left_link")
            .unwrap();
        let i = &wheel.inertial.inertia;
        p.i_m = 0.5 * (i.ixx + i.iyy);
        let wmr = Wmr::new(p).unwrap();
        let (r, b) = (p.r, p.b);
        // ν = (φ̇_L, φ̇_R) → (v, ω): v = r (φ̇_R + φ̇_L)/2, ω = r (φ̇_R − φ̇_L)/(2b).
        let g = Matrix2::new(r / 2.0, r / 2.0, -r / (2.0 * b), r / (2.0 * b));
        let reduced_u = Reduced::<_, _, 5, 3, 2>::new(&sys, &DirectTorque);
        let reduced_w = Reduced::<_, _, 3, 1, 2>::new(&wmr, &DirectTorque);
        for &(psi, wl, wr) in &[(0.3, 2.0, -1.0), (-2.0, 5.0, 4.0), (1.2, -3.0, 0.5)] {
            let q = SVector::<f64, 5>::new(0.2, -0.4, psi, 0.7, -1.9);
            let nu = nalgebra::Vector2::new(wl, wr);
            let vw = g * nu;
            let qw = nalgebra::Vector3::new(0.2, -0.4, psi);
            // M₂ in each basis: M₂(ν) = Gᵀ M₂(v, ω) G.
            let s_u = sys.null_space_basis(&q);
            let m2_u = s_u.transpose() * sys.inertia_matrix(&q) * s_u;
            let s_w = wmr.null_space_basis(&qw);
            let m2_w = g.transpose() * (s_w.transpose() * wmr.inertia_matrix(&qw) * s_w) * g;
            crate_close(file, "M2", m2_u.as_slice(), m2_w.as_slice(), 1e-12);
            // B₂ = Sᵀ B: inputs (τ_L, τ_R) here, (τ_R, τ_L) in Wmr.
            let b2_u = s_u.transpose() * sys.input_matrix(&q);
            let bw = wmr.input_matrix(&qw);
            let b2_w = g.transpose() * (s_w.transpose() * bw) * Matrix2::new(0.0, 1.0, 1.0, 0.0);
            crate_close(file, "B2", b2_u.as_slice(), b2_w.as_slice(), 1e-12);
            // h, L_f h, L_f²h, D at the same motion.
            let xu = SVector::<f64, 7>::from_column_slice(&[0.2, -0.4, psi, 0.7, -1.9, wl, wr]);
            let xw = SVector::<f64, 5>::from_column_slice(&[0.2, -0.4, psi, vw[0], vw[1]]);
            let lu =
                lie_derivatives::<_, _, 7, 2, 2>(&reduced_u, &OnConfiguration(&out), &xu).unwrap();
            let lw = lie_derivatives::<_, _, 5, 2, 2>(
                &reduced_w,
                &OnConfiguration(&LookAhead { l }),
                &xw,
            )
            .unwrap();
            crate_close(file, "h", lu.h.as_slice(), lw.h.as_slice(), 1e-12);
            crate_close(
                file,
                "Lf_h",
                lu.lie_f_h.as_slice(),
                lw.lie_f_h.as_slice(),
                1e-12,
            );
            crate_close(
                file,
                "Lf2_h",
                lu.lie_f2_h.as_slice(),
                lw.lie_f2_h.as_slice(),
                1e-12,
            );
            let dw = lw.decoupling * Matrix2::new(0.0, 1.0, 1.0, 0.0);
            crate_close(file, "D", lu.decoupling.as_slice(), dw.as_slice(), 1e-12);
            assert_eq!(out.output(&q).len(), 2);
        }
    }
}

fn crate_close(file: &str, key: &str, got: &[f64], want: &[f64], rel: f64) {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= rel * scale,
            "{file} {key}[{i}]: {g:e} vs {w:e} (|diff| {:e}, scale {scale:e})",
            (g - w).abs()
        );
    }
}

/// Run-time sizes: one compiled size serves every robot of the same `K`. The Burger padded to
/// 24 coordinates (19 coordinates of unit mass, each held at rest by one more row) has the
/// motion, `M₂`, `h`, `L_f h`, `L_f²h` and `D` of the Burger at its own size, and its padding
/// rows of `S` are zero.
#[test]
fn a_robot_padded_to_a_larger_compiled_size_is_the_same_robot() {
    use nalgebra::SVector;
    use pfaff_control::{Reduced, lie_derivatives};
    use pfaff_model::{DirectTorque, OnConfiguration, PfaffianSystem};
    use pfaff_robots::wheeled::WheeledOutput;
    let m = load("data/urdf/turtlebot3_burger.urdf", &WheelOptions::default()).unwrap();
    let exact = m.sized::<5, 3, 2>().unwrap();
    let padded = m.sized::<24, 22, 2>().unwrap();
    assert!(m.sized::<24, 21, 2>().is_err(), "M must grow with N");
    let parts = m.default_output(0.1).unwrap();
    let out5 = WheeledOutput::<5, 2>::new(&exact, parts.clone()).unwrap();
    let out24 = WheeledOutput::<24, 2>::new(&padded, parts).unwrap();
    let r5 = Reduced::<_, _, 5, 3, 2>::new(&exact, &DirectTorque);
    let r24 = Reduced::<_, _, 24, 22, 2>::new(&padded, &DirectTorque);
    for x in [
        [0.3, -0.2, 0.9, 1.0, -2.0, 3.0, -1.5],
        [-1.0, 2.0, -2.5, 0.0, 0.4, -0.7, 2.2],
    ] {
        let x5 = SVector::<f64, 7>::from_column_slice(&x);
        let x24 = SVector::<f64, 26>::from_fn(|i, _| match i {
            0..5 => x[i],
            24 | 25 => x[i - 19],
            _ => 0.0,
        });
        let a = lie_derivatives::<_, _, 7, 2, 2>(&r5, &OnConfiguration(&out5), &x5).unwrap();
        let b = lie_derivatives::<_, _, 26, 2, 2>(&r24, &OnConfiguration(&out24), &x24).unwrap();
        for (key, g, w) in [
            ("h", b.h.as_slice(), a.h.as_slice()),
            ("Lf_h", b.lie_f_h.as_slice(), a.lie_f_h.as_slice()),
            ("Lf2_h", b.lie_f2_h.as_slice(), a.lie_f2_h.as_slice()),
            ("D", b.decoupling.as_slice(), a.decoupling.as_slice()),
        ] {
            crate_close("padded", key, g, w, 1e-12);
        }
        let q24 = SVector::<f64, 24>::from_fn(|i, _| x24[i]);
        let s = padded.null_space_basis(&q24);
        assert!(
            s.rows(5, 19).amax() == 0.0,
            "padding rows of S: {}",
            s.rows(5, 19)
        );
        let q5 = SVector::<f64, 5>::from_fn(|i, _| x[i]);
        let s5 = exact.null_space_basis(&q5);
        let a2 = s5.transpose() * exact.inertia_matrix(&q5) * s5;
        let b2 = s.transpose() * padded.inertia_matrix(&q24) * s;
        crate_close("padded", "M2", b2.as_slice(), a2.as_slice(), 1e-12);
    }
}

/// The TurtleBot3 + OpenMANIPULATOR-X file read as a wheeled robot (the wheels' angles kept,
/// the gripper locked as `MobileManipulator` locks it) against `MobileManipulator` (wheel
/// angles eliminated), at the same physical states: `h`, `L_f h`, `L_f²h`, `D` to 1e-12. With
/// the default idealisation (frames turned so the axes are exact) they differ by 8e-9
/// relative: the wheels' spin couples to the yaw through the 8e-4 rad tilt.
#[test]
fn the_manipulator_file_equals_mobile_manipulator() {
    use nalgebra::SVector;
    use pfaff_control::{Reduced, lie_derivatives};
    use pfaff_model::{DirectTorque, OnConfiguration};
    use pfaff_robots::mobile_manipulator::{BaseAndJoints, MobileManipulator};
    use pfaff_robots::wheeled::WheeledOutput;
    let doc = UrdfDocument::load(&repo("data/urdf/turtlebot3_manipulation.urdf")).unwrap();
    let mm = MobileManipulator::<7, 6, 9>::from_document(&doc, &Default::default()).unwrap();
    // Same idealisations: MobileManipulator keeps the file's wheel axes (8e-4 rad off
    // horizontal) in M and takes them as horizontal in its rolling map.
    let opts = WheelOptions {
        locked: mm.locked_joints().to_vec(),
        idealise_frames: false,
        ..WheelOptions::default()
    };
    let wm = WheeledModel::from_document(&doc, &opts).unwrap();
    assert_eq!((wm.n(), wm.m(), wm.k()), (9, 3, 6));
    let sys = wm.sized::<9, 3, 6>().unwrap();
    let out = WheeledOutput::<9, 6>::new(&sys, wm.default_output(0.1).unwrap()).unwrap();
    let mm_out = BaseAndJoints::new(0.1).unwrap();
    let (rw, rm) = (
        Reduced::<_, _, 9, 3, 6>::new(&sys, &DirectTorque),
        Reduced::<_, _, 7, 1, 6>::new(&mm, &DirectTorque),
    );
    let tree = mm.tree_model();
    let names = wm.coordinate_names().to_vec();
    for (q, v) in [
        (
            [0.3, -0.2, 0.8, 0.2, -0.4, 0.3, 0.1],
            [0.2, -0.5, 0.3, -0.2, 0.1, 0.4],
        ),
        (
            [-1.0, 0.5, -2.0, -0.6, 0.5, -0.2, 0.7],
            [-0.1, 0.9, -0.4, 0.6, -0.3, 0.2],
        ),
    ] {
        let qm = SVector::<f64, 7>::from_column_slice(&q);
        let vm = SVector::<f64, 6>::from_column_slice(&v);
        let qf_dot = mm.full_null_space(&qm) * vm;
        let qf = mm.full_configuration(&qm);
        let by_name = |x: &SVector<f64, 9>, name: &str| x[tree.coordinate_index(name).unwrap()];
        // The wheels' angles do not enter M (both sides average the wheels): any value.
        let mut qw = SVector::<f64, 9>::from_fn(|i, _| by_name(&qf, &names[i]));
        qw[3] = 0.7;
        qw[4] = -1.3;
        let ind = wm.independent().unwrap();
        let xw = SVector::<f64, 15>::from_fn(|i, _| {
            if i < 9 {
                qw[i]
            } else {
                by_name(&qf_dot, &names[ind[i - 9]])
            }
        });
        let xm = SVector::<f64, 13>::from_fn(|i, _| if i < 7 { q[i] } else { v[i - 7] });
        let a = lie_derivatives::<_, _, 15, 6, 6>(&rw, &OnConfiguration(&out), &xw).unwrap();
        let b =
            lie_derivatives::<_, _, 13, 6, 6>(&rm, &OnConfiguration::<_, 7>(&mm_out), &xm).unwrap();
        crate_close("mm", "h", a.h.as_slice(), b.h.as_slice(), 1e-12);
        crate_close(
            "mm",
            "Lf_h",
            a.lie_f_h.as_slice(),
            b.lie_f_h.as_slice(),
            1e-12,
        );
        crate_close(
            "mm",
            "Lf2_h",
            a.lie_f2_h.as_slice(),
            b.lie_f2_h.as_slice(),
            1e-12,
        );
        // Inputs (τ_L, τ_R, arm) here, (τ_R, τ_L, arm) there.
        let mut dm = b.decoupling;
        dm.swap_columns(0, 1);
        crate_close("mm", "D", a.decoupling.as_slice(), dm.as_slice(), 1e-12);
    }
}

/// The castor robot (masses on every link, castors passive): `Ṁ − 2C` is skew-symmetric,
/// kinetic energy is conserved with no input (the rolling constraints do no work), and
/// `q̈`, `λ` of `pfaff_model::constrained_acceleration` equal a direct solve of eq. (1)
/// `[M Aᵀ; A 0] [q̈; λ] = [B τ − C q̇ − G; −Ȧ q̇]` written here (Ȧ q̇ by one dual pass), and
/// `q̈ = S v̇ + Ṡ v` of the reduced model.
#[test]
fn the_castor_robot_conserves_energy_and_its_constraint_forces_solve_eq_1() {
    use nalgebra::{DMatrix, DVector, SVector};
    use pfaff_control::{Reduced, null_space_basis_dot};
    use pfaff_model::num_dual::Dual64;
    use pfaff_model::{ControlAffine, DirectTorque, PfaffianSystem, constrained_acceleration};
    let m = load(
        "tests/data/castor_diff_drive.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    let sys = m.sized::<9, 7, 2>().unwrap();
    let reduced = Reduced::<_, _, 9, 7, 2>::new(&sys, &DirectTorque);
    let q = SVector::<f64, 9>::from_column_slice(&[0.3, -0.2, 0.5, 0.1, 0.7, 0.4, -0.3, -0.6, 1.1]);
    let v = SVector::<f64, 2>::new(3.0, -1.0);
    let s = sys.null_space_basis(&q);
    let qd = s * v;
    // Ṁ − 2C skew.
    let q_dual = SVector::<Dual64, 9>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
    let m_dot = sys.inertia_matrix(&q_dual).map(|d| d.eps);
    let n = m_dot - sys.coriolis_matrix(&q, &qd) * 2.0;
    assert!(
        (n + n.transpose()).amax() < 1e-12 * m_dot.amax().max(1.0),
        "{}",
        n + n.transpose()
    );
    // λ and q̈ against the KKT solve.
    let tau = SVector::<f64, 2>::new(0.05, -0.02);
    let zero = SVector::<f64, 9>::zeros();
    let (qdd, lambda) = constrained_acceleration(&sys, &q, &qd, &tau, &zero).unwrap();
    let mm = sys.inertia_matrix(&q);
    let a = sys.constraint_matrix(&q);
    let a_dot_qd = (sys.constraint_matrix(&q_dual) * qd.map(Dual64::from)).map(|d| d.eps);
    let rhs_top = sys.input_matrix(&q) * tau
        - sys.coriolis_matrix(&q, &qd) * qd
        - sys.generalized_forces(&q, &qd);
    let mut kkt = DMatrix::<f64>::zeros(16, 16);
    kkt.view_mut((0, 0), (9, 9)).copy_from(&mm);
    kkt.view_mut((0, 9), (9, 7)).copy_from(&a.transpose());
    kkt.view_mut((9, 0), (7, 9)).copy_from(&a);
    let mut rhs = DVector::<f64>::zeros(16);
    rhs.rows_mut(0, 9).copy_from(&rhs_top);
    rhs.rows_mut(9, 7).copy_from(&(-a_dot_qd));
    let sol = kkt.lu().solve(&rhs).unwrap();
    crate_close(
        "castor",
        "qdd",
        qdd.as_slice(),
        sol.rows(0, 9).as_slice(),
        1e-10,
    );
    crate_close(
        "castor",
        "lambda",
        lambda.as_slice(),
        sol.rows(9, 7).as_slice(),
        1e-10,
    );
    let x = SVector::<f64, 11>::from_fn(|i, _| if i < 9 { q[i] } else { v[i - 9] });
    let xdot = reduced.drift(&x) + ControlAffine::<11, 2>::input_fields(&reduced, &x) * tau;
    let (_, sdot) = null_space_basis_dot::<f64, _, 9, 7, 2>(&sys, &q, &v);
    let qdd_reduced = s * SVector::<f64, 2>::new(xdot[9], xdot[10]) + sdot * v;
    crate_close(
        "castor",
        "qdd reduced",
        qdd_reduced.as_slice(),
        sol.rows(0, 9).as_slice(),
        1e-10,
    );
    // Energy with no input: RK4 on the reduced model for 2 s.
    let energy = |x: &SVector<f64, 11>| {
        let q = SVector::<f64, 9>::from_fn(|i, _| x[i]);
        let qd = sys.null_space_basis(&q) * SVector::<f64, 2>::new(x[9], x[10]);
        0.5 * (qd.transpose() * sys.inertia_matrix(&q) * qd)[(0, 0)]
    };
    let f = |x: &SVector<f64, 11>| reduced.drift(x);
    let (mut x, dt) = (x, 1e-3);
    let e0 = energy(&x);
    for _ in 0..2000 {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (dt / 2.0)));
        let k3 = f(&(x + k2 * (dt / 2.0)));
        let k4 = f(&(x + k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    let e1 = energy(&x);
    assert!((e1 - e0).abs() < 1e-9 * e0, "energy {e0} → {e1}");
    // The castors turned while the robot drove (a real test of the swivel dynamics).
    assert!(
        (x[5] - q[5]).abs() > 1e-3 && (x[7] - q[7]).abs() > 1e-3,
        "{x}"
    );
}

/// `data/urdf/car_typical.urdf` (the car of `CarParams::TYPICAL`, massless wheels) against
/// `Car` with `SteeredLookAhead`: the same physical state (`v_r = r φ̇_rear`), inputs
/// `(τ_rear, τ_s)` here and `(F = τ_rear / r, τ_s)` there, so `D` here is `D_car diag(1/r, 1)`
/// and `M₂` here `Gᵀ M₂,car G` with `G = diag(r, 1)`.
#[test]
fn the_car_urdf_equals_the_car() {
    use nalgebra::{Matrix2, SVector};
    use pfaff_control::{Reduced, lie_derivatives};
    use pfaff_model::{DirectTorque, OnConfiguration, PfaffianSystem};
    use pfaff_robots::car::{Car, SteeredLookAhead};
    use pfaff_robots::wheeled::WheeledOutput;
    let opts = WheelOptions {
        actuated: vec!["rear_wheel_joint".into(), "steering_joint".into()],
        ..WheelOptions::default()
    };
    let m = load("data/urdf/car_typical.urdf", &opts).unwrap();
    assert_eq!((m.n(), m.m(), m.k()), (6, 4, 2));
    assert_eq!(
        m.coordinate_names(),
        [
            "root_x",
            "root_y",
            "root_yaw",
            "rear_wheel_joint",
            "steering_joint",
            "front_wheel_joint"
        ]
    );
    let sys = m.sized::<6, 4, 2>().unwrap();
    let l = 0.3;
    let out = WheeledOutput::<6, 2>::new(&sys, m.default_output(l).unwrap()).unwrap();
    let car = Car::typical();
    let look = SteeredLookAhead::new(&car, l).unwrap();
    let r = 0.1;
    let g = Matrix2::new(r, 0.0, 0.0, 1.0);
    let (ru, rc) = (
        Reduced::<_, _, 6, 4, 2>::new(&sys, &DirectTorque),
        Reduced::<_, _, 4, 2, 2>::new(&car, &DirectTorque),
    );
    for (q, v) in [
        ([0.2, -0.1, 0.4, 0.3], [1.5, -0.4]),
        ([-1.0, 2.0, -2.2, -0.5], [-0.7, 0.8]),
    ] {
        let qc = SVector::<f64, 4>::from_column_slice(&q);
        let qu = SVector::<f64, 6>::from_column_slice(&[q[0], q[1], q[2], 0.9, q[3], -0.4]);
        let xc = SVector::<f64, 6>::from_column_slice(&[q[0], q[1], q[2], q[3], v[0], v[1]]);
        let xu = SVector::<f64, 8>::from_column_slice(&[
            q[0],
            q[1],
            q[2],
            0.9,
            q[3],
            -0.4,
            v[0] / r,
            v[1],
        ]);
        let su = sys.null_space_basis(&qu);
        let m2u = su.transpose() * sys.inertia_matrix(&qu) * su;
        let sc = car.null_space_basis(&qc);
        let m2c = g.transpose() * (sc.transpose() * car.inertia_matrix(&qc) * sc) * g;
        crate_close("car", "M2", m2u.as_slice(), m2c.as_slice(), 1e-12);
        let a = lie_derivatives::<_, _, 8, 2, 2>(&ru, &OnConfiguration(&out), &xu).unwrap();
        let b = lie_derivatives::<_, _, 6, 2, 2>(&rc, &OnConfiguration(&look), &xc).unwrap();
        crate_close("car", "h", a.h.as_slice(), b.h.as_slice(), 1e-12);
        crate_close(
            "car",
            "Lf_h",
            a.lie_f_h.as_slice(),
            b.lie_f_h.as_slice(),
            1e-12,
        );
        crate_close(
            "car",
            "Lf2_h",
            a.lie_f2_h.as_slice(),
            b.lie_f2_h.as_slice(),
            1e-12,
        );
        let dc = b.decoupling * Matrix2::new(1.0 / r, 0.0, 0.0, 1.0);
        crate_close("car", "D", a.decoupling.as_slice(), dc.as_slice(), 1e-12);
    }
}

/// `data/urdf/tractor_3_trailers.urdf` (`NTrailer<3>` typical, massless wheels) against
/// `NTrailer<3>`: hitch angles relative here (`θ_i − θ_{i−1}`), absolute there; `ν` the
/// tractor's wheel rates `(v₀ ∓ b ω₀)/r`; inputs `(τ_L, τ_R)` here, `(F, τ) = P (τ_L, τ_R)`
/// there with `P = [[1/r, 1/r], [−b/r, b/r]]`, so `D` here is `D_tr P`. The trailers' wheels are
/// castors by geometry (a free vertical hitch ahead of each), so they are not actuated.
#[test]
fn the_trailers_urdf_equals_ntrailer_3() {
    use nalgebra::{Matrix2, SVector};
    use pfaff_control::{Reduced, lie_derivatives};
    use pfaff_model::{DirectTorque, OnConfiguration};
    use pfaff_robots::trailers::NTrailer;
    use pfaff_robots::wheeled::WheeledOutput;
    let m = load(
        "data/urdf/tractor_3_trailers.urdf",
        &WheelOptions::default(),
    )
    .unwrap();
    assert_eq!((m.n(), m.m(), m.k()), (11, 9, 2));
    let names: Vec<&str> = m.coordinate_names().iter().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "root_x",
            "root_y",
            "root_yaw",
            "tractor_left_wheel_joint",
            "tractor_right_wheel_joint",
            "hitch1",
            "trailer1_wheel_joint",
            "hitch2",
            "trailer2_wheel_joint",
            "hitch3",
            "trailer3_wheel_joint"
        ]
    );
    assert!(m.wheels()[2..].iter().all(|w| w.castor));
    let sys = m.sized::<11, 9, 2>().unwrap();
    let l = 0.4;
    let out = WheeledOutput::<11, 2>::new(&sys, m.default_output(l).unwrap()).unwrap();
    let tr = NTrailer::<3, 6, 4>::typical();
    let look = tr.look_ahead(l);
    let (r, b) = (0.1, 0.2);
    let p = Matrix2::new(1.0 / r, 1.0 / r, -b / r, b / r);
    let (ru, rt) = (
        Reduced::<_, _, 11, 9, 2>::new(&sys, &DirectTorque),
        Reduced::<_, _, 6, 4, 2>::new(&tr, &DirectTorque),
    );
    for (q, v) in [
        ([0.2, 0.1, 0.3, 0.1, -0.2, 0.25], [0.7, 0.2]),
        ([-0.5, 1.5, -1.1, -0.8, -1.3, -0.9], [-0.4, -0.6]),
    ] {
        let xt = SVector::<f64, 8>::from_fn(|i, _| if i < 6 { q[i] } else { v[i - 6] });
        let qu = [
            q[0],
            q[1],
            q[2],
            0.4,
            -0.6,
            q[3] - q[2],
            1.1,
            q[4] - q[3],
            -0.2,
            q[5] - q[4],
            0.8,
        ];
        let (v0, w0) = (v[0], v[1]);
        let xu = SVector::<f64, 13>::from_fn(|i, _| match i {
            0..11 => qu[i],
            11 => (v0 - b * w0) / r,
            _ => (v0 + b * w0) / r,
        });
        let a = lie_derivatives::<_, _, 13, 2, 2>(&ru, &OnConfiguration(&out), &xu).unwrap();
        let t = lie_derivatives::<_, _, 8, 2, 2>(&rt, &OnConfiguration(&look), &xt).unwrap();
        crate_close("trailers", "h", a.h.as_slice(), t.h.as_slice(), 1e-12);
        crate_close(
            "trailers",
            "Lf_h",
            a.lie_f_h.as_slice(),
            t.lie_f_h.as_slice(),
            1e-12,
        );
        crate_close(
            "trailers",
            "Lf2_h",
            a.lie_f2_h.as_slice(),
            t.lie_f2_h.as_slice(),
            1e-12,
        );
        let dt = t.decoupling * p;
        crate_close(
            "trailers",
            "D",
            a.decoupling.as_slice(),
            dt.as_slice(),
            1e-12,
        );
    }
}

/// `WheeledSystem::null_space_basis` computes `S` in the root's frame and turns it (constant
/// `S_b` where no hinge moves a wheel, `S_b(q)` by elimination where hinges do); it must equal
/// the plain elimination of `A(q)` with the same independent velocities
/// (`pfaff_model::null_space_basis_by_elimination`, the trait's default form), in value and in
/// its derivative along a direction (one dual pass), for every kind of robot. The same robots'
/// `C q̇` and `C q̇ + G` by one RNEA pass equal the Christoffel form of `M(q)` by AD (plus
/// gravity).
#[test]
fn the_turned_body_frame_null_space_equals_the_elimination_of_a() {
    use nalgebra::SVector;
    use pfaff_model::num_dual::Dual64;
    use pfaff_model::{PfaffianSystem, null_space_basis_by_elimination};
    fn check<const N: usize, const M: usize, const K: usize>(file: &str, opts: &WheelOptions) {
        let m = load(file, opts).unwrap();
        let sys = m.sized::<N, M, K>().unwrap();
        let ind: [usize; K] = sys.independent_velocities();
        for seed in 0..4 {
            let q = SVector::<f64, N>::from_fn(|i, _| {
                (0.7 * (i + 1) as f64 + 1.3 * seed as f64).sin() * 2.0
            });
            let dq = SVector::<f64, N>::from_fn(|i, _| (0.4 * i as f64 - seed as f64).cos());
            let fast = sys.null_space_basis(&q);
            let slow = null_space_basis_by_elimination(&sys, &q, &ind).unwrap();
            assert!(
                (fast - slow).amax() <= 1e-12 * slow.amax().max(1.0),
                "{file}: S at q = {q}: {fast} vs {slow}"
            );
            assert!(
                (sys.constraint_matrix(&q) * fast).amax() < 1e-12,
                "{file}: A S = 0"
            );
            let qd = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], dq[i]));
            let fast_d = sys.null_space_basis(&qd).map(|d| d.eps);
            let slow_d = null_space_basis_by_elimination(&sys, &qd, &ind)
                .unwrap()
                .map(|d| d.eps);
            assert!(
                (fast_d - slow_d).amax() <= 1e-12 * slow_d.amax().max(1.0),
                "{file}: dS at q = {q}: {fast_d} vs {slow_d}"
            );
            // C q̇ and C q̇ + G by RNEA against the Christoffel form of M(q) by AD.
            let c_q = pfaff_model::christoffel_coriolis(|x| sys.inertia_matrix(x), &q, &dq) * dq;
            let g = sys.generalized_forces(&q, &dq);
            let scale = c_q.amax().max(g.amax()).max(1.0);
            assert!(
                (sys.coriolis_forces(&q, &dq) - c_q).amax() <= 1e-12 * scale,
                "{file}: C q' by RNEA"
            );
            assert!(
                (sys.bias_forces(&q, &dq) - c_q - g).amax() <= 1e-12 * scale,
                "{file}: C q' + G by RNEA"
            );
        }
    }
    let d = WheelOptions::default();
    check::<5, 3, 2>("data/urdf/turtlebot3_burger.urdf", &d);
    check::<5, 3, 2>("data/urdf/turtlebot3_waffle_pi.urdf", &d);
    check::<9, 3, 6>(
        "data/urdf/turtlebot3_manipulation.urdf",
        &WheelOptions {
            locked: vec!["gripper_left_joint".into()],
            ..WheelOptions::default()
        },
    );
    check::<9, 7, 2>("tests/data/castor_diff_drive.urdf", &d);
    check::<11, 9, 2>("data/urdf/tractor_3_trailers.urdf", &d);
    check::<6, 4, 2>(
        "data/urdf/car_typical.urdf",
        &WheelOptions {
            actuated: vec!["rear_wheel_joint".into(), "steering_joint".into()],
            ..WheelOptions::default()
        },
    );
}

const RACECAR: &str = "tests/data/urdf-corpus/pybullet_data/racecar/racecar.urdf";

/// The racecar's steering hinges linked by `kind` (left leading), driven at the left rear wheel
/// and the left hinge.
fn racecar_linked(kind: pfaff_robots::wheeled::LinkageKind) -> WheelOptions {
    WheelOptions {
        linkages: vec![pfaff_robots::wheeled::Linkage {
            kind,
            leader: "left_steering_hinge_joint".into(),
            follower: "right_steering_hinge_joint".into(),
        }],
        actuated: vec![
            "left_rear_wheel_joint".into(),
            "left_steering_hinge_joint".into(),
        ],
        ..WheelOptions::default()
    }
}

/// The MIT racecar (`urdf-corpus/pybullet_data/racecar/racecar.urdf`) with
/// `--ackermann left_steering_hinge_joint,right_steering_hinge_joint`. From the file: rear
/// wheels at x = 0 (y = ±0.1), steering hinges at (0.325, ±0.1), vertical (axis +z). The exact
/// Ackermann relation, by hand: the turning centre is on the rear axle's line at
/// `y_c = 0.1 + 0.325 cot β_l`, and the right hinge turns to `cot β_r = (y_c + 0.1) / 0.325`.
/// A rigid turn about that centre (hinges at rest, any wheel spins) has no sideways velocity at
/// any wheel: every lateral row annihilates it; one lateral row is now redundant (M = 6 of 8
/// coordinates, K = 2). Without the linkage, the same turn violates the right wheel's lateral
/// row once its hinge is not at the Ackermann angle.
#[test]
fn the_racecar_with_an_ackermann_linkage_turns_about_one_centre() {
    use pfaff_robots::wheeled::LinkageKind;
    let file = RACECAR;
    let linkage = racecar_linked;
    let m = load(file, &linkage(LinkageKind::Ackermann)).unwrap();
    assert_eq!((m.n(), m.m(), m.k()), (8, 6, 2), "{:?}", m.report().notes);
    assert!(
        !m.coordinate_names()
            .iter()
            .any(|c| c == "right_steering_hinge_joint")
    );
    assert!(m.independent().is_some(), "{:?}", m.report().notes);
    assert!(
        m.report().notes[0].contains("exact Ackermann relation"),
        "{:?}",
        m.report().notes
    );
    let names = m.coordinate_names().to_vec();
    let at = |n: &str| names.iter().position(|c| c == n).unwrap();
    for (beta, psi, omega) in [(0.3, 0.4, 0.7), (-0.5, -1.2, 0.3)] {
        let y_c: f64 = 0.1 + 0.325 / f64::tan(beta);
        // The root (the rear axle's midpoint) turning about (0, y_c) in its own frame.
        let (vx_b, vy_b) = (omega * y_c, 0.0);
        let (s, c) = f64::sin_cos(psi);
        let mut q = vec![0.3, -0.2, psi, 0.0, 0.0, 0.0, 0.0, 0.0];
        q[at("left_steering_hinge_joint")] = beta;
        let mut qd = [0.0; 8];
        qd[0] = c * vx_b - s * vy_b;
        qd[1] = s * vx_b + c * vy_b;
        qd[2] = omega;
        let a = m.constraint_matrix(&q).unwrap();
        let rows = m.rows();
        for (i, row) in rows.iter().enumerate() {
            if row.kind == RowKind::Lateral {
                let r: f64 = (0..8).map(|j| a[(i, j)] * qd[j]).sum();
                // 1e-9, not 1e-12: the file writes π/2 as 1.5708, which moves its wheels'
                // contact points by up to 1e-7 m off the hand geometry.
                assert!(r.abs() < 1e-9, "lateral row of {}: {r}", row.wheel);
            }
        }
        // The follower's angle: the right front wheel's lateral row (dropped as redundant
        // here) holds for the hand-computed β_r in the model without the linkage.
        let free = load(
            file,
            &WheelOptions {
                actuated: vec![],
                ..WheelOptions::default()
            },
        )
        .unwrap();
        let fnames = free.coordinate_names().to_vec();
        let fat = |n: &str| fnames.iter().position(|c| c == n).unwrap();
        let beta_r = f64::atan(0.325 / (y_c + 0.1));
        for (right, want_zero) in [(beta_r, true), (beta, false)] {
            let mut qf = vec![0.3, -0.2, psi, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            qf[fat("left_steering_hinge_joint")] = beta;
            qf[fat("right_steering_hinge_joint")] = right;
            let mut qdf = [0.0; 9];
            qdf[..3].copy_from_slice(&qd[..3]);
            let af = free.constraint_matrix(&qf).unwrap();
            let worst = free
                .rows()
                .iter()
                .enumerate()
                .filter(|(_, r)| r.kind == RowKind::Lateral)
                .map(|(i, _)| (0..9).map(|j| af[(i, j)] * qdf[j]).sum::<f64>().abs())
                .fold(0.0, f64::max);
            assert_eq!(
                worst < 1e-9,
                want_zero,
                "β_r = {right}: worst lateral {worst}"
            );
        }
    }
    // Parallel: the steered wheels' axles never meet the rear axle's line at one point but
    // when straight; the notes say so with the ranks.
    let p = load(file, &linkage(LinkageKind::Parallel)).unwrap();
    let notes = p.report().notes.join(" | ");
    assert!(notes.contains("only straight motion"), "{notes}");
    assert_eq!(p.report().base_mobility, 0, "{notes}");
}

/// The Ackermann follower in the tree's dynamics: `M(q)` of the linked racecar equals
/// `Jᵀ M_free(φ(q)) J` of the racecar without the linkage (`J` the Jacobian of the hand
/// relation `β_r(β_l)` of the test above, by central differences), and `C(q, q̇) q̇ + G` by
/// RNEA (with the follower's `φ'' q̇²` acceleration) equals the Christoffel form of that `M(q)`
/// by AD plus gravity: two independent routes to the same forces.
#[test]
fn an_ackermann_follower_moves_the_dynamics_as_its_relation_says() {
    use nalgebra::{SMatrix, SVector};
    use pfaff_model::{PfaffianSystem, christoffel_coriolis};
    use pfaff_robots::wheeled::LinkageKind;
    let file = RACECAR;
    let linked = load(file, &racecar_linked(LinkageKind::Ackermann)).unwrap();
    let sys = linked.sized::<8, 6, 2>().unwrap();
    let free = load(file, &WheelOptions::default()).unwrap();
    let ftree = free.multibody().with_dof::<9>().unwrap();
    let names = linked.coordinate_names().to_vec();
    let fnames = free.coordinate_names().to_vec();
    let beta_r = |b: f64| f64::atan2(0.325 * b.sin(), 0.325 * b.cos() + 0.2 * b.sin());
    let kl = names
        .iter()
        .position(|c| c == "left_steering_hinge_joint")
        .unwrap();
    let full = |q: &SVector<f64, 8>| {
        SVector::<f64, 9>::from_fn(|i, _| {
            let n = &fnames[i];
            match names.iter().position(|c| c == n) {
                Some(j) => q[j],
                None => beta_r(q[kl]),
            }
        })
    };
    for seed in 0..3 {
        let q = SVector::<f64, 8>::from_fn(|i, _| ((i + 2 * seed) as f64 * 0.9).sin() * 0.6);
        let qd = SVector::<f64, 8>::from_fn(|i, _| ((i + seed) as f64 * 1.7).cos());
        let h = 1e-6;
        let j = SMatrix::<f64, 9, 8>::from_fn(|r, c| {
            let mut e = SVector::<f64, 8>::zeros();
            e[c] = h;
            (full(&(q + e))[r] - full(&(q - e))[r]) / (2.0 * h)
        });
        let m_want = j.transpose() * ftree.mass_matrix(&full(&q)) * j;
        let m = sys.inertia_matrix(&q);
        assert!(
            (m - m_want).amax() < 1e-8 * m_want.amax(),
            "M: {m} vs {m_want}"
        );
        let bias = sys.bias_forces(&q, &qd);
        let want = christoffel_coriolis(|x| sys.inertia_matrix(x), &q, &qd) * qd
            + sys.generalized_forces(&q, &qd);
        assert!(
            (bias - want).amax() < 1e-12 * want.amax().max(1.0),
            "C q' + G: {bias} vs {want}"
        );
    }
}

/// The default actuation rule reads the file's `<transmission>` elements (and `<ros2_control>`
/// command interfaces): where they name some of the wheels, only those are actuated, with a
/// note; a `<ros2_control>` joint with only a state interface is not driven.
#[test]
fn transmissions_name_the_actuated_wheels() {
    let burger = std::fs::read_to_string(repo("data/urdf/turtlebot3_burger.urdf")).unwrap();
    let with = |extra: &str| burger.replacen("</robot>", &format!("{extra}\n</robot>"), 1);
    type Names = Vec<String>;
    let coord = |m: &Names, j: &str| m.iter().position(|c| c == j).unwrap();
    let plain = text(&burger, &WheelOptions::default()).unwrap();
    assert_eq!(plain.actuated().len(), 2);
    let one = text(
        &with(
            r#"<transmission name="t"><type>SimpleTransmission</type>
                 <joint name="wheel_left_joint"><hardwareInterface>E</hardwareInterface></joint>
                 <actuator name="m"/></transmission>"#,
        ),
        &WheelOptions::default(),
    )
    .unwrap();
    let names: Names = one.coordinate_names().to_vec();
    assert_eq!(one.actuated(), [coord(&names, "wheel_left_joint")]);
    assert!(
        one.report()
            .notes
            .iter()
            .any(|n| n.contains("<transmission>")),
        "{:?}",
        one.report().notes
    );
    let state_only = text(
        &with(
            r#"<ros2_control name="c" type="system">
                 <joint name="wheel_left_joint"><command_interface name="effort"/></joint>
                 <joint name="wheel_right_joint"><state_interface name="position"/></joint>
               </ros2_control>"#,
        ),
        &WheelOptions::default(),
    )
    .unwrap();
    let names: Names = state_only.coordinate_names().to_vec();
    assert_eq!(state_only.actuated(), [coord(&names, "wheel_left_joint")]);
    // Named explicitly, the actuated joints are the ones given.
    let given = text(
        &with(r#"<transmission name="t"><joint name="wheel_left_joint"/></transmission>"#),
        &WheelOptions {
            actuated: vec!["wheel_left_joint".into(), "wheel_right_joint".into()],
            ..WheelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(given.actuated().len(), 2);
}
