//! `mobile-manipulator`: a differential-drive base carrying an arm, from a URDF (default: the
//! embedded TurtleBot3 Waffle Pi + OpenMANIPULATOR-X; `docs/mobile-manipulator.md`) — its part
//! of the robot interface. What is its own: the controller model is the robot itself with a
//! per-channel input effectiveness `θ` (P = K) and its closed-form regressor; the true plant
//! has joint friction and weaker drives than modelled; the rows carry the end effector's
//! position; `λ` is of the full tree (the axle's lateral force and the wheels' longitudinal
//! ones). The arm's size, read from the URDF, becomes the const sizes in
//! [`MobileManipulatorEntry::build`], once.

use std::path::PathBuf;

use nalgebra::SVector;
use pfaff_model::{DirectTorque, ModelError, linalg, split_state};
use pfaff_robots::mobile_manipulator::{
    BaseAndJoints, FullTree, InputGainRegressor, MobileManipulator, MobileManipulatorOptions,
    arm_joint_names_of,
};
use pfaff_robots::urdf::UrdfDocument;
use serde::{Deserialize, Serialize};

use super::{
    OptionInfo, Robot, RobotEntry, RobotInstance, RobotTable, check_table_keys, instance,
    look_ahead, table_value,
};
use crate::Error;
use crate::runner::{
    ClosedLoop, ConstraintForces, Extras, Integrator, Names, Plant, Run, run_closed_loop,
};
use crate::scenario::{
    ControllerKind, ControllerSpec, ErrorKind, NoiseSpec, PerEntry, ReferenceSpec, RegressorKind,
    Scenario, ScenarioError, SlipSpec,
};

/// The TurtleBot3 Waffle Pi + OpenMANIPULATOR-X (ROBOTIS, Apache-2.0, xacro-expanded; see
/// `data/urdf/README.md`), the default URDF of `mobile-manipulator`.
pub const TURTLEBOT3_MANIPULATION_URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/urdf/turtlebot3_manipulation.urdf"
));

/// The largest arm the registry maps onto a model type.
pub const MAX_ARM_JOINTS: usize = 6;

/// `[robot.plant]`: the true plant beyond the model — input effectiveness and joint friction
/// `F = c_v ω + c_c tanh(ω / ε)` on every wheel and arm joint (unknown to the controller).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct PlantSpec {
    /// True per-channel input gains `θ` (default 0.8: drives 20 % weaker than modelled).
    input_gain: f64,
    /// Wheel `c_v`, N m s/rad (default 0.001).
    wheel_viscous: f64,
    /// Wheel `c_c`, N m (default 0.001).
    wheel_coulomb: f64,
    /// Arm joint `c_v`, N m s/rad (default 0.002).
    joint_viscous: f64,
    /// Arm joint `c_c`, N m (default 0.001).
    joint_coulomb: f64,
    /// Smoothing speed `ε`, rad/s (default 0.1).
    smoothing: f64,
}

impl Default for PlantSpec {
    fn default() -> Self {
        Self {
            input_gain: 0.8,
            wheel_viscous: 0.001,
            wheel_coulomb: 0.001,
            joint_viscous: 0.002,
            joint_coulomb: 0.001,
            smoothing: 0.1,
        }
    }
}

/// The true mobile-manipulator plant: `q̇ = S v`,
/// `v̇ = −M₂⁻¹ (C₂ v + G₂ + S_fᵀ F(S_f v)) + diag(θ) M₂⁻¹ B₂ u` (eqs. 5–8 with gravity `G`),
/// with per-joint friction `F_i = c_v ω_i + c_c tanh(ω_i / ε)` on the wheels and arm joints.
#[derive(Debug, Clone, Copy)]
pub struct MmPlantModel<'a, const N: usize, const K: usize, const NF: usize> {
    /// The robot.
    pub robot: &'a MobileManipulator<N, K, NF>,
    /// True per-channel input gains `θ`.
    pub theta: SVector<f64, K>,
    /// `(c_v, c_c)` per full-tree coordinate (zero on the root coordinates).
    pub friction: [SVector<f64, NF>; 2],
    /// Smoothing speed `ε`, rad/s.
    pub smoothing: f64,
}

