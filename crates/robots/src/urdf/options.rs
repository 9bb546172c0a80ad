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
    /// Movable joints (not the drive wheels) to take as fixed at position 0, as asked for: the
    /// links they move become part of the chassis (or of the wheel they hang from), each with a
    /// warning saying what that drops. Default none.
    pub fixed_joints: Vec<String>,
    /// Leave the other movable joints, and the links below them, out of the model (listed in
    /// [`super::UrdfDiagnostics::ignored`]) instead of refusing the file with
    /// [`super::UrdfError::NotDifferentialDrive`]. Default `false`; the mobile manipulator's
    /// base sets it, as its tree models every joint.
    pub ignore_other_joints: bool,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self {
            right_wheel_joint: None,
            left_wheel_joint: None,
            base_link: None,
            axis_tolerance_rad: 0.01,
            fixed_joints: Vec::new(),
            ignore_other_joints: false,
        }
    }
}
