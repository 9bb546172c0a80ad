//! The multibody algorithms against Pinocchio 4.1 on the real TurtleBot3 manipulator
//! (`tests/data/pinocchio_turtlebot3_manipulation.json`, written by
//! `bench/peers/pinocchio_dynamics.py`), against hand derivations (two-link pendulum, a box on
//! a planar root), and against physical identities (Ṁ − 2C skew, ½ q̇ᵀMq̇ = T, G = ∂V/∂q,
//! conservation of T + V).

use nalgebra::{SMatrix, SVector, Vector3};
use pfaff_model::christoffel_coriolis;
use pfaff_model::num_dual::{Dual, Dual64, DualStruct};
use pfaff_robots::multibody::{
    FramePlacement, Multibody, MultibodyError, MultibodyModel, MultibodyOptions, RootJoint,
};
use pfaff_robots::urdf::UrdfError;

const MANIPULATOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../data/urdf/turtlebot3_manipulation.urdf"
);
const REFERENCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/pinocchio_turtlebot3_manipulation.json"
);
const NV: usize = 7;

fn manipulator() -> MultibodyModel {
    MultibodyModel::from_urdf_file(MANIPULATOR.as_ref(), &MultibodyOptions::default()).unwrap()
}

fn reference() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(REFERENCE).unwrap()).unwrap()
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap()
}

/// The states of the reference as (q, v) vectors in the model's coordinate order.
fn states(
    model: &MultibodyModel,
    r: &serde_json::Value,
) -> Vec<(SVector<f64, NV>, SVector<f64, NV>)> {
    r["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let vec = |key: &str| {
                SVector::<f64, NV>::from_fn(|i, _| f(&s[key][&model.coordinate_names()[i]]))
            };
            (vec("q"), vec("v"))
        })
        .collect()
}

