//! The paper's WMR (eqs. 47–52): reduction, Lie derivatives and decoupling matrix by AD at the
//! paper's initial state, checked against the spec's closed forms (S-4, S-5).
//!
//! `cargo run --example wmr_eval`: prints the quantities, ends in assertions.

use nalgebra::{Vector2, Vector3, Vector5};
use pfaff::control::{
    Reduced, decoupling_diagnostic, lie_derivatives, reduced_matrices, relative_degree,
};
use pfaff::model::OnConfiguration;
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = WmrParams::PAPER;
    let wmr = Wmr::new(p)?;
    let motor = p.motor()?;
    let reduced = Reduced::new(&wmr, &motor);
    let out = LookAhead::PAPER;
    let x = Vector5::new(2.5, 6.0, -std::f64::consts::FRAC_PI_6, 0.3, 0.1);
    let rm = reduced_matrices(
        &wmr,
        &motor,
        &Vector3::new(x[0], x[1], x[2]),
        &Vector2::new(x[3], x[4]),
    );
    let lie = lie_derivatives(&reduced, &OnConfiguration(&out), &x)?;
    let degree = relative_degree(&reduced, &OnConfiguration(&out), &x, 1e-9)?;
    let diag = decoupling_diagnostic(&lie.decoupling);
    println!("M2 = {}C2 = {}B2 = {}", rm.m2, rm.c2, rm.b2);
    println!(
        "h = {:?}, L_f h = {:?}, L_f^2 h = {:?}",
        lie.h.as_slice(),
        lie.lie_f_h.as_slice(),
        lie.lie_f2_h.as_slice()
    );
    println!(
        "D = {}det D = {:.15}, condition {:.3}, relative degree {degree:?}",
        lie.decoupling, diag.determinant, diag.condition
    );

    // Spec S-4 (48): M2 = diag(m, I), C2 = [[2k2/r², −mC d ω], [mC d ω, 2b²k2/r²]], B2 = (k1/r)[[1, 1], [b, −b]].
    let (m2, c2, b2) = pfaff::robots::wmr::closed_form::reduced_matrices(&p, x[4]);
    assert!(
        (rm.m2 - m2).amax() < 1e-12 && (rm.c2 - c2).amax() < 1e-12 && (rm.b2 - b2).amax() < 1e-12
    );
    // Spec S-5: the closed forms at the true θ.
    let cf = ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: out.l,
    }
    .lie(&p.theta(), &x);
    assert!((lie.lie_f2_h - cf.lf2_h).amax() < 1e-12 && (lie.decoupling - cf.d).amax() < 1e-12);
    // det D = −2 k1² L θ1 θ3 = −0.45485055474394925 (spec S-5), state independent.
    assert!((diag.determinant + 0.45485055474394925).abs() < 1e-12);
    assert_eq!(degree, [2, 2]);
    println!("ok");
    Ok(())
}
