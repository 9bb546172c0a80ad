//! Known generalized forces `G(q, q̇)` of eq. (1) extended (`M q̈ + C q̇ + G + d = B τ − Aᵀλ`)
//! through the reduction, both Lie engines, `UnknownInputGains`, the AD regressor and the plant,
//! on the paper's WMR driving on a slope. The hand derivation: the ground rises along world
//! `x` at angle α, so `V = m g sin α · x₀`, `G = ∂V/∂q = [m g sin α, 0, 0]`, `G₂ = Sᵀ G =
//! [m g sin α cos φ, 0]`, and with the paper's `M₂ = diag(m, I)` (κ = 0) the slope adds
//! `Δv̇ = −g sin α cos φ` to the drift and `J S Δv̇` to `L_f²h`.

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Matrix3x2, SVector, Vector2, Vector3, Vector5};
use pfaff::control::{
    AdRegressor, Reduced, SparseAdRegressor, UnknownInputGains, lie_derivatives,
    lie_derivatives_mechanical, reduced_matrices,
};
use pfaff::model::{
    ControlAffine, DirectTorque, OnConfiguration, ParameterizedModel, PfaffianSystem, Regressor,
    Scalar,
};
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams};

const G: f64 = 9.81;
const ALPHA: f64 = 0.1;

/// The paper's WMR on the slope: every matrix delegated, `G` added.
struct Sloped(Wmr);

impl PfaffianSystem<3, 1, 2> for Sloped {
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3<T> {
        self.0.inertia_matrix(q)
    }
    fn coriolis_matrix<T: Scalar>(&self, q: &SVector<T, 3>, qd: &SVector<T, 3>) -> Matrix3<T> {
        self.0.coriolis_matrix(q, qd)
    }
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        self.0.input_matrix(q)
    }
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> nalgebra::Matrix1x3<T> {
        self.0.constraint_matrix(q)
    }
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        self.0.null_space_basis(q)
    }
    fn generalized_forces<T: Scalar>(&self, _q: &SVector<T, 3>, _qd: &SVector<T, 3>) -> Vector3<T> {
        Vector3::new(T::from(38.0 * G * ALPHA.sin()), T::zero(), T::zero())
    }
}

fn x() -> Vector5<f64> {
    Vector5::new(1.0, -2.0, 0.7, 0.8, -0.3)
}

#[test]
fn the_default_is_the_papers_form() {
    let wmr = Wmr::paper();
    let q = Vector3::new(1.0, 2.0, 0.3);
    assert_eq!(
        wmr.generalized_forces(&q, &Vector3::new(0.1, 0.2, 0.3)),
        Vector3::zeros()
    );
    let rm =
        reduced_matrices::<f64, _, _, 3, 1, 2>(&wmr, &DirectTorque, &q, &Vector2::new(1.0, 0.5));
    assert_eq!(rm.g2, Vector2::zeros());
}

#[test]
fn reduction_and_drift_carry_s_transpose_g() {
    assert_eq!(WmrParams::PAPER.m_c + 2.0 * WmrParams::PAPER.m_w, 38.0);
    let sloped = Sloped(Wmr::paper());
    let flat = Wmr::paper();
    let x = x();
    let (q, v) = (
        x.fixed_rows::<3>(0).into_owned(),
        x.fixed_rows::<2>(3).into_owned(),
    );
    let rm = reduced_matrices::<f64, _, _, 3, 1, 2>(&sloped, &DirectTorque, &q, &v);
    let phi: f64 = x[2];
    let g2 = Vector2::new(38.0 * G * ALPHA.sin() * phi.cos(), 0.0);
    assert_relative_eq!(rm.g2, g2, epsilon = 1e-12);
    let dv = Vector2::new(-G * ALPHA.sin() * phi.cos(), 0.0);
    let fs = ControlAffine::<5, 2>::drift(&Reduced::new(&sloped, &DirectTorque), &x);
    let ff = ControlAffine::<5, 2>::drift(&Reduced::new(&flat, &DirectTorque), &x);
    assert_relative_eq!((fs - ff).fixed_rows::<3>(0).into_owned(), Vector3::zeros());
    assert_relative_eq!(
        (fs - ff).fixed_rows::<2>(3).into_owned(),
        dv,
        epsilon = 1e-12
    );
    // UnknownInputGains sees it too.
    let theta = Vector2::new(1.0, 1.0);
    let a_s = UnknownInputGains::new(&sloped, &DirectTorque).drift_acceleration(&theta, &q, &v);
    let a_f = UnknownInputGains::new(&flat, &DirectTorque).drift_acceleration(&theta, &q, &v);
    assert_relative_eq!(a_s - a_f, dv, epsilon = 1e-12);
}

