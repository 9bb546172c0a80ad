//! Rolling in 3D (`pfaff_robots::rolling`) and the Whipple bicycle (`pfaff_robots::bicycle`):
//! tilting-wheel contact points, rows and heights, the benchmark bicycle upright, its URDF
//! file, its mass matrix, and bad input.
//!
//! Reference values are independent of the code under test: the contact point of a tilted disk
//! and the bodies' poses written out by hand from the floating root's convention
//! (`Rz(yaw) Rx(roll) Ry(pitch)`) and the URDF's joints; body-point velocities by central
//! differences of those hand poses; the planar rows from the wheeled module (its own code
//! path); inertias by the parallel-axis theorem from Meijaard et al. (2007)'s Table 1.

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, SVector, Unit, Vector3};
use pfaff_model::num_dual::Dual64;
use pfaff_model::{Holonomic, PfaffianSystem};
use pfaff_robots::bicycle::{BicycleError, WhippleBicycle, WhippleParams, bicycle_urdf};
use pfaff_robots::multibody::{MultibodyError, MultibodyModel, MultibodyOptions, RootJoint};
use pfaff_robots::rolling::{
    RollingDisk, RollingDiskError, RollingDiskParams, RollingError, TiltingWheel,
};
use pfaff_robots::urdf::UrdfDocument;
use pfaff_robots::wheeled::{WheelOptions, WheeledModel};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// A small deterministic generator (splitmix64): uniform numbers in `[lo, hi)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn vector<const N: usize>(&mut self, lo: f64, hi: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| self.next(lo, hi))
    }
}

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation by `angle` about the unit `axis` (right hand).
fn about(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).matrix()
}

/// A rigid pose: `p_world = rot · p_body + pos`.
#[derive(Clone, Copy)]
struct Pose {
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
}

/// The floating root's frame at `q = (x, y, z, yaw, roll, pitch, …)`, by hand.
fn root_pose(q: &[f64]) -> Pose {
    Pose {
        rot: rz(q[3]) * rx(q[4]) * ry(q[5]),
        pos: Vector3::new(q[0], q[1], q[2]),
    }
}

/// The lowest point of a disk of centre `c`, unit axle `a`, radius `r` (and a torus tube `r_t`)
/// on the ground `z = 0`, by hand: the unit vector in the wheel plane closest to the vertical,
/// `u = (ẑ − a_z a)/|ẑ − a_z a|`, and `p = c − r u − r_t ẑ`.
fn lowest_point(c: Vector3<f64>, a: Vector3<f64>, r: f64, r_t: f64) -> Vector3<f64> {
    let up = Vector3::z();
    let u = (up - a * a.z).normalize();
    c - u * r - up * r_t
}

/// The bicycle's coordinates, in the order the module docs give (floating root, then the
/// joints depth-first in file order).
const BIKE_COORDS: [&str; 9] = [
    "root_x",
    "root_y",
    "root_z",
    "root_yaw",
    "root_roll",
    "root_pitch",
    "rear_wheel_joint",
    "steer_joint",
    "front_wheel_joint",
];

/// The rear and front wheels' poses (frames at the wheel centres) of the bicycle of `p` at `q`,
/// by hand from the URDF the module docs describe: the rear frame is the floating root at the
/// rear wheel centre; the rear wheel turns about `−y`; the front frame hangs on the steering
/// axis `(sin λ, 0, −cos λ)` through the ground point `(w + c, 0, −r_R)` of the rear frame;
/// the front wheel's centre is `(−c, 0, r_F)` in the front frame, turning about `−y`.
fn bike_wheel_poses(p: &WhippleParams, q: &[f64]) -> [Pose; 2] {
    let root = root_pose(q);
    let rear = Pose {
        rot: root.rot * about(-Vector3::y(), q[6]),
        pos: root.pos,
    };
    let axis = Vector3::new(p.lambda.sin(), 0.0, -p.lambda.cos());
    let front_frame = Pose {
        rot: root.rot * about(axis, q[7]),
        pos: root.pos + root.rot * Vector3::new(p.w + p.c, 0.0, -p.rR),
    };
    let front = Pose {
        rot: front_frame.rot * about(-Vector3::y(), q[8]),
        pos: front_frame.pos + front_frame.rot * Vector3::new(-p.c, 0.0, p.rF),
    };
    [rear, front]
}

