//! The tractor with N on-axle trailers (N = 1, 2, 5 by property tests; all aliases 1…10 built)
//! against physics and independent derivations: wheel-point velocities from positions, `M`
//! from a kinetic energy written here, `Ṁ − 2C` skew, energy balance, the AD Lie derivatives
//! against central finite differences, `det D = L / det M₂`, and `f64` against dual evaluation.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use pfaff_control::{
    Reduced, decoupling_diagnostic, lie_derivatives, lie_derivatives_generic, reduced_matrices,
    relative_degree,
};
use pfaff_model::num_dual::{Derivative, Dual, Dual64, DualSVec64};
use pfaff_model::{
    ControlAffine, DirectTorque, ModelError, OnConfiguration, OutputMap, PfaffianSystem, Scalar,
    check_null_space_basis, join_state, real_part,
};
use pfaff_robots::trailers::{
    NTrailer, NTrailer1, NTrailer2, NTrailer3, NTrailer4, NTrailer5, NTrailer6, NTrailer7,
    NTrailer8, NTrailer9, NTrailer10, NTrailerParams, TractorParams, TrailerParams,
};
use proptest::prelude::*;

const L: f64 = 0.3;

/// Trailers that differ from one another, so that an index slip shows.
fn params<const NT: usize>() -> NTrailerParams<NT> {
    NTrailerParams {
        tractor: TractorParams {
            mass: 30.0,
            yaw_inertia: 1.5,
            com_offset: 0.2,
        },
        trailers: core::array::from_fn(|i| TrailerParams {
            hitch_length: 0.6 + 0.1 * i as f64,
            mass: 8.0 + 2.0 * i as f64,
            yaw_inertia: 0.3 + 0.05 * i as f64,
        }),
    }
}

// ---- independent references ------------------------------------------------------------------

/// Body points written from the geometry: the tractor's centre of mass `P₀ + a₀ e₀` and its
/// axle `P₀`, then each trailer axle `P_i = P_{i−1} − d_i e_i`, `e_i = [cos θ_i, sin θ_i]`.
fn points<T: Scalar, const NT: usize, const NQ: usize>(
    p: &NTrailerParams<NT>,
    q: &SVector<T, NQ>,
) -> (Vector2<T>, Vec<Vector2<T>>) {
    let heading = |i: usize| Vector2::new(q[2 + i].cos(), q[2 + i].sin());
    let p0 = Vector2::new(q[0], q[1]);
    let com = p0 + heading(0) * T::from(p.tractor.com_offset);
    let mut axles = vec![p0];
    for i in 1..=NT {
        let prev = axles[i - 1];
        axles.push(prev - heading(i) * T::from(p.trailers[i - 1].hitch_length));
    }
    (com, axles)
}

/// Velocities of those points along `q̇`, exact (one dual number).
fn point_velocities<const NT: usize, const NQ: usize>(
    p: &NTrailerParams<NT>,
    q: &SVector<f64, NQ>,
    qd: &SVector<f64, NQ>,
) -> (Vector2<f64>, Vec<Vector2<f64>>) {
    let qe = SVector::<Dual64, NQ>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
    let (com, axles) = points(p, &qe);
    (
        com.map(|d| d.eps),
        axles.iter().map(|a| a.map(|d| d.eps)).collect(),
    )
}

/// `T = ½ m₀ |Ṗ_c0|² + ½ J₀ θ̇₀² + Σ_i (½ m_i |Ṗ_i|² + ½ J_i θ̇_i²)`, from the bodies, not from `M`.
fn kinetic_energy<const NT: usize, const NQ: usize>(
    p: &NTrailerParams<NT>,
    q: &SVector<f64, NQ>,
    qd: &SVector<f64, NQ>,
) -> f64 {
    let (vc, va) = point_velocities(p, q, qd);
    let t = &p.tractor;
    let mut e = 0.5 * t.mass * vc.norm_squared() + 0.5 * t.yaw_inertia * qd[2] * qd[2];
    for (i, tr) in p.trailers.iter().enumerate() {
        e +=
            0.5 * tr.mass * va[i + 1].norm_squared() + 0.5 * tr.yaw_inertia * qd[3 + i] * qd[3 + i];
    }
    e
}

