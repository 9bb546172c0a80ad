//! `pfaff eval`: the cross-check interface. One JSON object with the model, Lie-derivative and
//! control quantities of the paper's WMR at one state, keys and conventions exactly as in the
//! spec's `wmr_reference.json` (matrices as arrays of rows).

use nalgebra::{SVector, Vector2, Vector5, Vector6};
use pfaff_control::{ControlError, Reduced, lie_derivatives, reduced_matrices};
use pfaff_model::{AtTheta, ControlAffine, OnConfiguration};
use pfaff_robots::wmr::{LookAhead, Wmr, WmrTheta};
use serde::Serialize;

use crate::json::{rows, vector};

/// The model quantities of issue 2 (true `θ`) and the estimated ones (at `θ̂`).
#[derive(Debug, Clone, Serialize)]
#[expect(non_snake_case, reason = "keys are the reference file's symbols")]
pub struct ModelReport {
    /// `M₂` (eq. 7).
    pub M2: Vec<Vec<f64>>,
    /// `C₂` (eq. 7).
    pub C2: Vec<Vec<f64>>,
    /// `B₂` (eq. 7).
    pub B2: Vec<Vec<f64>>,
    /// `f(x)` (eq. 8).
    pub f_x: Vec<f64>,
    /// `g(x)` (eq. 8), 5 × 2.
    pub g_x: Vec<Vec<f64>>,
    /// `h(q)` (eq. 49).
    pub h: Vec<f64>,
    /// `L_f h` (eq. 11).
    pub Lf_h: Vec<f64>,
    /// `L_f²h` (eq. 11).
    pub Lf2_h: Vec<f64>,
    /// `D` (eq. 12).
    pub D: Vec<Vec<f64>>,
    /// `det D`.
    pub det_D: f64,
    /// `L_f²ĥ` at `θ̂` (eq. 15).
    pub Lf2_h_hat: Vec<f64>,
    /// `D̂` at `θ̂` (eq. 15).
    pub D_hat: Vec<Vec<f64>>,
    /// `det D̂`.
    pub det_D_hat: f64,
}

/// Evaluates the model quantities of the WMR at `x` with the true `θ` of `wmr` and at `theta_hat`.
///
/// `M2`, `C2`, `B2`, `f_x`, `g_x`, `Lf2_h`, `D` come from the generic reduction of the
/// 3-coordinate model (eqs. 5–8, `Ṡ` by AD); the `_hat` values from the `θ`-parametrized model
/// at `θ̂` through the same Lie-derivative engine (eq. 15).
pub fn model_report(
    wmr: &Wmr,
    output: &LookAhead,
    x: &Vector5<f64>,
    theta_hat: &Vector6<f64>,
) -> Result<ModelReport, crate::Error> {
    pfaff_control::check_finite("theta_hat", theta_hat)?;
    let motor = wmr.params().motor()?;
    let reduced = Reduced::new(wmr, &motor);
    let q = x.fixed_rows::<3>(0).into_owned();
    let v: Vector2<f64> = x.fixed_rows::<2>(3).into_owned();
    let rm = reduced_matrices(wmr, &motor, &q, &v);
    let out = OnConfiguration(output);
    let lie = lie_derivatives(&reduced, &out, x)?;
    let f: SVector<f64, 5> = reduced.drift(x);
    let g = ControlAffine::<5, 2>::input_fields(&reduced, x);
    let model = WmrTheta::new(wmr.params());
    let at_hat = AtTheta::<_, 3, 6>::new(&model, *theta_hat);
    let lie_hat = lie_derivatives(&at_hat, &out, x)?;
    if !f.iter().chain(g.iter()).all(|v| v.is_finite()) {
        return Err(ControlError::NonFinite { what: "f(x), g(x)" }.into());
    }
    Ok(ModelReport {
        M2: rows(&rm.m2),
        C2: rows(&rm.c2),
        B2: rows(&rm.b2),
        f_x: vector(&f),
        g_x: rows(&g),
        h: vector(&lie.h),
        Lf_h: vector(&lie.lie_f_h),
        Lf2_h: vector(&lie.lie_f2_h),
        D: rows(&lie.decoupling),
        det_D: lie.decoupling.determinant(),
        Lf2_h_hat: vector(&lie_hat.lie_f2_h),
        D_hat: rows(&lie_hat.decoupling),
        det_D_hat: lie_hat.decoupling.determinant(),
    })
}
