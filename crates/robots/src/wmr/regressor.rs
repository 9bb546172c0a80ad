//! The WMR's hand-written regressor `W = J S Y` (spec S-5), for the controller and for
//! cross-checking the AD regressor.

use nalgebra::{SMatrix, SVector, Vector2};
use pfaff_model::Regressor;

use crate::wmr::closed_form::ClosedForm;
use crate::wmr::{LookAhead, WmrParams};

/// `W(x, u_a)` of spec S-5 (P6), entry by entry; `u_a = [u_R, u_L]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrRegressor {
    closed: ClosedForm,
}

impl WmrRegressor {
    /// The regressor of a robot with these motor constants and look-ahead output.
    pub fn new(params: &WmrParams, output: &LookAhead) -> Self {
        Self {
            closed: ClosedForm {
                k1: params.k1,
                k2: params.k2,
                l: output.l,
            },
        }
    }
}

impl Regressor<5, 2, 2, 6> for WmrRegressor {
    #[inline(always)]
    fn regressor(&self, x: &SVector<f64, 5>, ua: &Vector2<f64>) -> SMatrix<f64, 2, 6> {
        self.closed.regressor(x, ua)
    }
}

/// The P5 regressor `W[:, 1..5]` (spec S-4, the paper-faithful variant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrRegressorP5 {
    closed: ClosedForm,
}

impl WmrRegressorP5 {
    /// The P5 regressor of a robot with these motor constants and look-ahead output.
    pub fn new(params: &WmrParams, output: &LookAhead) -> Self {
        Self {
            closed: ClosedForm {
                k1: params.k1,
                k2: params.k2,
                l: output.l,
            },
        }
    }
}

impl Regressor<5, 2, 2, 5> for WmrRegressorP5 {
    #[inline(always)]
    fn regressor(&self, x: &SVector<f64, 5>, ua: &Vector2<f64>) -> SMatrix<f64, 2, 5> {
        self.closed
            .regressor(x, ua)
            .fixed_columns::<5>(0)
            .into_owned()
    }
}