/// `M₂` by polarization of the kinetic energy along `q̇ = S v`.
fn reduced_inertia_from_energy<const NT: usize, const NQ: usize, const M: usize>(
    robot: &NTrailer<NT, NQ, M>,
    q: &SVector<f64, NQ>,
) -> Matrix2<f64> {
    let s = robot.null_space_basis(q);
    let e = |v: Vector2<f64>| kinetic_energy(robot.params(), q, &(s * v));
    Matrix2::from_fn(|j, k| {
        let (ej, ek) = (Vector2::ith(j, 1.0), Vector2::ith(k, 1.0));
        e(ej + ek) - e(ej) - e(ek)
    })
}

// ---- finite differences ----------------------------------------------------------------------

fn central<const NX: usize, const R: usize, const C: usize>(
    fun: impl Fn(&SVector<f64, NX>) -> SMatrix<f64, R, C>,
    x: &SVector<f64, NX>,
    dir: &SVector<f64, NX>,
    eps: f64,
) -> SMatrix<f64, R, C> {
    (fun(&(x + dir * eps)) - fun(&(x - dir * eps))) / (2.0 * eps)
}

/// Step and tolerance: with `ε = 1e-5` the central difference has truncation error
/// `ε²/6 · |∂³|` ≈ 1e-10 · (derivative scale) and rounding error `u |value| / ε` ≈ 1e-10 on
/// these states; `1e-6` relative to the quantity's size (at least 1) is four orders above both
/// and far below the O(1) error of a wrong term.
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

// ---- the checks, for any N -------------------------------------------------------------------

/// `q = [x, y, θ₀…θ_N]` and `q̇` from raw random numbers (enough for N = 5).
fn config<const NQ: usize>(raw: &[f64]) -> SVector<f64, NQ> {
    SVector::from_fn(|i, _| if i < 2 { 1.5 * raw[i] } else { raw[i] })
}

/// `A S = 0`, `S` full rank; along `q̇ = S v` no axle moves sideways (velocities from positions);
/// `M` SPD, `½ q̇ᵀ M q̇ = T`, `Ṁ − 2C` skew (`Ṁ` by central differences along `q̇`).
fn check_model<const NT: usize, const NQ: usize, const M: usize>(
    raw_q: &[f64],
    raw_qd: &[f64],
    v: Vector2<f64>,
) {
    let robot = NTrailer::<NT, NQ, M>::new(params()).unwrap();
    let p = robot.params();
    let (q, qd) = (config::<NQ>(raw_q), config::<NQ>(raw_qd));

    let (a, s) = (robot.constraint_matrix(&q), robot.null_space_basis(&q));
    check_null_space_basis(&a, &s, 1e-12).unwrap();
    let (_, axles) = point_velocities(p, &q, &(s * v));
    for (i, vel) in axles.iter().enumerate() {
        let lateral = -q[2 + i].sin() * vel[0] + q[2 + i].cos() * vel[1];
        assert!(
            lateral.abs() < 1e-12 * (1.0 + vel.norm()),
            "axle {i} slips: {lateral:e}"
        );
    }
    assert!(
        (axles[0].norm() - v[0].abs()).abs() < 1e-12,
        "tractor speed is v₀"
    );

    let m = robot.inertia_matrix(&q);
    assert_eq!(m, m.transpose());
    assert!(m.cholesky().is_some(), "M not positive definite");
    let t = kinetic_energy(p, &q, &qd);
    assert!(
        (0.5 * qd.dot(&(m * qd)) - t).abs() <= 1e-12 * t.max(1.0),
        "½ q̇ᵀMq̇ ≠ T"
    );

    let c = robot.coriolis_matrix(&q, &qd);
    let m_dot: SMatrix<f64, NQ, NQ> = central(|q| robot.inertia_matrix(q), &q, &qd, EPS);
    let n = m_dot - c * 2.0;
    let skew_err = (n + n.transpose()).amax();
    assert!(
        skew_err <= FD_TOL * m_dot.amax().max(1.0),
        "Ṁ − 2C not skew: {skew_err:e}"
    );
}

