//! Options of the URDF loader (spec S-4 geometry extraction).

/// How to read a URDF as the spec S-4 WMR. [`Default`] auto-detects everything.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfOptions {
    /// The right wheel's joint; `None`: auto-detect (the wheel with the smaller `y`).
    pub right_wheel_joint: Option<String>,
    /// The left wheel's joint; `None`: auto-detect.
    pub left_wheel_joint: Option<String>,
    /// The base link whose frame is the robot frame (x forward, y left, z up) and whose
    /// fixed-joint component is the chassis; `None`: the root of the kinematic tree.
    pub base_link: Option<String>,
    /// Largest angle (rad) allowed between each wheel's spin axis and the axle line, and
    /// between the axle line and the base `y` axis. Default `0.01` rad (0.57°): real files
    /// write `rpy="-1.57 0 0"` for a quarter turn, 8·10⁻⁴ rad short of `π/2`.
    pub axis_tolerance_rad: f64,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self {
            right_wheel_joint: None,
            left_wheel_joint: None,
            base_link: None,
            axis_tolerance_rad: 0.01,
        }
    }
}
