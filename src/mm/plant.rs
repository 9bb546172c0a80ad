//! The true mobile-manipulator plant: the reduced dynamics with gravity (eqs. 5–8 with `G`),
//! input effectiveness `θ` and joint friction the controller does not know.

use nalgebra::SVector;
use pfaff_model::{linalg, split_state};
use pfaff_robots::mobile_manipulator::{FullTree, MobileManipulator};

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

impl<const N: usize, const K: usize, const NF: usize> MmPlantModel<'_, N, K, NF> {
    /// The constraint forces `λ` of eq. (1) at `(q, v)` under the input `u`, N: of the full
    /// tree ([`FullTree`]: wheel joints kept, `A` = no lateral slip (eq. 47) and the two
    /// rolling constraints), so `λ = [lateral force at the axle, longitudinal force of the
    /// right wheel, of the left wheel]`. With this plant's joint friction `F(S_f v)` and input
    /// gains: the torque that gives the plant's `diag(θ) M₂⁻¹ B₂ u` is
    /// `τ = B₂⁻¹ M₂ diag(θ) M₂⁻¹ B₂ u` (`= θ u` for a uniform θ).
    ///
    /// Not of the model with the wheel angles eliminated by the rolling map: its reduction is
    /// exact, but its `q`-space `λ` is not the physical force (docs/model.md, "Constraint forces").
    pub fn constraint_force(
        &self,
        q: &SVector<f64, N>,
        v: &SVector<f64, K>,
        u: &SVector<f64, K>,
    ) -> Result<SVector<f64, 3>, pfaff_model::ModelError> {
        let singular = || pfaff_model::ModelError::NonFinite {
            what: "M2 or B2 of the mobile manipulator",
        };
        let fd = self.robot.fast_dynamics(q, v, false);
        let b2 = self.robot.reduced_input();
        let a = linalg::solve(&fd.m2, &(b2 * u))
            .ok_or_else(singular)?
            .component_mul(&self.theta);
        let tau = linalg::solve(&b2, &(fd.m2 * a)).ok_or_else(singular)?;
        let sf = self.robot.full_null_space(q);
        let rates = sf * v;
        let friction = SVector::<f64, NF>::from_fn(|i, _| {
            self.friction[0][i] * rates[i]
                + self.friction[1][i] * (rates[i] / self.smoothing).tanh()
        });
        let full = FullTree { robot: self.robot };
        pfaff_model::constraint_forces(
            &full,
            &self.robot.full_configuration(q),
            &rates,
            &tau,
            &friction,
        )
    }
}