/// AD `L_f h`, `L_f²h`, `D` against central differences along `f` and `g_k`; relative degree
/// `[2, 2]`; `M₂` from the kinetic energy and in closed form; `det D = L / det M₂`; `B₂ = I`; energy balance
/// `L_f E = 0`, `L_g E = vᵀ`.
fn check_lie<const NT: usize, const NQ: usize, const M: usize, const NX: usize>(
    raw_q: &[f64],
    v: Vector2<f64>,
) {
    let robot = NTrailer::<NT, NQ, M>::new(params()).unwrap();
    let output = robot.look_ahead(L);
    let out = OnConfiguration(&output);
    let reduced = Reduced::new(&robot, &DirectTorque);
    let q = config::<NQ>(raw_q);
    let x: SVector<f64, NX> = join_state(&q, &v);
    let f: SVector<f64, NX> = reduced.drift(&x);
    let g: SMatrix<f64, NX, 2> = reduced.input_fields(&x);

    let lie = lie_derivatives(&reduced, &out, &x).unwrap();
    let h = |x: &SVector<f64, NX>| output.output(&x.fixed_rows::<NQ>(0).into_owned());
    let lf_h = |x: &SVector<f64, NX>| lie_derivatives_generic(&reduced, &out, x).lie_f_h;
    assert_fd("L_f h", &lie.lie_f_h, &central(h, &x, &f, EPS));
    assert_fd("L_f^2 h", &lie.lie_f2_h, &central(lf_h, &x, &f, EPS));
    for k in 0..2 {
        let col = lie.decoupling.column(k).into_owned();
        assert_fd(
            "D column",
            &col,
            &central(lf_h, &x, &g.column(k).into_owned(), EPS),
        );
    }
    assert_eq!(relative_degree(&reduced, &out, &x, 1e-9).unwrap(), [2, 2]);

    let m2 = reduced_inertia_from_energy(&robot, &q);
    let rm = reduced_matrices(&robot, &DirectTorque, &q, &v);
    assert!(
        (rm.m2 - m2).amax() <= 1e-12 * m2.amax(),
        "M₂ {} vs energy {m2}",
        rm.m2
    );
    assert!((rm.b2 - Matrix2::identity()).amax() < 1e-15);
    // the closed form of `pfaff_robots::trailers`: M₂ = diag(m_eff, J₀ + m₀ a₀²)
    let p = robot.params();
    let (mut pi, mut m_eff) = (1.0, p.tractor.mass);
    for (i, tr) in p.trailers.iter().enumerate() {
        let delta = q[2 + i] - q[3 + i];
        let yaw_rate = pi * delta.sin() / tr.hitch_length;
        pi *= delta.cos();
        m_eff += tr.mass * pi * pi + tr.yaw_inertia * yaw_rate * yaw_rate;
    }
    let j0 = p.tractor.yaw_inertia + p.tractor.mass * p.tractor.com_offset.powi(2);
    assert!(
        (m2 - Matrix2::new(m_eff, 0.0, 0.0, j0)).amax() <= 1e-12 * m2.amax(),
        "M₂ {m2} vs diag({m_eff}, {j0})"
    );
    let det = decoupling_diagnostic(&lie.decoupling).determinant;
    let want = L / (m_eff * j0);
    assert!(
        (det - want).abs() <= 1e-10 * want,
        "det D {det} vs L / (m_eff (J₀ + m₀ a₀²)) = {want}"
    );

    let energy = |x: &SVector<f64, NX>| {
        let (q, v) = (
            x.fixed_rows::<NQ>(0).into_owned(),
            x.fixed_rows::<2>(NQ).into_owned(),
        );
        SMatrix::<f64, 1, 1>::new(kinetic_energy(
            robot.params(),
            &q,
            &(robot.null_space_basis(&q) * v),
        ))
    };
    let e = energy(&x)[0];
    let lf_e = central(energy, &x, &f, EPS)[0];
    assert!(lf_e.abs() <= FD_TOL * e.max(1.0), "L_f E = {lf_e:e}");
    for k in 0..2 {
        let lg_e = central(energy, &x, &g.column(k).into_owned(), EPS)[0];
        assert!(
            (lg_e - v[k]).abs() <= FD_TOL,
            "L_g{k} E = {lg_e} vs {}",
            v[k]
        );
    }

    // L = 0: the tractor's axle point, D singular at every state
    let at_axle = lie_derivatives(&reduced, &OnConfiguration(&robot.look_ahead(0.0)), &x).unwrap();
    let diag = decoupling_diagnostic(&at_axle.decoupling);
    assert!(
        diag.sigma_min <= 1e-12 * diag.sigma_max,
        "L = 0: σ_min {}",
        diag.sigma_min
    );
}

