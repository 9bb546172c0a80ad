//! The growth section of the benchmark report (issue 22, item 3): the cost of `L_f h, L_f²h, D`
//! (eqs. 11–12) against the robot's size for three families, and the exponent `p` of the
//! least-squares fit `cost ≈ c · nᵖ` on log–log axes.
//!
//! * **N-trailer chain**: the tractor with `NT = 1 … 30` on-axle trailers, `n = NT + 3`
//!   coordinates, through the generic route (`Reduced` + `lie_derivatives_generic`, `Ṡ` and
//!   `Sᵀ C q̇` by AD: the trailers' `C` is the Christoffel matrix of `M`, so the reduction takes
//!   `K + 1` directional derivatives of `M`).
//! * **Arm chain on a mobile base**: the TurtleBot3 Waffle Pi with a serial arm of
//!   `k = 1 … 24` revolute joints appended to `base_link` (generated URDF), `n = k + 3`
//!   coordinates (`x, y, θ`, the arm), through the mechanical engine
//!   (`lie_derivatives_mechanical`, the mobile manipulator's route).
//! * **Differential drive with `k` castors**: the robot of `tests/data/castor_diff_drive.urdf`
//!   with `k = 1 … 8` passive castors (generated URDF: two driven wheels named by
//!   `<transmission>`, each castor a `continuous` vertical swivel with a 0.03 m trail carrying a
//!   `continuous` wheel), read by `WheeledModel` at its exact sizes `N = 2k + 5`,
//!   `M = N − 2`, `K = 2`; `n = N` coordinates (`x, y, θ`, the two wheels, a swivel and a wheel
//!   per castor), through the mechanical engine with `UnknownInputGains` and the default output
//!   (the point 0.1 m ahead of the axle). The generated `k = 2` robot must give the file's
//!   `h, L_f h, L_f²h, D`, and every size finite values and a non-singular `D`, or the report
//!   fails.
//!
//! The sizes are sampled across each range (every size is a separate monomorphization, and
//! each costs release build time).

use std::hint::black_box;

use nalgebra::{SVector, Vector2};
use pfaff::bench::ns_per_call;
use pfaff::control::{
    MechanicalLie, Reduced, UnknownInputGains, lie_derivatives_generic, lie_derivatives_mechanical,
};
use pfaff::model::{DirectTorque, OnConfiguration, join_state};
use pfaff::robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator, MobileManipulatorOptions,
};
use pfaff::robots::trailers::{NTrailer, NTrailerParams};
use pfaff::robots::urdf::UrdfDocument;
use pfaff::robots::wheeled::{WheelOptions, WheeledModel, WheeledOutput};

/// One family's measured points `(n, ns)` and its fit.
pub(crate) struct Family {
    /// The name in `growth_exponent_<name>=`.
    pub(crate) name: &'static str,
    /// A caption for the table and the plot.
    pub(crate) caption: &'static str,
    /// `(size n, ns per evaluation)`.
    pub(crate) points: Vec<(usize, f64)>,
}

impl Family {
    /// The least-squares slope and intercept of `ln ns` against `ln n` over `points`.
    pub(crate) fn fit(points: &[(usize, f64)]) -> (f64, f64) {
        let m = points.len() as f64;
        let (sx, sy) = points.iter().fold((0.0, 0.0), |(a, b), &(n, t)| {
            (a + (n as f64).ln(), b + t.ln())
        });
        let (mx, my) = (sx / m, sy / m);
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for &(n, t) in points {
            let dx = (n as f64).ln() - mx;
            sxy += dx * (t.ln() - my);
            sxx += dx * dx;
        }
        let slope = sxy / sxx;
        (slope, my - slope * mx)
    }

    /// The exponent fitted over every point.
    pub(crate) fn exponent(&self) -> f64 {
        Self::fit(&self.points).0
    }

    /// The exponent fitted over the upper half of the sizes (the local slope at the large
    /// end, where fixed per-call costs weigh least).
    pub(crate) fn tail_exponent(&self) -> f64 {
        let half = self.points.len() / 2;
        Self::fit(&self.points[half..]).0
    }