impl<const N: usize, const K: usize, const NF: usize> MmPlantModel<'_, N, K, NF> {
    fn friction_at(&self, rates: &SVector<f64, NF>) -> SVector<f64, NF> {
        SVector::<f64, NF>::from_fn(|i, _| {
            self.friction[0][i] * rates[i]
                + self.friction[1][i] * (rates[i] / self.smoothing).tanh()
        })
    }

    /// The constraint forces `λ` of eq. (1) at `(q, v)` under the input `u`, N: of the full
    /// tree ([`FullTree`]: wheel joints kept, `A` = no lateral slip (eq. 47) and the two
    /// rolling constraints), so `λ = [lateral force at the axle, longitudinal force of the
    /// right wheel, of the left wheel]`. With this plant's joint friction `F(S_f v)` and input
    /// gains: the torque that gives the plant's `diag(θ) M₂⁻¹ B₂ u` is
    /// `τ = B₂⁻¹ M₂ diag(θ) M₂⁻¹ B₂ u` (`= θ u` for a uniform θ).
    ///
    /// Not of the model with the wheel angles eliminated by the rolling map: its reduction is
    /// exact, but its `q`-space `λ` is not the physical force (docs/model.md, "Constraint forces").
    pub fn constraint_force(
        &self,
        q: &SVector<f64, N>,
        v: &SVector<f64, K>,
        u: &SVector<f64, K>,
    ) -> Result<SVector<f64, 3>, ModelError> {
        let singular = || ModelError::NonFinite {
            what: "M2 or B2 of the mobile manipulator",
        };
        let fd = self.robot.fast_dynamics(q, v, false);
        let b2 = self.robot.reduced_input();
        let a = linalg::solve(&fd.m2, &(b2 * u))
            .ok_or_else(singular)?
            .component_mul(&self.theta);
        let tau = linalg::solve(&b2, &(fd.m2 * a)).ok_or_else(singular)?;
        let sf = self.robot.full_null_space(q);
        let rates = sf * v;
        let friction = self.friction_at(&rates);
        let full = FullTree { robot: self.robot };
        pfaff_model::constraint_forces(
            &full,
            &self.robot.full_configuration(q),
            &rates,
            &tau,
            &friction,
        )
    }
}

impl<const N: usize, const K: usize, const NF: usize, const NX: usize> Plant<NX, K>
    for MmPlantModel<'_, N, K, NF>
{
    fn derivative(&self, _t: f64, x: &SVector<f64, NX>, u: &SVector<f64, K>) -> SVector<f64, NX> {
        let (q, v) = split_state::<f64, N, K, NX>(x);
        let fd = self.robot.fast_dynamics(&q, &v, true);
        let sf = self.robot.full_null_space(&q);
        let rates = sf * v;
        let friction = self.friction_at(&rates);
        let b2u = self.robot.reduced_input() * u;
        let drive = linalg::solve(&fd.m2, &b2u).map(|a| a.component_mul(&self.theta));
        let drift = linalg::solve(&fd.m2, &(fd.bias + sf.transpose() * friction));
        let v_dot = match (drive, drift) {
            (Some(a), Some(b)) => a - b,
            _ => SVector::from_element(f64::NAN),
        };
        let q_dot = pfaff_model::PfaffianSystem::<N, 1, K>::null_space_basis(self.robot, &q) * v;
        pfaff_model::join_state(&q_dot, &v_dot)
    }
}

impl<const N: usize, const K: usize, const NF: usize, const NX: usize> ConstraintForces<NX, K>
    for MmPlantModel<'_, N, K, NF>
{
    fn count(&self) -> usize {
        3
    }
    fn forces(
        &self,
        _t: f64,
        x: &SVector<f64, NX>,
        _x_dot: &SVector<f64, NX>,
        u: &SVector<f64, K>,
        out: &mut Vec<f64>,
    ) -> Result<(), ModelError> {
        let (q, v) = split_state::<f64, N, K, NX>(x);
        out.extend(self.constraint_force(&q, &v, u)?.iter());
        Ok(())
    }
}

/// The end effector's position `ee_x, ee_y, ee_z` (m, world frame) from the full tree.
struct EndEffector<'a, const N: usize, const K: usize, const NF: usize> {
    robot: &'a MobileManipulator<N, K, NF>,
    link: usize,
}

