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
    /// The full-tree rows where the base columns of `S_f` (`v`, `ω`) are non-zero: `x`, `y`,
    /// `φ` and the two wheels. Every other column of `S_f` is a unit vector on one arm joint.
    #[inline(always)]
    fn base_rows(&self) -> [usize; 5] {
        [0, 1, 2, self.wheel_index[0], self.wheel_index[1]]
    }

    /// `M₂ = S_fᵀ M_f S_f` (eq. 7) from the block structure of `S_f`: the arm–arm block is
    /// `M_f`'s own, the base columns are `M_f` times the two sparse base columns. `O(NF + n²)`
    /// work instead of the dense `O(NF² K)` product; the same sums of the same non-zero terms.
    #[inline(always)]
    fn reduce_inertia<T: Scalar>(
        &self,
        mf: &SMatrix<T, NF, NF>,
        sf: &SMatrix<T, NF, K>,
    ) -> SMatrix<T, K, K> {
        let rows = self.base_rows();
        let u: [SVector<T, NF>; 2] = core::array::from_fn(|j| {
            SVector::from_fn(|r, _| {
                let mut acc = T::zero();
                for &s in &rows {
                    acc += mf[(r, s)] * sf[(s, j)];
                }
                acc
            })
        });
        let mut m2 = SMatrix::<T, K, K>::zeros();
        for i in 0..2 {
            for j in 0..2 {
                let mut acc = T::zero();
                for &s in &rows {
                    acc += sf[(s, i)] * u[j][s];
                }
                m2[(i, j)] = acc;
            }
        }
        for (a, &ia) in self.arm_index.iter().enumerate() {
            for j in 0..2 {
                m2[(2 + a, j)] = u[j][ia];
                m2[(j, 2 + a)] = u[j][ia];
            }
            for (b, &ib) in self.arm_index.iter().enumerate() {
                m2[(2 + a, 2 + b)] = mf[(ia, ib)];
            }
        }
        m2
    }

    /// `S_fᵀ τ` (eqs. 5, 7) from the block structure of `S_f`.
    #[inline(always)]
    fn reduce_forces<T: Scalar>(
        &self,
        sf: &SMatrix<T, NF, K>,
        tau: &SVector<T, NF>,
    ) -> SVector<T, K> {
        let rows = self.base_rows();
        let mut out = SVector::<T, K>::zeros();
        for j in 0..2 {
            let mut acc = T::zero();
            for &s in &rows {
                acc += sf[(s, j)] * tau[s];
            }
            out[j] = acc;
        }
        for (a, &ia) in self.arm_index.iter().enumerate() {
            out[2 + a] = tau[ia];
        }
        out
    }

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
        let m2 = self.reduce_inertia(&tree.mass_matrix(&qf), &sf);
        FastDynamics {
            m2,
            bias: self.reduced_bias(q, v, &qf, &sf, gravity),
        }
    }

    /// `C₂ v + G₂ = S_fᵀ RNEA(q_f, S_f v, Ṡ_f v)` (eq. 7).
    #[inline(always)]
    fn reduced_bias<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
        qf: &SVector<T, NF>,
        sf: &SMatrix<T, NF, K>,
        gravity: bool,
    ) -> SVector<T, K> {
        // Ṡ_f v: only the base rows move, d/dt [cos φ v, sin φ v] = [−sin φ ω v, cos φ ω v].
        let (s, c) = q[2].sin_cos();
        let mut sdot_v = SVector::<T, NF>::zeros();
        sdot_v[0] = -s * v[1] * v[0];
        sdot_v[1] = c * v[1] * v[0];
        let tau = self
            .tree()
            .inverse_dynamics(qf, &(sf * v), &sdot_v, gravity);
        self.reduce_forces(sf, &tau)
    }

    /// `B₂ = S_fᵀ E` (eq. 7, direct torque), constant: `s/r [1, ±b]` for the wheels, the
    /// identity for the arm.
    #[inline(always)]
    pub fn reduced_input(&self) -> SMatrix<f64, K, K> {
        // S_fᵀ E from the structure of both: E puts input w on wheel w and input 2 + a on arm
        // joint a, where S_f's entries are s/r (v), ±b s/r (ω) and 1.
        let mut b2 = SMatrix::<f64, K, K>::zeros();
        for (w, turn) in [(0, self.b), (1, -self.b)] {
            let k = self.sign[w] / self.r;
            b2[(0, w)] = k;
            b2[(1, w)] = turn * k;
        }
        for a in 0..self.arm_index.len() {
            b2[(2 + a, 2 + a)] = 1.0;
        }
        b2
    }

    /// `M₂⁻¹ B₂` at `q` (`M₂` factored as `L D Lᵀ`, SPD); NaN if `M₂` is not positive
    /// definite.
    #[inline(always)]
    pub fn nominal_input_acceleration<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, K, K> {
        let tree = self.tree();
        let sf = self.full_null_space(q);
        let m2 = self.reduce_inertia(&tree.mass_matrix(&self.full_configuration(q)), &sf);
        linalg::solve_spd(&m2, &lift::<T, K, K>(&self.reduced_input()))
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
        linalg::solve_spd(&fd.m2, &fd.bias)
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

    /// Both accelerations from one CRBA, one RNEA and one `L D Lᵀ` factorization of the SPD
    /// `M₂` (eqs. 7, 8): `a = −M₂⁻¹ (C₂ v + G₂)`, `G = diag(θ) M₂⁻¹ B₂`.
    #[inline(always)]
    fn accelerations<T: Scalar>(
        &self,
        theta: &SVector<T, K>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> (SVector<T, K>, SMatrix<T, K, K>) {
        let qf = self.full_configuration(q);
        let sf = self.full_null_space(q);
        let m2 = self.reduce_inertia(&self.tree().mass_matrix(&qf), &sf);
        let bias = self.reduced_bias(q, v, &qf, &sf, true);
        pfaff_model::input_gain_accelerations(
            theta,
            &m2,
            &bias,
            &lift::<T, K, K>(&self.reduced_input()),
        )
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