#[test]
fn both_lie_engines_see_the_slope() {
    let sloped = Sloped(Wmr::paper());
    let flat = Wmr::paper();
    let out = LookAhead::PAPER;
    let x = x();
    let phi: f64 = x[2];
    // J S = [[cos φ, −L sin φ], [sin φ, L cos φ]]; only v̇ changes, by −g sin α cos φ.
    let dv = -G * ALPHA.sin() * phi.cos();
    let d_lf2h = Vector2::new(phi.cos() * dv, phi.sin() * dv);
    let o = OnConfiguration::<_, 3>(&out);
    let ls =
        lie_derivatives::<_, _, 5, 2, 2>(&Reduced::new(&sloped, &DirectTorque), &o, &x).unwrap();
    let lf = lie_derivatives::<_, _, 5, 2, 2>(&Reduced::new(&flat, &DirectTorque), &o, &x).unwrap();
    assert_relative_eq!(ls.lie_f2_h - lf.lie_f2_h, d_lf2h, epsilon = 1e-10);
    assert_relative_eq!(ls.decoupling, lf.decoupling, epsilon = 1e-12);
    let (q, v) = (
        x.fixed_rows::<3>(0).into_owned(),
        x.fixed_rows::<2>(3).into_owned(),
    );
    let one = Vector2::new(1.0, 1.0);
    let ms = lie_derivatives_mechanical::<f64, _, _, 3, 2, 2, 2>(
        &UnknownInputGains::new(&sloped, &DirectTorque),
        &one,
        &out,
        &q,
        &v,
    );
    assert_relative_eq!(ms.lie.lie_f2_h, ls.lie_f2_h, epsilon = 1e-10);
    // W = J S ∂v̇/∂θ does not depend on G (G is known, not in θ): same as on flat ground.
    let u = Vector2::new(3.0, -1.0);
    let ws = AdRegressor::<_, _, 3>::new(&UnknownInputGains::new(&sloped, &DirectTorque), &out)
        .regressor(&x, &u);
    let wf = AdRegressor::<_, _, 3>::new(&UnknownInputGains::new(&flat, &DirectTorque), &out)
        .regressor(&x, &u);
    assert_relative_eq!(ws, wf, epsilon = 1e-12);
    // The sparse seeding on this factorizing model (M₂⁻¹ by a linear solve, gravity known):
    // the same W as the scalar passes.
    let wss =
        SparseAdRegressor::<_, _, 3>::new(&UnknownInputGains::new(&sloped, &DirectTorque), &out)
            .regressor(&x, &u);
    assert_relative_eq!(wss, ws, epsilon = 1e-14, max_relative = 1e-14);
}

#[test]
fn energy_balance_on_the_slope() {
    // d/dt (½ vᵀ M₂ v + V) = vᵀ B₂ τ with V = m g sin α x₀, integrated by RK4.
    let sloped = Sloped(Wmr::paper());
    let sys = Reduced::new(&sloped, &DirectTorque);
    let tau = Vector2::new(5.0, 2.0);
    let b2 = reduced_matrices::<f64, _, _, 3, 1, 2>(
        &sloped,
        &DirectTorque,
        &Vector3::zeros(),
        &Vector2::zeros(),
    )
    .b2;
    let energy = |x: &Vector5<f64>| {
        0.5 * (38.0 * x[3] * x[3] + 19.995 * x[4] * x[4]) + 38.0 * G * ALPHA.sin() * x[0]
    };
    let power = |x: &Vector5<f64>| Vector2::new(x[3], x[4]).dot(&(b2 * tau));
    let f = |x: &Vector5<f64>| sys.drift(x) + ControlAffine::<5, 2>::input_fields(&sys, x) * tau;
    let mut x = x();
    let (e0, mut work, h) = (energy(&x), 0.0, 1e-3);
    for _ in 0..2000 {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        work += (power(&x)
            + 2.0 * power(&(x + k1 * (h / 2.0)))
            + 2.0 * power(&(x + k2 * (h / 2.0)))
            + power(&(x + k3 * h)))
            * h
            / 6.0;
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    let drift = energy(&x) - e0 - work;
    assert!(drift.abs() < 1e-8 * (1.0 + work.abs()), "off by {drift:e}");
}
