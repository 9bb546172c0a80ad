//! The reduced dynamics of the mobile manipulator with no AD: `M₂ = S_fᵀ M_f S_f` by the
//! composite-rigid-body algorithm and `C₂ v + G₂ = S_fᵀ RNEA(q_f, S_f v, Ṡ_f v)` by recursive
//! Newton–Euler (eqs. 5, 7 with `S_f = T S`), and the paper's controller model on it.

use nalgebra::{SMatrix, SVector};
use pfaff_model::num_dual::Dual64;
use pfaff_model::{OutputMap, ParameterizedModel, Regressor, Scalar, lift, linalg, split_state};

use super::MobileManipulator;

/// The reduced quantities of eq. (7) at `(q, v)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastDynamics<T: Scalar, const K: usize> {
    /// `M₂ = S_fᵀ M_f S_f`.
    pub m2: SMatrix<T, K, K>,
    /// `C₂ v + G₂` (with `G₂` only if gravity was asked for).
    pub bias: SVector<T, K>,
}

impl<const N: usize, const K: usize, const NF: usize> MobileManipulator<N, K, NF> {
    /// `M₂` and `C₂ v + G₂` (eq. 7) at `(q, v)` by CRBA and RNEA on the full tree.
    #[inline(always)]
    pub fn fast_dynamics<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
        gravity: bool,
    ) -> FastDynamics<T, K> {
        let tree = self.tree();
        let qf = self.full_configuration(q);
        let sf = self.full_null_space(q);
        let m2 = sf.transpose() * (tree.mass_matrix(&qf) * sf);
        // Ṡ_f v: only the base rows move, d/dt [cos φ v, sin φ v] = [−sin φ ω v, cos φ ω v].
        let (s, c) = q[2].sin_cos();
        let mut sdot_v = SVector::<T, NF>::zeros();
        sdot_v[0] = -s * v[1] * v[0];
        sdot_v[1] = c * v[1] * v[0];
        let tau = tree.inverse_dynamics(&qf, &(sf * v), &sdot_v, gravity);
        FastDynamics {
            m2,
            bias: sf.transpose() * tau,
        }
    }

    /// `B₂ = S_fᵀ E` (eq. 7, direct torque), constant: `s/r [1, ±b]` for the wheels, the
    /// identity for the arm.
    #[inline(always)]
    pub fn reduced_input(&self) -> SMatrix<f64, K, K> {
        let q = SVector::<f64, N>::zeros();
        self.full_null_space(&q).transpose() * self.input_placement()
    }

    /// `M₂⁻¹ B₂` at `q`; NaN if `M₂` is singular.
    #[inline(always)]
    pub fn nominal_input_acceleration<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, K, K> {
        let tree = self.tree();
        let sf = self.full_null_space(q);
        let m2 = sf.transpose() * (tree.mass_matrix(&self.full_configuration(q)) * sf);
        linalg::solve(&m2, &lift::<T, K, K>(&self.reduced_input()))
            .unwrap_or_else(|| SMatrix::from_element(T::from(f64::NAN)))
    }
}

/// The controller's model: per-channel input gains unknown, as
/// `pfaff_control::UnknownInputGains` (`v̇ = −M₂⁻¹ (C₂ v + G₂) + diag(θ) M₂⁻¹ B₂ u`, true
/// `θ = [1; K]`), computed with no AD. Gravity is known and included.
impl<const N: usize, const K: usize, const NF: usize> ParameterizedModel<N, K, K>
    for MobileManipulator<N, K, NF>
{
    #[inline(always)]
    fn kinematics<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        pfaff_model::PfaffianSystem::<N, 1, K>::null_space_basis(self, q)
    }

    #[inline(always)]
    fn drift_acceleration<T: Scalar>(
        &self,
        _theta: &SVector<T, K>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> SVector<T, K> {
        let fd = self.fast_dynamics(q, v, true);
        linalg::solve(&fd.m2, &fd.bias)
            .map(|a| -a)
            .unwrap_or_else(|| SVector::from_element(T::from(f64::NAN)))
    }

    #[inline(always)]
    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, K>,
        q: &SVector<T, N>,
    ) -> SMatrix<T, K, K> {
        let g = self.nominal_input_acceleration(q);
        SMatrix::from_fn(|i, j| theta[i] * g[(i, j)])
    }
}

/// The regressor of the unknown-input-gain model, `W = J S diag(M₂⁻¹ B₂ u)` (eq. 19), in
/// closed form: `∂v̇/∂θ_i` is row `i` of `M₂⁻¹ B₂ u`; `J S` from the output map by one dual
/// pass per pseudo-velocity (or handed over by the controller, which already has it).
#[derive(Debug, Clone, Copy)]
pub struct InputGainRegressor<'a, H, const N: usize, const K: usize, const NF: usize> {
    /// The robot.
    pub robot: &'a MobileManipulator<N, K, NF>,
    /// The output map `y = h(q)` (eq. 9).
    pub output: &'a H,
}

impl<H, const N: usize, const K: usize, const NF: usize, const NX: usize> Regressor<NX, K, K, K>
    for InputGainRegressor<'_, H, N, K, NF>
where
    H: OutputMap<N, K>,
{
    fn regressor(&self, x: &SVector<f64, NX>, ua: &SVector<f64, K>) -> SMatrix<f64, K, K> {
        let (q, _v) = split_state::<f64, N, K, NX>(x);
        let s = pfaff_model::PfaffianSystem::<N, 1, K>::null_space_basis(self.robot, &q);
        let mut js = SMatrix::<f64, K, K>::zeros();
        for k in 0..K {
            let qd = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(q[i], s[(i, k)]));
            js.set_column(k, &self.output.output(&qd).map(|d| d.eps));
        }
        self.regressor_with_output_jacobian(x, ua, &js)
    }

    #[inline(always)]
    fn regressor_with_output_jacobian(
        &self,
        x: &SVector<f64, NX>,
        ua: &SVector<f64, K>,
        js: &SMatrix<f64, K, K>,
    ) -> SMatrix<f64, K, K> {
        let (q, _v) = split_state::<f64, N, K, NX>(x);
        let gu = self.robot.nominal_input_acceleration(&q) * ua;
        SMatrix::from_fn(|i, j| js[(i, j)] * gu[j])
    }
}
