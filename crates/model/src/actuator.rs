//! Actuators, eq. (6): the DC motor `τ = k₁ u_a − k₂ X v`, and direct torque input.

use nalgebra::{SMatrix, SVector};

use crate::ModelError;

/// An actuator linear in its input and in the pseudo-velocities: `τ = K_u u_a − K_v v`.
///
/// This is the form of eq. (6); the reduction (7) then reads
/// `C₂ = C₁ + B₁ K_v` and `B₂ = B₁ K_u`.
pub trait Actuator<const K: usize> {
    /// `K_u`: torque per unit input (for the DC motor `k₁ I`), `K × K`.
    fn input_gain(&self) -> SMatrix<f64, K, K>;
    /// `K_v`: torque lost per unit pseudo-velocity (for the DC motor `k₂ X`), `K × K`.
    fn velocity_gain(&self) -> SMatrix<f64, K, K>;
    /// Actuator torques `τ = K_u u_a − K_v v` (eq. 6).
    fn torque(&self, ua: &SVector<f64, K>, v: &SVector<f64, K>) -> SVector<f64, K> {
        self.input_gain() * ua - self.velocity_gain() * v
    }
}

/// DC motors with the armature inductance neglected, eq. (6): `τ = k₁ u_a − k₂ X v`.
///
/// `X` maps pseudo-velocities to shaft speeds, `shaft speeds = X v` (spec S-2, the direction
/// the formula needs). With gear ratio `N`, torque constant `K_t`, back-EMF constant `K_b` and
/// armature resistance `R_a`: `k₁ = N K_t / R_a`, `k₂ = N² K_t K_b / R_a`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor<const K: usize> {
    /// Torque constant `k₁`, in N m / V (paper: 7.2).
    k1: f64,
    /// Back-EMF damping `k₂`, in N m s / rad (paper: 2.6).
    k2: f64,
    /// `X`: pseudo-velocities to shaft speeds, rad/s per unit of `v`.
    x: SMatrix<f64, K, K>,
}

impl<const K: usize> DcMotor<K> {
    /// A DC motor bank; `k1 > 0`, `k2 ≥ 0`, `X` finite, or a [`ModelError`] naming the value.
    pub fn new(k1: f64, k2: f64, x: SMatrix<f64, K, K>) -> Result<Self, ModelError> {
        if !(k1.is_finite() && k1 > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "k1",
                value: k1,
                requirement: "finite and > 0",
            });
        }
        if !(k2.is_finite() && k2 >= 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "k2",
                value: k2,
                requirement: "finite and >= 0",
            });
        }
        if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
            return Err(ModelError::InvalidParameter {
                name: "X",
                value: *bad,
                requirement: "finite",
            });
        }
        Ok(Self { k1, k2, x })
    }
    /// `k₁`, N m / V.
    pub fn k1(&self) -> f64 {
        self.k1
    }
    /// `k₂`, N m s / rad.
    pub fn k2(&self) -> f64 {
        self.k2
    }
    /// `X`, shaft speeds per pseudo-velocity.
    pub fn shaft_map(&self) -> &SMatrix<f64, K, K> {
        &self.x
    }
    /// Shaft speeds `X v` (rad/s).
    pub fn shaft_speeds(&self, v: &SVector<f64, K>) -> SVector<f64, K> {
        self.x * v
    }
}

impl<const K: usize> Actuator<K> for DcMotor<K> {
    fn input_gain(&self) -> SMatrix<f64, K, K> {
        SMatrix::identity() * self.k1
    }
    fn velocity_gain(&self) -> SMatrix<f64, K, K> {
        self.x * self.k2
    }
}

/// Torques applied directly: `τ = u_a` (no motor dynamics).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DirectTorque;

impl<const K: usize> Actuator<K> for DirectTorque {
    fn input_gain(&self) -> SMatrix<f64, K, K> {
        SMatrix::identity()
    }
    fn velocity_gain(&self) -> SMatrix<f64, K, K> {
        SMatrix::zeros()
    }
}
