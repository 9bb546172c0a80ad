//! Outputs of the mobile manipulator (eq. 9): the base look-ahead point with the arm joint
//! angles, or with the end-effector position (task space).

use nalgebra::SVector;
use pfaff_model::{OutputMap, Scalar};

use super::{MobileManipulator, MobileManipulatorError};

fn check_look_ahead(l: f64) -> Result<f64, MobileManipulatorError> {
    if l.is_finite() && l != 0.0 {
        Ok(l)
    } else {
        Err(MobileManipulatorError::InvalidOption {
            name: "look_ahead",
            value: l,
            requirement: "finite and non-zero (L = 0 makes D singular)",
        })
    }
}

/// `y = [x₀ + L cos φ, y₀ + L sin φ, q₁ … q_n]` (eq. 9 with the WMR's eq. 49 point): the
/// default output. Relative degree `(2, …, 2)`; `D` is nonsingular everywhere for `L ≠ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseAndJoints {
    l: f64,
}

impl BaseAndJoints {
    /// The paper's look-ahead distance, `L = 0.1 m`.
    pub const DEFAULT_LOOK_AHEAD: f64 = 0.1;

    /// The output with look-ahead distance `l` (m, finite, non-zero).
    pub fn new(l: f64) -> Result<Self, MobileManipulatorError> {
        Ok(Self {
            l: check_look_ahead(l)?,
        })
    }

    /// The look-ahead distance `L`, m.
    pub fn look_ahead(&self) -> f64 {
        self.l
    }
}

impl Default for BaseAndJoints {
    fn default() -> Self {
        Self {
            l: Self::DEFAULT_LOOK_AHEAD,
        }
    }
}

impl<const N: usize, const K: usize> OutputMap<N, K> for BaseAndJoints {
    #[inline(always)]
    fn output<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, K> {
        const { assert!(K + 1 == N, "K = N - 1 outputs") };
        let (s, c) = q[2].sin_cos();
        let l = T::from(self.l);
        let mut y = SVector::<T, K>::zeros();
        y[0] = q[0] + l * c;
        y[1] = q[1] + l * s;
        for a in 0..N - 3 {
            y[2 + a] = q[3 + a];
        }
        y
    }
}

/// Task space: `y = [x₀ + L cos φ, y₀ + L sin φ, p_E (3), q₄ … q_n]`, `p_E` the end-effector
/// link's origin in the world frame; square for `n ≥ 3` arm joints. `D` is singular where the
/// end-effector position Jacobian of the first three arm joints (with the base) loses rank.
#[derive(Debug, Clone, Copy)]
pub struct TaskSpace<'a, const N: usize, const K: usize, const NF: usize> {
    robot: &'a MobileManipulator<N, K, NF>,
    l: f64,
    link: usize,
}

impl<'a, const N: usize, const K: usize, const NF: usize> TaskSpace<'a, N, K, NF> {
    /// The task-space output of `robot` with look-ahead `l` and end-effector link `link`
    /// (`None`: the only link whose name contains `end_effector`, else the child link of the
    /// last arm joint).
    pub fn new(
        robot: &'a MobileManipulator<N, K, NF>,
        l: f64,
        link: Option<&str>,
    ) -> Result<Self, MobileManipulatorError> {
        let l = check_look_ahead(l)?;
        if N < 6 {
            return Err(MobileManipulatorError::ArmSize {
                expected: 3,
                found: N - 3,
                names: robot.arm_joints().to_vec(),
            });
        }
        let index = robot.end_effector_link(link)?;
        Ok(Self {
            robot,
            l,
            link: index,
        })
    }

    /// The end-effector link's index in the tree.
    pub fn link(&self) -> usize {
        self.link
    }
}

impl<const N: usize, const K: usize, const NF: usize> OutputMap<N, K> for TaskSpace<'_, N, K, NF> {
    #[inline(always)]
    fn output<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, K> {
        const { assert!(K + 1 == N, "K = N - 1 outputs") };
        let (s, c) = q[2].sin_cos();
        let l = T::from(self.l);
        let p = self
            .robot
            .tree()
            .link_position(&self.robot.full_configuration(q), self.link);
        let mut y = SVector::<T, K>::zeros();
        y[0] = q[0] + l * c;
        y[1] = q[1] + l * s;
        y[2] = p[0];
        y[3] = p[1];
        y[4] = p[2];
        for a in 3..N - 3 {
            y[2 + a] = q[3 + a];
        }
        y
    }
}