/// The velocity of the material point of a body that coincides with `point` at `q`, for the
/// motion `q + t q̇`, by central differences of the hand poses `pose_at`.
fn body_point_velocity<const N: usize>(
    pose_at: impl Fn(&SVector<f64, N>) -> Pose,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
    point: Vector3<f64>,
) -> Vector3<f64> {
    let here = pose_at(q);
    let in_body = here.rot.transpose() * (point - here.pos);
    let eps = 1e-6;
    let at = |s: f64| {
        let pose = pose_at(&(q + q_dot * s));
        pose.pos + pose.rot * in_body
    };
    (at(eps) - at(-eps)) / (2.0 * eps)
}

/// One link, a uniform disk of radius `r`, mass `m` (axle along the link's `y`), no joints.
fn disk_urdf(r: f64, m: f64) -> String {
    let (a, c) = (m * r * r / 4.0, m * r * r / 2.0);
    format!(
        "<robot name=\"disk\">\n  <link name=\"disk\">\n    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"{m}\"/>\n      <inertia ixx=\"{a}\" ixy=\"0\" ixz=\"0\" iyy=\"{c}\" iyz=\"0\" izz=\"{a}\"/>\n    </inertial>\n  </link>\n</robot>\n"
    )
}

fn floating() -> MultibodyOptions {
    MultibodyOptions {
        root: RootJoint::Floating {
            offset: nalgebra::Isometry3::identity(),
        },
        ..Default::default()
    }
}

fn disk_model(r: f64) -> MultibodyModel {
    MultibodyModel::from_urdf_str(&disk_urdf(r, 1.5), &floating()).unwrap()
}

/// A random configuration of a 6-coordinate floating root: roll within ±0.5, pitch within ±0.3.
fn random_floating_q(rng: &mut Rng) -> SVector<f64, 6> {
    SVector::from([
        rng.next(-2.0, 2.0),
        rng.next(-2.0, 2.0),
        rng.next(0.1, 0.6),
        rng.next(-3.0, 3.0),
        rng.next(-0.5, 0.5),
        rng.next(-0.3, 0.3),
    ])
}

/// A random bicycle configuration: roll within ±0.5, pitch within ±0.3, steer within ±0.8.
fn random_bike_q(rng: &mut Rng) -> SVector<f64, 9> {
    SVector::from([
        rng.next(-2.0, 2.0),
        rng.next(-2.0, 2.0),
        rng.next(0.2, 0.4),
        rng.next(-3.0, 3.0),
        rng.next(-0.5, 0.5),
        rng.next(-0.3, 0.3),
        rng.next(-4.0, 4.0),
        rng.next(-0.8, 0.8),
        rng.next(-4.0, 4.0),
    ])
}

fn row_times<const N: usize>(row: &SVector<f64, N>, v: &SVector<f64, N>) -> f64 {
    row.dot(v)
}

/// An orthonormal basis (columns) of the span of `rows` and its dimension.
fn row_space(rows: &[DVector<f64>]) -> (DMatrix<f64>, usize) {
    let n = rows[0].len();
    let a = DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]);
    let svd = a.svd(false, true);
    let v_t = svd.v_t.unwrap();
    let scale = svd.singular_values.max().max(1.0);
    let rank = svd
        .singular_values
        .iter()
        .filter(|&&s| s > 1e-9 * scale)
        .count();
    let mut basis = DMatrix::zeros(n, rank);
    let mut k = 0;
    for (i, &s) in svd.singular_values.iter().enumerate() {
        if s > 1e-9 * scale {
            basis.set_column(k, &v_t.row(i).transpose());
            k += 1;
        }
    }
    (basis, rank)
}

/// The largest distance of a row of `rows` from the span of `basis`.
fn largest_distance(rows: &[DVector<f64>], basis: &DMatrix<f64>) -> f64 {
    rows.iter()
        .map(|r| (r - basis * (basis.transpose() * r)).amax())
        .fold(0.0, f64::max)
}

