//! Constraint forces `λ` and the constrained acceleration `q̈` of eq. (1)
//! (`pfaff_model::constraint_forces`, `constrained_acceleration`) against
//!
//! * a hand derivation for the paper's WMR (below), at random states, to 1e-12;
//! * the reduced dynamics (5)–(8) of `pfaff_control::Reduced` for the WMR, the car and
//!   trailer chains: `q̈ = S v̇ + Ṡ v` with `v̇ = f_v + g_v τ − M₂⁻¹ Sᵀ d`, and `λ` recovered
//!   from eq. (1) with that `q̈`, `λ = −(A Aᵀ)⁻¹ A (M q̈ + C q̇ + d − B τ)`;
//! * the differentiated constraint `A q̈ + Ȧ q̇ = 0`, with `Ȧ` by central differences;
//! * typed errors for non-finite inputs, a massless allowed motion (`Sᵀ M S`) and a singular
//!   `A M⁻¹ Aᵀ`; a singular `M` that is definite on the allowed motions against a KKT solve.
//!
//! # λ for the WMR by hand (spec S-4, eqs. 47, 52; `kappa = 0`)
//!
//! `q = [x, y, φ]`, `s = sin φ`, `c = cos φ`, `m = m_C + 2 m_w`, `I` the yaw inertia about `P₀`,
//! `μ = m_C d`. Eq. (1) as printed, `M q̈ + C q̇ + d = B τ − Aᵀ λ`, with `A = [−s, c, 0]`
//! (so `−Aᵀ λ = λ [s, −c, 0]`), `C q̇ = [−μ c φ̇², −μ s φ̇², 0]`, `B τ = [c T/r, s T/r, b Δ/r]`,
//! `T = τ_R + τ_L`, `Δ = τ_R − τ_L`, reads row by row
//!
//! ```text
//! x:  m ẍ − μ s φ̈ − μ c φ̇² = c T/r − d_x + s λ
//! y:  m ÿ + μ c φ̈ − μ s φ̇² = s T/r − d_y − c λ
//! φ:  μ (−s ẍ + c ÿ) + I φ̈ = b Δ/r − d_φ
//! ```
//!
//! Project x, y on the left normal `n = [−s, c]` and on the heading `t = [c, s]`, with
//! `a_n = −s ẍ + c ÿ`, `a_t = c ẍ + s ÿ`, `d_n = −s d_x + c d_y`, `d_t = c d_x + s d_y`:
//!
//! ```text
//! n:  m a_n + μ φ̈ = −d_n − λ
//! t:  m a_t − μ φ̇² = T/r − d_t
//! φ:  μ a_n + I φ̈ = b Δ/r − d_φ
//! ```
//!
//! The constraint `−s ẋ + c ẏ = 0` differentiated: `a_n − φ̇ (c ẋ + s ẏ) = 0`, so with the
//! forward speed `u = c ẋ + s ẏ`, `a_n = φ̇ u`. Then
//!
//! ```text
//! φ̈ = (b Δ/r − d_φ − μ φ̇ u) / I
//! λ  = −d_n − m φ̇ u − μ φ̈ = −d_n − m φ̇ u − (μ / I)(b Δ/r − d_φ − μ φ̇ u)
//! a_t = (T/r − d_t + μ φ̇²) / m,      ẍ = c a_t − s a_n,   ÿ = s a_t + c a_n
//! ```
//!
//! With `d = 0` and no torque difference, `λ = −(m − μ²/I) φ̇ u`: the centripetal force
//! `m φ̇ u` the wheels must supply, reduced by the part the offset centre of mass takes up
//! through the yaw coupling.

use nalgebra::{SMatrix, SVector, Vector2, Vector3};
use pfaff_control::{Reduced, null_space_basis_dot};
use pfaff_model::{
    ControlAffine, DirectTorque, ModelError, PfaffianSystem, Scalar, constrained_acceleration,
    constrained_acceleration_stabilized, constraint_forces, join_state,
};
use pfaff_robots::car::Car;
use pfaff_robots::trailers::{NTrailer2, NTrailer3};
use pfaff_robots::wmr::{WheelSpin, Wmr, WmrParams};

