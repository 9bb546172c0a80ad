//! The cost of one `pfaff eval` report in Rust (`pfaff::eval::eval_wmr`: model, Lie
//! derivatives, four controller evaluations), to set beside the per-call time of
//! `pfaff.eval_wmr` from Python (docs/python.md).
//!
//! `cargo run --release --example eval_timing`

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Vector5;
use pfaff::control::Lissajous;
use pfaff::robots::wmr::Wmr;

fn main() {
    let wmr = Wmr::paper();
    let x = Vector5::new(1.0, 2.0, 0.3, 0.5, -0.2);
    let n = 20_000;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        for _ in 0..n {
            let r = pfaff::eval::eval_wmr(
                &wmr,
                &pfaff::robots::wmr::LookAhead::PAPER,
                black_box(&x),
                None,
                10.0,
                &Lissajous::TEXT,
            );
            black_box(r.expect("eval"));
        }
        best = best.min(t0.elapsed().as_secs_f64() / n as f64);
    }
    println!(
        "eval_wmr (Rust): {:.2} us/call (best of 5 x {n})",
        best * 1e6
    );
}
