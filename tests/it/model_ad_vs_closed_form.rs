//! The generic AD route (`lie_derivatives` on the θ-parametrized WMR and on the generic
//! reduction of `M`, `C`, `B`, `S`) against the hand-written closed forms of spec S-5 and
//! against central finite differences, on random states and random `θ`.
//!
//! Finite differences (FD) are taken along a direction `d` at `x` as
//! `(F(x + t d) − F(x − t d)) / (2t)` with `t |d|_∞ = δ = 1e-5 (1 + |x|_∞)`: the state moves by
//! `δ` in its largest component, a step relative to the size of `x` so that `x ± t d` is
//! represented to ~11 significant digits of `δ`. Rounding then contributes about
//! `u |F| / δ ≤ 2.2e-16 · 30 / 1e-5 ≈ 7e-10` relative to `|d|`, and the truncation error is
//! `O(δ²) ≈ 1e-10 … 2e-8` (the WMR's third derivatives are trigonometric of size ≤ |d|³); a
//! tolerance of `1e-6` relative leaves a margin of more than 50 over the worst case while
//! still catching any wrong derivative term (those are of order 1).

use nalgebra::{Matrix2, SMatrix, SVector, Vector5, Vector6};
use pfaff::control::{
    ControlError, LieDerivatives, Reduced, decoupling_diagnostic, invert_decoupling,
    lie_derivatives, lie_g_h, relative_degree,
};
use pfaff::model::{AtTheta, ControlAffine, OnConfiguration};
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams, WmrTheta};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// `|a − b|_∞ ≤ tol · max(1, |b|_∞)`.
fn close<const R: usize, const C: usize>(
    what: &str,
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
) -> Result<(), TestCaseError> {
    let diff = (a - b).amax();
    let bound = tol * b.amax().max(1.0);
    if diff <= bound {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}: |diff| {diff:e} > {bound:e}\n got {a}\n want {b}"
        )))
    }
}

/// Central FD of `F` along `d` at `x` (step rule in the module docs).
fn fd<const M: usize>(
    f: impl Fn(&Vector5<f64>) -> SVector<f64, M>,
    x: &Vector5<f64>,
    d: &Vector5<f64>,
) -> SVector<f64, M> {
    let dmax = d.amax();
    if dmax == 0.0 {
        return SVector::zeros();
    }
    let t = 1e-5 * (1.0 + x.amax()) / dmax;
    (f(&(x + d * t)) - f(&(x - d * t))) / (2.0 * t)
}

fn closed_form(l: f64) -> ClosedForm {
    let p = WmrParams::PAPER;
    ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l,
    }
}

fn state() -> impl Strategy<Value = Vector5<f64>> {
    (
        -20.0..20.0f64,
        -20.0..20.0f64,
        -std::f64::consts::PI..std::f64::consts::PI,
        -2.0..2.0f64,
        -2.0..2.0f64,
    )
        .prop_map(|(x0, y0, phi, v, w)| Vector5::new(x0, y0, phi, v, w))
}