/// Bit-identical real parts with `f64`, `Dual64` and the engine's nested `Dual<DualSVec64<3>>`.
fn check_dual<const NT: usize, const NQ: usize, const M: usize>(
    raw_q: &[f64],
    raw_qd: &[f64],
    seed: &[f64],
) {
    let robot = NTrailer::<NT, NQ, M>::new(params()).unwrap();
    let (q, qd) = (config::<NQ>(raw_q), config::<NQ>(raw_qd));
    let dual =
        |x: &SVector<f64, NQ>| SVector::<Dual64, NQ>::from_fn(|i, _| Dual64::new(x[i], seed[i]));
    let nested = |x: &SVector<f64, NQ>| {
        SVector::<Dual<DualSVec64<3>>, NQ>::from_fn(|i, _| {
            let inner = |re: f64| {
                DualSVec64::<3>::new(re, Derivative::some(SVector::<f64, 3>::repeat(seed[i])))
            };
            Dual::new(inner(x[i]), inner(seed[(i + 1) % NQ]))
        })
    };
    same_real_parts(&robot, &q, &qd, dual);
    same_real_parts(&robot, &q, &qd, nested);
}

fn same_real_parts<T: Scalar, const NT: usize, const NQ: usize, const M: usize>(
    robot: &NTrailer<NT, NQ, M>,
    q: &SVector<f64, NQ>,
    qd: &SVector<f64, NQ>,
    lift: impl Fn(&SVector<f64, NQ>) -> SVector<T, NQ>,
) {
    let (qt, qdt) = (lift(q), lift(qd));
    let out = robot.look_ahead(L);
    assert_eq!(
        real_part(&robot.inertia_matrix(&qt)),
        robot.inertia_matrix(q)
    );
    assert_eq!(
        real_part(&robot.coriolis_matrix(&qt, &qdt)),
        robot.coriolis_matrix(q, qd)
    );
    assert_eq!(real_part(&robot.input_matrix(&qt)), robot.input_matrix(q));
    assert_eq!(
        real_part(&robot.constraint_matrix(&qt)),
        robot.constraint_matrix(q)
    );
    assert_eq!(
        real_part(&robot.null_space_basis(&qt)),
        robot.null_space_basis(q)
    );
    assert_eq!(real_part(&out.output(&qt)), out.output(q));
}

// ---- tests -----------------------------------------------------------------------------------

fn raw() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-3.2..3.2f64, 8)
}

fn pseudo_velocity() -> impl Strategy<Value = Vector2<f64>> {
    (-3.0..3.0, -2.0..2.0f64).prop_map(|(v, w)| Vector2::new(v, w))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn model_identities(q in raw(), qd in raw(), v in pseudo_velocity()) {
        check_model::<1, 4, 2>(&q, &qd, v);
        check_model::<2, 5, 3>(&q, &qd, v);
        check_model::<5, 8, 6>(&q, &qd, v);
    }

    #[test]
    fn lie_derivatives_and_decoupling(q in raw(), v in pseudo_velocity()) {
        check_lie::<1, 4, 2, 6>(&q, v);
        check_lie::<2, 5, 3, 7>(&q, v);
        check_lie::<5, 8, 6, 10>(&q, v);
    }

    #[test]
    fn f64_and_dual_real_parts_identical(q in raw(), qd in raw(), seed in raw()) {
        check_dual::<1, 4, 2>(&q, &qd, &seed);
        check_dual::<2, 5, 3>(&q, &qd, &seed);
        check_dual::<5, 8, 6>(&q, &qd, &seed);
    }
}