/// A small deterministic generator (xorshift64*), uniform in `[lo, hi)`.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    fn vector<const R: usize>(&mut self, lo: f64, hi: f64) -> SVector<f64, R> {
        SVector::from_fn(|_, _| self.uniform(lo, hi))
    }
}

/// `λ` and `q̈` of the WMR by the hand derivation in the module docs.
fn wmr_by_hand(
    p: &WmrParams,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    tau: &Vector2<f64>,
    d: &Vector3<f64>,
) -> (Vector3<f64>, f64) {
    let (s, c) = q[2].sin_cos();
    let (m, i, mu) = (p.total_mass(), p.total_inertia(), p.m_c * p.d);
    let (tsum, tdiff) = (tau[0] + tau[1], tau[0] - tau[1]);
    let (d_n, d_t) = (-s * d[0] + c * d[1], c * d[0] + s * d[1]);
    let phid = qd[2];
    let u = c * qd[0] + s * qd[1];
    let a_n = phid * u;
    let phidd = (p.b * tdiff / p.r - d[2] - mu * phid * u) / i;
    let lambda = -d_n - m * phid * u - mu * phidd;
    let a_t = (tsum / p.r - d_t + mu * phid * phid) / m;
    (
        Vector3::new(c * a_t - s * a_n, s * a_t + c * a_n, phidd),
        lambda,
    )
}

#[test]
fn wmr_lambda_and_acceleration_match_the_hand_derivation() {
    let wmr = Wmr::paper();
    let p = *wmr.params();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for k in 0..200 {
        let q = rng.vector::<3>(-3.0, 3.0);
        let v = rng.vector::<2>(-2.0, 2.0);
        // Half the samples on the constraint manifold (q̇ = S v), half anywhere: the formula
        // imposes A q̈ + Ȧ q̇ = 0 either way.
        let qd = if k % 2 == 0 {
            wmr.null_space_basis(&q) * v
        } else {
            rng.vector::<3>(-2.0, 2.0)
        };
        let tau = rng.vector::<2>(-20.0, 20.0);
        let d = rng.vector::<3>(-5.0, 5.0);
        let (qdd_hand, lambda_hand) = wmr_by_hand(&p, &q, &qd, &tau, &d);
        let lambda = constraint_forces(&wmr, &q, &qd, &tau, &d).unwrap();
        let (qdd, lambda2) = constrained_acceleration(&wmr, &q, &qd, &tau, &d).unwrap();
        let scale = 1.0 + lambda_hand.abs();
        assert!(
            (lambda[0] - lambda_hand).abs() < 1e-12 * scale,
            "sample {k}: λ = {} vs hand {lambda_hand}",
            lambda[0]
        );
        assert_eq!(lambda, lambda2);
        assert!(
            (qdd - qdd_hand).norm() < 1e-12 * (1.0 + qdd_hand.norm()),
            "sample {k}: q̈ = {qdd} vs hand {qdd_hand}"
        );
    }
}

#[test]
fn wmr_lambda_is_the_centripetal_force_on_a_coasting_turn() {
    // d = 0, τ = 0 (coasting): λ = −(m − μ²/I) φ̇ u, with the paper's numbers (eq. 52).
    let wmr = Wmr::paper();
    let p = *wmr.params();
    let (m, i, mu) = (p.total_mass(), p.total_inertia(), p.m_c * p.d);
    let (u, omega) = (1.2, 0.5);
    let q = Vector3::new(0.3, -0.2, 0.7);
    let qd = wmr.null_space_basis(&q) * Vector2::new(u, omega);
    let lambda = constraint_forces(&wmr, &q, &qd, &Vector2::zeros(), &Vector3::zeros()).unwrap();
    let expected = -(m - mu * mu / i) * omega * u; // 38 kg, μ = 10.8, I = 19.995
    assert!((lambda[0] - expected).abs() < 1e-12 * expected.abs());
    assert!((expected - (-(38.0 - 10.8 * 10.8 / 19.995) * 0.6)).abs() < 1e-12);
}

