//! The whole robot's centre of mass.

use nalgebra::{SVector, Vector3};
use pfaff_model::Scalar;

use super::Multibody;
use super::kinematics::body_poses;
use super::spatial::lift_v;

impl<const NV: usize> Multibody<'_, NV> {
    /// The centre of mass of all links `c = Σ m_i c_i / Σ m_i` in the root frame (world frame
    /// for a planar root); NaN if the robot has no mass.
    pub fn center_of_mass<T: Scalar>(&self, q: &SVector<T, NV>) -> Vector3<T> {
        let poses = body_poses(self.model, q);
        let mut first = Vector3::<T>::zeros();
        for (b, p) in self.model.bodies.iter().zip(&poses) {
            if b.mass != 0.0 {
                first += (p.pos + p.rot * lift_v::<T>(&b.com)) * T::from(b.mass);
            }
        }
        first / T::from(self.model.total_mass())
    }
}