#[test]
fn tilting_rows_of_an_upright_wheel_are_the_planar_rows() {
    let path = repo("data/urdf/turtlebot3_burger.urdf");
    let wheeled = WheeledModel::from_document(
        &UrdfDocument::load(&path).unwrap(),
        &WheelOptions::default(),
    )
    .unwrap();
    let system = wheeled.sized::<5, 3, 2>().unwrap();
    // The tree the wheeled module uses: the planar root, the wheels' frames idealised (their
    // axles exactly horizontal), the same MultibodyModel as the system's.
    let model = wheeled.multibody();
    assert!(matches!(model.root(), RootJoint::Planar { .. }));
    assert_eq!(model, system.multibody());
    assert_eq!(model.nv(), 5);
    // Each wheel from the file itself: the joint's axis (in the child link's frame, the URDF
    // convention) and the collision cylinder's centre, read by urdf-rs, not by pfaff.
    let robot = urdf_rs::read_file(&path).unwrap();
    let wheels: Vec<TiltingWheel> = wheeled
        .wheels()
        .iter()
        .map(|w| {
            let joint = robot.joints.iter().find(|j| j.name == w.joint).unwrap();
            let link = robot.links.iter().find(|l| l.name == w.link).unwrap();
            let cylinder = link
                .collision
                .iter()
                .find(|c| matches!(c.geometry, urdf_rs::Geometry::Cylinder { .. }))
                .unwrap();
            TiltingWheel::new(
                model,
                &w.link,
                Vector3::from(cylinder.origin.xyz.0),
                Vector3::from(joint.axis.xyz.0),
                w.radius,
                0.0,
            )
            .unwrap()
        })
        .collect();
    assert_eq!(wheels.len(), 2);
    assert!(wheels.iter().all(|w| (w.radius - 0.033).abs() < 1e-15));
    let mut rng = Rng(11);
    for _ in 0..8 {
        let q: SVector<f64, 5> = rng.vector(-3.0, 3.0);
        let mut tilting = Vec::new();
        for w in &wheels {
            let [x, y, z] = w.rows_at(model, &q);
            assert!(z.amax() < 1e-12, "{}: vertical row {z} at {q}", w.name);
            tilting.push(DVector::from_column_slice(x.as_slice()));
            tilting.push(DVector::from_column_slice(y.as_slice()));
            // Upright: the contact is right under the centre, on the ground.
            let (p, h) = w.contact_at(model, &q);
            assert!(h.abs() < 1e-12, "{}: height {h}", w.name);
            assert!(p.z.abs() < 1e-12);
        }
        let a = system.constraint_matrix(&q);
        let planar: Vec<DVector<f64>> = (0..3)
            .map(|i| DVector::from_iterator(5, a.row(i).iter().copied()))
            .collect();
        let (b_tilt, rank_tilt) = row_space(&tilting);
        let (b_planar, rank_planar) = row_space(&planar);
        assert_eq!((rank_tilt, rank_planar), (3, 3), "at {q}");
        let d1 = largest_distance(&planar, &b_tilt);
        let d2 = largest_distance(&tilting, &b_planar);
        assert!(d1 < 1e-12 && d2 < 1e-12, "at {q}: {d1:e}, {d2:e}");
    }
}

#[test]
fn contact_point_of_a_tilted_disk_by_hand() {
    let r = 0.3;
    let model = disk_model(r);
    assert_eq!(
        model.coordinate_names(),
        [
            "root_x",
            "root_y",
            "root_z",
            "root_yaw",
            "root_roll",
            "root_pitch"
        ]
    );
    let disk = TiltingWheel::new(&model, "disk", Vector3::zeros(), Vector3::y(), r, 0.0).unwrap();
    let r_t = 0.04;
    let torus = TiltingWheel::new(&model, "disk", Vector3::zeros(), Vector3::y(), r, r_t).unwrap();
    let mut rng = Rng(22);
    for i in 0..20 {
        let mut q = random_floating_q(&mut rng);
        if i == 0 {
            q[4] = 0.0;
        }
        let (x, y, z, psi, phi) = (q[0], q[1], q[2], q[3], q[4]);
        // By hand: the axle is Rz(ψ) Rx(φ) Ry(θ) ŷ = Rz(ψ) (0, cos φ, sin φ)
        // = (−sin ψ cos φ, cos ψ cos φ, sin φ) (the pitch θ turns the disk in its own plane).
        // ẑ − a_z a = cos φ (sin ψ sin φ, −cos ψ sin φ, cos φ), of length cos φ, so the unit
        // vector from the contact up to the centre in the wheel's plane is
        // u = (sin ψ sin φ, −cos ψ sin φ, cos φ) and p = c − r u: horizontally r sin φ from
        // the centre's ground projection along (−sin ψ, cos ψ), perpendicular to the heading
        // (cos ψ, sin ψ) (to the left for φ > 0: a positive roll about the heading tips the
        // top to the right), at height z − r cos φ.
        let lateral = Vector3::new(-psi.sin(), psi.cos(), 0.0);
        let want = Vector3::new(x, y, z - r * phi.cos()) + lateral * (r * phi.sin());
        let (p, h) = disk.contact_at(&model, &q);
        assert!((p - want).amax() < 1e-14, "at {q}: {p} vs {want}");
        assert!((h - (z - r * phi.cos())).abs() < 1e-14);
        let heading = Vector3::new(psi.cos(), psi.sin(), 0.0);
        let offset = Vector3::new(p.x - x, p.y - y, 0.0);
        assert!(offset.dot(&heading).abs() < 1e-14);
        assert!((offset.norm() - r * phi.sin().abs()).abs() < 1e-14);
        // A torus: the tube's lowest point, r_t below the disk's rim point.
        let (pt, ht) = torus.contact_at(&model, &q);
        assert!((pt - (want - Vector3::z() * r_t)).amax() < 1e-14);
        assert!((ht - (z - r * phi.cos() - r_t)).abs() < 1e-14);
    }
}

