//! A tractor with three on-axle trailers: the Lie derivatives and decoupling matrix of the
//! tractor's look-ahead point (eqs. 11–12) at one state, by AD, checked against central finite
//! differences and the hand-derived `det D = L / det M₂` of `pfaff::robots::trailers`.
//!
//! `cargo run --example trailers_lie`: prints the quantities, ends in assertions.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use pfaff::control::{
    Reduced, decoupling_diagnostic, lie_derivatives, lie_derivatives_generic, reduced_matrices,
    relative_degree,
};
use pfaff::model::{ControlAffine, DirectTorque, OnConfiguration, OutputMap, join_state};
use pfaff::robots::trailers::{NTrailer3, NTrailerParams};

/// `q ∈ ℝ⁶` for three trailers; the state `x = [q; v]` has 8 entries.
type State = SVector<f64, 8>;

/// Central difference of `fun` at `x` along `dir`.
fn central<const R: usize>(
    fun: impl Fn(&State) -> SVector<f64, R>,
    x: &State,
    dir: &State,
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
    let robot = NTrailer3::new(NTrailerParams::TYPICAL)?;
    let l = 0.3;
    let output = robot.look_ahead(l);
    let out = OnConfiguration(&output);
    let reduced = Reduced::new(&robot, &DirectTorque);

    let q = SVector::<f64, 6>::from_column_slice(&[0.5, -1.0, 0.6, 0.2, -0.3, 0.1]); // x, y, θ₀…θ₃
    let v = Vector2::new(1.0, 0.4); // v₀, ω₀
    let x: State = join_state(&q, &v);
    let lie = lie_derivatives(&reduced, &out, &x)?;
    let degree = relative_degree(&reduced, &out, &x, 1e-9)?;
    let diag = decoupling_diagnostic(&lie.decoupling);
    println!(
        "tractor + 3 trailers, look-ahead L = {l} m, at x = {}",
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

    let f: State = reduced.drift(&x);
    let g: SMatrix<f64, 8, 2> = reduced.input_fields(&x);
    let h = |x: &State| output.output(&x.fixed_rows::<6>(0).into_owned());
    let lf_h = |x: &State| lie_derivatives_generic(&reduced, &out, x).lie_f_h;
    let err_lf = (lie.lie_f_h - central(h, &x, &f)).amax();
    let err_lf2 = (lie.lie_f2_h - central(lf_h, &x, &f)).amax();
    let err_d = (0..2)
        .map(|k| (lie.decoupling.column(k) - central(lf_h, &x, &g.column(k).into_owned())).amax())
        .fold(0.0, f64::max);
    println!("|AD − FD|: L_f h {err_lf:.1e}, L_f²h {err_lf2:.1e}, D {err_d:.1e}");

    // det D = L det K_u / det M₂ (J S = [[cos θ₀, −L sin θ₀], [sin θ₀, L cos θ₀]], B₂ = K_u = I).
    let rm = reduced_matrices(&robot, &DirectTorque, &q, &v);
    let det_hand = l / rm.m2.determinant();
    println!(
        "M₂ = {}, det D by hand = L / det M₂ = {det_hand:.6e}",
        rows(&rm.m2)
    );

    // The predicted singular set: L = 0.
    let axle = robot.look_ahead(0.0);
    let d_axle =
        decoupling_diagnostic(&lie_derivatives(&reduced, &OnConfiguration(&axle), &x)?.decoupling);
    println!(
        "L = 0: σ_min/σ_max = {:.1e}",
        d_axle.sigma_min / d_axle.sigma_max
    );

    assert_eq!(degree, [2, 2]);
    assert!(err_lf <= 1e-6 * lie.lie_f_h.amax().max(1.0));
    assert!(err_lf2 <= 1e-6 * lie.lie_f2_h.amax().max(1.0));
    assert!(err_d <= 1e-6 * lie.decoupling.amax().max(1.0));
    assert!((rm.b2 - Matrix2::identity()).amax() < 1e-15);
    assert!((diag.determinant - det_hand).abs() <= 1e-10 * det_hand);
    assert!(d_axle.sigma_min <= 1e-12 * d_axle.sigma_max);
    println!("ok");
    Ok(())
}
