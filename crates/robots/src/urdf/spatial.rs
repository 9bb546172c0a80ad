//! Rigid-body helpers for the spec S-4 aggregation: URDF rotations, poses, and mass properties
//! (rotated inertia tensors `R I Rᵀ`, parallel-axis theorem).

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The URDF rotation of an `rpy` triple: `R = Rz(yaw) Ry(pitch) Rx(roll)` (fixed axes x, y, z),
/// i.e. nalgebra's [`Rotation3::from_euler_angles`]`(roll, pitch, yaw)`.
pub(crate) fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner()
}

/// A frame `B` seen from a frame `A` (`p_A = R p_B + t`): nalgebra's rigid transform.
pub(crate) type Pose = Isometry3<f64>;

/// A URDF `<origin xyz rpy>` as the pose `parent ← child`.
pub(crate) fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(xyz)),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The rotation matrix of a pose (columns: `B`'s axes in `A`).
pub(crate) fn rotation_matrix(pose: &Pose) -> Matrix3<f64> {
    pose.rotation.to_rotation_matrix().into_inner()
}

/// `R I Rᵀ`: an inertia tensor given in frame `B`, expressed in frame `A` (`R` = `A ← B`).
pub(crate) fn rotate_inertia(rotation: &Matrix3<f64>, inertia: &Matrix3<f64>) -> Matrix3<f64> {
    rotation * inertia * rotation.transpose()
}

/// Parallel-axis (Steiner) theorem: the tensor about a point `o`, from the tensor about the
/// centre of mass, `I_o = I_C + m (|r|² E − r rᵀ)` with `r = C − o`.
pub(crate) fn parallel_axis(
    inertia_about_com: &Matrix3<f64>,
    mass: f64,
    com_minus_point: &Vector3<f64>,
) -> Matrix3<f64> {
    let r = com_minus_point;
    inertia_about_com + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * mass
}

/// A body's mass, centre of mass and inertia tensor about that centre, all in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MassProps {
    /// Mass, kg.
    pub(crate) mass: f64,
    /// Centre of mass, m.
    pub(crate) com: Vector3<f64>,
    /// Inertia tensor about `com`, kg m².
    pub(crate) inertia: Matrix3<f64>,
}

impl MassProps {
    /// No mass.
    #[cfg(test)]
    pub(crate) fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body expressed in frame `A`, given in `B`, with `pose` = `A ← B`.
    pub(crate) fn expressed_in(&self, pose: &Pose) -> Self {
        Self {
            mass: self.mass,
            com: pose.transform_point(&Point3::from(self.com)).coords,
            inertia: rotate_inertia(&rotation_matrix(pose), &self.inertia),
        }
    }