/// `θ` with each entry in `[0.2, 3] ×` the paper's.
fn theta() -> impl Strategy<Value = Vector6<f64>> {
    prop::array::uniform6(0.2..3.0f64)
        .prop_map(|f| WmrParams::PAPER.theta().component_mul(&Vector6::from(f)))
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// AD against closed form (1e-12) and against FD (1e-6) for one control-affine system.
fn check_against_closed_form_and_fd<S: ControlAffine<5, 2>>(
    sys: &S,
    theta: &Vector6<f64>,
    x: &Vector5<f64>,
) -> Result<(), TestCaseError> {
    let out = OnConfiguration(&LookAhead::PAPER);
    let ad: LieDerivatives<2, 2> =
        lie_derivatives(sys, &out, x).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let cf = closed_form(LookAhead::PAPER.l);
    let want = cf.lie(theta, x);
    close("h", &ad.h, &want.h, 1e-12)?;
    close("L_f h", &ad.lie_f_h, &want.lf_h, 1e-12)?;
    close("L_f^2 h", &ad.lie_f2_h, &want.lf2_h, 1e-12)?;
    close("D", &ad.decoupling, &want.d, 1e-12)?;
    // f and g themselves.
    close("f", &sys.drift(x), &cf.drift(theta, x), 1e-12)?;
    close("g", &sys.input_fields(x), &cf.input_fields(theta), 1e-12)?;

    // Finite differences: L_f h = Dh·f, L_f²h = D(L_f h)·f, D_{:,k} = D(L_f h)·g_k.
    let f = sys.drift(x);
    let g = sys.input_fields(x);
    let h = |z: &Vector5<f64>| {
        use pfaff::model::Output;
        out.output::<f64>(z)
    };
    let lf_h = |z: &Vector5<f64>| lie_derivatives(sys, &out, z).expect("finite").lie_f_h;
    close("L_f h vs FD", &ad.lie_f_h, &fd(h, x, &f), 1e-6)?;
    close("L_f^2 h vs FD", &ad.lie_f2_h, &fd(lf_h, x, &f), 1e-6)?;
    for k in 0..2 {
        let col = ad.decoupling.column(k).into_owned();
        close(
            &format!("D[:, {k}] vs FD"),
            &col,
            &fd(lf_h, x, &g.column(k).into_owned()),
            1e-6,
        )?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn at_theta_matches_closed_form_and_finite_differences(x in state(), th in theta()) {
        let model = WmrTheta::new(&WmrParams::PAPER);
        let sys = AtTheta::<_, 3, 6>::new(&model, th);
        check_against_closed_form_and_fd(&sys, &th, &x)?;
    }

    #[test]
    fn generic_reduction_matches_closed_form_and_finite_differences(x in state()) {
        let wmr = Wmr::paper();
        let motor = wmr.params().motor().unwrap();
        let sys = Reduced::new(&wmr, &motor);
        check_against_closed_form_and_fd(&sys, &WmrParams::PAPER.theta(), &x)?;
    }

    /// `L_g h = 0` exactly (h depends on q only, g acts on v only) and the vector relative
    /// degree is [2, 2] (eq. 11).
    #[test]
    fn relative_degree_is_two(x in state(), th in theta()) {
        let model = WmrTheta::new(&WmrParams::PAPER);
        let sys = AtTheta::<_, 3, 6>::new(&model, th);
        let out = OnConfiguration(&LookAhead::PAPER);
        prop_assert_eq!(lie_g_h(&sys, &out, &x), Matrix2::zeros());
        prop_assert_eq!(relative_degree(&sys, &out, &x, 1e-9).unwrap(), [2, 2]);
        let wmr = Wmr::paper();
        let motor = wmr.params().motor().unwrap();
        let reduced = Reduced::new(&wmr, &motor);
        prop_assert_eq!(lie_g_h(&reduced, &out, &x), Matrix2::zeros());
        prop_assert_eq!(relative_degree(&reduced, &out, &x, 1e-9).unwrap(), [2, 2]);
    }

    /// Spec S-5: `det D = −2 k₁² L θ₁ θ₃`, independent of the state.
    #[test]
    fn det_d_is_state_independent(x in state(), th in theta(), l in 0.01..2.0f64) {
        let p = WmrParams::PAPER;
        let model = WmrTheta::new(&p);
        let sys = AtTheta::<_, 3, 6>::new(&model, th);
        let look = LookAhead { l };
        let d = lie_derivatives(&sys, &OnConfiguration(&look), &x).unwrap().decoupling;
        let want = -2.0 * p.k1 * p.k1 * l * th[0] * th[2];
        prop_assert!((d.determinant() - want).abs() <= 1e-12 * want.abs(), "{} vs {want}", d.determinant());
    }

    /// Spec S-5: `D` is singular iff `L = 0` (the axle midpoint as output).
    #[test]
    fn zero_look_ahead_makes_d_singular(x in state(), th in theta()) {
        let model = WmrTheta::new(&WmrParams::PAPER);
        let sys = AtTheta::<_, 3, 6>::new(&model, th);
        let axle = LookAhead { l: 0.0 };
        let d = lie_derivatives(&sys, &OnConfiguration(&axle), &x).unwrap().decoupling;
        let diag = decoupling_diagnostic(&d);
        prop_assert!(diag.sigma_max > 0.1, "D is not zero: {d}");
        prop_assert!(diag.sigma_min <= 1e-14 * diag.sigma_max, "sigma_min {:e}", diag.sigma_min);
        let err = invert_decoupling(&d, "D", 1e12).unwrap_err();
        prop_assert!(
            matches!(err, ControlError::SingularDecoupling { which: "D", limit, .. } if limit == 1e12),
            "{err:?}"
        );
        // ... so the vector relative degree is not (2, 2) there (spec S-5).
        let rd = relative_degree(&sys, &OnConfiguration(&axle), &x, 1e-9);
        prop_assert!(matches!(rd, Err(ControlError::RelativeDegree { found: 3, .. })), "{rd:?}");
        // At the paper's L the same state is fine, and the inverse is one.
        let d = lie_derivatives(&sys, &OnConfiguration(&LookAhead::PAPER), &x).unwrap().decoupling;
        let inv = invert_decoupling(&d, "D", 1e12).unwrap();
        prop_assert!((d * inv - Matrix2::identity()).amax() < 1e-12);
    }
}

/// The spec's quick value (S-8): `det D = −0.45485055474394925` for the paper's numbers,
/// through the generic reduction.
#[test]
fn det_d_of_the_paper() {
    let wmr = Wmr::paper();
    let motor = wmr.params().motor().unwrap();
    let sys = Reduced::new(&wmr, &motor);
    let x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
    let d = lie_derivatives(&sys, &OnConfiguration(&LookAhead::PAPER), &x)
        .unwrap()
        .decoupling;
    let want = -0.45485055474394925;
    assert!(
        (d.determinant() - want).abs() <= 1e-13,
        "{}",
        d.determinant()
    );
}
