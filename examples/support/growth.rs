//! The growth section of the benchmark report (issue 22, item 3): the cost of `L_f h, L_f²h, D`
//! (eqs. 11–12) against the robot's size for two families, and the exponent `p` of the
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
//!
//! The sizes are sampled across each range (every size is a separate monomorphization, and
//! each costs release build time).

use std::hint::black_box;

use nalgebra::{SVector, Vector2};
use pfaff::bench::ns_per_call;
use pfaff::control::{Reduced, lie_derivatives_generic, lie_derivatives_mechanical};
use pfaff::model::{DirectTorque, OnConfiguration, join_state};
use pfaff::robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator, MobileManipulatorOptions,
};
use pfaff::robots::trailers::{NTrailer, NTrailerParams};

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
