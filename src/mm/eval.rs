//! `pfaff eval --robot mobile-manipulator`: the model and Lie-derivative quantities at one
//! state, by the fully general AD route (`Reduced` + `lie_derivatives`, eqs. 5–12).

use nalgebra::SVector;
use pfaff_control::{Reduced, lie_derivatives, reduced_matrices};
use pfaff_model::{DirectTorque, OnConfiguration, split_state};
use pfaff_robots::mobile_manipulator::{BaseAndJoints, MobileManipulator};
use serde::Serialize;

use crate::Error;

/// The JSON of `pfaff eval --robot mobile-manipulator` (matrices as arrays of rows).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[expect(non_snake_case, reason = "the keys are the paper's symbols")]
pub struct MmEvalReport {
    /// `x = [q; v]` names.
    pub state_names: Vec<String>,
    /// `u` names (direct joint torques).
    pub input_names: Vec<String>,
    /// `h(x)` (eq. 9): look-ahead point, arm joint angles.
    pub h: Vec<f64>,
    /// `L_f h` (eq. 11).
    pub Lf_h: Vec<f64>,
    /// `L_f²h` (eq. 11).
    pub Lf2_h: Vec<f64>,
    /// `D = L_g L_f h` (eq. 12).
    pub D: Vec<Vec<f64>>,
    /// `M₂ = Sᵀ M S` (eq. 7).
    pub M2: Vec<Vec<f64>>,
}

fn rows<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

/// The report at `x` (length `N + K`) with look-ahead `look_ahead`.
pub fn mm_eval_report<const N: usize, const K: usize, const NF: usize, const NX: usize>(
    robot: &MobileManipulator<N, K, NF>,
    x: &[f64],
    look_ahead: f64,
) -> Result<MmEvalReport, Error> {
    if x.len() != NX {
        return Err(Error::InvalidArgument {
            what: "--state".into(),
            reason: format!(
                "{} values given, the robot's state has {NX}: {}",
                x.len(),
                robot.state_names().join(",")
            ),
        });
    }
    let x = SVector::<f64, NX>::from_column_slice(x);
    let output = BaseAndJoints::new(look_ahead)?;
    let sys = Reduced::new(robot, &DirectTorque);
    let lie = lie_derivatives::<_, _, NX, K, K>(&sys, &OnConfiguration::<_, N>(&output), &x)?;
    let (q, v) = split_state::<f64, N, K, NX>(&x);
    let rm = reduced_matrices::<f64, _, _, N, 1, K>(robot, &DirectTorque, &q, &v);
    Ok(MmEvalReport {
        state_names: robot.state_names(),
        input_names: robot.input_names(),
        h: lie.h.iter().copied().collect(),
        Lf_h: lie.lie_f_h.iter().copied().collect(),
        Lf2_h: lie.lie_f2_h.iter().copied().collect(),
        D: rows(&lie.decoupling),
        M2: rows(&rm.m2),
    })
}
