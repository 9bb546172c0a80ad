//! `car`: the front-steered car of `pfaff_robots::car` with two DC drives — its part of the
//! robot interface (the default closed loop: the paper's controller with the two input gains
//! unknown, on the reduced model; `λ` of the rear axle and the front wheel).

use pfaff_model::DcMotor;
use pfaff_robots::car::{Car, SteeredLookAhead};
use serde::{Deserialize, Serialize};

use super::{OptionInfo, Robot, RobotTable, check_table_keys, look_ahead, table_value};
use crate::Error;
use crate::runner::{Integrator, Names};
use crate::scenario::{
    ControllerSpec, ErrorKind, NoiseSpec, PerEntry, ReferenceSpec, RegressorKind, Scenario,
    ScenarioError, SlipSpec,
};

/// `[robot.motor]` of the car and the trailers: the two DC drives of eq. (6),
/// `τ = k₁ u − k₂ X v`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct MotorSpec {
    /// `k₁` (torque or force per unit input, default 1).
    pub(crate) k1: f64,
    /// `k₂` (back-EMF damping, default 4).
    pub(crate) k2: f64,
    /// `diag(X)`, the shaft map from `v` (two entries, default `[1, 0.05]`).
    pub(crate) shaft: Vec<f64>,
}

impl Default for MotorSpec {
    fn default() -> Self {
        Self {
            k1: 1.0,
            k2: 4.0,
            shaft: vec![1.0, 0.05],
        }
    }
}

impl MotorSpec {
    /// The table's `motor` (default drives), as motors.
    pub(crate) fn motor(table: &RobotTable) -> Result<DcMotor<2>, Error> {
        let m: MotorSpec = table_value(table, "motor", MotorSpec::default())?;
        let bad = |field: &str, reason: String| {
            Error::Scenario(ScenarioError::Invalid {
                field: format!("robot.motor.{field}"),
                reason,
            })
        };
        if m.shaft.len() != 2 {
            return Err(bad(
                "shaft",
                format!("has {} entries, the drives are 2", m.shaft.len()),
            ));
        }
        DcMotor::new(
            m.k1,
            m.k2,
            nalgebra::Matrix2::new(m.shaft[0], 0.0, 0.0, m.shaft[1]),
        )
        .map_err(|e| bad("k1", e.to_string()))
    }
}

/// The common settings of the car's and the trailers' built-in scenarios: 60 s at 0.01 s,
/// RK4, the figure-eight `(0, 0, 3, 0.1)`, gains `β₁ = 4, β₂ = 4, α = 2`, `Γ = diag(40, 2)`,
/// `θ̂(0) = [0.5, 0.5]` (half the true gains), floors 0.1, inputs limited to `[200, 20]`.
pub(crate) fn vehicle_scenario(name: &str, initial_state: Vec<f64>, std: Vec<f64>) -> Scenario {
    Scenario {
        name: name.into(),
        t_end: 60.0,
        dt: 0.01,
        substeps: 1,
        integrator: Integrator::Rk4,
        initial_state,
        reference: ReferenceSpec::figure_eight(0.0, 0.0, 3.0, 0.1),
        controller: ControllerSpec {
            beta1: 4.0.into(),
            beta2: 4.0.into(),
            alpha: 2.0.into(),
            gamma: [40.0, 2.0].into(),
            sigma: 0.001,
            prior_sigma: 0.001,
            u_max: [200.0, 20.0].into(),
            theta_hat0: Some([0.5, 0.5].into()),
            theta_hat0_factors: None,
            projection: true,
            theta_min: 0.1.into(),
            theta_max: f64::INFINITY.into(),
            recommended_theta_min: 0.1.into(),
            error: ErrorKind::SatAware,
            adaptation: true,
            regressor: RegressorKind::Ad,
            max_condition: 1e10,
        },
        noise: NoiseSpec {
            enabled: true,
            seed: 1,
            std: PerEntry::Each(std),
        },
        slip: SlipSpec::default(),
    }
}

