//! Physical identities of the WMR as a `PfaffianSystem<3, 1, 2>` (spec S-2, S-4), with the
//! wheel-spin switch off (`kappa = 0`, the paper) and on (`kappa = 1`), at seeded random states.
//!
//! Every expected value is written out here from the spec or from mechanics (kinetic energy,
//! Lagrange's equations, projectors), or taken by central finite differences.

use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3, Vector5};
use pfaff::control::{Reduced, reduced_matrices};
use pfaff::model::num_dual::{Dual, Dual64, DualSVec64};
use pfaff::model::{
    AtTheta, ControlAffine, ModelError, OutputMap, PfaffianSystem, Scalar, check_null_space_basis,
    christoffel_coriolis, orthonormal_null_space, real_part,
};
use pfaff::robots::wmr::{LookAhead, WheelSpin, Wmr, WmrParams, WmrTheta};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SAMPLES: usize = 64;

/// The paper's robot with `kappa = 0` and with `kappa = 1`.
fn robots() -> [(&'static str, Wmr); 2] {
    let spin = WmrParams {
        wheel_spin: WheelSpin::Included,
        ..WmrParams::PAPER
    };
    [
        ("kappa=0", Wmr::paper()),
        ("kappa=1", Wmr::new(spin).unwrap()),
    ]
}

/// Seeded random `(q, q̇, v)`: `x₀, y₀ ∈ [−20, 20]`, `φ ∈ [−π, π]`, `q̇, v ∈ [−2, 2]`.
fn samples(seed: u64) -> Vec<(Vector3<f64>, Vector3<f64>, Vector2<f64>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pi = std::f64::consts::PI;
    (0..SAMPLES)
        .map(|_| {
            let q = Vector3::new(
                rng.random_range(-20.0..20.0),
                rng.random_range(-20.0..20.0),
                rng.random_range(-pi..pi),
            );
            let qd = Vector3::from_fn(|_, _| rng.random_range(-2.0..2.0));
            let v = Vector2::from_fn(|_, _| rng.random_range(-2.0..2.0));
            (q, qd, v)
        })
        .collect()
}

/// `|a − b|_∞ ≤ tol · max(1, |b|_∞)`.
fn assert_close<const R: usize, const C: usize>(
    what: &str,
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
) {
    let diff = (a - b).amax();
    let bound = tol * b.amax().max(1.0);
    assert!(
        diff <= bound,
        "{what}: |diff| {diff:e} > {bound:e}\n got {a}\n want {b}"
    );
}

/// `S(q) = [[c, 0], [s, 0], [0, 1]]` (eq. 47), written out.
fn s_of(q: &Vector3<f64>) -> SMatrix<f64, 3, 2> {
    let (s, c) = q[2].sin_cos();
    SMatrix::<f64, 3, 2>::new(c, 0.0, s, 0.0, 0.0, 1.0)
}

/// The kinetic energy of spec S-4, written out:
/// `T = ½ m (ẋ² + ẏ²) + m_C d φ̇ (ẏ c − ẋ s) + ½ I φ̇² + ½ κ I_w (θ̇_R² + θ̇_L²)` with the
/// rolling wheel rates `θ̇_R = (c ẋ + s ẏ + b φ̇)/r`, `θ̇_L = (c ẋ + s ẏ − b φ̇)/r`,
/// `m = m_C + 2 m_w`, `I = I_C + m_C d² + 2 m_w b² + 2 I_m`.
fn kinetic_energy(p: &WmrParams, q: &Vector3<f64>, qd: &Vector3<f64>) -> f64 {
    let (s, c) = q[2].sin_cos();
    let (xd, yd, phid) = (qd[0], qd[1], qd[2]);
    let m = p.m_c + 2.0 * p.m_w;
    let i = p.i_c + p.m_c * p.d * p.d + 2.0 * p.m_w * p.b * p.b + 2.0 * p.i_m;
    let kappa = match p.wheel_spin {
        WheelSpin::Neglected => 0.0,
        WheelSpin::Included => 1.0,
    };
    let th_r = (c * xd + s * yd + p.b * phid) / p.r;
    let th_l = (c * xd + s * yd - p.b * phid) / p.r;
    0.5 * m * (xd * xd + yd * yd)
        + p.m_c * p.d * phid * (yd * c - xd * s)
        + 0.5 * i * phid * phid
        + 0.5 * kappa * p.i_w * (th_r * th_r + th_l * th_l)
}

/// Central FD of `F` along `d` at `q`, step `1e-5 (1 + |q|_∞) / |d|_∞` (as in
/// `model_ad_vs_closed_form.rs`: rounding ~1e-10, truncation ~1e-10 relative).
fn fd<const R: usize, const C: usize>(
    f: impl Fn(&Vector3<f64>) -> SMatrix<f64, R, C>,
    q: &Vector3<f64>,
    d: &Vector3<f64>,
) -> SMatrix<f64, R, C> {
    let t = 1e-5 * (1.0 + q.amax()) / d.amax();
    (f(&(q + d * t)) - f(&(q - d * t))) / (2.0 * t)
}

#[test]
fn null_space_basis_annihilates_the_constraint_and_has_full_rank() {
    for (name, wmr) in robots() {
        for (q, _, _) in samples(1) {
            let a = wmr.constraint_matrix(&q);
            let s = wmr.null_space_basis(&q);
            check_null_space_basis(&a, &s, 1e-12).unwrap_or_else(|e| panic!("{name}: {e}"));
            // Full rank, independently: SᵀS = I for this S (columns orthonormal).
            assert_close(name, &(s.transpose() * s), &Matrix2::identity(), 1e-15);
            // The check can fail: a basis with the constraint normal Aᵀ as a column.
            let mut bad = s;
            bad.set_column(0, &a.transpose());
            assert!(matches!(
                check_null_space_basis(&a, &bad, 1e-12),
                Err(ModelError::NotInNullSpace { .. })
            ));
        }
    }
}

/// `orthonormal_null_space(A)` and `S` span the same plane: equal orthogonal projectors
/// `N Nᵀ = S (SᵀS)⁻¹ Sᵀ = I − Aᵀ (A Aᵀ)⁻¹ A`.
#[test]
fn orthonormal_null_space_spans_the_same_space_as_s() {
    let wmr = Wmr::paper();
    for (q, _, _) in samples(2) {
        let a = wmr.constraint_matrix(&q);
        let s = wmr.null_space_basis(&q);
        let n: SMatrix<f64, 3, 2> = orthonormal_null_space(&a, 1e-12).unwrap();
        let p_n = n * n.transpose();
        let p_s = s * (s.transpose() * s).try_inverse().unwrap() * s.transpose();
        let p_a =
            Matrix3::identity() - a.transpose() * (a * a.transpose()).try_inverse().unwrap() * a;
        assert_close("N N^T vs S projector", &p_n, &p_s, 1e-12);
        assert_close("N N^T vs I - A^+ A", &p_n, &p_a, 1e-12);
        assert_close("N^T N", &(n.transpose() * n), &Matrix2::identity(), 1e-12);
    }
}

#[test]
fn inertia_matrix_is_symmetric_positive_definite() {
    for (name, wmr) in robots() {
        for (q, _, _) in samples(3) {
            let m = wmr.inertia_matrix(&q);
            assert_eq!(m, m.transpose(), "{name}: M not symmetric");
            let eig = m.symmetric_eigenvalues();
            assert!(eig.min() > 0.0, "{name}: eigenvalues {eig}");
            assert!(m.cholesky().is_some(), "{name}");
        }
    }
}

/// `Ṁ − 2C` is skew-symmetric (Christoffel factorization), with `Ṁ = Σ_k ∂M/∂q_k q̇_k` by
/// central FD along an arbitrary `q̇`.
#[test]
fn m_dot_minus_two_c_is_skew_symmetric() {
    for (name, wmr) in robots() {
        for (q, qd, _) in samples(4) {
            let m_dot = fd(|z| wmr.inertia_matrix(z), &q, &qd);
            let n = m_dot - wmr.coriolis_matrix(&q, &qd) * 2.0;
            let scale = 1.0 + m_dot.amax();
            assert!(
                (n + n.transpose()).amax() <= 1e-7 * scale,
                "{name}: N + N^T = {}",
                n + n.transpose()
            );
            // Sanity: Ṁ itself is not zero (the FD is doing something).
            assert!(m_dot.amax() > 1e-3 * qd[2].abs(), "{name}: Mdot = {m_dot}");
        }
    }
}

/// Lagrange's equations: the Coriolis vector is `C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q`, with `Ṁ` and
/// the gradient of the kinetic energy of spec S-4 by central FD.
#[test]
fn coriolis_vector_follows_from_lagrange() {
    for (name, wmr) in robots() {
        let p = *wmr.params();
        for (q, qd, _) in samples(5) {
            let m_dot = fd(|z| wmr.inertia_matrix(z), &q, &qd);
            let t_of_q = |z: &Vector3<f64>| SMatrix::<f64, 1, 1>::new(kinetic_energy(&p, z, &qd));
            let grad = Vector3::from_fn(|k, _| fd(t_of_q, &q, &Vector3::ith(k, 1.0))[0]);
            let want = m_dot * qd - grad;
            assert_close(name, &(wmr.coriolis_matrix(&q, &qd) * qd), &want, 1e-7);
        }
    }
}

/// `½ q̇ᵀ M q̇` is the kinetic energy of spec S-4 on `q̇ = S v`; for an arbitrary `q̇` too,
/// since `M` is the Hessian of `T` with the wheel rates defined by rolling.
#[test]
fn quadratic_form_of_m_is_the_kinetic_energy() {
    for (name, wmr) in robots() {
        let p = *wmr.params();
        for (q, qd_any, v) in samples(6) {
            let m = wmr.inertia_matrix(&q);
            let qd = s_of(&q) * v;
            for (which, qd) in [("S v", qd), ("arbitrary", qd_any)] {
                let t = kinetic_energy(&p, &q, &qd);
                let quad = 0.5 * (qd.transpose() * m * qd)[0];
                assert!(
                    (quad - t).abs() <= 1e-12 * t.abs().max(1.0),
                    "{name} {which}: {quad} vs {t}"
                );
            }
        }
    }
}

/// Eq. (48) as reconstructed in spec S-4: `M₂ = diag(m̄, Ī)`, `C₂ = [[2k₂/r², −m_C d ω],
/// [m_C d ω, 2b²k₂/r²]]`, `B₂ = (k₁/r)[[1, 1], [b, −b]]`, from the generic reduction.
#[test]
fn reduced_matrices_are_those_of_eq_48() {
    for (name, wmr) in robots() {
        let p = *wmr.params();
        let kappa = if name == "kappa=1" { 1.0 } else { 0.0 };
        let m = p.m_c + 2.0 * p.m_w;
        let i = p.i_c + p.m_c * p.d * p.d + 2.0 * p.m_w * p.b * p.b + 2.0 * p.i_m;
        let m_bar = m + 2.0 * kappa * p.i_w / (p.r * p.r);
        let i_bar = i + 2.0 * kappa * p.b * p.b * p.i_w / (p.r * p.r);
        // The spec's numbers: kappa = 0: 38, 19.995; kappa = 1: 38.4444… = 38 + 4/9, 20.245.
        let (m_num, i_num) = if kappa == 1.0 {
            (38.0 + 4.0 / 9.0, 20.245)
        } else {
            (38.0, 19.995)
        };
        assert!(
            (m_bar - m_num).abs() < 1e-12 && (i_bar - i_num).abs() < 1e-12,
            "{name}"
        );
        let motor = p.motor().unwrap();
        for (q, _, v) in samples(7) {
            let rm = reduced_matrices(&wmr, &motor, &q, &v);
            let w = v[1];
            let (r, b, k1, k2, mcd) = (p.r, p.b, p.k1, p.k2, p.m_c * p.d);
            let m2 = Matrix2::new(m_bar, 0.0, 0.0, i_bar);
            let c2 = Matrix2::new(
                2.0 * k2 / (r * r),
                -mcd * w,
                mcd * w,
                2.0 * b * b * k2 / (r * r),
            );
            let b2 = Matrix2::new(1.0, 1.0, b, -b) * (k1 / r);
            assert_close(&format!("{name} M2"), &rm.m2, &m2, 1e-12);
            assert_close(&format!("{name} C2"), &rm.c2, &c2, 1e-12);
            assert_close(&format!("{name} B2"), &rm.b2, &b2, 1e-12);
            assert_close(
                &format!("{name} B1"),
                &rm.b1,
                &(Matrix2::new(1.0, 1.0, b, -b) / r),
                1e-12,
            );
        }
    }
}

/// The Christoffel form of `M` equals the hand-written `C` of spec S-4 (`kappa = 0`):
/// `[[0, 0, −m_C d φ̇ c], [0, 0, −m_C d φ̇ s], [0, 0, 0]]`.
#[test]
fn christoffel_coriolis_of_m_is_the_hand_written_c() {
    let wmr = Wmr::paper();
    let p = WmrParams::PAPER;
    for (q, qd, _) in samples(8) {
        let (s, c) = q[2].sin_cos();
        let k = p.m_c * p.d * qd[2];
        let want = Matrix3::new(0.0, 0.0, -k * c, 0.0, 0.0, -k * s, 0.0, 0.0, 0.0);
        let got = christoffel_coriolis(|z: &SVector<Dual64, 3>| wmr.inertia_matrix(z), &q, &qd);
        assert_close("christoffel", &got, &want, 1e-13);
        assert_close(
            "coriolis_matrix",
            &wmr.coriolis_matrix(&q, &qd),
            &want,
            1e-13,
        );
    }
}

/// The θ-parametrized model at the true `θ` (`AtTheta` of `WmrTheta`) has the same `f` and
/// `g` as the generic reduction of `M`, `C`, `B`, `S` (`Reduced`).
#[test]
fn theta_model_at_true_theta_equals_the_reduction() {
    for (name, wmr) in robots() {
        let p = *wmr.params();
        let motor = p.motor().unwrap();
        let reduced = Reduced::new(&wmr, &motor);
        let model = WmrTheta::new(&p);
        let at = AtTheta::<_, 3, 6>::new(&model, p.theta());
        for (q, _, v) in samples(9) {
            let x = Vector5::new(q[0], q[1], q[2], v[0], v[1]);
            let (f1, f2): (Vector5<f64>, Vector5<f64>) = (reduced.drift(&x), at.drift(&x));
            assert_close(&format!("{name} f"), &f1, &f2, 1e-12);
            let g1 = ControlAffine::<5, 2>::input_fields(&reduced, &x);
            let g2 = ControlAffine::<5, 2>::input_fields(&at, &x);
            assert_close(&format!("{name} g"), &g1, &g2, 1e-12);
        }
    }
}

/// `M`, `C`, `B`, `A`, `S` and `h` at one scalar type, as real parts.
type RealParts = (
    Matrix3<f64>,
    Matrix3<f64>,
    SMatrix<f64, 3, 2>,
    SMatrix<f64, 1, 3>,
    SMatrix<f64, 3, 2>,
    Vector2<f64>,
);

fn real_parts<T: Scalar>(wmr: &Wmr, q: &SVector<T, 3>, qd: &SVector<T, 3>) -> RealParts {
    (
        real_part(&wmr.inertia_matrix(q)),
        real_part(&wmr.coriolis_matrix(q, qd)),
        real_part(&wmr.input_matrix(q)),
        real_part(&wmr.constraint_matrix(q)),
        real_part(&wmr.null_space_basis(q)),
        real_part(&LookAhead::PAPER.output(q)),
    )
}

fn assert_same<const R: usize, const C: usize>(
    what: &str,
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
) {
    for (x, y) in a.iter().zip(b.iter()) {
        assert!(
            x == y || (x - y).abs() <= 1e-15 * y.abs().max(1.0),
            "{what}: {a} vs {b}"
        );
    }
}

fn assert_same_parts(what: &str, a: &RealParts, b: &RealParts) {
    assert_same(&format!("{what} M"), &a.0, &b.0);
    assert_same(&format!("{what} C"), &a.1, &b.1);
    assert_same(&format!("{what} B"), &a.2, &b.2);
    assert_same(&format!("{what} A"), &a.3, &b.3);
    assert_same(&format!("{what} S"), &a.4, &b.4);
    assert_same(&format!("{what} h"), &a.5, &b.5);
}

/// One robot code, several scalars: `f64`, `Dual64`, `DualSVec64<3>` and `Dual<Dual64>` give
/// the same real parts; and the derivative parts are right (`∂h/∂q = J` of spec S-5,
/// `ε`-part of `M(q + ε q̇)` = `Ṁ` by FD).
#[test]
fn f64_and_dual_scalars_agree() {
    for (name, wmr) in robots() {
        for (q, qd, _) in samples(10) {
            let want = real_parts(&wmr, &q, &qd);

            let q1 = q.zip_map(&qd, Dual64::new);
            let qd1 = qd.map(|x| Dual64::new(x, 0.5));
            assert_same_parts(
                &format!("{name} Dual64"),
                &real_parts(&wmr, &q1, &qd1),
                &want,
            );
            let m_dot = fd(|z| wmr.inertia_matrix(z), &q, &qd);
            assert_close(
                &format!("{name} eps(M)"),
                &wmr.inertia_matrix(&q1).map(|d| d.eps),
                &m_dot,
                1e-7,
            );

            let q3 = SVector::<DualSVec64<3>, 3>::from_fn(|i, _| {
                DualSVec64::from_re(q[i]).derivative(i)
            });
            let qd3 = qd.map(DualSVec64::<3>::from_re);
            assert_same_parts(
                &format!("{name} DualSVec64<3>"),
                &real_parts(&wmr, &q3, &qd3),
                &want,
            );
            let h3 = LookAhead::PAPER.output(&q3);
            let jac = SMatrix::<f64, 2, 3>::from_fn(|i, j| {
                h3[i].eps.unwrap_generic(nalgebra::U3, nalgebra::U1)[j]
            });
            let (s, c) = q[2].sin_cos();
            let l = LookAhead::PAPER.l;
            assert_close(
                &format!("{name} J"),
                &jac,
                &SMatrix::<f64, 2, 3>::new(1.0, 0.0, -l * s, 0.0, 1.0, l * c),
                1e-15,
            );

            let q2 = q.map(|x| Dual::new(Dual64::new(x, 1.0), Dual64::new(0.25, -0.5)));
            let qd2 = qd.map(|x| Dual::new(Dual64::new(x, 0.3), Dual64::new(-0.7, 0.1)));
            assert_same_parts(
                &format!("{name} Dual<Dual64>"),
                &real_parts(&wmr, &q2, &qd2),
                &want,
            );
        }
    }
}
