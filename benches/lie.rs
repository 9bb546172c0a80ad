//! Benches (issue 2, 6): model evaluation f, g; L_f h + L_f²h + D by the general
//! engine, by the pseudo-velocity engine and by the hand-written closed form, in the same run;
//! the generic reduction of the N-trailer robot for n = 4 … 13.

mod harness;

use std::hint::black_box;

use harness::Criterion;

use nalgebra::{SVector, Vector2, Vector3, Vector5, Vector6};
use pfaff::control::{Reduced, lie_derivatives_generic, lie_derivatives_mechanical};
use pfaff::model::{AtTheta, ControlAffine, DirectTorque, OnConfiguration, join_state};
use pfaff::robots::trailers::NTrailerParams;
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams, WmrTheta};

fn wmr(c: &mut Criterion) {
    let p = WmrParams::PAPER;
    let wmr = Wmr::paper();
    let motor = p.motor().unwrap();
    let out = LookAhead::PAPER;
    let x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
    let (q, v) = (Vector3::new(1.0, 2.0, 0.3), Vector2::new(0.5, -0.2));
    let theta: Vector6<f64> = p.theta();
    let model = WmrTheta::new(&p);
    let closed = ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: out.l,
    };
    let mut g = c.benchmark_group("model_fg_wmr");
    g.bench_function("ad_generic", |b| {
        let sys = AtTheta::<_, 3, 6>::new(&model, theta);
        b.iter(|| {
            let f: Vector5<f64> = sys.drift(black_box(&x));
            (f, ControlAffine::<5, 2>::input_fields(&sys, black_box(&x)))
        })
    });
    g.bench_function("closed_form", |b| {
        b.iter(|| {
            (
                closed.drift(black_box(&theta), black_box(&x)),
                closed.input_fields(black_box(&theta)),
            )
        })
    });
    g.finish();
    let mut g = c.benchmark_group("lie_wmr");
    g.bench_function("closed_form", |b| {
        b.iter(|| closed.lie(black_box(&theta), black_box(&x)))
    });
    g.bench_function("ad_mechanical_engine", |b| {
        b.iter(|| {
            lie_derivatives_mechanical::<f64, _, _, 3, 2, 6, 2>(
                &model,
                black_box(&theta),
                &out,
                black_box(&q),
                black_box(&v),
            )
        })
    });
    g.bench_function("ad_general_engine", |b| {
        b.iter(|| {
            let sys = AtTheta::<_, 3, 6>::new(&model, *black_box(&theta));
            lie_derivatives_generic(&sys, &OnConfiguration(&out), black_box(&x))
        })
    });
    g.bench_function("ad_general_engine_on_generic_reduction", |b| {
        let sys = Reduced::new(&wmr, &motor);
        b.iter(|| lie_derivatives_generic(black_box(&sys), &OnConfiguration(&out), black_box(&x)))
    });
    g.finish();
}

macro_rules! trailer {
    ($g:ident, $alias:ident, $nq:literal, $nx:literal) => {{
        let robot = pfaff::robots::trailers::$alias::new(NTrailerParams::TYPICAL).unwrap();
        let out = robot.look_ahead(0.3);
        let red = Reduced::new(&robot, &DirectTorque);
        let q = SVector::<f64, $nq>::from_fn(|i, _| {
            if i < 2 {
                i as f64
            } else {
                0.1 * (i as f64 - 2.0)
            }
        });
        let x: SVector<f64, $nx> = join_state(&q, &Vector2::new(1.0, 0.2));
        $g.bench_function(concat!("n=", stringify!($nq)), |b| {
            b.iter(|| lie_derivatives_generic(&red, &OnConfiguration(&out), black_box(&x)))
        });
    }};
}

fn trailers(c: &mut Criterion) {
    let mut g = c.benchmark_group("trailers_lie_vs_dimension");
    trailer!(g, NTrailer1, 4, 6);
    trailer!(g, NTrailer2, 5, 7);
    trailer!(g, NTrailer3, 6, 8);
    trailer!(g, NTrailer4, 7, 9);
    trailer!(g, NTrailer5, 8, 10);
    trailer!(g, NTrailer6, 9, 11);
    trailer!(g, NTrailer7, 10, 12);
    trailer!(g, NTrailer8, 11, 13);
    trailer!(g, NTrailer9, 12, 14);
    trailer!(g, NTrailer10, 13, 15);
    g.finish();
}

fn main() {
    let mut c = Criterion::from_args();
    wmr(&mut c);
    trailers(&mut c);
}
