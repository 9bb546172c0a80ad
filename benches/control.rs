//! Benches (issues 3, 4, 6): the full control step by the generic AD route and by
//! the hand-written closed form, same run; one simulation step (noise, control, plant); one
//! 140-s paper run.

mod harness;

use std::hint::black_box;

use harness::Criterion;

use nalgebra::SVector;
use pfaff::control::{
    AdRegressor, AdaptationError, AdaptiveController, Lissajous, Reference, SparseAdRegressor,
};
use pfaff::registry::{Friction, Registry, RobotTable, WheelDisturbance, WmrPlant};
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrTheta};
use pfaff::runner::{Integrator, MeasurementNoise};
use pfaff::scenario::ControllerKind;

fn control_step(c: &mut Criterion) {
    let p = WmrParams::PAPER;
    let out = LookAhead::PAPER;
    let model = WmrTheta::new(&p);
    let closed = ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: out.l,
    };
    let (x, _, th_hat) = pfaff::bench::wmr_timing_case();
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, true).unwrap();
    let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &out,
        SparseAdRegressor::<_, _, 3>::new(&model, &out),
        cfg,
        th_hat,
    )
    .unwrap();
    let mut ctl_dense = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &out,
        AdRegressor::<_, _, 3>::new(&model, &out),
        cfg,
        th_hat,
    )
    .unwrap();
    let st = pfaff::paper::closed_form_settings(pfaff::paper::SIGMA, 0.02);
    let mut g = c.benchmark_group("control_step_wmr");
    g.bench_function("ad_generic", |b| {
        b.iter(|| {
            ctl.step(black_box(2.0), black_box(&x), &Lissajous::TEXT, 0.02)
                .map(|s| s.ua_sat)
        })
    });
    g.bench_function("ad_generic_dense_seeding", |b| {
        b.iter(|| {
            ctl_dense
                .step(black_box(2.0), black_box(&x), &Lissajous::TEXT, 0.02)
                .map(|s| s.ua_sat)
        })
    });
    g.bench_function("closed_form", |b| {
        b.iter(|| {
            let r = Lissajous::TEXT.sample(black_box(2.0));
            closed
                .control_step(
                    black_box(&x),
                    &[r.y, r.y_dot, r.y_ddot],
                    black_box(&th_hat),
                    &st,
                )
                .ua_sat
        })
    });
    g.finish();
    let mut g = c.benchmark_group("simulation");
    // One simulated step as the runner does it: measure (noise), control, plant.
    let plant = WmrPlant::new(&p, Some(Friction::SPEC), Some(WheelDisturbance::SPEC));
    let mut noise = MeasurementNoise::new(SVector::from([0.01, 0.01, 0.005, 0.01, 0.01]), 1);
    let mut ctl2 = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &out,
        SparseAdRegressor::<_, _, 3>::new(&model, &out),
        cfg,
        th_hat,
    )
    .unwrap();
    g.bench_function("one_step", |b| {
        b.iter(|| {
            let xm = noise.measure(black_box(&x));
            let u = ctl2
                .step(black_box(2.0), &xm, &Lissajous::TEXT, 0.02)
                .map(|s| s.ua_sat)
                .unwrap_or_default();
            Integrator::Euler.advance(&plant, 2.0, black_box(&x), &u, 0.02, 1)
        })
    });
    let robot = Registry::builtin()
        .build("paper-wmr", &RobotTable::new())
        .unwrap();
    let s = robot.scenario(Some("paper-text")).unwrap();
    g.bench_function("paper_run_140s", |b| {
        b.iter(|| {
            robot
                .simulate(black_box(&s), ControllerKind::RobustAfl)
                .map(|r| r.summary.rms_e_last40)
        })
    });
    g.finish();
}

fn main() {
    let mut c = Criterion::from_args();
    control_step(&mut c);
}
