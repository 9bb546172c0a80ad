//! The car against physics and independent derivations: the constraints from wheel-point
//! velocities, `M` from a kinetic energy written here, `Ṁ − 2C` skew, energy balance of the
//! reduced dynamics, the AD Lie derivatives against central finite differences, `det D`
//! against the hand derivation of `pfaff_robots::car`, and `f64` against dual evaluation.

use nalgebra::{Matrix2, Matrix4, SMatrix, SVector, Vector2, Vector4, Vector6};
use pfaff_control::{
    Reduced, decoupling_diagnostic, lie_derivatives, lie_derivatives_generic, reduced_matrices,
    relative_degree,
};
use pfaff_model::num_dual::{Derivative, Dual, Dual64, DualSVec64};
use pfaff_model::{
    ControlAffine, DcMotor, DirectTorque, DualNum, ModelError, OnConfiguration, OutputMap,
    PfaffianSystem, Scalar, check_null_space_basis, join_state, real_part,
};
use pfaff_robots::car::{Car, CarParams, RearLookAhead, SteeredLookAhead};
use proptest::prelude::*;

const P: CarParams = CarParams::TYPICAL;
const L: f64 = 0.2;

// ---- independent references ------------------------------------------------------------------

/// Velocity of a point `p(q)` along `q̇`, exact: `p(q + ε q̇)` with one dual number.
fn point_velocity(
    p: impl Fn(&Vector4<Dual64>) -> Vector2<Dual64>,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
) -> Vector2<f64> {
    let qe = Vector4::from_fn(|i, _| Dual64::new(q[i], qd[i]));
    p(&qe).map(|d| d.eps)
}

/// The kinetic energy written from the bodies, not from `M`:
/// `T = ½ m |Ṗ_c|² + ½ I_z θ̇² + ½ I_s (θ̇ + φ̇)²`, `P_c = (x, y) + a [cos θ, sin θ]`.
fn kinetic_energy(p: &CarParams, q: &Vector4<f64>, qd: &Vector4<f64>) -> f64 {
    let a = p.com_offset;
    let vc = point_velocity(
        |q| Vector2::new(q[0] + q[2].cos() * a, q[1] + q[2].sin() * a),
        q,
        qd,
    );
    0.5 * p.mass * vc.norm_squared()
        + 0.5 * p.yaw_inertia * qd[2] * qd[2]
        + 0.5 * p.steer_inertia * (qd[2] + qd[3]).powi(2)
}

/// `M₂` by polarization of the kinetic energy along `q̇ = S v`: `M₂_jk = E(e_j + e_k) − E(e_j) − E(e_k)`.
fn reduced_inertia_from_energy(car: &Car, q: &Vector4<f64>) -> Matrix2<f64> {
    let s = car.null_space_basis(q);
    let e = |v: Vector2<f64>| kinetic_energy(car.params(), q, &(s * v));
    Matrix2::from_fn(|j, k| {
        let (ej, ek) = (Vector2::ith(j, 1.0), Vector2::ith(k, 1.0));
        e(ej + ek) - e(ej) - e(ek)
    })
}

/// `M₂` as derived by hand in `pfaff_robots::car`: `[[m + (I_z + m a² + I_s) t²/ℓ², I_s t/ℓ], [I_s t/ℓ, I_s]]`.
fn reduced_inertia_by_hand(p: &CarParams, phi: f64) -> Matrix2<f64> {
    let t = phi.tan() / p.wheelbase;
    let j = p.yaw_inertia + p.mass * p.com_offset * p.com_offset + p.steer_inertia;
    Matrix2::new(
        p.mass + j * t * t,
        p.steer_inertia * t,
        p.steer_inertia * t,
        p.steer_inertia,
    )
}

/// `det D = L cos φ / (I_s (m cos²φ + (I_z + m a²) sin²φ / ℓ²))` (hand derivation, `K_u = I`).
fn det_d_by_hand(p: &CarParams, l: f64, phi: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let j = p.yaw_inertia + p.mass * p.com_offset * p.com_offset;
    l * c / (p.steer_inertia * (p.mass * c * c + j * s * s / (p.wheelbase * p.wheelbase)))
}

// ---- finite differences ----------------------------------------------------------------------

