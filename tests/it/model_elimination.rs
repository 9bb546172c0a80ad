//! `S(q)` by elimination from `A(q)` alone ([`pfaff::model::null_space_by_elimination`], the
//! default `PfaffianSystem::null_space_basis`), against the hand-written `S(q)` of the WMR, the
//! car and the tractor with three trailers.
//!
//! Independent check: a change of pseudo-velocity basis `S' = S T` leaves the physical motion
//! unchanged, so at the same `(q, q̇)` the output `h`, `L_f h`, `L_f²h` and the decoupling
//! matrix `D = J S M₂⁻¹ Sᵀ B` (with `τ = u`) are the same. Here `T = (S_i)⁻¹`, the inverse of
//! the hand `S`'s rows of the independent coordinates, so `S' = S (S_i)⁻¹` is also an exact
//! reference for the eliminated basis itself; `Ṡ` by AD of the elimination is compared with
//! `Ṡ` of that product, differentiated through the hand-written `S` alone.

use nalgebra::{SMatrix, SVector};
use pfaff::control::{Reduced, lie_derivatives, null_space_basis_dot};
use pfaff::model::{
    DependentVelocities, DirectTorque, ModelError, OnConfiguration, OutputMap, PfaffianSystem,
    Scalar, null_space_basis_by_elimination,
};
use pfaff::robots::car::{Car, SteeredLookAhead};
use pfaff::robots::trailers::NTrailer;
use pfaff::robots::wmr::{LookAhead, Wmr};

use crate::common::assert_close;

/// A robot with its hand-written `S` hidden: everything else delegated, `S` by elimination
/// (the trait's default) with the velocities of `independent` as `v`.
struct OnlyA<'a, R, const K: usize> {
    robot: &'a R,
    independent: [usize; K],
}

impl<R, const N: usize, const M: usize, const K: usize> PfaffianSystem<N, M, K> for OnlyA<'_, R, K>
where
    R: PfaffianSystem<N, M, K>,
{
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.robot.inertia_matrix(q)
    }
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
    ) -> SMatrix<T, N, N> {
        self.robot.coriolis_matrix(q, qd)
    }
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        self.robot.input_matrix(q)
    }
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, M, N> {
        self.robot.constraint_matrix(q)
    }
    fn independent_velocities(&self) -> [usize; K] {
        self.independent
    }
}

/// `S (S_i)⁻¹` from the hand-written `S` (2 × 2 inverse in closed form).
fn reference_basis<T: Scalar, const N: usize>(
    s: &SMatrix<T, N, 2>,
    independent: &[usize; 2],
) -> SMatrix<T, N, 2> {
    let [i, j] = *independent;
    let (a, b, c, d) = (s[(i, 0)], s[(i, 1)], s[(j, 0)], s[(j, 1)]);
    let det = a * d - b * c;
    let inv = nalgebra::Matrix2::new(d, -b, -c, a) / det;
    s * inv
}

/// The checks of the module docs for one robot at a few states.
fn check<R, H, const N: usize, const M: usize, const NX: usize>(
    name: &str,
    robot: &R,
    output: &H,
    independent: [usize; 2],
    states: &[([f64; N], [f64; 2])],
) where
    R: PfaffianSystem<N, M, 2>,
    H: OutputMap<N, 2>,
{
    let only_a = OnlyA { robot, independent };
    let (hand, elim) = (
        Reduced::<_, _, N, M, 2>::new(robot, &DirectTorque),
        Reduced::<_, _, N, M, 2>::new(&only_a, &DirectTorque),
    );
    let out = OnConfiguration(output);
    for (q, v) in states {
        let q = SVector::<f64, N>::from_column_slice(q);
        let v = SVector::<f64, 2>::from_column_slice(v);
        // The basis and its time derivative along q̇ = S v.
        let s_hand = robot.null_space_basis(&q);
        let s_ref = reference_basis(&s_hand, &independent);
        let s_elim = only_a.null_space_basis(&q);
        assert_close(
            &format!("{name} S"),
            s_elim.as_slice(),
            s_ref.as_slice(),
            1e-13,
            1e-14,
        );
        let q_dot = s_hand * v;
        let v_elim = SVector::<f64, 2>::new(q_dot[independent[0]], q_dot[independent[1]]);
        let (_, sdot_elim) = null_space_basis_dot::<f64, _, N, M, 2>(&only_a, &q, &v_elim);
        // Ṡ' of S (S_i)⁻¹ along q̇, by one dual pass through the hand-written S only.
        let qd = SVector::<pfaff::model::num_dual::Dual64, N>::from_fn(|i, _| {
            pfaff::model::num_dual::Dual64::new(q[i], q_dot[i])
        });
        let sdot_ref = reference_basis(&robot.null_space_basis(&qd), &independent).map(|d| d.eps);
        assert_close(
            &format!("{name} Sdot"),
            sdot_elim.as_slice(),
            sdot_ref.as_slice(),
            1e-12,
            1e-13,
        );
        // The same motion through both bases: h, L_f h, L_f²h, D.
        let x = SVector::<f64, NX>::from_fn(|i, _| if i < N { q[i] } else { v[i - N] });
        let x_elim = SVector::<f64, NX>::from_fn(|i, _| if i < N { q[i] } else { v_elim[i - N] });
        let a = lie_derivatives::<_, _, NX, 2, 2>(&hand, &out, &x).unwrap();
        let b = lie_derivatives::<_, _, NX, 2, 2>(&elim, &out, &x_elim).unwrap();
        for (key, got, want) in [
            ("h", b.h.as_slice(), a.h.as_slice()),
            ("Lf_h", b.lie_f_h.as_slice(), a.lie_f_h.as_slice()),
            ("Lf2_h", b.lie_f2_h.as_slice(), a.lie_f2_h.as_slice()),
            ("D", b.decoupling.as_slice(), a.decoupling.as_slice()),
        ] {
            assert_close(&format!("{name} {key}"), got, want, 1e-12, 1e-12);
        }
    }
}

