//! The pseudo-velocity Lie engine (`lie_derivatives_mechanical`) against the general engine
//! (`lie_derivatives`) and against the closed form of spec S-5, on random states and θ.

use nalgebra::{Vector2, Vector3, Vector5};
use pfaff::control::{lie_derivatives, lie_derivatives_mechanical, output_velocity_jacobian};
use pfaff::model::{AtTheta, OnConfiguration};
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrTheta};
use proptest::prelude::*;

fn close(a: &[f64], b: &[f64], what: &str) {
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
            "{what}: {x} vs {y}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn mechanical_engine_equals_general_engine_and_closed_form(
        x0 in -20.0..20.0f64, y0 in -20.0..20.0f64, phi in -3.2..3.2f64, v in -2.0..2.0f64, w in -2.0..2.0f64,
        f in proptest::collection::vec(0.2..3.0f64, 6), l in 0.05..1.0f64,
    ) {
        let p = WmrParams::PAPER;
        let theta = p.theta().zip_map(&nalgebra::Vector6::from_vec(f), |t, k| t * k);
        let model = WmrTheta::new(&p);
        let out = LookAhead { l };
        let q = Vector3::new(x0, y0, phi);
        let vel = Vector2::new(v, w);
        let x = Vector5::new(x0, y0, phi, v, w);
        let m = lie_derivatives_mechanical::<f64, _, _, 3, 2, 6, 2>(&model, &theta, &out, &q, &vel);
        let g = lie_derivatives(&AtTheta::<_, 3, 6>::new(&model, theta), &OnConfiguration(&out), &x).unwrap();
        let c = ClosedForm { k1: p.k1, k2: p.k2, l }.lie(&theta, &x);
        for (got, name) in [(&m.lie, "mechanical"), (&g, "general")] {
            close(got.h.as_slice(), c.h.as_slice(), name);
            close(got.lie_f_h.as_slice(), c.lf_h.as_slice(), name);
            close(got.lie_f2_h.as_slice(), c.lf2_h.as_slice(), name);
            close(got.decoupling.as_slice(), c.d.as_slice(), name);
        }
        // J S = [[c, −L s], [s, L c]] (spec S-5), and the regressor's own J S pass agrees.
        let (s, co) = phi.sin_cos();
        close(m.js.as_slice(), &[co, s, -l * s, l * co], "JS");
        let js2 = output_velocity_jacobian::<_, _, 3, 2, 6, 2>(&model, &out, &q);
        close(m.js.as_slice(), js2.as_slice(), "JS pass");
    }
}