    /// The cost at size `n`, if measured.
    pub(crate) fn at(&self, n: usize) -> Option<f64> {
        self.points.iter().find(|p| p.0 == n).map(|p| p.1)
    }
}

macro_rules! trailer_point {
    ($pts:ident, $nt:literal, $nq:literal, $m:literal, $nx:literal, $batches:expr, $ms:expr) => {{
        let robot =
            NTrailer::<$nt, $nq, $m>::new(NTrailerParams::TYPICAL).expect("typical trailer");
        let out = robot.look_ahead(0.3);
        let o = OnConfiguration(&out);
        let red = Reduced::new(&robot, &DirectTorque);
        let q = SVector::<f64, $nq>::from_fn(|i, _| {
            if i < 2 {
                i as f64
            } else {
                0.1 * (i as f64 - 2.0)
            }
        });
        let x: SVector<f64, $nx> = join_state(&q, &Vector2::new(1.0, 0.2));
        let ns = ns_per_call(
            || {
                black_box(lie_derivatives_generic(&red, &o, black_box(&x)));
            },
            $batches,
            $ms,
        );
        $pts.push(($nq, ns));
    }};
}

/// The N-trailer family, `NT` ∈ {1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 15, 20, 25, 30}.
pub(crate) fn trailers(batches: usize, ms: f64) -> Family {
    let mut p = Vec::new();
    trailer_point!(p, 1, 4, 2, 6, batches, ms);
    trailer_point!(p, 2, 5, 3, 7, batches, ms);
    trailer_point!(p, 3, 6, 4, 8, batches, ms);
    trailer_point!(p, 4, 7, 5, 9, batches, ms);
    trailer_point!(p, 5, 8, 6, 10, batches, ms);
    trailer_point!(p, 6, 9, 7, 11, batches, ms);
    trailer_point!(p, 7, 10, 8, 12, batches, ms);
    trailer_point!(p, 8, 11, 9, 13, batches, ms);
    trailer_point!(p, 10, 13, 11, 15, batches, ms);
    trailer_point!(p, 12, 15, 13, 17, batches, ms);
    trailer_point!(p, 15, 18, 16, 20, batches, ms);
    trailer_point!(p, 20, 23, 21, 25, batches, ms);
    trailer_point!(p, 25, 28, 26, 30, batches, ms);
    trailer_point!(p, 30, 33, 31, 35, batches, ms);
    Family {
        name: "trailers",
        caption: "N-trailer chain, generic reduction + L_f h, L_f^2 h, D (n = N + 3)",
        points: p,
    }
}

/// The TurtleBot3 Waffle Pi with a serial arm of `k` revolute joints on `base_link`: link `i`
/// is a 6 cm rod (0.2 kg, a full inertia tensor about its centre), joint axes alternating
/// `z`, `y`, `x` with a small skew so that no two are parallel by accident.
pub(crate) fn chain_on_base_urdf(k: usize) -> String {
    let base = include_str!("../../data/urdf/turtlebot3_waffle_pi.urdf");
    let mut arm = String::new();
    let mut parent = "base_link".to_owned();
    for i in 1..=k {
        let axis = match i % 3 {
            1 => "0 0.1 1",
            2 => "0 1 0.1",
            _ => "1 0.1 0",
        };
        let origin = if i == 1 { "0 0 0.12" } else { "0 0 0.06" };
        let link = format!("arm_link_{i}");
        arm.push_str(&format!(
            r#"  <joint name="arm_joint_{i}" type="revolute">
    <parent link="{parent}"/>
    <child link="{link}"/>
    <origin xyz="{origin}" rpy="0 0 0"/>
    <axis xyz="{axis}"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <link name="{link}">
    <inertial>
      <origin xyz="0.003 -0.002 0.03" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="7.0e-5" ixy="1.0e-6" ixz="-2.0e-6" iyy="6.5e-5" iyz="1.5e-6" izz="1.2e-5"/>
    </inertial>
  </link>
"#
        ));
        parent = link;
    }
    let end = base.rfind("</robot>").expect("a URDF ends with </robot>");
    format!("{}{arm}{}", &base[..end], &base[end..])
}

