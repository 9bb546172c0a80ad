//! The mechanical Lie engine in `f64` leaves the structural zeros of `S` out of its derivative
//! passes (`pfaff_control::lie_derivatives_mechanical`) for a model that declares
//! `INLINE_KINEMATICS` (the WMR); otherwise, and in any other scalar, it seeds every entry.
//! The two must give the same numbers: here the `f64` engine against the real parts of the
//! engine run in `Dual64` (the dense passes, in the same order), on the WMR (both
//! parametrizations), and on the mobile manipulator and the wheeled URDF robots wrapped in
//! [`Inline`] (which declares it for them, so that the sparse passes are checked on
//! kinematics with loops and solves too), at pseudo-random states and parameters. Compared exactly (`==`, so `−0 = +0`) where the model does not
//! divide; the wheeled robots' dense reduction divides, and num-dual's `Dual64` divides by
//! multiplying with the reciprocal, so there its real parts differ from `f64` by rounding and
//! the comparison is to 1e-13 of the quantity's scale.

use nalgebra::{SMatrix, SVector};
use pfaff_control::lie_derivatives_mechanical;
use pfaff_model::num_dual::{Dual64, DualStruct};
use pfaff_model::{OutputMap, ParameterizedModel, Scalar};
use pfaff_robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator4, MobileManipulatorOptions,
};
use pfaff_robots::wmr::{LookAhead, WmrParams, WmrTheta, WmrThetaP5};

use crate::wheeled_structured::Rng;

/// `model` with `INLINE_KINEMATICS` declared: the `f64` engine takes its sparse passes on it.
pub(crate) struct Inline<'a, M>(pub(crate) &'a M);

impl<M: ParameterizedModel<N, K, P>, const N: usize, const K: usize, const P: usize>
    ParameterizedModel<N, K, P> for Inline<'_, M>
{
    const INLINE_KINEMATICS: bool = true;
    fn kinematics<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        self.0.kinematics(q)
    }
    fn drift_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, P>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> SVector<T, K> {
        self.0.drift_acceleration(theta, q, v)
    }
    fn input_acceleration<T: Scalar>(
        &self,
        theta: &SVector<T, P>,
        q: &SVector<T, N>,
    ) -> SMatrix<T, K, K> {
        self.0.input_acceleration(theta, q)
    }
    fn accelerations<T: Scalar>(
        &self,
        theta: &SVector<T, P>,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> (SVector<T, K>, SMatrix<T, K, K>) {
        self.0.accelerations(theta, q, v)
    }
}

/// The `f64` engine equals the dense one (the `Dual64` run's real parts) exactly.
pub(crate) fn assert_sparse_equals_dense<
    Mdl: ParameterizedModel<N, K, P>,
    H: OutputMap<N, NY>,
    const N: usize,
    const K: usize,
    const P: usize,
    const NY: usize,
>(
    what: &str,
    tol: f64,
    model: &Mdl,
    theta: &SVector<f64, P>,
    output: &H,
    q: &SVector<f64, N>,
    v: &SVector<f64, K>,
) {
    let fast = lie_derivatives_mechanical::<f64, _, _, N, K, P, NY>(model, theta, output, q, v);
    let d = |x: &f64| Dual64::from(*x);
    let dense = lie_derivatives_mechanical::<Dual64, _, _, N, K, P, NY>(
        model,
        &theta.map(|x| d(&x)),
        output,
        &q.map(|x| d(&x)),
        &v.map(|x| d(&x)),
    );
    let at = format!("{what} at q = {q}, v = {v}, theta = {theta}");
    let same = |name: &str, a: &[f64], b: &[Dual64]| {
        let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.re().abs()));
        for (x, y) in a.iter().zip(b) {
            let y = y.re();
            assert!(
                if tol == 0.0 {
                    *x == y
                } else {
                    (x - y).abs() <= tol * scale
                },
                "{name}: {x:e} against {y:e} (dense), {at}"
            );
        }
    };
    same("h", fast.lie.h.as_slice(), dense.lie.h.as_slice());
    same(
        "Lf h",
        fast.lie.lie_f_h.as_slice(),
        dense.lie.lie_f_h.as_slice(),
    );
    same(
        "Lf2 h",
        fast.lie.lie_f2_h.as_slice(),
        dense.lie.lie_f2_h.as_slice(),
    );
    same(
        "D",
        fast.lie.decoupling.as_slice(),
        dense.lie.decoupling.as_slice(),
    );
    same("J S", fast.js.as_slice(), dense.js.as_slice());
}

#[test]
fn the_wmr_engine_without_structural_zeros_equals_the_dense_one() {
    let p = WmrParams::PAPER;
    let p6 = WmrTheta::new(&p);
    let p5 = WmrThetaP5::new(&p);
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for _ in 0..64 {
        let q = SVector::<f64, 3>::from_fn(|i, _| {
            rng.next(-20.0, 20.0) * if i == 2 { 0.3 } else { 1.0 }
        });
        let v = SVector::<f64, 2>::from_fn(|_, _| rng.next(-2.0, 2.0));
        let out = LookAhead {
            l: rng.next(0.05, 1.0),
        };
        let th6 = p.theta().map(|t| t * rng.next(0.2, 3.0));
        let th5 = SVector::<f64, 5>::from_fn(|i, _| th6[i]);
        assert_sparse_equals_dense("WMR P6", 0.0, &p6, &th6, &out, &q, &v);
        assert_sparse_equals_dense("WMR P5", 0.0, &p5, &th5, &out, &q, &v);
    }
    // On the axes, where cos φ or sin φ is an exact zero that is not structural.
    for phi in [0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::PI] {
        let q = SVector::<f64, 3>::new(1.0, -2.0, phi);
        let v = SVector::<f64, 2>::new(0.0, 0.4);
        assert_sparse_equals_dense("WMR P6", 0.0, &p6, &p.theta(), &LookAhead::PAPER, &q, &v);
    }
}

#[test]
fn the_mobile_manipulator_engine_without_structural_zeros_equals_the_dense_one() {
    let mm = MobileManipulator4::from_urdf_str(
        include_str!("../../../../data/urdf/turtlebot3_manipulation.urdf"),
        &MobileManipulatorOptions::default(),
    )
    .expect("loads");
    let out = BaseAndJoints::default();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..16 {
        let q = SVector::<f64, 7>::from_fn(|_, _| rng.next(-2.0, 2.0));
        let v = SVector::<f64, 6>::from_fn(|_, _| rng.next(-1.0, 1.0));
        let theta = SVector::<f64, 6>::from_fn(|_, _| rng.next(0.5, 1.5));
        assert_sparse_equals_dense::<_, _, 7, 6, 6, 6>(
            "mobile manipulator",
            0.0,
            &Inline(&mm),
            &theta,
            &out,
            &q,
            &v,
        );
    }
}