/// Central difference of `fun` at `x` along the frozen direction `dir`, step `eps`.
fn central<const NX: usize, const R: usize, const C: usize>(
    fun: impl Fn(&SVector<f64, NX>) -> SMatrix<f64, R, C>,
    x: &SVector<f64, NX>,
    dir: &SVector<f64, NX>,
    eps: f64,
) -> SMatrix<f64, R, C> {
    (fun(&(x + dir * eps)) - fun(&(x - dir * eps))) / (2.0 * eps)
}

/// Step and tolerance of the finite-difference checks. With `ε = 1e-5` the central difference
/// has truncation error `ε²/6 · |∂³|` ≈ 1e-10 · (derivative scale) on these states, and rounding
/// error `u |value| / ε` ≈ 1e-16 · 10 / 1e-5 = 1e-10; `1e-6` relative to the quantity's size
/// (at least 1) is four orders above both and far below the O(1) error of a wrong term.
const EPS: f64 = 1e-5;
const FD_TOL: f64 = 1e-6;

fn assert_fd<const R: usize, const C: usize>(
    what: &str,
    ad: &SMatrix<f64, R, C>,
    fd: &SMatrix<f64, R, C>,
) {
    let err = (ad - fd).amax();
    let tol = FD_TOL * ad.amax().max(1.0);
    assert!(
        err <= tol,
        "{what}: AD {ad} vs FD {fd}: max error {err:e} > {tol:e}"
    );
}

// ---- strategies ------------------------------------------------------------------------------

/// `|φ| ≤ 1.2` rad keeps `tan φ` (and the FD truncation error) moderate; the chart is `|φ| < π/2`.
fn config() -> impl Strategy<Value = Vector4<f64>> {
    (-5.0..5.0, -5.0..5.0, -3.2..3.2, -1.2..1.2f64)
        .prop_map(|(x, y, th, ph)| Vector4::new(x, y, th, ph))
}

fn velocity() -> impl Strategy<Value = Vector4<f64>> {
    (-2.0..2.0, -2.0..2.0, -1.5..1.5, -1.5..1.5f64)
        .prop_map(|(a, b, c, d)| Vector4::new(a, b, c, d))
}

fn pseudo_velocity() -> impl Strategy<Value = Vector2<f64>> {
    (-3.0..3.0, -2.0..2.0f64).prop_map(|(v, w)| Vector2::new(v, w))
}

// ---- tests -----------------------------------------------------------------------------------