#[test]
fn invalid_parameters_are_named() {
    let name = |p: NTrailerParams<3>| match NTrailer3::new(p) {
        Err(ModelError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    let ok = params::<3>();
    assert!(NTrailer3::new(ok).is_ok());
    let mut p = ok;
    p.tractor.mass = 0.0;
    assert_eq!(name(p), "m_0");
    let mut p = ok;
    p.tractor.yaw_inertia = -1.0;
    assert_eq!(name(p), "J_0");
    let mut p = ok;
    p.tractor.com_offset = f64::NAN;
    assert_eq!(name(p), "a_0");
    let mut p = ok;
    p.trailers[1].hitch_length = 0.0;
    assert_eq!(name(p), "d_2");
    let mut p = ok;
    p.trailers[0].mass = f64::INFINITY;
    assert_eq!(name(p), "m_1");
    let mut p = ok;
    p.trailers[2].yaw_inertia = -0.1;
    assert_eq!(name(p), "J_3");
    // point-mass trailers (J_i = 0) are allowed
    let mut p = ok;
    p.trailers[2].yaw_inertia = 0.0;
    assert!(NTrailer3::new(p).is_ok());
}

/// Aligned configuration (all headings equal, no trailer turns): by hand,
/// `M₂ = diag(m₀ + Σ m_i, J₀ + m₀ a₀²)` (the trailers add mass to the drive channel only), so
/// `det D = L / ((m₀ + Σ m_i)(J₀ + m₀ a₀²))`.
#[test]
fn aligned_configuration_by_hand() {
    let robot = NTrailer5::new(params()).unwrap();
    let q = SVector::<f64, 8>::from_column_slice(&[2.0, -1.0, 0.7, 0.7, 0.7, 0.7, 0.7, 0.7]);
    let v = Vector2::new(1.2, -0.4);
    let m_total = 30.0 + (8.0 + 10.0 + 12.0 + 14.0 + 16.0);
    let j0 = 1.5 + 30.0 * 0.2 * 0.2;
    let rm = reduced_matrices(&robot, &DirectTorque, &q, &v);
    assert!((rm.m2 - Matrix2::new(m_total, 0.0, 0.0, j0)).amax() < 1e-12 * m_total);
    let x: SVector<f64, 10> = join_state(&q, &v);
    let lie = lie_derivatives(
        &Reduced::new(&robot, &DirectTorque),
        &OnConfiguration(&robot.look_ahead(L)),
        &x,
    )
    .unwrap();
    let det = decoupling_diagnostic(&lie.decoupling).determinant;
    let want = L / (m_total * j0);
    assert!((det - want).abs() < 1e-12 * want, "{det} vs {want}");
}

/// Every alias (N = 1…10, n = 4…13) builds, satisfies `A S = 0`, and has relative degree `[2, 2]`.
#[test]
fn all_aliases_build_and_reduce() {
    macro_rules! check {
        ($($ty:ty => ($nq:literal, $nx:literal)),*) => {$({
            let robot = <$ty>::typical();
            let q = SVector::<f64, $nq>::from_fn(|i, _| 0.3 * (i as f64).sin());
            check_null_space_basis(&robot.constraint_matrix(&q), &robot.null_space_basis(&q), 1e-12).unwrap();
            let x: SVector<f64, $nx> = join_state(&q, &Vector2::new(0.5, 0.2));
            let reduced = Reduced::new(&robot, &DirectTorque);
            assert_eq!(relative_degree(&reduced, &OnConfiguration(&robot.look_ahead(L)), &x, 1e-9).unwrap(), [2, 2]);
        })*};
    }
    check!(NTrailer1 => (4, 6), NTrailer2 => (5, 7), NTrailer3 => (6, 8), NTrailer4 => (7, 9),
        NTrailer5 => (8, 10), NTrailer6 => (9, 11), NTrailer7 => (10, 12), NTrailer8 => (11, 13),
        NTrailer9 => (12, 14), NTrailer10 => (13, 15));
}

/// The trailers through the reduction's matrix route: every method forwarded, but
/// `CORIOLIS_IS_CHRISTOFFEL` left at its default `false`, so `Reduced` forms `C` by Christoffel
/// symbols (`N` passes over `M`) as it did before the `K + 1`-pass route existed.
struct MatrixRoute<S>(S);

impl<const NT: usize, const NQ: usize, const M: usize> PfaffianSystem<NQ, M, 2>
    for MatrixRoute<NTrailer<NT, NQ, M>>
{
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NQ> {
        self.0.inertia_matrix(q)
    }
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, NQ>,
        q_dot: &SVector<T, NQ>,
    ) -> SMatrix<T, NQ, NQ> {
        self.0.coriolis_matrix(q, q_dot)
    }
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, 2> {
        self.0.input_matrix(q)
    }
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, M, NQ> {
        self.0.constraint_matrix(q)
    }
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, 2> {
        self.0.null_space_basis(q)
    }
}

/// The `K + 1`-pass route of the reduction (`Sᵀ C q̇` from directional derivatives of `M`,
/// taken because the trailers declare `CORIOLIS_IS_CHRISTOFFEL`) gives the values of the
/// matrix route (`C` by Christoffel symbols, `C₂ = Sᵀ (M Ṡ + C S)`) to rounding: `M₂`, the
/// reduced bias, the drift `f(x)` of eq. (8), and `L_f h`, `L_f²h`, `D` (eqs. 11–12). Also
/// `C q̇` by `christoffel_coriolis_forces` against the Christoffel matrix times `q̇`.
fn check_routes_agree<const NT: usize, const NQ: usize, const M: usize, const NX: usize>(
    raw_q: &[f64],
    raw_qd: &[f64],
    v: Vector2<f64>,
) {
    const { assert!(<NTrailer<NT, NQ, M> as PfaffianSystem<NQ, M, 2>>::CORIOLIS_IS_CHRISTOFFEL) };
    const {
        assert!(!<MatrixRoute<NTrailer<NT, NQ, M>> as PfaffianSystem<NQ, M, 2>>::CORIOLIS_IS_CHRISTOFFEL)
    };
    let robot = NTrailer::<NT, NQ, M>::new(params()).unwrap();
    let matrix_route = MatrixRoute(robot);
    let (q, qd) = (config::<NQ>(raw_q), config::<NQ>(raw_qd));
    let rel = |a: f64, b: f64, scale: f64| (a - b).abs() / scale.max(1e-300);

    let cf = robot.coriolis_forces(&q, &qd);
    let cm = robot.coriolis_matrix(&q, &qd) * qd;
    let scale = cm.amax().max(1.0);
    for i in 0..NQ {
        assert!(
            rel(cf[i], cm[i], scale) < 1e-12,
            "C q̇[{i}]: {} vs {}",
            cf[i],
            cm[i]
        );
    }

    let (m2, bias) = pfaff_control::reduced_inertia_and_bias(&robot, &DirectTorque, &q, &v);
    let rm = reduced_matrices(&matrix_route, &DirectTorque, &q, &v);
    let want_bias = rm.c2 * v + rm.g2;
    let (ms, bs) = (rm.m2.amax(), want_bias.amax().max(1.0));
    for (a, b) in m2.iter().zip(rm.m2.iter()) {
        assert!(rel(*a, *b, ms) < 1e-12, "M₂: {a} vs {b}");
    }
    for (a, b) in bias.iter().zip(want_bias.iter()) {
        assert!(rel(*a, *b, bs) < 1e-12, "C₂ v + G₂: {a} vs {b}");
    }

    let output = robot.look_ahead(L);
    let out = OnConfiguration(&output);
    let fast = Reduced::new(&robot, &DirectTorque);
    let slow = Reduced::new(&matrix_route, &DirectTorque);
    let x: SVector<f64, NX> = join_state(&q, &v);
    let (f1, f2): (SVector<f64, NX>, SVector<f64, NX>) = (fast.drift(&x), slow.drift(&x));
    let fs = f2.amax().max(1.0);
    for i in 0..NX {
        assert!(
            rel(f1[i], f2[i], fs) < 1e-12,
            "f[{i}]: {} vs {}",
            f1[i],
            f2[i]
        );
    }
    let (l1, l2) = (
        lie_derivatives(&fast, &out, &x).unwrap(),
        lie_derivatives(&slow, &out, &x).unwrap(),
    );
    let pairs = l1
        .lie_f_h
        .iter()
        .chain(l1.lie_f2_h.iter())
        .chain(l1.decoupling.iter())
        .zip(
            l2.lie_f_h
                .iter()
                .chain(l2.lie_f2_h.iter())
                .chain(l2.decoupling.iter()),
        );
    let ls = l2.lie_f2_h.amax().max(l2.decoupling.amax()).max(1.0);
    for (a, b) in pairs {
        assert!(rel(*a, *b, ls) < 1e-12, "Lie derivatives: {a} vs {b}");
    }
}

#[test]
fn christoffel_route_equals_matrix_route() {
    let raws: [[f64; 13]; 3] = [
        [
            0.3, -1.2, 0.4, 0.1, -0.5, 0.9, -1.3, 0.2, 0.7, -0.4, 1.1, -0.8, 0.05,
        ],
        [
            -2.0, 0.5, -2.8, -2.1, -1.0, 0.3, 1.6, 2.4, 2.9, 2.0, 1.2, 0.4, -0.3,
        ],
        [
            1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
    ];
    let rates = [
        0.7, -0.3, 1.1, -0.9, 0.4, 0.25, -0.6, 0.8, -0.15, 0.5, -1.0, 0.35, 0.2,
    ];
    for (raw, v) in raws.iter().zip([
        Vector2::new(0.8, -0.4),
        Vector2::new(-1.3, 2.0),
        Vector2::new(0.0, 0.0),
    ]) {
        check_routes_agree::<1, 4, 2, 6>(raw, &rates, v);
        check_routes_agree::<3, 6, 4, 8>(raw, &rates, v);
        check_routes_agree::<10, 13, 11, 15>(raw, &rates, v);
    }
}
