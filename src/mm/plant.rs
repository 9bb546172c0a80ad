//! The true mobile-manipulator plant: the reduced dynamics with gravity (eqs. 5–8 with `G`),
//! input effectiveness `θ` and joint friction the controller does not know.

use nalgebra::SVector;
use pfaff_model::{linalg, split_state};
use pfaff_robots::mobile_manipulator::MobileManipulator;

use crate::sim::Plant;

/// `q̇ = S v`, `v̇ = −M₂⁻¹ (C₂ v + G₂ + S_fᵀ F(S_f v)) + diag(θ) M₂⁻¹ B₂ u`, with per-joint
/// friction `F_i = c_v ω_i + c_c tanh(ω_i / ε)` on the wheels and arm joints.
#[derive(Debug, Clone, Copy)]
pub struct MmPlantModel<'a, const N: usize, const K: usize, const NF: usize> {
    /// The robot.
    pub robot: &'a MobileManipulator<N, K, NF>,
    /// True per-channel input gains `θ`.
    pub theta: SVector<f64, K>,
    /// `(c_v, c_c)` per full-tree coordinate (zero on the root coordinates).
    pub friction: [SVector<f64, NF>; 2],
    /// Smoothing speed `ε`, rad/s.
    pub smoothing: f64,
}

impl<const N: usize, const K: usize, const NF: usize, const NX: usize> Plant<NX, K>
    for MmPlantModel<'_, N, K, NF>
{
    fn derivative(&self, _t: f64, x: &SVector<f64, NX>, u: &SVector<f64, K>) -> SVector<f64, NX> {
        let (q, v) = split_state::<f64, N, K, NX>(x);
        let fd = self.robot.fast_dynamics(&q, &v, true);
        let sf = self.robot.full_null_space(&q);
        let rates = sf * v;
        let friction = SVector::<f64, NF>::from_fn(|i, _| {
            self.friction[0][i] * rates[i]
                + self.friction[1][i] * (rates[i] / self.smoothing).tanh()
        });
        let b2u = self.robot.reduced_input() * u;
        let drive = linalg::solve(&fd.m2, &b2u).map(|a| a.component_mul(&self.theta));
        let drift = linalg::solve(&fd.m2, &(fd.bias + sf.transpose() * friction));
        let v_dot = match (drive, drift) {
            (Some(a), Some(b)) => a - b,
            _ => SVector::from_element(f64::NAN),
        };
        let q_dot = pfaff_model::PfaffianSystem::<N, 1, K>::null_space_basis(self.robot, &q) * v;
        pfaff_model::join_state(&q_dot, &v_dot)
    }
}