#[test]
fn invalid_parameters_are_named() {
    assert!(Car::new(P).is_ok());
    let bad = |p: CarParams| match Car::new(p) {
        Err(ModelError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(
        bad(CarParams {
            wheelbase: 0.0,
            ..P
        }),
        "wheelbase"
    );
    assert_eq!(bad(CarParams { mass: -1.0, ..P }), "mass");
    assert_eq!(
        bad(CarParams {
            com_offset: f64::NAN,
            ..P
        }),
        "com_offset"
    );
    assert_eq!(
        bad(CarParams {
            yaw_inertia: 0.0,
            ..P
        }),
        "yaw_inertia"
    );
    assert_eq!(
        bad(CarParams {
            steer_inertia: f64::INFINITY,
            ..P
        }),
        "steer_inertia"
    );
    // a negative COM offset (behind the rear axle) is physical
    assert!(
        Car::new(CarParams {
            com_offset: -0.1,
            ..P
        })
        .is_ok()
    );
    assert!(SteeredLookAhead::new(&Car::typical(), f64::NAN).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `A S = 0`, `S` full rank, and the constraints mean what they say: along `q̇ = S v` the
    /// rear-axle point moves along `θ` and the front-axle point along `θ + φ` (velocities
    /// from positions, not from `A`).
    #[test]
    fn constraints_and_null_space(q in config(), v in pseudo_velocity()) {
        let car = Car::typical();
        let (a, s) = (car.constraint_matrix(&q), car.null_space_basis(&q));
        check_null_space_basis(&a, &s, 1e-12).unwrap();
        let qd = s * v;
        let wb = P.wheelbase;
        let rear = point_velocity(|q| Vector2::new(q[0], q[1]), &q, &qd);
        let front = point_velocity(|q| Vector2::new(q[0] + q[2].cos() * wb, q[1] + q[2].sin() * wb), &q, &qd);
        let lateral = |angle: f64, vel: Vector2<f64>| -angle.sin() * vel[0] + angle.cos() * vel[1];
        prop_assert!(lateral(q[2], rear).abs() < 1e-12);
        prop_assert!(lateral(q[2] + q[3], front).abs() < 1e-12 * (1.0 + front.norm()));
        // the rear speed is v_r, the steering rate is φ̇
        prop_assert!((rear.norm() - v[0].abs()).abs() < 1e-12);
        prop_assert_eq!(qd[3], v[1]);
    }

    /// `M` symmetric positive definite, `½ q̇ᵀ M q̇` = the kinetic energy of the bodies,
    /// `C` = its closed form, `Ṁ − 2C` skew-symmetric (`Ṁ` by central differences along `q̇`).
    #[test]
    fn inertia_and_coriolis(q in config(), qd in velocity()) {
        let car = Car::typical();
        let m = car.inertia_matrix(&q);
        prop_assert_eq!(m, m.transpose());
        prop_assert!(m.cholesky().is_some());
        let sym = nalgebra::SymmetricEigen::new(m);
        prop_assert!(sym.eigenvalues.min() > 0.0);
        let t = kinetic_energy(&P, &q, &qd);
        prop_assert!((0.5 * qd.dot(&(m * qd)) - t).abs() <= 1e-12 * t.max(1.0));

        let c = car.coriolis_matrix(&q, &qd);
        // Christoffel form by hand: only C₁₃ = −m a θ̇ cos θ and C₂₃ = −m a θ̇ sin θ (1-based).
        let k = P.mass * P.com_offset * qd[2];
        let mut c_hand = Matrix4::zeros();
        c_hand[(0, 2)] = -k * q[2].cos();
        c_hand[(1, 2)] = -k * q[2].sin();
        prop_assert!((c - c_hand).amax() < 1e-12 * (1.0 + k.abs()));

        let m_dot: Matrix4<f64> = central(|q| car.inertia_matrix(q), &q, &qd, EPS);
        let n = m_dot - c * 2.0;
        let skew_err = (n + n.transpose()).amax();
        prop_assert!(skew_err <= FD_TOL * m_dot.amax().max(1.0), "Ṁ − 2C not skew: {skew_err:e}");
    }

    /// The reduced matrices (eq. 7) against the kinetic energy along `q̇ = S v` and the hand
    /// derivation of `pfaff_robots::car`; `B₂ = I` for direct torques.
    #[test]
    fn reduced_matrices_match_energy(q in config(), v in pseudo_velocity()) {
        let car = Car::typical();
        let rm = reduced_matrices(&car, &DirectTorque, &q, &v);
        let m2_energy = reduced_inertia_from_energy(&car, &q);
        let m2_hand = reduced_inertia_by_hand(&P, q[3]);
        let scale = m2_hand.amax();
        prop_assert!((rm.m2 - m2_energy).amax() < 1e-12 * scale);
        prop_assert!((rm.m2 - m2_hand).amax() < 1e-12 * scale);
        prop_assert!((rm.b2 - Matrix2::identity()).amax() < 1e-15);
    }

    /// `L_f h`, `L_f²h` and `D` of the AD engine (eqs. 11–12) against central differences:
    /// `L_f h` = FD of `h` along `f`, `L_f²h` = FD of `L_f h` along `f`, `D` column `k` = FD of
    /// `L_f h` along `g_k`. Relative degree `[2, 2]` for the steered look-ahead point. Energy
    /// balance of the reduced dynamics (`E = ½ (S v)ᵀ M (S v)`, written from the bodies):
    /// `L_f E = 0` and `L_g E = vᵀ` (power `F v_r + τ_s φ̇`, since `Sᵀ B = I`).
    #[test]
    fn lie_derivatives_match_finite_differences(q in config(), v in pseudo_velocity()) {
        let car = Car::typical();
        let reduced = Reduced::new(&car, &DirectTorque);
        let x: Vector6<f64> = join_state(&q, &v);
        let f: Vector6<f64> = reduced.drift(&x);
        let g: SMatrix<f64, 6, 2> = reduced.input_fields(&x);
        let steered = SteeredLookAhead::new(&car, L).unwrap();
        let rear = RearLookAhead { l: L };
        check_output(&reduced, &steered, &x, &f, &g);
        check_output(&reduced, &rear, &x, &f, &g);
        prop_assert_eq!(relative_degree(&reduced, &OnConfiguration(&steered), &x, 1e-9).unwrap(), [2, 2]);

        let energy = |x: &Vector6<f64>| {
            let (q, v) = (x.fixed_rows::<4>(0).into_owned(), x.fixed_rows::<2>(4).into_owned());
            SMatrix::<f64, 1, 1>::new(kinetic_energy(&P, &q, &(car.null_space_basis(&q) * v)))
        };
        let e = energy(&x)[0];
        let lf_e = central(energy, &x, &f, EPS)[0];
        prop_assert!(lf_e.abs() <= FD_TOL * e.max(1.0), "L_f E = {lf_e:e}");
        for k in 0..2 {
            let lg_e = central(energy, &x, &g.column(k).into_owned(), EPS)[0];
            prop_assert!((lg_e - v[k]).abs() <= FD_TOL, "L_g{k} E = {lg_e} vs v = {}", v[k]);
        }
    }

    /// `det D` of the steered look-ahead point = the hand derivation, for direct torques and
    /// for DC motors (`K_u = k₁ I`: `det D` scales by `k₁²`; `K_v` does not enter `D`).
    #[test]
    fn det_d_matches_hand_derivation(q in config(), v in pseudo_velocity(), l in -1.0..1.0f64) {
        let car = Car::typical();
        let output = SteeredLookAhead::new(&car, l).unwrap();
        let x: Vector6<f64> = join_state(&q, &v);
        let direct = lie_derivatives(&Reduced::new(&car, &DirectTorque), &OnConfiguration(&output), &x).unwrap();
        let want = det_d_by_hand(&P, l, q[3]);
        let got = decoupling_diagnostic(&direct.decoupling).determinant;
        prop_assert!((got - want).abs() <= 1e-10 * want.abs().max(1e-3), "det D {got} vs {want}");
        let motor = DcMotor::new(3.0, 0.7, Matrix2::new(10.0, 0.0, 0.0, 5.0)).unwrap();
        let dc = lie_derivatives(&Reduced::new(&car, &motor), &OnConfiguration(&output), &x).unwrap();
        let got_dc = decoupling_diagnostic(&dc.decoupling).determinant;
        prop_assert!((got_dc - 9.0 * want).abs() <= 1e-10 * (9.0 * want).abs().max(1e-3));
    }

    /// The chassis look-ahead point: `D = w (M₂⁻¹)₁,:` with `w = [cos θ − L sin θ tan φ/ℓ,
    /// sin θ + L cos θ tan φ/ℓ]` and `M₂` from the kinetic energy: rank one at every state.
    #[test]
    fn rear_look_ahead_d_is_rank_one_everywhere(q in config(), v in pseudo_velocity(), l in -1.0..1.0f64) {
        let car = Car::typical();
        let x: Vector6<f64> = join_state(&q, &v);
        let lie = lie_derivatives(&Reduced::new(&car, &DirectTorque), &OnConfiguration(&RearLookAhead { l }), &x).unwrap();
        let (s, c) = q[2].sin_cos();
        let t = q[3].tan() / P.wheelbase;
        let w = Vector2::new(c - l * s * t, s + l * c * t);
        let m2_inv = reduced_inertia_from_energy(&car, &q).try_inverse().unwrap();
        let want = w * m2_inv.row(0);
        prop_assert!((lie.decoupling - want).amax() <= 1e-10 * want.amax());
        let diag = decoupling_diagnostic(&lie.decoupling);
        prop_assert!(diag.sigma_min <= 1e-12 * diag.sigma_max, "σ_min {} σ_max {}", diag.sigma_min, diag.sigma_max);
    }

    /// `L = 0` (the front-axle point): `D` singular at every state.
    #[test]
    fn steered_look_ahead_d_singular_at_zero_l(q in config(), v in pseudo_velocity()) {
        let car = Car::typical();
        let output = SteeredLookAhead::new(&car, 0.0).unwrap();
        let x: Vector6<f64> = join_state(&q, &v);
        let lie = lie_derivatives(&Reduced::new(&car, &DirectTorque), &OnConfiguration(&output), &x).unwrap();
        let diag = decoupling_diagnostic(&lie.decoupling);
        prop_assert!(diag.sigma_min <= 1e-12 * diag.sigma_max);
    }

    /// The robot code gives bit-identical real parts with `f64`, `Dual64` and the engine's
    /// nested `Dual<DualSVec64<3>>` (random derivative seeds).
    #[test]
    fn f64_and_dual_real_parts_identical(q in config(), qd in velocity(), seed in velocity()) {
        let car = Car::typical();
        let steered = SteeredLookAhead::new(&car, L).unwrap();
        let rear = RearLookAhead { l: L };
        let dual = |i: usize, x: &Vector4<f64>| Dual64::new(x[i], seed[i]);
        let nested = |i: usize, x: &Vector4<f64>| {
            let inner = |re: f64| DualSVec64::<3>::new(re, Derivative::some(SVector::<f64, 3>::repeat(seed[i])));
            Dual::new(inner(x[i]), inner(seed[(i + 1) % 4]))
        };
        same_real_parts(&car, &steered, &rear, &q, &qd, |x| Vector4::from_fn(|i, _| dual(i, x)));
        same_real_parts(&car, &steered, &rear, &q, &qd, |x| Vector4::from_fn(|i, _| nested(i, x)));
    }
}

/// `L_f h`, `L_f²h`, `D` against central differences (see [`EPS`], [`FD_TOL`]).
fn check_output<H: OutputMap<4, 2>>(
    reduced: &Reduced<'_, Car, DirectTorque, 4, 2, 2>,
    output: &H,
    x: &Vector6<f64>,
    f: &Vector6<f64>,
    g: &SMatrix<f64, 6, 2>,
) {
    let out = OnConfiguration(output);
    let lie = lie_derivatives(reduced, &out, x).unwrap();
    let h = |x: &Vector6<f64>| output.output(&x.fixed_rows::<4>(0).into_owned());
    let lf_h = |x: &Vector6<f64>| lie_derivatives_generic(reduced, &out, x).lie_f_h;
    assert_fd("L_f h", &lie.lie_f_h, &central(h, x, f, EPS));
    assert_fd("L_f^2 h", &lie.lie_f2_h, &central(lf_h, x, f, EPS));
    for k in 0..2 {
        let col = lie.decoupling.column(k).into_owned();
        assert_fd(
            "D column",
            &col,
            &central(lf_h, x, &g.column(k).into_owned(), EPS),
        );
    }
}

fn same_real_parts<T: Scalar>(
    car: &Car,
    steered: &SteeredLookAhead,
    rear: &RearLookAhead,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
    lift: impl Fn(&Vector4<f64>) -> Vector4<T>,
) {
    let (qt, qdt) = (lift(q), lift(qd));
    assert_eq!(real_part(&car.inertia_matrix(&qt)), car.inertia_matrix(q));
    assert_eq!(
        real_part(&car.coriolis_matrix(&qt, &qdt)),
        car.coriolis_matrix(q, qd)
    );
    assert_eq!(real_part(&car.input_matrix(&qt)), car.input_matrix(q));
    assert_eq!(
        real_part(&car.constraint_matrix(&qt)),
        car.constraint_matrix(q)
    );
    assert_eq!(
        real_part(&car.null_space_basis(&qt)),
        car.null_space_basis(q)
    );
    assert_eq!(real_part(&steered.output(&qt)), steered.output(q));
    assert_eq!(real_part(&rear.output(&qt)), rear.output(q));
}

/// `det D → 0` like `cos φ` at the edge of the chart: `det D / δ → L ℓ² / (I_s (I_z + m a²))`
/// for `φ = π/2 − δ` (hand derivation, `cos φ ≈ δ`, `sin φ ≈ 1`).
#[test]
fn steered_look_ahead_d_tends_to_singular_at_right_angle_steering() {
    let car = Car::typical();
    let output = SteeredLookAhead::new(&car, L).unwrap();
    let reduced = Reduced::new(&car, &DirectTorque);
    let limit = L * P.wheelbase * P.wheelbase / (P.steer_inertia * P.rear_axle_inertia());
    for delta in [1e-2, 1e-3, 1e-4] {
        let q = Vector4::new(0.5, -0.5, 1.0, std::f64::consts::FRAC_PI_2 - delta);
        let x: Vector6<f64> = join_state(&q, &Vector2::new(0.3, 0.1));
        let lie = lie_derivatives(&reduced, &OnConfiguration(&output), &x).unwrap();
        let ratio = decoupling_diagnostic(&lie.decoupling).determinant / delta;
        // next term of the expansion is O(δ²) relative
        assert!(
            (ratio / limit - 1.0).abs() < 10.0 * delta * delta + 1e-9,
            "δ = {delta}: {ratio} vs {limit}"
        );
    }
}