#[test]
fn contact_rows_are_the_contact_point_velocity() {
    let mut rng = Rng(33);
    // The disk (and a torus), on the floating root.
    let r = 0.3;
    let model = disk_model(r);
    for r_t in [0.0, 0.05] {
        let w = TiltingWheel::new(&model, "disk", Vector3::zeros(), Vector3::y(), r, r_t).unwrap();
        for _ in 0..20 {
            let q = random_floating_q(&mut rng);
            let q_dot: SVector<f64, 6> = rng.vector(-2.0, 2.0);
            let pose = root_pose(q.as_slice());
            let p = lowest_point(pose.pos, pose.rot * Vector3::y(), r, r_t);
            assert!((w.contact_at(&model, &q).0 - p).amax() < 1e-14);
            let v = body_point_velocity(|q| root_pose(q.as_slice()), &q, &q_dot, p);
            let rows = w.rows_at(&model, &q);
            for k in 0..3 {
                let got = row_times(&rows[k], &q_dot);
                assert!(
                    (got - v[k]).abs() < 1e-7,
                    "disk r_t = {r_t}, component {k} at {q}: {got} vs {}",
                    v[k]
                );
            }
        }
    }
    // The benchmark bicycle's two wheels.
    let bike = WhippleBicycle::benchmark();
    let p = WhippleParams::BENCHMARK;
    let model = bike.system().multibody();
    assert_eq!(model.coordinate_names(), BIKE_COORDS);
    let radii = [p.rR, p.rF];
    for _ in 0..20 {
        let q = random_bike_q(&mut rng);
        let q_dot: SVector<f64, 9> = rng.vector(-3.0, 3.0);
        let poses = bike_wheel_poses(&p, q.as_slice());
        // The hand poses agree with the tree's wheel links (their origins are the centres).
        let tree = model.with_dof::<9>().unwrap();
        for (i, link) in ["rear_wheel", "front_wheel"].iter().enumerate() {
            let at = tree.link_position(&q, model.link_index(link).unwrap());
            assert!(
                (at - poses[i].pos).amax() < 1e-14,
                "{link}: {at} vs {}",
                poses[i].pos
            );
        }
        for (i, w) in bike.system().wheels().iter().enumerate() {
            let contact = lowest_point(poses[i].pos, poses[i].rot * Vector3::y(), radii[i], 0.0);
            let (c, h) = w.contact_at(model, &q);
            assert!((c - contact).amax() < 1e-14, "{}: {c} vs {contact}", w.name);
            assert_eq!(h, c.z);
            let v = body_point_velocity(
                |q| bike_wheel_poses(&p, q.as_slice())[i],
                &q,
                &q_dot,
                contact,
            );
            let rows = w.rows_at(model, &q);
            for k in 0..3 {
                let got = row_times(&rows[k], &q_dot);
                assert!(
                    (got - v[k]).abs() < 1e-7,
                    "{} component {k} at {q}: {got} vs {}",
                    w.name,
                    v[k]
                );
            }
        }
        // The system's A(q) is the two wheels' rows, rear first.
        let a = bike.system().constraint_matrix(&q);
        for (i, w) in bike.system().wheels().iter().enumerate() {
            let rows = w.rows_at(model, &q);
            for (k, row) in rows.iter().enumerate() {
                assert!((a.row(3 * i + k).transpose() - row).amax() < 1e-15);
            }
        }
    }
}

/// `∂h/∂q` of wheel `w` on `model` at `q` by forward-mode AD of the contact height.
fn height_gradient<const N: usize>(
    w: &TiltingWheel,
    model: &MultibodyModel,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    SVector::from_fn(|k, _| {
        let qk = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], f64::from(i == k)));
        w.contact_at(model, &qk).1.eps
    })
}

/// `∂h/∂q` by central differences (step 1e-6).
fn height_gradient_fd<const N: usize>(
    w: &TiltingWheel,
    model: &MultibodyModel,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    let e = 1e-6;
    SVector::from_fn(|k, _| {
        let mut qp = *q;
        let mut qm = *q;
        qp[k] += e;
        qm[k] -= e;
        (w.contact_at(model, &qp).1 - w.contact_at(model, &qm).1) / (2.0 * e)
    })
}