macro_rules! arm_point {
    ($pts:ident, $k:literal, $n:literal, $kk:literal, $nf:literal, $batches:expr, $ms:expr) => {{
        let text = chain_on_base_urdf($k);
        let mm = MobileManipulator::<$n, $kk, $nf>::from_urdf_str(
            &text,
            &MobileManipulatorOptions::default(),
        )
        .expect("the generated arm loads");
        let out = BaseAndJoints::default();
        let q = SVector::<f64, $n>::from_fn(|i, _| 0.3 * ((i as f64) * 0.7).sin() + 0.1);
        let v = SVector::<f64, $kk>::from_fn(|i, _| 0.2 * ((i as f64) * 1.3).cos());
        let ones = SVector::<f64, $kk>::from_element(1.0);
        let ns = ns_per_call(
            || {
                black_box(lie_derivatives_mechanical::<f64, _, _, $n, $kk, $kk, $kk>(
                    &mm,
                    black_box(&ones),
                    &out,
                    black_box(&q),
                    black_box(&v),
                ));
            },
            $batches,
            $ms,
        );
        $pts.push(($n, ns));
    }};
}

/// The arm-chain family, `k` ∈ {1, 2, 3, 4, 6, 8, 12, 16, 20, 24} arm joints.
pub(crate) fn arm_chain(batches: usize, ms: f64) -> Family {
    let mut p = Vec::new();
    arm_point!(p, 1, 4, 3, 6, batches, ms);
    arm_point!(p, 2, 5, 4, 7, batches, ms);
    arm_point!(p, 3, 6, 5, 8, batches, ms);
    arm_point!(p, 4, 7, 6, 9, batches, ms);
    arm_point!(p, 6, 9, 8, 11, batches, ms);
    arm_point!(p, 8, 11, 10, 13, batches, ms);
    arm_point!(p, 12, 15, 14, 17, batches, ms);
    arm_point!(p, 16, 19, 18, 21, batches, ms);
    arm_point!(p, 20, 23, 22, 25, batches, ms);
    arm_point!(p, 24, 27, 26, 29, batches, ms);
    Family {
        name: "arm_chain",
        caption: "arm chain on a mobile base, mechanical engine L_f h, L_f^2 h, D (n = k + 3)",
        points: p,
    }
}