/// Checks `constrained_acceleration` against the reduced dynamics at random states on the
/// constraint manifold, with torques `τ` and a disturbance `d`; returns the largest
/// deviations `(q̈, λ, A q̈ + Ȧ q̇)` seen, each relative to `1 + |reference|`.
fn against_reduced<Sys, const N: usize, const M: usize, const K: usize, const NX: usize>(
    sys: &Sys,
    seed: u64,
    angle_range: f64,
) -> (f64, f64, f64)
where
    Sys: PfaffianSystem<N, M, K>,
{
    let reduced = Reduced::new(sys, &DirectTorque); // τ = u_a
    let mut rng = Rng(seed);
    let (mut e_qdd, mut e_lambda, mut e_constraint) = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..100 {
        let mut q = rng.vector::<N>(-angle_range, angle_range);
        q[0] = rng.uniform(-5.0, 5.0);
        q[1] = rng.uniform(-5.0, 5.0);
        let v = rng.vector::<K>(-1.5, 1.5);
        let tau = rng.vector::<K>(-10.0, 10.0);
        let d = rng.vector::<N>(-3.0, 3.0);
        let s = sys.null_space_basis(&q);
        let qd = s * v;

        let (qdd, lambda) = constrained_acceleration(sys, &q, &qd, &tau, &d).unwrap();

        // Reduced route: v̇ = f_v(x) + g_v(x) τ + ξ_v(x), q̈ = S v̇ + Ṡ v.
        let x: SVector<f64, NX> = join_state(&q, &v);
        let xdot = reduced.drift(&x)
            + reduced.input_fields(&x) * tau
            + reduced.disturbance_field(&x, &d).unwrap();
        let v_dot: SVector<f64, K> = xdot.fixed_rows::<K>(N).into_owned();
        let (_, s_dot) = null_space_basis_dot::<f64, Sys, N, M, K>(sys, &q, &v);
        let qdd_red = s * v_dot + s_dot * v;
        e_qdd = e_qdd.max((qdd - qdd_red).norm() / (1.0 + qdd_red.norm()));

        // λ from eq. (1) with the reduced q̈: −Aᵀ λ = M q̈ + C q̇ + d − B τ (G = 0 here).
        let a = sys.constraint_matrix(&q);
        let residual = sys.inertia_matrix(&q) * qdd_red + sys.coriolis_matrix(&q, &qd) * qd + d
            - sys.input_matrix(&q) * tau;
        let lambda_red = -(a * a.transpose()).try_inverse().unwrap() * (a * residual);
        e_lambda = e_lambda.max((lambda - lambda_red).norm() / (1.0 + lambda_red.norm()));

        // A q̈ + Ȧ q̇ = 0 with Ȧ by central differences along q̇ (independent of the AD pass).
        let h = 1e-6;
        let a_dot = (sys.constraint_matrix(&(q + qd * h)) - sys.constraint_matrix(&(q - qd * h)))
            / (2.0 * h);
        let c = a * qdd + a_dot * qd;
        e_constraint = e_constraint.max(c.norm() / (1.0 + (a * qdd).norm()));
    }
    eprintln!(
        "N = {N}: max rel. error q̈ {e_qdd:.1e}, λ {e_lambda:.1e}, A q̈ + Ȧ q̇ {e_constraint:.1e}"
    );
    (e_qdd, e_lambda, e_constraint)
}