impl<const N: usize, const K: usize, const NF: usize> Extras<N> for EndEffector<'_, N, K, NF> {
    fn names(&self) -> Vec<String> {
        ["ee_x", "ee_y", "ee_z"].map(String::from).to_vec()
    }
    fn values(&self, q: &SVector<f64, N>, out: &mut Vec<f64>) {
        match self.robot.tree_model().with_dof::<NF>() {
            Ok(tree) => out.extend(
                tree.link_position(&self.robot.full_configuration(q), self.link)
                    .iter(),
            ),
            Err(_) => out.extend([f64::NAN; 3]),
        }
    }
}

/// The mobile manipulator with `n = N − 3` arm joints as a registered robot.
#[derive(Debug, Clone)]
pub struct MmRobot<const N: usize, const K: usize, const NF: usize> {
    robot: MobileManipulator<N, K, NF>,
    output: BaseAndJoints,
    look_ahead: f64,
    plant: PlantSpec,
    ee_link: usize,
    ee_name: String,
}

/// Per-joint defaults of the arm references (joints beyond the fourth: offset 0, amplitude
/// 0.2, frequency 0.3 + 0.1 i).
const OFFSET: [f64; 4] = [0.0, -0.3, 0.3, 0.6];
const AMPLITUDE: [f64; 4] = [0.5, 0.3, 0.3, 0.3];
const FREQUENCY: [f64; 4] = [0.3, 0.4, 0.5, 0.6];

impl<const N: usize, const K: usize, const NF: usize> MmRobot<N, K, NF> {
    fn new(robot: MobileManipulator<N, K, NF>, table: &RobotTable) -> Result<Self, Error> {
        let l = look_ahead(table, BaseAndJoints::DEFAULT_LOOK_AHEAD)?;
        let plant: PlantSpec = table_value(table, "plant", PlantSpec::default())?;
        let bad = |field: &str, reason: String| {
            Error::Scenario(ScenarioError::Invalid {
                field: format!("robot.plant.{field}"),
                reason,
            })
        };
        if !(plant.input_gain.is_finite() && plant.input_gain > 0.0) {
            return Err(bad(
                "input_gain",
                format!("{} must be finite and > 0", plant.input_gain),
            ));
        }
        for (k, v) in [
            ("wheel_viscous", plant.wheel_viscous),
            ("wheel_coulomb", plant.wheel_coulomb),
            ("joint_viscous", plant.joint_viscous),
            ("joint_coulomb", plant.joint_coulomb),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(k, format!("{v} must be finite and >= 0")));
            }
        }
        if !(plant.smoothing.is_finite() && plant.smoothing > 0.0) {
            return Err(bad(
                "smoothing",
                format!("{} must be finite and > 0", plant.smoothing),
            ));
        }
        let ee_link = robot.end_effector_link(None)?;
        let ee_name = robot
            .tree_model()
            .link_names()
            .get(ee_link)
            .map(|s| s.to_string())
            .unwrap_or_default();
        Ok(Self {
            output: BaseAndJoints::new(l)?,
            look_ahead: l,
            plant,
            ee_link,
            ee_name,
            robot,
        })
    }

    /// The end effector's link name.
    pub fn end_effector(&self) -> &str {
        &self.ee_name
    }
}