#[test]
fn coordinates_follow_the_documented_order() {
    let model = manipulator();
    let r = reference();
    let want: Vec<String> = r["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(model.coordinate_names(), want.as_slice());
    assert_eq!(model.nv(), NV);
    assert_eq!(model.link_names().len(), 20);
    assert_eq!(model.coordinate_index("joint2"), Some(3));
    assert_eq!(model.coordinate_index("gripper_right_joint"), None); // mimic follower
}

#[test]
fn matches_pinocchio_at_every_state() {
    let model = manipulator();
    let mb = model.with_dof::<NV>().unwrap();
    let r = reference();
    let mut worst = [0.0f64; 6];
    for ((q, v), s) in states(&model, &r)
        .iter()
        .zip(r["states"].as_array().unwrap())
    {
        let m = mb.mass_matrix(q);
        let g = mb.gravity(q);
        let c = mb.coriolis(q, v);
        for i in 0..NV {
            for j in 0..NV {
                worst[0] = worst[0].max((m[(i, j)] - f(&s["M"][i][j])).abs());
            }
            worst[1] = worst[1].max((g[i] - f(&s["g"][i])).abs());
            worst[2] = worst[2].max((c[i] - f(&s["coriolis"][i])).abs());
        }
        let frames = mb.frame_origins(q);
        assert_eq!(frames.len(), 20);
        for (name, p) in &frames {
            for k in 0..3 {
                worst[3] = worst[3].max((p[k] - f(&s["frames"][name][k])).abs());
            }
        }
        worst[4] = worst[4].max((model.total_mass() - f(&s["total_mass"])).abs());
        let com = mb.center_of_mass(q);
        for k in 0..3 {
            worst[5] = worst[5].max((com[k] - f(&s["com"][k])).abs());
        }
        // Inverse dynamics at a nonzero q̈ is M q̈ + C q̇ + G.
        let a = SVector::<f64, NV>::from_fn(|i, _| 0.3 * i as f64 - 1.0);
        let tau = mb.inverse_dynamics(q, v, &a, true);
        assert!((tau - (m * a + c + g)).abs().max() < 1e-12);
    }
    eprintln!(
        "max |pfaff − pinocchio|: M {:e}, g {:e}, coriolis {:e}, frames {:e}, total_mass {:e}, com {:e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
    for (name, w) in ["M", "g", "coriolis", "frames", "total_mass", "com"]
        .iter()
        .zip(worst)
    {
        assert!(w <= 1e-10, "{name}: {w:e}");
    }
}

/// `Ṁ = Σ_k ∂M/∂q_k q̇_k` by one Dual64 pass along q̇.
fn m_dot(
    mb: &Multibody<'_, NV>,
    q: &SVector<f64, NV>,
    v: &SVector<f64, NV>,
) -> SMatrix<f64, NV, NV> {
    let qd = SVector::<Dual64, NV>::from_fn(|i, _| Dual64::new(q[i], v[i]));
    mb.mass_matrix(&qd).map(|x| x.eps)
}

#[test]
fn physical_identities_on_the_manipulator() {
    let model = manipulator();
    let mb = model.with_dof::<NV>().unwrap();
    let r = reference();
    for (q, v) in states(&model, &r) {
        let m = mb.mass_matrix(&q);
        assert!((m - m.transpose()).abs().max() == 0.0, "M symmetric");
        assert!(m.cholesky().is_some(), "M positive definite");
        let c = christoffel_coriolis(|x| mb.mass_matrix(x), &q, &v);
        let skew = m_dot(&mb, &q, &v) - c * 2.0;
        assert!((skew + skew.transpose()).abs().max() < 1e-12, "Ṁ − 2C skew");
        assert!(
            (c * v - mb.coriolis(&q, &v)).abs().max() < 1e-12,
            "C q̇ = Christoffel C q̇"
        );
        let t = mb.kinetic_energy(&q, &v);
        assert!((t - 0.5 * v.dot(&(m * v))).abs() < 1e-13, "T = ½ q̇ᵀ M q̇");
        let g = mb.gravity(&q);
        for k in 0..NV {
            let qk = SVector::<Dual64, NV>::from_fn(|i, _| {
                Dual64::new(q[i], if i == k { 1.0 } else { 0.0 })
            });
            let dv = mb.potential_energy(&qk).eps;
            assert!(
                (g[k] - dv).abs() < 1e-12,
                "G_{k} = ∂V/∂q_{k}: {} vs {dv}",
                g[k]
            );
        }
    }
}

#[test]
fn nested_duals_give_second_derivatives() {
    let model = manipulator();
    let mb = model.with_dof::<NV>().unwrap();
    let (q, _) = states(&model, &reference())[2];
    // ∂²V/∂q_3² two ways: nested duals on V, and one dual on G = ∂V/∂q.
    let k = 3;
    let qq = SVector::<Dual<Dual64>, NV>::from_fn(|i, _| {
        let s = if i == k { 1.0 } else { 0.0 };
        Dual::new(Dual64::new(q[i], s), Dual64::new(s, 0.0))
    });
    let v2 = mb.potential_energy(&qq).eps.eps;
    let q1 =
        SVector::<Dual64, NV>::from_fn(|i, _| Dual64::new(q[i], if i == k { 1.0 } else { 0.0 }));
    let dg = mb.gravity(&q1)[k].eps;
    assert!((v2 - dg).abs() < 1e-12, "{v2} vs {dg}");
    let m2 = mb.mass_matrix(&qq).map(|x| x.re.re);
    assert!((m2 - mb.mass_matrix(&q)).abs().max() < 1e-15);
    let p = mb.link_position(&qq, model.link_index("end_effector_link").unwrap());
    assert!(p.map(|x| x.re()).iter().all(|x| x.is_finite()));
    let _ = mb.inverse_dynamics(&qq, &qq, &qq, true);
    let _ = mb.center_of_mass(&qq);
    let _ = mb.kinetic_energy(&qq, &qq);
}

/// `q̈ = M⁻¹ (τ − C q̇ − G)` with `τ = 0`.
fn accel(mb: &Multibody<'_, NV>, q: &SVector<f64, NV>, v: &SVector<f64, NV>) -> SVector<f64, NV> {
    let rhs = -(mb.coriolis(q, v) + mb.gravity(q));
    mb.mass_matrix(q).cholesky().unwrap().solve(&rhs)
}

#[test]
fn unforced_tree_conserves_energy_along_rk4() {
    let model = manipulator();
    let mb = model.with_dof::<NV>().unwrap();
    let (mut q, mut v) = states(&model, &reference())[1];
    let energy = |q: &SVector<f64, NV>, v: &SVector<f64, NV>| {
        mb.kinetic_energy(q, v) + mb.potential_energy(q)
    };
    let e0 = energy(&q, &v);
    let dt = 2e-4;
    for _ in 0..500 {
        let (k1q, k1v) = (v, accel(&mb, &q, &v));
        let (q2, v2) = (q + k1q * (dt / 2.0), v + k1v * (dt / 2.0));
        let (k2q, k2v) = (v2, accel(&mb, &q2, &v2));
        let (q3, v3) = (q + k2q * (dt / 2.0), v + k2v * (dt / 2.0));
        let (k3q, k3v) = (v3, accel(&mb, &q3, &v3));
        let (q4, v4) = (q + k3q * dt, v + k3v * dt);
        let (k4q, k4v) = (v4, accel(&mb, &q4, &v4));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
    }
    let drift = (energy(&q, &v) - e0).abs();
    assert!(drift < 1e-8, "T + V drifted by {drift:e} over 0.1 s");
    // ... while the state did move: d/dt(T + V) = q̇ᵀτ = 0 is not trivially met.
    assert!(v.norm() > 0.1);
}

/// Two links on revolute joints about y, moving in the x–z plane, links along x.
fn pendulum_urdf(extra: &str) -> String {
    format!(
        r#"<robot name="pendulum">
  <link name="world"/>
  <joint name="j1" type="revolute"><parent link="world"/><child link="l1"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint>
  <link name="l1"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.7 0 0"/><axis xyz="0 1 0"/>{extra}</joint>
  <link name="l2"><inertial><origin xyz="0.4 0 0"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
</robot>"#
    )
}

#[test]
fn two_link_pendulum_matches_the_closed_form() {
    let model =
        MultibodyModel::from_urdf_str(&pendulum_urdf(""), &MultibodyOptions::default()).unwrap();
    let mb = model.with_dof::<2>().unwrap();
    let (m1, c1, i1, l1, m2, c2, i2, g) = (2.0, 0.3, 0.05, 0.7, 1.5, 0.4, 0.03, 9.81);
    for (q1, q2, v1, v2) in [
        (0.0, 0.0, 0.0, 0.0),
        (0.4, -1.1, 0.7, -2.0),
        (-2.0, 2.5, 1.3, 0.4),
    ] {
        let q = SVector::<f64, 2>::new(q1, q2);
        let v = SVector::<f64, 2>::new(v1, v2);
        let cos2: f64 = q2.cos();
        // Hand derivation: x̂ rotated about +y by θ is (cos θ, 0, −sin θ).
        let m11 = m1 * c1 * c1 + i1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * cos2) + i2;
        let m12 = m2 * (c2 * c2 + l1 * c2 * cos2) + i2;
        let m22 = m2 * c2 * c2 + i2;
        let want_m = SMatrix::<f64, 2, 2>::new(m11, m12, m12, m22);
        // V = −g [m1 c1 sin q1 + m2 (l1 sin q1 + c2 sin(q1 + q2))] + const.
        let g1 = -g * ((m1 * c1 + m2 * l1) * q1.cos() + m2 * c2 * (q1 + q2).cos());
        let g2 = -g * m2 * c2 * (q1 + q2).cos();
        let h = m2 * l1 * c2 * q2.sin();
        let want_c = SVector::<f64, 2>::new(-h * (2.0 * v1 * v2 + v2 * v2), h * v1 * v1);
        assert!((mb.mass_matrix(&q) - want_m).abs().max() < 1e-14);
        assert!(
            (mb.gravity(&q) - SVector::<f64, 2>::new(g1, g2))
                .abs()
                .max()
                < 1e-13
        );
        assert!((mb.coriolis(&q, &v) - want_c).abs().max() < 1e-13);
        let tip = mb.link_position(&q, model.link_index("l2").unwrap());
        let want_tip = Vector3::new(l1 * q1.cos(), 0.0, 1.0 - l1 * q1.sin());
        assert!((tip - want_tip).norm() < 1e-15);
    }
}

#[test]
fn locked_joint_is_the_slice_of_the_full_model() {
    let full =
        MultibodyModel::from_urdf_str(&pendulum_urdf(""), &MultibodyOptions::default()).unwrap();
    let opts = MultibodyOptions {
        locked_joints: vec![("j2".into(), 0.3)],
        ..MultibodyOptions::default()
    };
    let locked = MultibodyModel::from_urdf_str(&pendulum_urdf(""), &opts).unwrap();
    assert_eq!(locked.coordinate_names(), ["j1"]);
    let (fm, lm) = (
        full.with_dof::<2>().unwrap(),
        locked.with_dof::<1>().unwrap(),
    );
    let q = SVector::<f64, 2>::new(0.8, 0.3);
    let ql = SVector::<f64, 1>::new(0.8);
    assert!((lm.mass_matrix(&ql)[(0, 0)] - fm.mass_matrix(&q)[(0, 0)]).abs() < 1e-14);
    assert!((lm.gravity(&ql)[0] - fm.gravity(&q)[0]).abs() < 1e-13);
    let v = SVector::<f64, 2>::new(1.1, 0.0);
    let vl = SVector::<f64, 1>::new(1.1);
    assert!((lm.coriolis(&ql, &vl)[0] - fm.coriolis(&q, &v)[0]).abs() < 1e-13);
    assert!((lm.center_of_mass(&ql) - fm.center_of_mass(&q)).norm() < 1e-15);
}

/// A tree with a locked prismatic joint on a tilted axis and a follower of it (a revolute mimic
/// with offset): both merge into their parent's body at their values, so the model equals the
/// free tree evaluated there — the free coordinate's row of `M`, gravity and Coriolis, and every
/// link frame.
#[test]
fn locked_prismatic_and_its_follower_merge_at_their_values() {
    let urdf = |mimic: &str| {
        format!(
            r#"<robot name="slider">
  <link name="world"/>
  <joint name="j1" type="revolute"><parent link="world"/><child link="l1"/>
    <origin xyz="0 0 1" rpy="0.1 0 0"/><axis xyz="0 1 0"/></joint>
  <link name="l1"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.7 0 0" rpy="0 0.2 0.3"/><axis xyz="1 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="l2"><inertial><origin xyz="0.1 0.05 0"/><mass value="1.5"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0.1"/><axis xyz="0 0 1"/>{mimic}
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l3"><inertial><origin xyz="0.25 0 0"/><mass value="0.8"/>
    <inertia ixx="0.01" ixy="0" ixz="0.002" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
</robot>"#
        )
    };
    let (v2, mult, off) = (0.25, -2.0, 0.1);
    let follower = format!(r#"<mimic joint="j2" multiplier="{mult}" offset="{off}"/>"#);
    let opts = MultibodyOptions {
        locked_joints: vec![("j2".into(), v2)],
        ..MultibodyOptions::default()
    };
    let locked = MultibodyModel::from_urdf_str(&urdf(&follower), &opts).unwrap();
    let full = MultibodyModel::from_urdf_str(&urdf(""), &MultibodyOptions::default()).unwrap();
    assert_eq!(locked.coordinate_names(), ["j1"]);
    assert_eq!(full.coordinate_names(), ["j1", "j2", "j3"]);
    assert_eq!(locked.body_count() + 2, full.body_count());
    assert!((locked.total_mass() - full.total_mass()).abs() < 1e-15);
    let (lm, fm) = (
        locked.with_dof::<1>().unwrap(),
        full.with_dof::<3>().unwrap(),
    );
    for (q1, w1) in [(0.0, 0.0), (0.8, 1.1), (-1.3, -0.6)] {
        let ql = SVector::<f64, 1>::new(q1);
        let vl = SVector::<f64, 1>::new(w1);
        let q = SVector::<f64, 3>::new(q1, v2, mult * v2 + off);
        let v = SVector::<f64, 3>::new(w1, 0.0, 0.0);
        assert!((lm.mass_matrix(&ql)[(0, 0)] - fm.mass_matrix(&q)[(0, 0)]).abs() < 1e-14);
        assert!((lm.gravity(&ql)[0] - fm.gravity(&q)[0]).abs() < 1e-13);
        assert!((lm.coriolis(&ql, &vl)[0] - fm.coriolis(&q, &v)[0]).abs() < 1e-13);
        let mut a = vec![FramePlacement::identity(); locked.link_names().len()];
        let mut b = vec![FramePlacement::identity(); full.link_names().len()];
        lm.frame_placements(&ql, &mut a).unwrap();
        fm.frame_placements(&q, &mut b).unwrap();
        assert_eq!(locked.link_names(), full.link_names());
        for (x, y) in a.iter().zip(&b) {
            assert!((x.rotation - y.rotation).abs().max() < 1e-15);
            assert!((x.translation - y.translation).abs().max() < 1e-15);
        }
    }
}

#[test]
fn mimic_follower_is_the_projection_of_the_independent_model() {
    let (mult, off) = (-2.0, 0.1);
    let extra = format!(r#"<mimic joint="j1" multiplier="{mult}" offset="{off}"/>"#);
    let mimic = MultibodyModel::from_urdf_str(&pendulum_urdf(&extra), &MultibodyOptions::default())
        .unwrap();
    let free =
        MultibodyModel::from_urdf_str(&pendulum_urdf(""), &MultibodyOptions::default()).unwrap();
    assert_eq!(mimic.coordinate_names(), ["j1"]);
    let (mm, fm) = (
        mimic.with_dof::<1>().unwrap(),
        free.with_dof::<2>().unwrap(),
    );
    let j = SMatrix::<f64, 2, 1>::new(1.0, mult);
    for (q1, v1) in [(0.0, 0.0), (0.5, 1.5), (-1.2, -0.7)] {
        let q = SVector::<f64, 1>::new(q1);
        let v = SVector::<f64, 1>::new(v1);
        let qf = SVector::<f64, 2>::new(q1, mult * q1 + off);
        let vf = j * v;
        let want_m = j.transpose() * fm.mass_matrix(&qf) * j;
        assert!((mm.mass_matrix(&q) - want_m).abs().max() < 1e-14);
        let want_g = j.transpose() * fm.gravity(&qf);
        assert!((mm.gravity(&q) - want_g).abs().max() < 1e-13);
        let want_c = j.transpose() * fm.coriolis(&qf, &vf);
        assert!((mm.coriolis(&q, &v) - want_c).abs().max() < 1e-13);
        assert!((mm.kinetic_energy(&q, &v) - fm.kinetic_energy(&qf, &vf)).abs() < 1e-14);
    }
}

#[test]
fn box_on_a_planar_root_by_hand() {
    let (m, ixx, iyy, izz) = (3.0, 0.2, 0.3, 0.4);
    let xml = format!(
        r#"<robot name="box"><link name="box"><inertial><mass value="{m}"/>
        <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link></robot>"#
    );
    let (a, b, h) = (0.5, -0.2, 0.3);
    let opts = MultibodyOptions {
        root: RootJoint::Planar {
            offset: nalgebra::Isometry3::translation(a, b, h),
        },
        ..MultibodyOptions::default()
    };
    let model = MultibodyModel::from_urdf_str(&xml, &opts).unwrap();
    assert_eq!(model.coordinate_names(), ["root_x", "root_y", "root_yaw"]);
    let mb = model.with_dof::<3>().unwrap();
    for psi in [0.0f64, 0.7, -2.4] {
        let q = SVector::<f64, 3>::new(1.0, -2.0, psi);
        let (s, c) = psi.sin_cos();
        // Box centre (x, y, 0) + Rz(ψ)(a, b, h): its velocity is
        // (ẋ − ψ̇ (a s + b c), ẏ + ψ̇ (a c − b s), 0), spin ψ̇ about z.
        let (k1, k2) = (-(a * s + b * c), a * c - b * s);
        let want = SMatrix::<f64, 3, 3>::new(
            m,
            0.0,
            m * k1, //
            0.0,
            m,
            m * k2, //
            m * k1,
            m * k2,
            izz + m * (a * a + b * b),
        );
        assert!((mb.mass_matrix(&q) - want).abs().max() < 1e-14, "ψ = {psi}");
        assert!(mb.gravity(&q).abs().max() < 1e-14);
        let v = SVector::<f64, 3>::new(0.3, -0.1, 1.7);
        // C q̇ = d/dt(M) q̇ part: the centripetal force −m ψ̇² (a c − b s, a s + b c) on x, y.
        let want_c = SVector::<f64, 3>::new(-m * 1.7 * 1.7 * k2, m * 1.7 * 1.7 * k1, 0.0);
        assert!((mb.coriolis(&q, &v) - want_c).abs().max() < 1e-13);
        let com = mb.center_of_mass(&q);
        assert!((com - Vector3::new(1.0 + a * c - b * s, -2.0 + a * s + b * c, h)).norm() < 1e-15);
        assert!((mb.potential_energy(&q) - m * 9.81 * h).abs() < 1e-13);
    }
}

fn err(xml: &str, opts: &MultibodyOptions) -> MultibodyError {
    MultibodyModel::from_urdf_str(xml, opts).unwrap_err()
}

#[test]
fn bad_files_are_typed_errors_naming_the_element() {
    let d = MultibodyOptions::default();
    let two = |kind: &str, extra: &str| {
        format!(
            r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="{kind}"><parent link="a"/><child link="b"/>{extra}</joint></robot>"#
        )
    };
    for kind in ["floating", "planar", "spherical"] {
        let e = err(&two(kind, ""), &d);
        assert!(
            matches!(&e, MultibodyError::UnsupportedJoint { joint, kind: k } if joint == "j" && *k == kind),
            "{e:?}"
        );
    }
    // A movable joint without <axis>: the URDF default 1 0 0, as urdfdom reads it, warned.
    let no_axis = MultibodyModel::from_urdf_str(&two("revolute", ""), &d).unwrap();
    assert_eq!(
        no_axis.warnings(),
        [
            "URDF text:2: joint 'j' is revolute without <limit> (URDF requires one; pfaff does \
             not use limits)",
            "URDF text:2: joint 'j' has no <axis>; the URDF default 1 0 0 is used"
        ]
    );
    let lp = r#"<robot name="r"><link name="r0"/><link name="a"/><link name="b"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    assert!(
        matches!(err(lp, &d), MultibodyError::Urdf(UrdfError::KinematicLoop { links }) if links.contains(&"a".to_owned()))
    );
    let tp = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
        <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    assert!(
        matches!(err(tp, &d), MultibodyError::Urdf(UrdfError::MultipleParents { link, .. }) if link == "c")
    );
    let ml = r#"<robot name="r"><link name="a"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>"#;
    assert!(
        matches!(err(ml, &d), MultibodyError::Urdf(UrdfError::MissingLink { link, .. }) if link == "ghost")
    );
    let neg = pendulum_urdf("").replace(r#"<mass value="1.5"/>"#, r#"<mass value="-1.5"/>"#);
    assert!(
        matches!(err(&neg, &d), MultibodyError::Urdf(UrdfError::NonPositiveMass { link, .. }) if link == "l2")
    );
    // A tensor that is not positive definite is used as given, with one warning naming it.
    let npd = pendulum_urdf("").replace(r#"iyy="0.03""#, r#"iyy="-0.03""#);
    let model = MultibodyModel::from_urdf_str(&npd, &d).unwrap();
    let about_l2: Vec<&String> = model
        .warnings()
        .iter()
        .filter(|w| w.contains("link 'l2'"))
        .collect();
    assert_eq!(about_l2.len(), 1, "{:?}", model.warnings());
    assert!(
        about_l2[0].contains("link 'l2': inertia tensor is not positive definite"),
        "{about_l2:?}"
    );
    let lock = MultibodyOptions {
        locked_joints: vec![("nope".into(), 0.0)],
        ..MultibodyOptions::default()
    };
    assert!(
        matches!(err(&pendulum_urdf(""), &lock), MultibodyError::UnknownLockedJoint { joint } if joint == "nope")
    );
    let ghost = pendulum_urdf(r#"<mimic joint="jx"/>"#);
    assert!(
        matches!(err(&ghost, &d), MultibodyError::MimicLeaderNotFound { joint, leader } if joint == "j2" && leader == "jx")
    );
    let self_mimic = pendulum_urdf(r#"<mimic joint="j2"/>"#);
    assert!(
        matches!(err(&self_mimic, &d), MultibodyError::InvalidMimicLeader { joint, .. } if joint == "j2")
    );
    assert!(matches!(
        err("<robot name='r'><link", &d),
        MultibodyError::Urdf(UrdfError::Xml { line: 1, .. })
    ));
}

#[test]
fn with_dof_checks_the_number_of_coordinates() {
    let model = manipulator();
    assert!(matches!(
        model.with_dof::<6>(),
        Err(MultibodyError::DofMismatch {
            nv: 7,
            requested: 6
        })
    ));
    assert!(model.with_dof::<7>().is_ok());
}

#[test]
fn too_many_bodies_is_an_error() {
    let mut xml = String::from(r#"<robot name="chain"><link name="l0"/>"#);
    for i in 1..=70 {
        xml.push_str(&format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/><axis xyz="0 0 1"/></joint>"#,
            i - 1
        ));
    }
    xml.push_str("</robot>");
    assert!(matches!(
        err(&xml, &MultibodyOptions::default()),
        MultibodyError::TooManyBodies { count: 71, max: 64 }
    ));
}

/// `frame_placements` (allocation-free forward kinematics of every link frame) gives the
/// translations of `link_position` and `frame_origins`, orthonormal rotations that compose
/// (a child link's frame = its parent's placement times the joint motion: checked on the
/// rigid `base_link` → `link1` pair through `link_position` of a point off the origin), and
/// refuses a buffer of the wrong length without touching it; also on a planar root and for
/// dual numbers.
#[test]
fn frame_placements_agree_with_link_position_and_frame_origins() {
    use pfaff_robots::multibody::FramePlacement;
    let fixed = manipulator();
    let planar = MultibodyModel::from_urdf_file(
        MANIPULATOR.as_ref(),
        &MultibodyOptions {
            root: RootJoint::Planar {
                offset: nalgebra::Isometry3::translation(0.1, -0.2, 0.03),
            },
            ..MultibodyOptions::default()
        },
    )
    .unwrap();
    let n_links = fixed.link_names().len();
    let fixed_mb = fixed.with_dof::<NV>().unwrap();
    let planar_mb = planar.with_dof::<{ NV + 3 }>().unwrap();
    let mut buf = vec![FramePlacement::<f64>::identity(); n_links];
    for s in 0..4 {
        let q = SVector::<f64, NV>::from_fn(|i, _| (0.37 * (i + 3 * s) as f64).sin() * 1.4);
        fixed_mb.frame_placements(&q, &mut buf).unwrap();
        let origins = fixed_mb.frame_origins(&q);
        for (l, p) in buf.iter().enumerate() {
            let by_link = fixed_mb.link_position(&q, l);
            assert!((p.translation - by_link).abs().max() < 1e-15, "link {l}");
            let o = &origins[l].1;
            assert!((p.translation - Vector3::new(o[0], o[1], o[2])).abs().max() < 1e-15);
            let r = p.rotation;
            assert!(
                (r.transpose() * r - nalgebra::Matrix3::identity())
                    .abs()
                    .max()
                    < 1e-14
            );
            assert!((r.determinant() - 1.0).abs() < 1e-14);
        }
        let qp = SVector::<f64, { NV + 3 }>::from_fn(|i, _| (0.29 * (i + s) as f64).cos());
        let mut buf_p = vec![FramePlacement::<f64>::identity(); n_links];
        planar_mb.frame_placements(&qp, &mut buf_p).unwrap();
        for (l, p) in buf_p.iter().enumerate() {
            assert!(
                (p.translation - planar_mb.link_position(&qp, l))
                    .abs()
                    .max()
                    < 1e-15
            );
        }
        // The base link's frame turns with the planar root's yaw, offset included.
        let base = planar.link_index("base_footprint").unwrap();
        let yaw = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), qp[2]);
        assert!((buf_p[base].rotation - yaw.matrix()).abs().max() < 1e-15);
        let want = Vector3::new(qp[0], qp[1], 0.0) + yaw * Vector3::new(0.1, -0.2, 0.03);
        assert!((buf_p[base].translation - want).abs().max() < 1e-15);
    }
    // A point fixed in link5 at (0.1, 0, 0) moves with link5's rotation: the end effector
    // (fixed to link5) is that point's placement composed with its own offset.
    let q = SVector::<f64, NV>::from_fn(|i, _| 0.2 * i as f64 - 0.5);
    fixed_mb.frame_placements(&q, &mut buf).unwrap();
    let l5 = fixed.link_index("link5").unwrap();
    let ee = fixed.link_index("end_effector_link").unwrap();
    let rel = buf[l5].rotation.transpose() * (buf[ee].translation - buf[l5].translation);
    let q2 = SVector::<f64, NV>::from_fn(|i, _| 0.5 - 0.3 * i as f64);
    fixed_mb.frame_placements(&q2, &mut buf).unwrap();
    let rel2 = buf[l5].rotation.transpose() * (buf[ee].translation - buf[l5].translation);
    assert!(
        (rel - rel2).abs().max() < 1e-15,
        "a fixed offset in link5's frame"
    );
    // Wrong buffer length: an error, the buffer untouched.
    let mut short = vec![FramePlacement::<f64>::identity(); n_links - 1];
    assert_eq!(
        fixed_mb.frame_placements(&q, &mut short),
        Err(MultibodyError::FrameBufferSize {
            links: n_links,
            given: n_links - 1
        })
    );
    assert!(short.iter().all(|p| *p == FramePlacement::identity()));
    // Dual numbers: the translation's derivative is the link origin's velocity.
    let qd =
        SVector::<Dual64, NV>::from_fn(|i, _| Dual64::new(q[i], if i == 2 { 1.0 } else { 0.0 }));
    let mut dbuf = vec![FramePlacement::<Dual64>::identity(); n_links];
    fixed_mb.frame_placements(&qd, &mut dbuf).unwrap();
    let h = 1e-6;
    let mut qh = q;
    qh[2] += h;
    let ph = fixed_mb.link_position(&qh, ee);
    let mut qm = q;
    qm[2] -= h;
    let pm = fixed_mb.link_position(&qm, ee);
    for k in 0..3 {
        let fd = (ph[k] - pm[k]) / (2.0 * h);
        assert!((dbuf[ee].translation[k].eps - fd).abs() < 1e-8);
    }
}