    /// The rigid union of bodies given in one frame: total mass, mass-weighted centre, and the
    /// sum of each tensor moved to the common centre by the parallel-axis theorem. A part of
    /// mass 0 adds its rotational inertia only (as in a spatial inertia of mass 0); with no mass
    /// at all the centre is the origin and the tensor the sum of the parts' tensors.
    pub(crate) fn combine<'a>(parts: impl IntoIterator<Item = &'a Self> + Clone) -> Self {
        let mass: f64 = parts.clone().into_iter().map(|p| p.mass).sum();
        let com = if mass > 0.0 {
            parts
                .clone()
                .into_iter()
                .fold(Vector3::zeros(), |acc, p| acc + p.com * p.mass)
                / mass
        } else {
            Vector3::zeros()
        };
        let inertia = parts.into_iter().fold(Matrix3::zeros(), |acc, p| {
            acc + parallel_axis(&p.inertia, p.mass, &(p.com - com))
        });
        Self { mass, com, inertia }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>) -> bool {
        (a - b).abs().max() < 1e-12
    }

    #[test]
    fn rpy_single_axes_match_hand_rotations() {
        // Roll +90°: y → z, z → −y (columns are the rotated axes).
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        assert!(close(&rpy_matrix([FRAC_PI_2, 0.0, 0.0]), &rx));
        // Pitch +90°: x → −z, z → x.
        let ry = Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
        assert!(close(&rpy_matrix([0.0, FRAC_PI_2, 0.0]), &ry));
        // Yaw +90°: x → y, y → −x.
        let rz = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!(close(&rpy_matrix([0.0, 0.0, FRAC_PI_2]), &rz));
        // Order: roll then yaw about the fixed axes, R = Rz Rx. Hand product of the two above:
        // Rz·Rx = [[0,-1,0],[1,0,0],[0,0,1]]·[[1,0,0],[0,0,-1],[0,1,0]] = [[0,0,1],[1,0,0],[0,1,0]].
        let rzx = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        assert!(close(&rpy_matrix([FRAC_PI_2, 0.0, FRAC_PI_2]), &rzx));
    }

    #[test]
    fn pose_compose_and_inverse() {
        // B is 1 m along A's x and yawed 90°; C is 2 m along B's x. C's origin in A: (1, 2, 0).
        let ab = pose_from_xyz_rpy([1.0, 0.0, 0.0], [0.0, 0.0, FRAC_PI_2]);
        let bc = pose_from_xyz_rpy([2.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
        let ac = ab * bc;
        assert!((ac.translation.vector - Vector3::new(1.0, 2.0, 0.0)).norm() < 1e-12);
        let back = ac.inverse() * ac;
        assert!(close(&rotation_matrix(&back), &Matrix3::identity()));
        assert!(back.translation.vector.norm() < 1e-12);
    }

    #[test]
    fn rotated_tensor_and_parallel_axis_by_hand() {
        // diag(1, 2, 3) rolled by 90°: the new y axis is the old −z and the new z the old y,
        // so R I Rᵀ = diag(1, 3, 2).
        let i = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        let r = rpy_matrix([FRAC_PI_2, 0.0, 0.0]);
        assert!(close(
            &rotate_inertia(&r, &i),
            &Matrix3::from_diagonal(&Vector3::new(1.0, 3.0, 2.0))
        ));
        // Point mass 2 kg offset r = (1, 2, 0) from the reference point, no own inertia:
        // m(|r|²E − r rᵀ) = 2·[[5−1, −2, 0], [−2, 5−4, 0], [0, 0, 5]]
        //                = [[8, −4, 0], [−4, 2, 0], [0, 0, 10]].
        let pa = parallel_axis(&Matrix3::zeros(), 2.0, &Vector3::new(1.0, 2.0, 0.0));
        let hand = Matrix3::new(8.0, -4.0, 0.0, -4.0, 2.0, 0.0, 0.0, 0.0, 10.0);
        assert!(close(&pa, &hand));
    }

    #[test]
    fn combine_two_point_masses_by_hand() {
        // 1 kg at x = 0 and 3 kg at x = 4: COM at x = 3; yaw inertia about it
        // 1·3² + 3·1² = 12, same about y; none about x.
        let a = MassProps {
            mass: 1.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        };
        let b = MassProps {
            mass: 3.0,
            com: Vector3::new(4.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let c = MassProps::combine(&[a, b]);
        assert_eq!(c.mass, 4.0);
        assert!((c.com - Vector3::new(3.0, 0.0, 0.0)).norm() < 1e-12);
        assert!(close(
            &c.inertia,
            &Matrix3::from_diagonal(&Vector3::new(0.0, 12.0, 12.0))
        ));
        // Massless parts change nothing; all-massless gives zero.
        let z = MassProps::zero();
        assert_eq!(MassProps::combine(&[a, b, z]), c);
        assert_eq!(MassProps::combine(&[z]), z);
        // A part of mass 0 with a tensor adds that tensor wherever it sits (no Steiner term).
        let spin = MassProps {
            mass: 0.0,
            com: Vector3::new(7.0, 0.0, 0.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)),
        };
        let with = MassProps::combine(&[a, b, spin]);
        assert_eq!((with.mass, with.com), (c.mass, c.com));
        assert!(close(&with.inertia, &(c.inertia + spin.inertia)));
        assert!(close(&MassProps::combine(&[spin]).inertia, &spin.inertia));
    }
}
