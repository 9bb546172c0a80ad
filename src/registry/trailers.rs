//! `trailers-N`: a differential-drive tractor pulling `N` on-axle trailers
//! (`pfaff_robots::trailers`, N = 1…10) — its part of the robot interface: one generic robot
//! type per `N`, and the family entry that maps the name onto the const sizes, once.

use pfaff_model::DcMotor;
use pfaff_robots::trailers::{NTrailer, TractorLookAhead};

use super::car::{MotorSpec, positive_loads, vehicle_options, vehicle_scenario};
use super::paper_wmr::differential_drive_load;
use super::{
    OptionInfo, Robot, RobotEntry, RobotInstance, RobotTable, check_table_keys, instance,
    look_ahead,
};
use crate::Error;
use crate::runner::Names;
use crate::scenario::{Scenario, SlipSpec};

/// The largest trailer count the family builds.
pub const MAX_TRAILERS: usize = 10;

/// The tractor with `NT` trailers (`NTrailer::typical()`, `NQ = NT + 3` coordinates,
/// `M = NT + 1` constraints) as a registered robot.
#[derive(Debug, Clone)]
pub struct TrailersRobot<const NT: usize, const NQ: usize, const M: usize> {
    robot: NTrailer<NT, NQ, M>,
    motor: DcMotor<2>,
    output: TractorLookAhead<NQ>,
    look_ahead: f64,
}

impl<const NT: usize, const NQ: usize, const M: usize> TrailersRobot<NT, NQ, M> {
    /// The robot of a `[robot]` table: `look_ahead` (m, default 0.3), `[robot.motor]`.
    pub fn from_table(table: &RobotTable) -> Result<Self, Error> {
        check_table_keys(&format!("trailers-{NT}"), table, &["look_ahead", "motor"])?;
        let robot = NTrailer::<NT, NQ, M>::typical();
        let l = look_ahead(table, 0.3)?;
        Ok(Self {
            output: robot.look_ahead(l),
            motor: MotorSpec::motor(table)?,
            robot,
            look_ahead: l,
        })
    }
}

impl<const NT: usize, const NQ: usize, const M: usize, const NX: usize> Robot<NQ, M, 2, NX>
    for TrailersRobot<NT, NQ, M>
{
    type System = NTrailer<NT, NQ, M>;
    type Actuator = DcMotor<2>;
    type Output = TractorLookAhead<NQ>;

    fn name(&self) -> String {
        format!("trailers-{NT}")
    }
    fn description(&self) -> String {
        "a differential-drive tractor with N on-axle trailers (N = 1..10), look-ahead point".into()
    }
    fn singular_set(&self) -> String {
        "L = 0 (the tracked point on the tractor's axle)".into()
    }
    fn system(&self) -> &Self::System {
        &self.robot
    }
    fn actuator(&self) -> &DcMotor<2> {
        &self.motor
    }
    fn output(&self) -> &TractorLookAhead<NQ> {
        &self.output
    }
    fn look_ahead(&self) -> Option<f64> {
        Some(self.look_ahead)
    }
    fn names(&self) -> Names {
        let mut state = vec!["x".to_string(), "y".into()];
        state.extend((0..=NT).map(|i| format!("theta{i}")));
        state.extend(["v0", "omega0"].map(String::from));
        Names {
            state,
            input: ["F", "tau"].map(String::from).to_vec(),
            output: ["px", "py"].map(String::from).to_vec(),
        }
    }
    fn scenarios(&self) -> Vec<Scenario> {
        // Every trailer aligned with the tractor; noise 0.01 on x, y, 0.005 on the headings,
        // 0.01 on v0 and omega0.
        let mut x0 = vec![-0.6, -0.3];
        x0.extend(std::iter::repeat_n(0.4, NT + 1));
        x0.extend([0.0, 0.0]);
        let mut std = vec![0.01, 0.01];
        std.extend(std::iter::repeat_n(0.005, NT + 1));
        std.extend([0.01, 0.01]);
        vec![vehicle_scenario(&format!("trailers-{NT}"), x0, std)]
    }
    fn options(&self) -> Vec<OptionInfo> {
        vehicle_options()
    }
    /// The tractor's axle as a differential drive ([`differential_drive_load`]); trailer `i`
    /// carries its own weight `m_i g` (centre of mass on its axle, hitched on-axle).
    fn wheel_loads(&self, slip: &SlipSpec) -> Result<Option<Vec<f64>>, Error> {
        let p = self.robot.params();
        let mut loads = vec![differential_drive_load(
            p.tractor.mass,
            p.tractor.com_offset,
            slip,
        )];
        loads.extend(p.trailers.iter().map(|t| t.mass * slip.gravity));
        positive_loads(loads, "the caster must lie beyond the centre of mass").map(Some)
    }
}

/// The family `trailers-N`, N = 1…[`MAX_TRAILERS`]: the one place the trailer count becomes
/// const sizes.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrailersEntry;

/// The trailer count of a `trailers-N` name.
pub fn trailer_count(name: &str) -> Option<usize> {
    name.strip_prefix("trailers-")?
        .parse()
        .ok()
        .filter(|n| (1..=MAX_TRAILERS).contains(n))
}

impl RobotEntry for TrailersEntry {
    fn name(&self) -> String {
        "trailers-N".into()
    }
    fn accepts(&self, name: &str) -> bool {
        trailer_count(name).is_some()
    }
    fn claims(&self, name: &str) -> bool {
        name.starts_with("trailers-") && name != "trailers-N"
    }
    fn instances(&self) -> Option<Vec<String>> {
        Some(
            (1..=MAX_TRAILERS)
                .map(|n| format!("trailers-{n}"))
                .collect(),
        )
    }
    fn representative(&self) -> String {
        "trailers-3".into()
    }
    fn family_options(&self) -> Vec<OptionInfo> {
        vec![OptionInfo::new(
            "N",
            serde_json::json!(3),
            "the number of trailers, 1 to 10, given in the name (trailers-N); N, M, K and the names above are for trailers-3",
        )]
    }
    fn build(&self, name: &str, table: &RobotTable) -> Result<Box<dyn RobotInstance>, Error> {
        macro_rules! one {
            ($nt:literal) => {
                instance::<
                    TrailersRobot<$nt, { $nt + 3 }, { $nt + 1 }>,
                    { $nt + 3 },
                    { $nt + 1 },
                    2,
                    { $nt + 5 },
                >(TrailersRobot::from_table(table)?)
            };
        }
        Ok(match trailer_count(name) {
            Some(1) => one!(1),
            Some(2) => one!(2),
            Some(3) => one!(3),
            Some(4) => one!(4),
            Some(5) => one!(5),
            Some(6) => one!(6),
            Some(7) => one!(7),
            Some(8) => one!(8),
            Some(9) => one!(9),
            Some(10) => one!(10),
            _ => {
                return Err(Error::InvalidArgument {
                    what: "robot".into(),
                    reason: format!(
                        "{name:?}: the tractor takes 1 to {MAX_TRAILERS} trailers (trailers-1 … trailers-{MAX_TRAILERS})"
                    ),
                });
            }
        })
    }
    fn provides_scenario(&self, scenario: &str) -> bool {
        self.accepts(scenario)
    }
}
