//! A [`ParameterizedModel`] for any reduced mechanical system whose per-channel input gains are
//! unknown: `v̇ = a(q, v) + diag(θ) G(q) u` (beyond the paper).

use nalgebra::{SMatrix, SVector};
use pfaff_model::{
    Actuator, ParameterizedModel, PfaffianSystem, Scalar, StructuredReduction,
    input_gain_accelerations, linalg,
};

use crate::mechanical::reduced_velocity_inertia_bias;
use crate::{reduced_inertia_and_bias, reduced_input_acceleration};

/// The reduced dynamics (eqs. 5–8) of a [`PfaffianSystem`] with an [`Actuator`], with the
/// effectiveness of each input channel unknown: `v̇ = −M₂⁻¹ (C₂ v + G₂) + diag(θ) M₂⁻¹ B₂ u`,
/// `θ ∈ ℝᴷ` (true value `[1; K]`: e.g. an unknown battery voltage or motor constant).
///
/// Affine in `θ`, so [`crate::AdRegressor`] gives an exact `W = J S diag(M₂⁻¹ B₂ u)` and the
/// paper's adaptive controller applies to any robot with no hand-written regressor.
#[derive(Debug, Clone, Copy)]
pub struct UnknownInputGains<'a, Sys, Act, const N: usize, const M: usize, const K: usize> {
    /// The mechanical system.
    pub system: &'a Sys,
    /// Its actuators.
    pub actuator: &'a Act,
}

impl<'a, Sys, Act, const N: usize, const M: usize, const K: usize>
    UnknownInputGains<'a, Sys, Act, N, M, K>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    /// The model of `system` driven by `actuator`.
    pub fn new(system: &'a Sys, actuator: &'a Act) -> Self {
        Self { system, actuator }
    }
}

impl<Sys, Act, const N: usize, const M: usize, const K: usize>
    UnknownInputGains<'_, Sys, Act, N, M, K>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    /// The bias `C₂ v + G₂ = Sᵀ (M Ṡ v + C q̇ + G) + B̄₁ K_v v` (eq. 7) of a structured
    /// reduction; `K_v = 0` (direct torque) adds nothing, exactly, and is not multiplied out.
    #[inline(always)]
    fn bias<T: Scalar>(&self, r: &StructuredReduction<T, K>, v: &SVector<T, K>) -> SVector<T, K> {
        let kv = self.actuator.velocity_gain();
        if is_zero(&kv) {
            r.forces
        } else {
            r.forces + r.b1 * (pfaff_model::lift::<T, K, K>(&kv) * v)
        }
    }

    /// `B₂ = B̄₁ K_u` (eq. 7) of a structured reduction; `K_u = I` (direct torque) is `B̄₁`
    /// itself, exactly, and is not multiplied out.
    #[inline(always)]
    fn input<T: Scalar>(&self, r: &StructuredReduction<T, K>) -> SMatrix<T, K, K> {
        let ku = self.actuator.input_gain();
        if is_identity(&ku) {
            r.b1
        } else {
            r.b1 * pfaff_model::lift::<T, K, K>(&ku)
        }
    }
}

/// `true` if every entry of `a` is zero (a plain indexed loop: a constant `a`, as
/// [`pfaff_model::DirectTorque`]'s, folds away).
#[inline(always)]
fn is_zero<const K: usize>(a: &SMatrix<f64, K, K>) -> bool {
    let mut zero = true;
    for j in 0..K {
        for i in 0..K {
            zero &= a[(i, j)] == 0.0;
        }
    }
    zero
}

/// `true` if `a` is the identity (as [`is_zero`]).
#[inline(always)]
fn is_identity<const K: usize>(a: &SMatrix<f64, K, K>) -> bool {
    let mut identity = true;
    for j in 0..K {
        for i in 0..K {
            identity &= a[(i, j)] == if i == j { 1.0 } else { 0.0 };
        }
    }
    identity
}

impl<Sys, Act, const N: usize, const M: usize, const K: usize> ParameterizedModel<N, K, K>
    for UnknownInputGains<'_, Sys, Act, N, M, K>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
{
    fn kinematics<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        self.system.null_space_basis(q)
    }

    fn drift_acceleration<T: Scalar>(
        &self,
        _theta: &SVector<T, K>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> SVector<T, K> {
        let (m2, bias) = match self.system.structured_reduction(q, v) {
            Some(r) => {
                let bias = self.bias(&r, v);
                (r.m2, bias)
            }
            None => {
                reduced_inertia_and_bias::<T, Sys, Act, N, M, K>(self.system, self.actuator, q, v)
            }
        };
        linalg::solve_spd(&m2, &bias)
            .map(|a| -a)
            .unwrap_or_else(|| SVector::from_element(T::from(f64::NAN)))
    }

    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, K>,
        q: &SVector<T, N>,
    ) -> SMatrix<T, K, K> {
        // M₂ and B₂ only: no Ṡ, C or G.
        let g = match self.system.structured_inertia_input(q) {
            Some(r) => linalg::solve_spd(&r.m2, &self.input(&r)),
            None => {
                reduced_input_acceleration::<T, Sys, Act, N, M, K>(self.system, self.actuator, q)
            }
        }
        .unwrap_or_else(|| SMatrix::from_element(T::from(f64::NAN)));
        SMatrix::from_fn(|i, j| theta[i] * g[(i, j)])
    }

    /// Both accelerations from one reduction (`S`, `M₂`, `C₂ v + G₂`) and one `L D Lᵀ`
    /// factorization of the SPD `M₂ = Sᵀ M S` (eq. 7): `M` is evaluated once, not once per
    /// acceleration. The reduction is the robot's own where it knows the structure of `S`
    /// ([`PfaffianSystem::structured_reduction`]), else the dense one. NaN where `M₂` is not
    /// positive definite.
    #[inline(always)]
    fn accelerations<T: Scalar>(
        &self,
        theta: &SVector<T, K>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> (SVector<T, K>, SMatrix<T, K, K>) {
        if let Some(r) = self.system.structured_reduction(q, v) {
            return input_gain_accelerations(theta, &r.m2, &self.bias(&r, v), &self.input(&r));
        }
        let parts =
            reduced_velocity_inertia_bias::<T, Sys, Act, N, M, K>(self.system, self.actuator, q, v);
        let b2 = parts.b1 * pfaff_model::lift::<T, K, K>(&self.actuator.input_gain());
        input_gain_accelerations(theta, &parts.m2, &parts.bias, &b2)
    }
}
