//! Measurement helpers for the benchmark report (`cargo run --release --example bench_report`):
//! interleaved batches, medians and ratios measured in one run, so machine noise cancels.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::{Vector5, Vector6};

use crate::robots::wmr::WmrParams;

/// The WMR state the control-step benchmarks time: spec case C
/// (`C_near_reference_unsaturated` in `tests/data/wmr_reference.json`, the case the peers in
/// `bench/peers/` time too): `(x, t, θ̂)` with `θ̂ = θ ∘ theta_hat_factors` for the paper's
/// parameters. `tests/it/wmr_reference_control.rs` checks it against the file.
pub fn wmr_timing_case() -> (Vector5<f64>, f64, Vector6<f64>) {
    let x = Vector5::new(11.45, 25.70, 0.47, 0.82, 0.02);
    let factors = Vector6::new(0.9, 1.1, 0.95, 1.2, 0.8, 1.05);
    (x, 2.0, WmrParams::PAPER.theta().component_mul(&factors))
}

/// Nanoseconds per call of `f`: the median over `batches` batches of a calibrated size
/// (each batch ≈ `target_ms`).
pub fn ns_per_call(mut f: impl FnMut(), batches: usize, target_ms: f64) -> f64 {
    let iters = calibrate(&mut f, target_ms);
    let mut v: Vec<f64> = (0..batches).map(|_| batch(&mut f, iters)).collect();
    median(&mut v)
}

/// The median over `pairs` interleaved batch pairs of `(ns(a), ns(b), ns(a)/ns(b))`.
pub fn paired(
    mut a: impl FnMut(),
    mut b: impl FnMut(),
    pairs: usize,
    target_ms: f64,
) -> (f64, f64, f64) {
    let (ia, ib) = (calibrate(&mut a, target_ms), calibrate(&mut b, target_ms));
    let (mut ta, mut tb, mut r) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..pairs {
        let x = batch(&mut a, ia);
        let y = batch(&mut b, ib);
        ta.push(x);
        tb.push(y);
        r.push(x / y);
    }
    (median(&mut ta), median(&mut tb), median(&mut r))
}

fn calibrate(f: &mut impl FnMut(), target_ms: f64) -> u64 {
    let mut n = 1u64;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        let ms = t.elapsed().as_secs_f64() * 1e3;
        if ms >= target_ms / 4.0 || n >= 1 << 30 {
            return ((n as f64) * target_ms / ms.max(1e-6)).ceil().max(1.0) as u64;
        }
        n *= 4;
    }
}

fn batch(f: &mut impl FnMut(), iters: u64) -> f64 {
    let t = Instant::now();
    for _ in 0..iters {
        f();
    }
    black_box(());
    t.elapsed().as_secs_f64() * 1e9 / iters as f64
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