/// The options of the car's and the trailers' tables.
pub(crate) fn vehicle_options() -> Vec<OptionInfo> {
    vec![
        OptionInfo::new(
            "look_ahead",
            serde_json::json!(0.3),
            "look-ahead distance L of the tracked point, m",
        ),
        OptionInfo::new(
            "motor",
            serde_json::to_value(MotorSpec::default()).unwrap_or_default(),
            "the two DC drives (eq. 6): k1, k2, shaft = diag(X)",
        ),
    ]
}

/// Static loads that must be positive; the error names the constraint.
pub(crate) fn positive_loads(loads: Vec<f64>, what: &str) -> Result<Vec<f64>, Error> {
    match loads.iter().position(|n| !(n.is_finite() && *n > 0.0)) {
        Some(j) => Err(Error::Scenario(ScenarioError::Invalid {
            field: "slip".into(),
            reason: format!(
                "the static load on the wheels of constraint {} is {} N: {what}",
                j + 1,
                loads[j]
            ),
        })),
        None => Ok(loads),
    }
}

/// The car (`Car::typical()`) as a registered robot.
#[derive(Debug, Clone)]
pub struct CarRobot {
    car: Car,
    motor: DcMotor<2>,
    output: SteeredLookAhead,
    look_ahead: f64,
}

impl CarRobot {
    /// The car of a `[robot]` table: `look_ahead` (m, default 0.3), `[robot.motor]`.
    pub fn from_table(table: &RobotTable) -> Result<Self, Error> {
        check_table_keys("car", table, &["look_ahead", "motor"])?;
        let car = Car::typical();
        let l = look_ahead(table, 0.3)?;
        Ok(Self {
            output: SteeredLookAhead::new(&car, l)?,
            motor: MotorSpec::motor(table)?,
            car,
            look_ahead: l,
        })
    }
}

impl Robot<4, 2, 2, 6> for CarRobot {
    type System = Car;
    type Actuator = DcMotor<2>;
    type Output = SteeredLookAhead;

    fn name(&self) -> String {
        "car".into()
    }
    fn description(&self) -> String {
        "a front-steered car (rear-axle drive force, steering torque), look-ahead point".into()
    }
    fn singular_set(&self) -> String {
        "|φ| → π/2 (the steering at a right angle to the body) or L = 0".into()
    }
    fn system(&self) -> &Car {
        &self.car
    }
    fn actuator(&self) -> &DcMotor<2> {
        &self.motor
    }
    fn output(&self) -> &SteeredLookAhead {
        &self.output
    }
    fn look_ahead(&self) -> Option<f64> {
        Some(self.look_ahead)
    }
    fn names(&self) -> Names {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect();
        Names {
            state: s(&["x", "y", "theta", "phi", "v_r", "phi_dot"]),
            input: s(&["F", "tau_s"]),
            output: s(&["px", "py"]),
        }
    }
    fn scenarios(&self) -> Vec<Scenario> {
        vec![vehicle_scenario(
            "car",
            vec![-0.6, -0.3, 0.4, 0.0, 0.0, 0.0],
            vec![0.01, 0.01, 0.005, 0.005, 0.01, 0.01],
        )]
    }
    fn options(&self) -> Vec<OptionInfo> {
        vehicle_options()
    }
    /// Rear axle `m g (ℓ − a)/ℓ`, front wheel `m g a/ℓ` (constraint rows 1, 2).
    fn wheel_loads(&self, slip: &SlipSpec) -> Result<Option<Vec<f64>>, Error> {
        let p = self.car.params();
        let w = p.mass * slip.gravity;
        positive_loads(
            vec![
                w * (1.0 - p.com_offset / p.wheelbase),
                w * p.com_offset / p.wheelbase,
            ],
            "the centre of mass must lie between the axles",
        )
        .map(Some)
    }
}
