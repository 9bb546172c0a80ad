//! `pfaff eval --robot car|trailers-N`: the model and Lie-derivative quantities at one state.

use nalgebra::SVector;
use pfaff_control::{ControlError, Reduced, lie_derivatives, reduced_matrices};
use pfaff_model::{ControlAffine, DcMotor, OnConfiguration};
use serde::Serialize;

use super::Vehicle;
use super::scenario::VehicleMotor;
use crate::Error;
use crate::json::{rows, vector};

/// The quantities of `pfaff eval` for a car or a tractor-trailer chain (matrices as arrays
/// of rows), of the reduced model (eqs. 5–8) with the drives `motor` and the output at
/// look-ahead `L`.
#[derive(Debug, Clone, Serialize)]
#[expect(
    non_snake_case,
    reason = "keys are the paper's symbols, as for the WMR"
)]
pub struct VehicleEvalReport {
    /// The robot.
    pub robot: String,
    /// The state entries' names, `q` then `v`.
    pub state_names: Vec<String>,
    /// The inputs' names.
    pub input_names: Vec<String>,
    /// The look-ahead distance `L`, m.
    pub look_ahead: f64,
    /// `h(q)` (eq. 9).
    pub h: Vec<f64>,
    /// `L_f h` (eq. 11).
    pub Lf_h: Vec<f64>,
    /// `L_f²h` (eq. 11).
    pub Lf2_h: Vec<f64>,
    /// `D` (eq. 12).
    pub D: Vec<Vec<f64>>,
    /// `M₂` (eq. 7).
    pub M2: Vec<Vec<f64>>,
    /// `f(x)` (eq. 8).
    pub f_x: Vec<f64>,
    /// `g(x)` (eq. 8).
    pub g_x: Vec<Vec<f64>>,
}

/// Evaluates `robot` at `x = [q; v]` (length `N + 2`).
pub fn eval_vehicle<R, const N: usize, const M: usize, const NX: usize>(
    name: &str,
    robot: &R,
    x: &[f64],
    look_ahead: f64,
    motor: &VehicleMotor,
) -> Result<VehicleEvalReport, Error>
where
    R: Vehicle<N, M>,
{
    if x.len() != NX {
        return Err(Error::InvalidArgument {
            what: "--state".into(),
            reason: format!(
                "has {} entries, {name} has {NX} ({})",
                x.len(),
                robot.state_names().join(",")
            ),
        });
    }
    let x = SVector::<f64, NX>::from_column_slice(x);
    pfaff_control::check_finite("state x", &x)?;
    let motor = DcMotor::new(
        motor.k1,
        motor.k2,
        nalgebra::Matrix2::new(motor.shaft[0], 0.0, 0.0, motor.shaft[1]),
    )?;
    let output = robot.output(look_ahead)?;
    let reduced = Reduced::new(robot, &motor);
    let q = x.fixed_rows::<N>(0).into_owned();
    let v = x.fixed_rows::<2>(N).into_owned();
    let rm = reduced_matrices(robot, &motor, &q, &v);
    let lie = lie_derivatives(&reduced, &OnConfiguration(&output), &x)?;
    let f: SVector<f64, NX> = reduced.drift(&x);
    let g = ControlAffine::<NX, 2>::input_fields(&reduced, &x);
    if !f.iter().chain(g.iter()).all(|v| v.is_finite()) {
        return Err(ControlError::NonFinite { what: "f(x), g(x)" }.into());
    }
    Ok(VehicleEvalReport {
        robot: name.into(),
        state_names: robot.state_names(),
        input_names: robot.input_names().map(String::from).to_vec(),
        look_ahead,
        h: vector(&lie.h),
        Lf_h: vector(&lie.lie_f_h),
        Lf2_h: vector(&lie.lie_f2_h),
        D: rows(&lie.decoupling),
        M2: rows(&rm.m2),
        f_x: vector(&f),
        g_x: rows(&g),
    })
}

/// [`eval_vehicle`] for a robot name (`car`, `trailers-N`), default drives.
pub fn eval_named(name: &str, x: &[f64], look_ahead: f64) -> Result<VehicleEvalReport, Error> {
    let motor = VehicleMotor::default();
    if name == "car" {
        return eval_vehicle::<_, 4, 2, 6>(
            name,
            &pfaff_robots::car::Car::typical(),
            x,
            look_ahead,
            &motor,
        );
    }
    let n = super::trailer_count(name).unwrap_or(0);
    crate::with_trailers!(
        n,
        |robot, NQ, M, NX| eval_vehicle::<_, NQ, M, NX>(name, &robot, x, look_ahead, &motor),
        Err(Error::InvalidArgument {
            what: "--robot".into(),
            reason: format!("{name:?}: expected car or trailers-N, N = 1..=10"),
        })
    )
}