#[test]
fn contact_height_row_is_the_gradient_of_the_height() {
    let mut rng = Rng(44);
    let r = 0.3;
    let model = disk_model(r);
    for r_t in [0.0, 0.05] {
        let w = TiltingWheel::new(&model, "disk", Vector3::zeros(), Vector3::y(), r, r_t).unwrap();
        for _ in 0..20 {
            let q = random_floating_q(&mut rng);
            let [_, _, z_row] = w.rows_at(&model, &q);
            let g = height_gradient(&w, &model, &q);
            let g_fd = height_gradient_fd(&w, &model, &q);
            assert!((z_row - g).amax() < 1e-12, "disk at {q}: {z_row} vs {g}");
            assert!((g - g_fd).amax() < 1e-8);
            // By hand, h = z − r cos φ − r_t: ∂h/∂z = 1, ∂h/∂φ = r sin φ, nothing else.
            let want = SVector::<f64, 6>::from([0.0, 0.0, 1.0, 0.0, r * q[4].sin(), 0.0]);
            assert!((z_row - want).amax() < 1e-14, "{z_row} vs {want}");
        }
    }
    let bike = WhippleBicycle::benchmark();
    let model = bike.system().multibody();
    for _ in 0..20 {
        let q = random_bike_q(&mut rng);
        for w in bike.system().wheels() {
            let [_, _, z_row] = w.rows_at(model, &q);
            let g = height_gradient(w, model, &q);
            let g_fd = height_gradient_fd(w, model, &q);
            assert!(
                (z_row - g).amax() < 1e-12,
                "{} at {q}: {z_row} vs {g}",
                w.name
            );
            assert!((g - g_fd).amax() < 1e-8, "{}: {g} vs {g_fd}", w.name);
        }
        // The holonomic constraints are the two heights.
        let h = bike.system().holonomic_constraints(&q);
        for (i, w) in bike.system().wheels().iter().enumerate() {
            assert_eq!(h[i], w.contact_at(model, &q).1);
        }
    }
}