#[test]
fn eliminated_bases_give_the_hand_written_robots_motion() {
    // WMR q = (x, y, θ): v = (ẏ, θ̇) is independent away from θ = 0, π (A_d = −sin θ).
    let wmr = Wmr::paper();
    let states = [
        ([0.3, -0.2, 0.7], [1.2, -0.4]),
        ([-1.0, 2.0, 2.4], [-0.3, 0.9]),
    ];
    check::<_, _, 3, 1, 5>("wmr", &wmr, &LookAhead::PAPER, [1, 2], &states);
    // Car q = (x, y, θ, φ): v = (ẋ, φ̇), away from cos θ = 0 and cos φ = 0.
    let car = Car::typical();
    let look = SteeredLookAhead::new(&car, 0.3).unwrap();
    let states = [
        ([0.1, 0.4, 0.5, 0.2], [0.8, -0.5]),
        ([2.0, -1.0, -0.9, -0.35], [-0.6, 0.3]),
    ];
    check::<_, _, 4, 2, 6>("car", &car, &look, [0, 3], &states);
    // Tractor + 3 trailers, q = (x, y, θ0, θ1, θ2, θ3): v = (ẋ, θ̇0).
    let tr = NTrailer::<3, 6, 4>::typical();
    let look = tr.look_ahead(0.4);
    let states = [
        ([0.2, 0.1, 0.3, 0.1, -0.2, 0.25], [0.7, 0.2]),
        ([-0.5, 1.5, -1.1, -0.8, -1.3, -0.9], [-0.4, -0.6]),
    ];
    check::<_, _, 6, 4, 8>("trailers-3", &tr, &look, [0, 2], &states);
}

#[test]
fn dependent_velocities_that_are_not_independent_are_a_typed_error_naming_q() {
    // The WMR at θ = 0 with v = (ẏ, θ̇): the lateral constraint reads ẏ = 0 there, so ẏ cannot
    // be independent.
    let wmr = Wmr::paper();
    let q = SVector::<f64, 3>::new(1.0, 2.0, 0.0);
    let e = null_space_basis_by_elimination::<_, f64, 3, 1, 2>(&wmr, &q, &[1, 2]).unwrap_err();
    assert_eq!(
        e,
        ModelError::DependentVelocitiesSingular(Box::new(DependentVelocities {
            independent: vec![1, 2],
            dependent: vec![0],
            configuration: Some(vec![1.0, 2.0, 0.0]),
        }))
    );
    assert!(e.to_string().contains("at q = [1.0, 2.0, 0.0]"), "{e}");
    // The trait's default gives NaN there, which the engines refuse as non-finite.
    let only_a = OnlyA {
        robot: &wmr,
        independent: [1, 2],
    };
    assert!(only_a.null_space_basis(&q).iter().all(|v| v.is_nan()));
    let reduced = Reduced::<_, _, 3, 1, 2>::new(&only_a, &DirectTorque);
    let x = SVector::<f64, 5>::new(1.0, 2.0, 0.0, 0.1, 0.2);
    assert!(
        lie_derivatives::<_, _, 5, 2, 2>(&reduced, &OnConfiguration(&LookAhead::PAPER), &x)
            .is_err()
    );
}