#[test]
fn wmr_matches_the_reduced_dynamics() {
    let (qdd, lambda, cons) = against_reduced::<_, 3, 1, 2, 5>(&Wmr::paper(), 1, 3.0);
    assert!(qdd < 1e-12 && lambda < 1e-12, "q̈ {qdd:e}, λ {lambda:e}");
    assert!(cons < 1e-8, "A q̈ + Ȧ q̇ {cons:e}");
    let spin = Wmr::new(WmrParams {
        wheel_spin: WheelSpin::Included,
        ..WmrParams::PAPER
    })
    .unwrap();
    let (qdd, lambda, cons) = against_reduced::<_, 3, 1, 2, 5>(&spin, 2, 3.0);
    assert!(qdd < 1e-12 && lambda < 1e-12, "q̈ {qdd:e}, λ {lambda:e}");
    assert!(cons < 1e-8, "A q̈ + Ȧ q̇ {cons:e}");
}

#[test]
fn car_matches_the_reduced_dynamics() {
    // |φ| < π/2 is the chart of S(q); keep the steering angle within ±1.2 rad.
    let (qdd, lambda, cons) = against_reduced::<_, 4, 2, 2, 6>(&Car::typical(), 3, 1.2);
    assert!(qdd < 1e-12 && lambda < 1e-12, "q̈ {qdd:e}, λ {lambda:e}");
    assert!(cons < 1e-8, "A q̈ + Ȧ q̇ {cons:e}");
}

#[test]
fn trailer_chains_match_the_reduced_dynamics() {
    let (qdd, lambda, cons) = against_reduced::<_, 5, 3, 2, 7>(&NTrailer2::typical(), 4, 3.0);
    assert!(qdd < 1e-12 && lambda < 1e-12, "q̈ {qdd:e}, λ {lambda:e}");
    assert!(cons < 1e-8, "A q̈ + Ȧ q̇ {cons:e}");
    let (qdd, lambda, cons) = against_reduced::<_, 6, 4, 2, 8>(&NTrailer3::typical(), 5, 3.0);
    assert!(qdd < 1e-12 && lambda < 1e-12, "q̈ {qdd:e}, λ {lambda:e}");
    assert!(cons < 1e-8, "A q̈ + Ȧ q̇ {cons:e}");
}

#[test]
fn baumgarte_term_acts_only_off_the_manifold() {
    let wmr = Wmr::paper();
    let q = Vector3::new(0.1, 0.2, 0.9);
    let tau = Vector2::new(3.0, -1.0);
    let d = Vector3::zeros();
    let on = wmr.null_space_basis(&q) * Vector2::new(0.7, 0.4);
    let plain = constrained_acceleration(&wmr, &q, &on, &tau, &d).unwrap();
    let stab = constrained_acceleration_stabilized(&wmr, &q, &on, &tau, &d, 25.0).unwrap();
    assert!((plain.0 - stab.0).norm() < 1e-13 && (plain.1 - stab.1).norm() < 1e-12);
    // Off the manifold: d/dt (A q̇) = A q̈ + Ȧ q̇ = −2α A q̇.
    let (s, c) = q[2].sin_cos();
    let off = on + Vector3::new(-s, c, 0.0) * 0.01; // A q̇ = 0.01
    let alpha = 25.0;
    let (qdd, _) = constrained_acceleration_stabilized(&wmr, &q, &off, &tau, &d, alpha).unwrap();
    let a_dot_qd = -off[2] * (c * off[0] + s * off[1]); // Ȧ = −φ̇ [c, s, 0]
    let rate = -s * qdd[0] + c * qdd[1] + a_dot_qd;
    assert!((rate - (-2.0 * alpha * 0.01)).abs() < 1e-12, "{rate}");
}

