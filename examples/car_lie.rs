//! The car's Lie derivatives and decoupling matrix (eqs. 11–12) at one state, by AD, checked
//! against central finite differences and the hand-derived `det D` of `pfaff::robots::car`.
//!
//! `cargo run --example car_lie`: prints the quantities, ends in assertions.

use nalgebra::{SMatrix, SVector, Vector2, Vector4, Vector6};
use pfaff::control::{
    Reduced, decoupling_diagnostic, lie_derivatives, lie_derivatives_generic, relative_degree,
};
use pfaff::model::{ControlAffine, DirectTorque, OnConfiguration, OutputMap, join_state};
use pfaff::robots::car::{Car, CarParams, RearLookAhead, SteeredLookAhead};

/// Central difference of `fun` at `x` along `dir`.
fn central<const R: usize>(
    fun: impl Fn(&Vector6<f64>) -> SVector<f64, R>,
    x: &Vector6<f64>,
    dir: &Vector6<f64>,
) -> SVector<f64, R> {
    let eps = 1e-5;
    (fun(&(x + dir * eps)) - fun(&(x - dir * eps))) / (2.0 * eps)
}

/// `[[a, b], [c, d]]`, six decimals.
fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> String {
    let row = |i: usize| format!("{:.6?}", m.row(i).iter().copied().collect::<Vec<_>>());
    format!("[{}]", (0..R).map(row).collect::<Vec<_>>().join(", "))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = CarParams::TYPICAL;
    let car = Car::new(p)?;
    let l = 0.2;
    let steered = SteeredLookAhead::new(&car, l)?;
    let out = OnConfiguration(&steered);
    let reduced = Reduced::new(&car, &DirectTorque);

    let q = Vector4::new(1.0, 2.0, 0.3, 0.4); // x, y, θ, φ
    let v = Vector2::new(1.5, -0.3); // v_r, φ̇
    let x: Vector6<f64> = join_state(&q, &v);
    let lie = lie_derivatives(&reduced, &out, &x)?;
    let degree = relative_degree(&reduced, &out, &x, 1e-9)?;
    let diag = decoupling_diagnostic(&lie.decoupling);
    println!(
        "car, steered look-ahead point L = {l} m, at x = {}",
        rows(&x.transpose())
    );
    println!("h      = {}", rows(&lie.h.transpose()));
    println!("L_f h  = {}", rows(&lie.lie_f_h.transpose()));
    println!("L_f²h  = {}", rows(&lie.lie_f2_h.transpose()));
    println!("D      = {}", rows(&lie.decoupling));
    println!(
        "det D  = {:.6e}, condition {:.3e}, relative degree {degree:?}",
        diag.determinant, diag.condition
    );

    // Finite differences: L_f h along f of h, L_f²h and D along f, g_k of L_f h.
    let f: Vector6<f64> = reduced.drift(&x);
    let g: SMatrix<f64, 6, 2> = reduced.input_fields(&x);
    let h = |x: &Vector6<f64>| steered.output(&x.fixed_rows::<4>(0).into_owned());
    let lf_h = |x: &Vector6<f64>| lie_derivatives_generic(&reduced, &out, x).lie_f_h;
    let err_lf = (lie.lie_f_h - central(h, &x, &f)).amax();
    let err_lf2 = (lie.lie_f2_h - central(lf_h, &x, &f)).amax();
    let err_d = (0..2)
        .map(|k| (lie.decoupling.column(k) - central(lf_h, &x, &g.column(k).into_owned())).amax())
        .fold(0.0, f64::max);
    println!("|AD − FD|: L_f h {err_lf:.1e}, L_f²h {err_lf2:.1e}, D {err_d:.1e}");

    // det D = L cos φ / (I_s (m cos²φ + (I_z + m a²) sin²φ / ℓ²)), derived by hand.
    let (s, c) = q[3].sin_cos();
    let det_hand = l * c
        / (p.steer_inertia
            * (p.mass * c * c + p.rear_axle_inertia() * s * s / p.wheelbase.powi(2)));
    println!("det D by hand = {det_hand:.6e}");

    // The predicted singular set: L = 0 (front-axle point), and every chassis point.
    let front_axle = SteeredLookAhead::new(&car, 0.0)?;
    let d_axle = decoupling_diagnostic(
        &lie_derivatives(&reduced, &OnConfiguration(&front_axle), &x)?.decoupling,
    );
    let rear = RearLookAhead { l: 0.3 };
    let d_rear =
        decoupling_diagnostic(&lie_derivatives(&reduced, &OnConfiguration(&rear), &x)?.decoupling);
    println!(
        "σ_min/σ_max: front-axle point {:.1e}, chassis point {:.1e}",
        d_axle.sigma_min / d_axle.sigma_max,
        d_rear.sigma_min / d_rear.sigma_max
    );
    // Every row of the chassis point's D is non-zero, but D has rank one: relative_degree
    // checks the rank and refuses it.
    let rear_degree = relative_degree(&reduced, &OnConfiguration(&rear), &x, 1e-9);
    println!("relative_degree for the chassis point: {rear_degree:?}");
    assert!(matches!(
        rear_degree,
        Err(pfaff::control::ControlError::RelativeDegree { found: 3, .. })
    ));

    assert_eq!(degree, [2, 2]);
    assert!(err_lf <= 1e-6 * lie.lie_f_h.amax().max(1.0));
    assert!(err_lf2 <= 1e-6 * lie.lie_f2_h.amax().max(1.0));
    assert!(err_d <= 1e-6 * lie.decoupling.amax().max(1.0));
    assert!((diag.determinant - det_hand).abs() <= 1e-10 * det_hand);
    assert!(d_axle.sigma_min <= 1e-12 * d_axle.sigma_max);
    assert!(d_rear.sigma_min <= 1e-12 * d_rear.sigma_max);
    println!("ok");
    Ok(())
}
