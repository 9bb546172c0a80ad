//! The paper's differential-drive wheeled mobile robot (spec S-4, S-5; eqs. 47–52).

pub mod closed_form;
mod model;
mod params;
mod regressor;
mod theta;

pub use model::{LookAhead, Wmr};
pub use params::{WheelSpin, WmrParams};
pub use regressor::{WmrRegressor, WmrRegressorP5};
pub use theta::{WmrTheta, WmrThetaP5};