/// A differential drive with `k` passive castors, the geometry and masses of
/// `tests/data/castor_diff_drive.urdf`: drive wheels `r = 0.05` m on an axle through
/// `base_link`'s origin, track 0.30 m, each named by a `<transmission>`; castors in a row
/// 0.20 m behind the axle, spread evenly over `y ∈ [−0.1, 0.1]` (`y = 0` for one), each a
/// free vertical swivel (`castor_<i>_swivel_joint`) carrying a wheel `r = 0.025` m
/// (`castor_<i>_wheel_joint`) that trails 0.03 m behind the swivel axis. With `k = 2` it is
/// that file's robot, the castors renamed.
pub(crate) fn castor_robot_urdf(k: usize) -> String {
    let mut s = String::from(
        r#"<?xml version="1.0"?>
<robot name="castor_diff_drive_generated">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.05" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.1"/>
    </inertial>
  </link>
"#,
    );
    for (side, y) in [("left", "0.15"), ("right", "-0.15")] {
        s.push_str(&format!(
            r#"  <link name="{side}_wheel">
    <inertial><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.000375"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="{side}_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="{side}_wheel"/>
    <origin xyz="0 {y} 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <transmission name="{side}_wheel_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="{side}_wheel_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="{side}_wheel_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
"#
        ));
    }
    for i in 1..=k {
        let y = if k == 1 {
            0.0
        } else {
            0.1 - 0.2 * (i - 1) as f64 / (k - 1) as f64
        };
        s.push_str(&format!(
            r#"  <link name="castor_{i}_fork">
    <inertial><origin xyz="-0.015 0 -0.01" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00002"/></inertial>
  </link>
  <joint name="castor_{i}_swivel_joint" type="continuous">
    <parent link="base_link"/><child link="castor_{i}_fork"/>
    <origin xyz="-0.2 {y} 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="castor_{i}_wheel">
    <inertial><mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000016"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.025" length="0.01"/></geometry></collision>
  </link>
  <joint name="castor_{i}_wheel_joint" type="continuous">
    <parent link="castor_{i}_fork"/><child link="castor_{i}_wheel"/>
    <origin xyz="-0.03 0 -0.025" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
"#
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// The generic state's value of the generated castor robot's coordinate `name`: non-zero
/// pose, wheel and swivel angles (`None` for a name the generator does not write).
fn castor_coordinate(name: &str) -> Option<f64> {
    match name {
        "root_x" => Some(0.4),
        "root_y" => Some(-0.3),
        "root_yaw" => Some(0.5),
        "left_wheel_joint" => Some(1.2),
        "right_wheel_joint" => Some(-0.7),
        _ => {
            let (i, joint) = name.strip_prefix("castor_")?.split_once('_')?;
            let i = i.parse::<f64>().ok()?;
            match joint {
                "swivel_joint" => Some(0.9 * (1.3 * i).sin() + 0.2),
                "wheel_joint" => Some(0.5 * (0.7 * i).cos() - 0.1),
                _ => None,
            }
        }
    }
}

/// The generic state's pseudo-velocity of the driven wheel `name` (turning while moving).
fn castor_wheel_rate(name: &str) -> Option<f64> {
    match name {
        "left_wheel_joint" => Some(3.0),
        "right_wheel_joint" => Some(2.2),
        _ => None,
    }
}

/// The castor robot in `text` at the sizes `N`, `M = N − 2`, `K = 2`, its default output (the
/// point 0.1 m ahead of the drive axle) and the engine's `h, L_f h, L_f²h, D` at the generic
/// state, coordinates found by name after `rename`; with `timing = Some((batches, ms))`,
/// also the ns per evaluation.
fn castor_lie<const N: usize, const M: usize>(
    text: &str,
    source: &str,
    rename: impl Fn(&str) -> &str,
    timing: Option<(usize, f64)>,
) -> Result<(MechanicalLie<2, 2>, Option<f64>), Box<dyn std::error::Error>> {
    let doc = UrdfDocument::parse(text, source)?;
    let wm = WheeledModel::from_document(&doc, &WheelOptions::default())?;
    let sys = wm.sized::<N, M, 2>()?;
    let out = WheeledOutput::<N, 2>::new(&sys, wm.default_output(0.1)?)?;
    let model = UnknownInputGains::<_, _, N, M, 2>::new(&sys, &DirectTorque);
    let names = wm.coordinate_names();
    let ind = wm
        .independent()
        .ok_or(format!("{source}: no independent inputs"))?;
    let mut q = SVector::<f64, N>::zeros();
    for (i, name) in names.iter().enumerate() {
        q[i] = castor_coordinate(rename(name))
            .ok_or(format!("{source}: unexpected coordinate {name}"))?;
    }
    let mut v = SVector::<f64, 2>::zeros();
    for (k, &i) in ind.iter().enumerate() {
        v[k] = castor_wheel_rate(rename(&names[i]))
            .ok_or(format!("{source}: unexpected pseudo-velocity {}", names[i]))?;
    }
    let ones = SVector::<f64, 2>::from_element(1.0);
    let lie = lie_derivatives_mechanical::<f64, _, _, N, 2, 2, 2>(&model, &ones, &out, &q, &v);
    let ns = timing.map(|(batches, ms)| {
        ns_per_call(
            || {
                black_box(lie_derivatives_mechanical::<f64, _, _, N, 2, 2, 2>(
                    &model,
                    black_box(&ones),
                    &out,
                    black_box(&q),
                    black_box(&v),
                ));
            },
            batches,
            ms,
        )
    });
    Ok((lie, ns))
}

/// Why `lie` is not sane: a non-finite entry, or a `D` that is singular (its singular values'
/// ratio below 10⁻⁹).
fn castor_insane(lie: &MechanicalLie<2, 2>) -> Option<String> {
    let l = &lie.lie;
    let finite = l.h.iter().all(|x| x.is_finite())
        && l.lie_f_h.iter().all(|x| x.is_finite())
        && l.lie_f2_h.iter().all(|x| x.is_finite())
        && l.decoupling.iter().all(|x| x.is_finite())
        && lie.js.iter().all(|x| x.is_finite());
    if !finite {
        return Some(format!("a non-finite value: {l:?}"));
    }
    let sv = l.decoupling.singular_values();
    let ratio = sv.min() / sv.max();
    (ratio.is_nan() || ratio <= 1e-9).then(|| format!("D singular (singular values {sv:?})"))
}

/// A coordinate name of `tests/data/castor_diff_drive.urdf` as the generated robot with
/// `k = 2` calls it (its castors are `left_…` and `right_…`, the generated ones `castor_1_…`
/// and `castor_2_…`).
fn castor_file_name(name: &str) -> &str {
    match name {
        "left_swivel_joint" => "castor_1_swivel_joint",
        "right_swivel_joint" => "castor_2_swivel_joint",
        "left_castor_joint" => "castor_1_wheel_joint",
        "right_castor_joint" => "castor_2_wheel_joint",
        n => n,
    }
}

macro_rules! castor_point {
    ($pts:ident, $k:literal, $n:literal, $m:literal, $batches:expr, $ms:expr) => {{
        let source = concat!("generated castor robot, k = ", $k);
        let (lie, ns) =
            castor_lie::<$n, $m>(&castor_robot_urdf($k), source, |s| s, Some(($batches, $ms)))?;
        if let Some(why) = castor_insane(&lie) {
            return Err(format!("{source}: {why}").into());
        }
        $pts.push(($n, ns.unwrap_or(f64::NAN)));
    }};
}

/// The castor family, `k` ∈ {1, 2, 3, 4, 6, 8} castors, `n = 2k + 5` coordinates. First the
/// generated `k = 2` robot is checked against `tests/data/castor_diff_drive.urdf` (the same
/// robot, read from the repository's file): `h, L_f h, L_f²h, D` to 10⁻¹⁰ relative; every
/// size must give finite values and a non-singular `D`, or the report fails.
pub(crate) fn castors(batches: usize, ms: f64) -> Result<Family, Box<dyn std::error::Error>> {
    let file = include_str!("../../tests/data/castor_diff_drive.urdf");
    let (want, _) = castor_lie::<9, 7>(file, "castor_diff_drive.urdf", castor_file_name, None)?;
    let (got, _) = castor_lie::<9, 7>(&castor_robot_urdf(2), "generated, k = 2", |s| s, None)?;
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
    let (w, g) = (&want.lie, &got.lie);
    let mut rels = Vec::new();
    for i in 0..2 {
        rels.push(rel(g.h[i], w.h[i]));
        rels.push(rel(g.lie_f_h[i], w.lie_f_h[i]));
        rels.push(rel(g.lie_f2_h[i], w.lie_f2_h[i]));
        for j in 0..2 {
            rels.push(rel(g.decoupling[(i, j)], w.decoupling[(i, j)]));
        }
    }
    if let Some(why) = castor_insane(&want) {
        return Err(format!("castor_diff_drive.urdf: {why}").into());
    }
    // `all` rather than a maximum, which would pass over a NaN.
    if !rels.iter().all(|&r| r <= 1e-10) {
        let diff = rels.iter().fold(0.0_f64, |a, &r| a.max(r));
        return Err(format!(
            "the generated castor robot (k = 2) differs from castor_diff_drive.urdf: max \
             relative difference {diff:e} (all: {rels:?})"
        )
        .into());
    }
    let mut p = Vec::new();
    castor_point!(p, 1, 7, 5, batches, ms);
    castor_point!(p, 2, 9, 7, batches, ms);
    castor_point!(p, 3, 11, 9, batches, ms);
    castor_point!(p, 4, 13, 11, batches, ms);
    castor_point!(p, 6, 17, 15, batches, ms);
    castor_point!(p, 8, 21, 19, batches, ms);
    Ok(Family {
        name: "castors",
        caption: "differential drive with k castors, mechanical engine L_f h, L_f^2 h, D \
                  (n = N = 2k + 5)",
        points: p,
    })
}