#[test]
fn projection_lands_on_the_manifold_along_the_kinetic_energy_normal() {
    // q̇⁺ = project_velocity(q̇) must satisfy A q̇⁺ = 0, and q̇ − q̇⁺ must be M-orthogonal to
    // every admissible velocity: Sᵀ M (q̇ − q̇⁺) = 0 (checked with S, which the projection
    // does not use). An admissible q̇ is left as it is.
    fn check<Sys: PfaffianSystem<N, M, K>, const N: usize, const M: usize, const K: usize>(
        sys: &Sys,
        seed: u64,
    ) {
        let mut rng = Rng(seed);
        for _ in 0..50 {
            let mut q = rng.vector::<N>(-1.2, 1.2);
            q[0] = rng.uniform(-5.0, 5.0);
            let qd = rng.vector::<N>(-2.0, 2.0);
            let p = pfaff_model::project_velocity(sys, &q, &qd).unwrap();
            let (a, s, m) = (
                sys.constraint_matrix(&q),
                sys.null_space_basis(&q),
                sys.inertia_matrix(&q),
            );
            assert!(
                (a * p).norm() < 1e-12 * (1.0 + qd.norm()),
                "A q̇⁺ = {}",
                a * p
            );
            let normal = s.transpose() * (m * (qd - p));
            assert!(normal.norm() < 1e-11 * (1.0 + (m * qd).norm()), "{normal}");
            let on = s * rng.vector::<K>(-1.0, 1.0);
            let kept = pfaff_model::project_velocity(sys, &q, &on).unwrap();
            assert!((kept - on).norm() < 1e-13 * (1.0 + on.norm()));
        }
    }
    check(&Wmr::paper(), 11);
    check(&Car::typical(), 12);
    check(&NTrailer3::typical(), 13);
}

/// A toy system for the error paths: `q = [x, y, φ]`, `M = diag(m, m, I)`, constraints
/// `[−s, c, 0]` and either `[0, 0, 1]` or (rank deficient) the first row again.
struct Toy {
    mass: f64,
    inertia: f64,
    duplicate_row: bool,
}

impl PfaffianSystem<3, 2, 1> for Toy {
    fn inertia_matrix<T: Scalar>(&self, _q: &SVector<T, 3>) -> SMatrix<T, 3, 3> {
        SMatrix::from_diagonal(&Vector3::new(self.mass, self.mass, self.inertia).map(T::from))
    }
    fn coriolis_matrix<T: Scalar>(
        &self,
        _q: &SVector<T, 3>,
        _q_dot: &SVector<T, 3>,
    ) -> SMatrix<T, 3, 3> {
        SMatrix::zeros()
    }
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 1> {
        let (s, c) = q[2].sin_cos();
        SMatrix::<T, 3, 1>::new(c, s, T::zero())
    }
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 2, 3> {
        let (s, c) = q[2].sin_cos();
        let (z, o) = (T::zero(), T::one());
        if self.duplicate_row {
            SMatrix::<T, 2, 3>::new(-s, c, z, -s, c, z)
        } else {
            SMatrix::<T, 2, 3>::new(-s, c, z, z, z, o)
        }
    }
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 1> {
        self.input_matrix(q)
    }
}

