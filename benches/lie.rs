//! L_f h + L_f²h + D on the WMR: the generic AD route vs the hand-written closed form, same run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector5, Vector6};
use pfaff::control::{Reduced, lie_derivatives_unchecked};
use pfaff::model::{AtTheta, OnConfiguration};
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, Wmr, WmrParams, WmrTheta};

fn bench(c: &mut Criterion) {
    let p = WmrParams::PAPER;
    let wmr = Wmr::paper();
    let motor = p.motor().unwrap();
    let out = LookAhead::PAPER;
    let x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
    let theta: Vector6<f64> = p.theta();
    let model = WmrTheta::new(&p);
    let closed = ClosedForm { k1: p.k1, k2: p.k2, l: out.l };
    let mut g = c.benchmark_group("lie_wmr");
    g.bench_function("closed_form", |b| b.iter(|| closed.lie(black_box(&theta), black_box(&x))));
    g.bench_function("ad_theta_model", |b| {
        b.iter(|| {
            let sys = AtTheta::<_, 3, 6>::new(&model, *black_box(&theta));
            lie_derivatives_unchecked(&sys, &OnConfiguration(&out), black_box(&x))
        })
    });
    g.bench_function("ad_reduced_mechanics", |b| {
        let sys = Reduced::new(&wmr, &motor);
        b.iter(|| lie_derivatives_unchecked(black_box(&sys), &OnConfiguration(&out), black_box(&x)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