#[test]
fn the_benchmark_bicycle_is_upright_on_both_wheels() {
    let bike = WhippleBicycle::benchmark();
    let sys = bike.system();
    let q = bike.upright();
    let names = sys.multibody().coordinate_names();
    assert_eq!(names, BIKE_COORDS);
    let want_q = SVector::<f64, 9>::from([0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(q, want_q);
    let h = sys.holonomic_constraints(&q);
    assert!(h.amax() < 1e-15, "heights {h}");
    let [rear, front] = bike.contact_points(&q);
    assert!(rear.amax() < 1e-14, "rear contact {rear}");
    assert!(
        (front - Vector3::new(1.02, 0.0, 0.0)).amax() < 1e-14,
        "front contact {front}"
    );
    let a = sys.constraint_matrix(&q);
    let s = sys.null_space_basis(&q);
    assert!((a * s).amax() < 1e-13, "A S = {}", a * s);
    let sv = s.svd(false, false).singular_values;
    assert!(sv.min() > 1e-3, "S singular values {sv}");
    // Steady rolling at 5 m/s: v = (φ̇, δ̇, θ̇_R) = (0, 0, −5 / r_R).
    let (q0, v) = bike.steady_motion(5.0);
    assert_eq!(q0, q);
    assert_eq!(v, SVector::<f64, 3>::new(0.0, 0.0, -5.0 / 0.3));
    let q_dot = sys.null_space_basis(&q0) * v;
    // Forward at 5 m/s, both wheels rolling (axles along −y: forward speed is −r θ̇), nothing
    // else moving.
    let mut want = SVector::<f64, 9>::zeros();
    want[0] = 5.0;
    want[6] = -5.0 / 0.3;
    want[8] = -5.0 / 0.35;
    assert!((q_dot - want).amax() < 1e-12, "q̇ = {q_dot} vs {want}");
    assert_eq!(bike.forward_coordinate(), 0);
    assert_eq!(bike.wheel_coordinates(), [6, 8]);
    assert_eq!(bike.dependent(), [2, 5]);
    assert_eq!(bike.lean_and_steer(), [4, 7]);
}

#[test]
fn the_urdf_file_is_the_benchmark() {
    let text = include_str!("../../../../data/urdf/whipple_bicycle.urdf");
    assert_eq!(text, bicycle_urdf(&WhippleParams::BENCHMARK));
    let from_file =
        WhippleBicycle::from_urdf_file(&repo("data/urdf/whipple_bicycle.urdf"), 9.81).unwrap();
    assert!(from_file.params().is_none());
    let bench = WhippleBicycle::benchmark();
    assert_eq!(from_file.gravity(), 9.81);
    let (f, b) = (from_file.system(), bench.system());
    let mut rng = Rng(66);
    for _ in 0..5 {
        let q = random_bike_q(&mut rng);
        let q_dot: SVector<f64, 9> = rng.vector(-2.0, 2.0);
        let d_m = (f.inertia_matrix(&q) - b.inertia_matrix(&q)).amax();
        let d_a = (f.constraint_matrix(&q) - b.constraint_matrix(&q)).amax();
        let d_b = (f.input_matrix(&q) - b.input_matrix(&q)).amax();
        let d_c = (f.bias_forces(&q, &q_dot) - b.bias_forces(&q, &q_dot)).amax();
        let d_h = (f.holonomic_constraints(&q) - b.holonomic_constraints(&q)).amax();
        assert!(
            d_m < 1e-13 && d_a < 1e-13 && d_b < 1e-13 && d_c < 1e-13 && d_h < 1e-13,
            "at {q}: {d_m:e} {d_a:e} {d_b:e} {d_c:e} {d_h:e}"
        );
    }
}

#[test]
fn the_total_mass_and_the_mass_matrix_at_rest_by_hand() {
    let bike = WhippleBicycle::benchmark();
    let m = bike.system().inertia_matrix(&bike.upright());
    let p = WhippleParams::BENCHMARK;
    let total = p.mR + p.mB + p.mH + p.mF;
    assert_eq!(total, 94.0);
    assert!((bike.system().multibody().total_mass() - 94.0).abs() < 1e-12);
    for k in 0..3 {
        assert!(
            (m[(k, k)] - 94.0).abs() < 1e-12,
            "M[{k}][{k}] = {}",
            m[(k, k)]
        );
    }
    // Roll. Meijaard et al. (2007)'s I_Txx, the whole machine's inertia about the ground line
    // (the x axis through the rear contact), with the bodies' centres of mass at
    // heights h_R = r_R, h_B = −z_B, h_H = −z_H, h_F = r_F above the ground and y = 0:
    //
    //   I_Txx = I_Rxx + I_Bxx + I_Hxx + I_Fxx + m_R r_R² + m_B z_B² + m_H z_H² + m_F r_F²
    //         = 0.0603 + 9.2 + 0.05892 + 0.1405 + 2·0.09 + 85·0.81 + 4·0.49 + 3·0.1225
    //         = 9.45972 + 0.18 + 68.85 + 1.96 + 0.3675 = 80.81722 kg m².
    //
    // With every other rate zero, a unit roll rate turns the whole machine rigidly about the
    // root's roll axis, the x axis through the root's origin, the rear wheel centre at height
    // r_R. Each body's parallel-axis term m_i h_i² about the ground becomes m_i (h_i − r_R)²:
    //
    //   M_roll,roll = I_Txx − 2 r_R Σ m_i h_i + r_R² Σ m_i,
    //   Σ m_i h_i = 2·0.3 + 85·0.9 + 4·0.7 + 3·0.35 = 80.95 kg m,
    //   M_roll,roll = 80.81722 − 2·0.3·80.95 + 0.09·94 = 80.81722 − 48.57 + 8.46 = 40.70722,
    //
    // the same as directly, 9.45972 + 2·0² + 85·0.6² + 4·0.4² + 3·0.05² = 40.70722 kg m².
    let it_xx = p.IRxx
        + p.IBxx
        + p.IHxx
        + p.IFxx
        + p.mR * p.rR * p.rR
        + p.mB * p.zB * p.zB
        + p.mH * p.zH * p.zH
        + p.mF * p.rF * p.rF;
    assert!((it_xx - 80.81722).abs() < 1e-12);
    let moment = p.mR * p.rR - p.mB * p.zB - p.mH * p.zH + p.mF * p.rF;
    assert!((moment - 80.95).abs() < 1e-12);
    let roll = it_xx - 2.0 * p.rR * moment + p.rR * p.rR * total;
    assert!((roll - 40.70722).abs() < 1e-12);
    assert!(
        (m[(4, 4)] - 40.70722).abs() < 1e-12,
        "M_roll,roll = {}",
        m[(4, 4)]
    );
    // The couplings of translation and rotation about the rear wheel centre: a unit roll rate
    // (ω = x̂) moves a point at (r_x, 0, r_z) from the centre by x̂ × r = (0, −r_z, 0), a unit
    // pitch rate (ω = ŷ) by ŷ × r = (r_z, 0, −r_x); so M[y][roll] = −Σ m_i r_z,i and
    // M[x][pitch] = Σ m_i r_z,i with Σ m_i r_z,i = Σ m_i h_i − r_R Σ m_i = 80.95 − 28.2 = 52.75.
    assert!(
        (m[(1, 4)] + 52.75).abs() < 1e-12,
        "M[y][roll] = {}",
        m[(1, 4)]
    );
    assert!(
        (m[(0, 5)] - 52.75).abs() < 1e-12,
        "M[x][pitch] = {}",
        m[(0, 5)]
    );
    // Pitch about the y axis through the rear wheel centre: the four I_yy plus m_i (r_x² + r_z²)
    // with (r_x, r_z) = B (0.3, 0.6), H (0.9, 0.4), F (1.02, 0.05), R (0, 0):
    // 0.12 + 11 + 0.06 + 0.28 + 85·0.45 + 4·0.97 + 3·1.0429 = 11.46 + 38.25 + 3.88 + 3.1287
    // = 56.7187 kg m².
    assert!(
        (m[(5, 5)] - 56.7187).abs() < 1e-12,
        "M_pitch,pitch = {}",
        m[(5, 5)]
    );
    // The rear wheel's own entry is its axial inertia.
    assert!((m[(6, 6)] - 0.12).abs() < 1e-12);
}

#[test]
fn bad_input_is_refused_by_name() {
    // Parameters.
    let e = WhippleParams::from_toml_str("wheelbase = 1\n").unwrap_err();
    assert!(
        matches!(&e, BicycleError::Params { reason } if reason.contains("wheelbase")),
        "{e}"
    );
    let e = WhippleParams::from_toml_str("mB = -1\n").unwrap_err();
    assert!(
        matches!(
            e,
            BicycleError::InvalidParameter {
                name: "mB",
                value: -1.0,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("mB"));
    let e = WhippleParams::from_toml_str("zB = 0.5\n").unwrap_err();
    assert!(
        matches!(e, BicycleError::InvalidParameter { name: "zB", .. }),
        "{e}"
    );
    let e = WhippleParams::from_toml_str("w = \"long\"\n").unwrap_err();
    assert!(matches!(e, BicycleError::Params { .. }), "{e}");
    let dir = std::env::temp_dir().join(format!("pfaff-rolling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("w_only.toml");
    std::fs::write(&file, "w = 1.1\n").unwrap();
    let only_w = WhippleParams::from_toml_file(&file).unwrap();
    let mut want = WhippleParams::BENCHMARK.values();
    want[0] = 1.1;
    assert_eq!(only_w.values(), want);
    let e = WhippleParams::from_toml_file(&dir.join("missing.toml")).unwrap_err();
    assert!(
        matches!(&e, BicycleError::Params { reason } if reason.contains("missing.toml")),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let other = WhippleParams::from_toml_file(&repo("crates/robots/tests/data/whipple_other.toml"))
        .unwrap();
    assert_eq!(
        (other.w, other.lambda, other.mB, other.IFyy),
        (1.1, 0.35, 80.0, 0.26)
    );
    assert!(WhippleBicycle::new(&other).is_ok());

    // Tilting wheels.
    let model = disk_model(0.3);
    let bad = [
        ("nope", Vector3::y(), 0.3, 0.0),
        ("disk", Vector3::zeros(), 0.3, 0.0),
        ("disk", Vector3::y(), 0.0, 0.0),
        ("disk", Vector3::y(), f64::NAN, 0.0),
        ("disk", Vector3::y(), 0.3, -0.1),
    ];
    for (link, axle, r, r_t) in bad {
        let e = TiltingWheel::new(&model, link, Vector3::zeros(), axle, r, r_t).unwrap_err();
        assert!(
            matches!(&e, RollingError::Wheel { wheel, .. } if wheel == link),
            "{link} {axle:?} {r} {r_t}: {e}"
        );
        assert!(e.to_string().contains(link), "{e}");
    }

    // The rolling disk.
    let e = RollingDisk::new(&RollingDiskParams {
        radius: -1.0,
        ..Default::default()
    })
    .unwrap_err();
    assert!(
        matches!(e, RollingDiskError::InvalidParameter { name: "radius", .. }),
        "{e}"
    );
    assert!(e.to_string().contains("radius"));

    // A URDF with one wheel only.
    let one_wheel = "<robot name=\"unicycle\">\n  <link name=\"frame\">\n    <inertial><origin xyz=\"0 0 0.5\"/><mass value=\"10\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n  </link>\n  <joint name=\"wheel_joint\" type=\"continuous\">\n    <parent link=\"frame\"/>\n    <child link=\"wheel\"/>\n    <axis xyz=\"0 -1 0\"/>\n  </joint>\n  <link name=\"wheel\">\n    <inertial><mass value=\"2\"/><inertia ixx=\"0.06\" ixy=\"0\" ixz=\"0\" iyy=\"0.12\" iyz=\"0\" izz=\"0.06\"/></inertial>\n    <collision><origin xyz=\"0 0 0\" rpy=\"1.5707963267948966 0 0\"/><geometry><cylinder radius=\"0.3\" length=\"0.02\"/></geometry></collision>\n  </link>\n</robot>\n";
    let e = WhippleBicycle::from_urdf_str(one_wheel, "unicycle", 9.81).unwrap_err();
    assert!(matches!(e, BicycleError::NotABicycle { .. }), "{e}");

    // Gravity.
    let mut model = disk_model(0.3);
    let before = model.clone();
    let e = model.set_gravity(f64::NAN).unwrap_err();
    assert!(matches!(e, MultibodyError::NonFiniteGravity { .. }), "{e}");
    assert_eq!(model, before);
    assert_eq!(model.gravity(), 9.81);
}

#[test]
fn rolling_disk_energy_and_constraints_at_rest() {
    let params = RollingDiskParams::default();
    let (r, m, g) = (params.radius, params.mass, params.g);
    let disk = RollingDisk::new(&params).unwrap();
    let sys = disk.system();
    let (q, v) = disk.steady_motion(1.2);
    assert_eq!(q, SVector::<f64, 6>::from([0.0, 0.0, r, 0.0, 0.0, 0.0]));
    // The root's origin is the disk's centre, and M's entry of a root coordinate is about the
    // root's own axis through that origin: a uniform thin disk has the diametral inertia
    // m r²/4 about x (roll) and z (yaw), the axial m r²/2 about y (pitch); the centre of mass
    // is on every axis, so nothing couples.
    let mm = sys.inertia_matrix(&q);
    let want =
        SVector::<f64, 6>::from([m, m, m, m * r * r / 4.0, m * r * r / 4.0, m * r * r / 2.0]);
    assert!(
        (mm - nalgebra::SMatrix::<f64, 6, 6>::from_diagonal(&want)).amax() < 1e-14,
        "M = {mm}"
    );
    // On the ground, with the contact under the centre.
    assert!(sys.holonomic_constraints(&q).amax() < 1e-15);
    assert!(sys.contact_points(&q)[0].amax() < 1e-15);
    // At rest: only the potential energy m g r.
    let rest = sys.energy(&q, &SVector::zeros());
    assert!((rest - m * g * r).abs() < 1e-13, "{rest}");
    // Rolling straight at speed 1.2: θ̇ = 1.2 / r about +y moves the centre forward at 1.2, so
    // T = ½ m v² + ½ (m r²/2)(v/r)² = ¾ m v².
    let s = sys.null_space_basis(&q);
    assert!((sys.constraint_matrix(&q) * s).amax() < 1e-14);
    let q_dot = s * v;
    let want_q_dot = SVector::<f64, 6>::from([1.2, 0.0, 0.0, 0.0, 0.0, 1.2 / r]);
    assert!((q_dot - want_q_dot).amax() < 1e-13, "{q_dot}");
    let e = sys.energy(&q, &q_dot);
    assert!((e - m * g * r - 0.75 * m * 1.2 * 1.2).abs() < 1e-12, "{e}");
    assert!((disk.critical_speed() - (g * r / 3.0).sqrt()).abs() < 1e-15);
    assert_eq!((disk.roll(), disk.height()), (4, 2));
}

#[test]
fn a_wheel_on_a_model_that_is_not_its_own_gives_nan_not_a_panic() {
    let disk = disk_model(0.3);
    let wheel = TiltingWheel::new(&disk, "disk", Vector3::zeros(), Vector3::y(), 0.3, 0.0).unwrap();
    // The right size: finite.
    let q = SVector::<f64, 6>::from_column_slice(&[0.0, 0.0, 0.3, 0.0, 0.1, 0.0]);
    let (p, h) = wheel.contact_at(&disk, &q);
    assert!(p.iter().all(|x| x.is_finite()) && h.is_finite());
    // A q of another size, or a model with fewer bodies: NaN.
    let q7 = SVector::<f64, 7>::zeros();
    assert!(wheel.contact_at(&disk, &q7).1.is_nan());
    assert!(
        wheel
            .rows_at(&disk, &q7)
            .iter()
            .all(|r| r.iter().all(|x| x.is_nan()))
    );
    let bike = WhippleBicycle::benchmark();
    let front = &bike.system().wheels()[1];
    assert!(front.contact_at(&disk, &q).1.is_nan());
    assert!(
        front
            .rows_at(&disk, &q)
            .iter()
            .all(|r| r.iter().all(|x| x.is_nan()))
    );
}
