//! `--robot`: the robots the command line knows.

use std::fmt;
use std::str::FromStr;

/// A robot name: `paper-wmr`, `car`, `trailers-N` (N = 1..=10) or `mobile-manipulator`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotArg {
    /// The paper's differential-drive WMR (eq. 52, or `--urdf`).
    PaperWmr,
    /// The front-steered car (`pfaff::robots::car`).
    Car,
    /// A tractor with `N` on-axle trailers (`pfaff::robots::trailers`), N = 1..=10.
    Trailers(usize),
    /// A differential-drive base carrying an arm, from a URDF (default: the embedded
    /// TurtleBot3 Waffle Pi + OpenMANIPULATOR-X).
    MobileManipulator,
}

/// The accepted spellings, for messages.
pub const ROBOT_NAMES: &str = "paper-wmr, car, trailers-N (N = 1..=10), mobile-manipulator";

impl FromStr for RobotArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper-wmr" => Ok(Self::PaperWmr),
            "car" => Ok(Self::Car),
            "mobile-manipulator" => Ok(Self::MobileManipulator),
            other => match crate::vehicle::trailer_count(other) {
                Some(n @ 1..=10) => Ok(Self::Trailers(n)),
                _ => Err(format!("unknown robot {other:?}: expected {ROBOT_NAMES}")),
            },
        }
    }
}

impl fmt::Display for RobotArg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PaperWmr => f.write_str("paper-wmr"),
            Self::Car => f.write_str("car"),
            Self::Trailers(n) => write!(f, "trailers-{n}"),
            Self::MobileManipulator => f.write_str("mobile-manipulator"),
        }
    }
}

/// The robot a scenario (built-in name or TOML file) is for: a file's `robot` key (a name, or
/// a table of WMR parameters = `paper-wmr`); `None` when a file has no `robot` key or the name
/// is no built-in scenario (then the caller's `--robot` or `paper-wmr` applies).
pub fn scenario_robot(name_or_path: &str) -> Result<Option<RobotArg>, crate::Error> {
    match name_or_path {
        "paper-text" | "paper-figure" => return Ok(Some(RobotArg::PaperWmr)),
        "mobile-manipulator" => return Ok(Some(RobotArg::MobileManipulator)),
        _ => {}
    }
    if let Ok(r) = name_or_path.parse::<RobotArg>()
        && r != RobotArg::PaperWmr
    {
        return Ok(Some(r));
    }
    let path = std::path::Path::new(name_or_path);
    if !(name_or_path.ends_with(".toml") || path.exists()) {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path).map_err(|e| crate::Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        crate::Error::Scenario(crate::scenario::ScenarioError::Toml {
            source_name: path.display().to_string(),
            message: e.to_string(),
        })
    })?;
    match table.get("robot") {
        None => Ok(None),
        Some(toml::Value::Table(_)) => Ok(Some(RobotArg::PaperWmr)),
        Some(toml::Value::String(s)) => s.parse().map(Some).map_err(|e| {
            crate::Error::Scenario(crate::scenario::ScenarioError::Invalid {
                field: "robot".into(),
                reason: e,
            })
        }),
        Some(other) => Err(crate::Error::Scenario(
            crate::scenario::ScenarioError::Invalid {
                field: "robot".into(),
                reason: format!(
                    "{other} is neither a robot name nor a table: expected {ROBOT_NAMES}"
                ),
            },
        )),
    }
}

/// The robot of a command: `--robot` if given, else the scenario's, else `paper-wmr`; a
/// `--robot` that contradicts the scenario's is an error.
pub fn resolve_robot(
    flag: Option<RobotArg>,
    scenario: Option<&str>,
) -> Result<RobotArg, crate::Error> {
    let from_scenario = match scenario {
        Some(s) => scenario_robot(s)?,
        None => None,
    };
    match (flag, from_scenario) {
        (Some(f), Some(s)) if f != s => Err(crate::Error::InvalidArgument {
            what: "--robot".into(),
            reason: format!(
                "{f} contradicts the scenario {:?}, which is for {s}",
                scenario.unwrap_or_default()
            ),
        }),
        (Some(f), _) => Ok(f),
        (None, Some(s)) => Ok(s),
        (None, None) => Ok(RobotArg::PaperWmr),
    }
}