impl<const N: usize, const K: usize, const NF: usize, const NX: usize> Robot<N, 1, K, NX>
    for MmRobot<N, K, NF>
{
    type System = MobileManipulator<N, K, NF>;
    type Actuator = DirectTorque;
    type Output = BaseAndJoints;

    fn name(&self) -> String {
        "mobile-manipulator".into()
    }
    fn description(&self) -> String {
        "a differential-drive base carrying an arm, from a URDF (default: TurtleBot3 Waffle Pi + OpenMANIPULATOR-X), with gravity".into()
    }
    fn singular_set(&self) -> String {
        "L = 0 (the tracked point on the wheel axis)".into()
    }
    fn system(&self) -> &Self::System {
        &self.robot
    }
    fn actuator(&self) -> &DirectTorque {
        &DirectTorque
    }
    fn output(&self) -> &BaseAndJoints {
        &self.output
    }
    fn look_ahead(&self) -> Option<f64> {
        Some(self.look_ahead)
    }
    fn names(&self) -> Names {
        let mut output = vec!["px".to_string(), "py".into()];
        output.extend(self.robot.arm_joints().iter().cloned());
        Names {
            state: self.robot.state_names(),
            input: self.robot.input_names(),
            output,
        }
    }
    fn scenarios(&self) -> Vec<Scenario> {
        let n = N - 3;
        let per = |d: &[f64; 4], f: &dyn Fn(usize) -> f64| -> PerEntry {
            PerEntry::Each(
                (0..n)
                    .map(|i| d.get(i).copied().unwrap_or_else(|| f(i)))
                    .collect(),
            )
        };
        let channels = |base: f64, arm: f64| {
            PerEntry::Each((0..K).map(|i| if i < 2 { base } else { arm }).collect())
        };
        let mut x0 = vec![-0.2, -0.2, 0.3];
        x0.extend(std::iter::repeat_n(0.0, n));
        x0.extend(std::iter::repeat_n(0.0, K));
        let mut std = vec![0.002, 0.002, 0.005];
        std.extend(std::iter::repeat_n(0.001, n));
        std.extend([0.005, 0.01]);
        std.extend(std::iter::repeat_n(0.01, n));
        vec![Scenario {
            name: "mobile-manipulator".into(),
            t_end: 60.0,
            dt: 0.01,
            substeps: 4,
            integrator: Integrator::Rk4,
            initial_state: x0,
            reference: ReferenceSpec {
                offset: per(&OFFSET, &|_| 0.0),
                amplitude: per(&AMPLITUDE, &|_| 0.2),
                frequency: per(&FREQUENCY, &|i| 0.3 + 0.1 * i as f64),
                ..ReferenceSpec::figure_eight(0.0, 0.0, 1.0, 0.1)
            },
            controller: ControllerSpec {
                beta1: channels(6.0, 20.0),
                beta2: channels(9.0, 100.0),
                alpha: channels(3.0, 10.0),
                gamma: 0.05.into(),
                sigma: 0.1,
                prior_sigma: 0.1,
                u_max: channels(1.0, 1.5),
                theta_hat0: Some(1.0.into()),
                theta_hat0_factors: None,
                projection: true,
                theta_min: 0.2.into(),
                theta_max: 5.0.into(),
                recommended_theta_min: 0.2.into(),
                error: ErrorKind::SatAware,
                adaptation: true,
                regressor: RegressorKind::ClosedForm,
                max_condition: pfaff_control::MAX_CONDITION,
            },
            noise: NoiseSpec {
                enabled: true,
                seed: 1,
                std: PerEntry::Each(std),
            },
            slip: SlipSpec::default(),
        }]
    }
    fn options(&self) -> Vec<OptionInfo> {
        vec![
            OptionInfo::new(
                "urdf",
                serde_json::Value::Null,
                "the robot's URDF (default: the embedded TurtleBot3 Waffle Pi + OpenMANIPULATOR-X)",
            ),
            OptionInfo::new(
                "arm_joints",
                serde_json::Value::Null,
                "the arm joints by name (default: every movable non-wheel, non-gripper, non-mimic joint)",
            ),
            OptionInfo::new(
                "look_ahead",
                serde_json::json!(BaseAndJoints::DEFAULT_LOOK_AHEAD),
                "look-ahead distance L of the base's tracked point, m",
            ),
            OptionInfo::new(
                "plant",
                serde_json::to_value(PlantSpec::default()).unwrap_or_default(),
                "the true plant: input effectiveness, wheel and joint friction",
            ),
        ]
    }

    fn warnings(&self) -> Vec<String> {
        self.robot
            .warnings()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// The robot's own closed loop: its model with per-channel input effectiveness (P = K,
    /// nominal 1) and closed-form regressor (`controller.regressor = "closed-form"`; `"ad"`
    /// differentiates the same model), the plant with friction and weaker drives, the end
    /// effector in every row, `λ` of the full tree.
    fn simulate(&self, scenario: &Scenario, kind: ControllerKind) -> Result<Run, Error> {
        let p = &self.plant;
        let mut friction = [SVector::<f64, NF>::zeros(), SVector::<f64, NF>::zeros()];
        let sf = self.robot.full_null_space(&SVector::<f64, N>::zeros());
        for i in 3..NF {
            // Wheel coordinates move with v, ω; arm coordinates with their own rate.
            let wheel = sf[(i, 0)] != 0.0;
            friction[0][i] = if wheel {
                p.wheel_viscous
            } else {
                p.joint_viscous
            };
            friction[1][i] = if wheel {
                p.wheel_coulomb
            } else {
                p.joint_coulomb
            };
        }
        let plant = MmPlantModel {
            robot: &self.robot,
            theta: SVector::from_element(p.input_gain),
            friction,
            smoothing: p.smoothing,
        };
        let ee = EndEffector {
            robot: &self.robot,
            link: self.ee_link,
        };
        let names = <Self as Robot<N, 1, K, NX>>::names(self);
        let name = <Self as Robot<N, 1, K, NX>>::name(self);
        macro_rules! problem {
            ($regressor:expr) => {
                ClosedLoop {
                    robot: &name,
                    model: &self.robot,
                    theta_nominal: SVector::repeat(1.0),
                    output: &self.output,
                    regressor: $regressor,
                    plant: &plant,
                    extras: &ee,
                    names: &names,
                    wheel_loads: None,
                }
            };
        }
        match scenario.controller.regressor {
            RegressorKind::ClosedForm => run_closed_loop::<_, _, _, _, _, N, K, K, NX>(
                problem!(InputGainRegressor {
                    robot: &self.robot,
                    output: &self.output,
                }),
                scenario,
                kind,
            ),
            RegressorKind::Ad => {
                let model = &self.robot;
                run_closed_loop::<_, _, _, _, _, N, K, K, NX>(
                    problem!(pfaff_control::AdRegressor::<_, _, N>::new(
                        model,
                        &self.output
                    )),
                    scenario,
                    kind,
                )
            }
        }
    }
}

/// The `mobile-manipulator` entry: reads the URDF once, and maps the arm's size onto the
/// const sizes (`N = 3 + n`, `K = 2 + n`, `NF = N + 2`, `NX = N + K`, n ≤ [`MAX_ARM_JOINTS`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct MobileManipulatorEntry;

impl RobotEntry for MobileManipulatorEntry {
    fn name(&self) -> String {
        "mobile-manipulator".into()
    }
    fn accepts(&self, name: &str) -> bool {
        name == "mobile-manipulator"
    }
    fn build(&self, name: &str, table: &RobotTable) -> Result<Box<dyn RobotInstance>, Error> {
        if !self.accepts(name) {
            return Err(Error::InvalidArgument {
                what: "robot".into(),
                reason: format!("{name:?} is not mobile-manipulator"),
            });
        }
        check_table_keys(name, table, &["urdf", "arm_joints", "look_ahead", "plant"])?;
        let urdf: Option<PathBuf> = table_value(table, "urdf", None)?;
        let arm_joints: Option<Vec<String>> = table_value(table, "arm_joints", None)?;
        // The file is read and parsed once; every builder takes the document.
        let doc = match &urdf {
            None => UrdfDocument::parse(
                TURTLEBOT3_MANIPULATION_URDF,
                "turtlebot3_manipulation.urdf (embedded)",
            )?,
            Some(p) => UrdfDocument::load(p)?,
        };
        let opts = MobileManipulatorOptions {
            arm_joints,
            ..Default::default()
        };
        let n = arm_joint_names_of(&doc, &opts)?.len();
        fn one<const N: usize, const K: usize, const NF: usize, const NX: usize>(
            doc: &UrdfDocument,
            opts: &MobileManipulatorOptions,
            table: &RobotTable,
        ) -> Result<Box<dyn RobotInstance>, Error> {
            let robot = MobileManipulator::<N, K, NF>::from_document(doc, opts)?;
            Ok(instance::<MmRobot<N, K, NF>, N, 1, K, NX>(MmRobot::new(
                robot, table,
            )?))
        }
        match n {
            0 => one::<3, 2, 5, 5>(&doc, &opts, table),
            1 => one::<4, 3, 6, 7>(&doc, &opts, table),
            2 => one::<5, 4, 7, 9>(&doc, &opts, table),
            3 => one::<6, 5, 8, 11>(&doc, &opts, table),
            4 => one::<7, 6, 9, 13>(&doc, &opts, table),
            5 => one::<8, 7, 10, 15>(&doc, &opts, table),
            6 => one::<9, 8, 11, 17>(&doc, &opts, table),
            n => Err(Error::InvalidArgument {
                what: "arm joints".into(),
                reason: format!(
                    "{n} arm joints; the registry builds arms of up to {MAX_ARM_JOINTS} (lock some with robot.arm_joints)"
                ),
            }),
        }
    }
    fn provides_scenario(&self, scenario: &str) -> bool {
        scenario == "mobile-manipulator"
    }
}