#[test]
fn errors_name_what_is_wrong() {
    let good = Toy {
        mass: 2.0,
        inertia: 1.0,
        duplicate_row: false,
    };
    let q = Vector3::new(0.0, 0.0, 0.3);
    let qd = good.null_space_basis(&q) * 1.5;
    let tau = SVector::<f64, 1>::new(1.0);
    let d = Vector3::zeros();
    // The good toy: a point mass pushed along its heading, no lateral or yaw force needed.
    let (qdd, lambda) = constrained_acceleration(&good, &q, &qd, &tau, &d).unwrap();
    assert!((qdd - good.input_matrix(&q) * 0.5).norm() < 1e-15);
    assert!(lambda.norm() < 1e-15);

    let non_finite = |what| Err(ModelError::NonFinite { what });
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        constraint_forces(&good, &nan, &qd, &tau, &d),
        non_finite("q")
    );
    assert_eq!(
        constraint_forces(&good, &q, &nan, &tau, &d),
        non_finite("q_dot")
    );
    let inf = SVector::<f64, 1>::new(f64::INFINITY);
    assert_eq!(
        constraint_forces(&good, &q, &qd, &inf, &d),
        non_finite("tau")
    );
    assert_eq!(
        constraint_forces(&good, &q, &qd, &tau, &nan),
        non_finite("d")
    );
    let bad_model = Toy {
        mass: f64::NAN,
        ..good
    };
    assert_eq!(
        constraint_forces(&bad_model, &q, &qd, &tau, &d),
        non_finite("M(q)")
    );

    // Massless along the only motion the constraints allow: S^T M S = 0.
    let massless = Toy { mass: 0.0, ..good };
    match constraint_forces(&massless, &q, &qd, &tau, &d) {
        Err(ModelError::NotPositiveDefinite {
            matrix: "S^T M S",
            pivot_ratio,
            ..
        }) => assert_eq!(pivot_ratio, 0.0),
        other => panic!("expected a singular S^T M S, got {other:?}"),
    }
    // M(q) nearly singular (pivot ratio 1e-16 < 1e-14), but only along the yaw, which the
    // constraints hold at rest: M₂ = m is fine, and q̈, λ solve eq. (1) with A q̈ + Ȧ q̇ = 0.
    let tiny = Toy {
        inertia: 1e-16,
        mass: 1.0,
        ..good
    };
    let (q_ddot, lambda) = constrained_acceleration(&tiny, &q, &qd, &tau, &d).unwrap();
    let residual = tiny.inertia_matrix(&q) * q_ddot + d - tiny.input_matrix(&q) * tau
        + tiny.constraint_matrix(&q).transpose() * lambda;
    assert!(residual.amax() < 1e-12, "eq. (1) residual {residual}");
    use pfaff_model::num_dual::Dual64;
    let qe = SVector::<Dual64, 3>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
    let a_dot = tiny.constraint_matrix(&qe).map(|x| x.eps);
    let drift = tiny.constraint_matrix(&q) * q_ddot + a_dot * qd;
    assert!(drift.amax() < 1e-12, "A q'' + A' q' = {drift}");
    // The same as a direct solve of the 5 x 5 KKT system [M A^T; A 0] (λ on the right side).
    let mut kkt = nalgebra::SMatrix::<f64, 5, 5>::zeros();
    kkt.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&tiny.inertia_matrix(&q));
    let at = tiny.constraint_matrix(&q).transpose();
    kkt.fixed_view_mut::<3, 2>(0, 3).copy_from(&at);
    kkt.fixed_view_mut::<2, 3>(3, 0).copy_from(&at.transpose());
    let mut rhs = nalgebra::SVector::<f64, 5>::zeros();
    rhs.fixed_rows_mut::<3>(0)
        .copy_from(&(tiny.input_matrix(&q) * tau - d));
    rhs.fixed_rows_mut::<2>(3).copy_from(&(-(a_dot * qd)));
    let sol = kkt.lu().solve(&rhs).unwrap();
    assert!((sol.fixed_rows::<3>(0) - q_ddot).amax() < 1e-10);
    assert!((sol.fixed_rows::<2>(3) - lambda).amax() < 1e-10);
    let rank_deficient = Toy {
        duplicate_row: true,
        ..good
    };
    assert!(matches!(
        constrained_acceleration(&rank_deficient, &q, &qd, &tau, &d),
        Err(ModelError::NotPositiveDefinite {
            matrix: "A M^-1 A^T",
            ..
        })
    ));
    for alpha in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            constrained_acceleration_stabilized(&good, &q, &qd, &tau, &d, alpha),
            Err(ModelError::InvalidParameter { name: "alpha", .. })
        ));
    }
    // The error message names the matrix.
    let msg = constraint_forces(&rank_deficient, &q, &qd, &tau, &d)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("A M^-1 A^T"), "{msg}");
}
