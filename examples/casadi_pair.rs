//! pfaff's WMR control step and CasADi's generated C for the same step, timed in one process
//! with interleaved batches (issue 22, Anchor 2).
//!
//! `cargo run --release --example casadi_pair -- --so bench/peers/build/wmr_casadi_gen.so [--json] [--quick]`
//!
//! `bench/peers/wmr_casadi.py` writes and compiles that shared library (CasADi SX → C,
//! `cc -O3 -shared -fPIC`); `bench/peers/run_all.py` runs this example after it. The library
//! is loaded with `dlopen`, so the same process times both sides and the load of the machine
//! cancels in each pair of batches, which it does not between the separate processes of the
//! C harness and `bench_report`.
//!
//! Both sides get the same inputs (the spec's case C, σ = 0.1, the paper's gains, `Γ` and
//! floors) and are first compared value by value (`u_cmd`, `u_sat`, `W`, `θ̂̇` to 1e-12 of
//! each quantity's scale), then timed in two pairings that do the same work:
//!
//! * `fixed`: every call at the same `x, t, θ̂` — pfaff's `AdaptiveController::evaluate`
//!   against one call of CasADi's `wmr_step` (the C harness's loop);
//! * `carried`: a controller period, `θ̂` carried from call to call — pfaff's
//!   `AdaptiveController::step` (evaluate, `θ̂ ← max(θ̂ + dt θ̂̇, floors)`) against `wmr_step`
//!   followed by the same update written here, its `θ̂` fed back as the next call's input.
//!
//! Prints `ratio_pfaff_ad_over_casadi_c_fixed=` and `ratio_pfaff_ad_over_casadi_c_carried=`
//! (medians over the pairs of the per-pair ratio); with `--json` the last line is one JSON
//! object instead. Exit status 1 if the library cannot be loaded or the values differ.

use std::ffi::{c_int, c_longlong, c_void};
use std::hint::black_box;

#[path = "support/dl.rs"]
mod dl;

use pfaff::bench::{paired, wmr_timing_case};
use pfaff::control::{AdaptationError, AdaptiveController, Lissajous, SparseAdRegressor};
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrTheta};

/// `int wmr_step(const double** arg, double** res, long long* iw, double* w, int mem)`.
type StepFn = unsafe extern "C" fn(
    *const *const f64,
    *const *mut f64,
    *mut c_longlong,
    *mut f64,
    c_int,
) -> c_int;
/// `int wmr_step_work(long long* sz_arg, long long* sz_res, long long* sz_iw, long long* sz_w)`.
type WorkFn = unsafe extern "C" fn(
    *mut c_longlong,
    *mut c_longlong,
    *mut c_longlong,
    *mut c_longlong,
) -> c_int;
type CountFn = unsafe extern "C" fn() -> c_longlong;

/// CasADi's generated `wmr_step` (4 inputs: x 5, t 1, θ̂ 6, σ 1; 4 outputs: `u_cmd` 2,
/// `u_sat` 2, `W` 2 × 6 column-major, `θ̂̇` 6), loaded from its shared library.
struct Casadi {
    step: StepFn,
    iw: Vec<c_longlong>,
    w: Vec<f64>,
}

/// The outputs of one call: `u_cmd`, `u_sat`, `W` (row-major 2 × 6), `θ̂̇`.
type Outputs = ([f64; 2], [f64; 2], [[f64; 6]; 2], [f64; 6]);

impl Casadi {
    fn load(path: &str) -> Result<Self, String> {
        let lib = dl::Library::open(path)?;
        let sym = |name: &str| lib.symbol(name);
        // SAFETY: the symbols' types are the ones CasADi's code generator writes into
        // wmr_casadi_gen.h (checked below by the function's declared numbers of inputs and
        // outputs and its work sizes).
        unsafe {
            let step: StepFn = std::mem::transmute::<*mut c_void, StepFn>(sym("wmr_step")?);
            let work: WorkFn = std::mem::transmute::<*mut c_void, WorkFn>(sym("wmr_step_work")?);
            let n_in: CountFn = std::mem::transmute::<*mut c_void, CountFn>(sym("wmr_step_n_in")?);
            let n_out: CountFn =
                std::mem::transmute::<*mut c_void, CountFn>(sym("wmr_step_n_out")?);
            if n_in() != 4 || n_out() != 4 {
                return Err(format!(
                    "{path}: wmr_step has {} inputs and {} outputs, expected 4 and 4",
                    n_in(),
                    n_out()
                ));
            }
            let (mut a, mut r, mut iw, mut w) = (0, 0, 0, 0);
            if work(&mut a, &mut r, &mut iw, &mut w) != 0 {
                return Err(format!("{path}: wmr_step_work failed"));
            }
            if a > 4 || r > 4 {
                return Err(format!(
                    "{path}: wmr_step needs {a} argument and {r} result pointers, expected 4"
                ));
            }
            Ok(Self {
                step,
                iw: vec![0; iw.max(1) as usize],
                w: vec![0.0; w.max(1) as usize],
            })
        }
    }

    /// One call; `out` receives the 22 outputs in CasADi's order. Returns the function's
    /// status (0 on success), checked where values are compared.
    #[inline(always)]
    fn call(
        &mut self,
        x: &[f64; 5],
        t: &f64,
        th: &[f64; 6],
        sigma: &f64,
        out: &mut [f64; 22],
    ) -> c_int {
        let arg: [*const f64; 4] = [x.as_ptr(), t, th.as_ptr(), sigma];
        let o = out.as_mut_ptr();
        // SAFETY: the output blocks are disjoint slices of `out` (2 + 2 + 12 + 6 = 22).
        let res: [*mut f64; 4] = unsafe { [o, o.add(2), o.add(4), o.add(16)] };
        // SAFETY: pointers to live arrays of the sizes the function's sparsity declares; work
        // arrays of the sizes `wmr_step_work` returned.
        unsafe {
            (self.step)(
                arg.as_ptr(),
                res.as_ptr(),
                self.iw.as_mut_ptr(),
                self.w.as_mut_ptr(),
                0,
            )
        }
    }

    fn outputs(out: &[f64; 22]) -> Outputs {
        let mut w = [[0.0; 6]; 2];
        for j in 0..6 {
            for i in 0..2 {
                w[i][j] = out[4 + 2 * j + i];
            }
        }
        (
            [out[0], out[1]],
            [out[2], out[3]],
            w,
            std::array::from_fn(|i| out[16 + i]),
        )
    }
}

/// `max |a − b| ≤ 1e-12 · max(1, max |b|)` over one quantity.
fn agree(name: &str, a: &[f64], b: &[f64]) -> Result<f64, String> {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if err.is_finite() && err <= 1e-12 * scale {
        Ok(err / scale)
    } else {
        Err(format!(
            "{name}: pfaff {a:?} and CasADi {b:?} differ by {err:e} (scale {scale:e})"
        ))
    }
}

fn main() {
    if let Err(e) = run() {
        eprintln!("casadi_pair: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let so = args
        .iter()
        .position(|a| a == "--so")
        .and_then(|i| args.get(i + 1))
        .ok_or("usage: casadi_pair --so PATH [--json] [--quick]")?;
    for a in args.iter().skip(1) {
        if a.starts_with("--") && !["--so", "--json", "--quick"].contains(&a.as_str()) {
            return Err(format!("unknown option {a}"));
        }
    }
    let json = args.iter().any(|a| a == "--json");
    let (pairs, ms) = if args.iter().any(|a| a == "--quick") {
        (5, 10.0)
    } else {
        (21, 40.0)
    };
    let mut casadi = Casadi::load(so)?;

    // Case C of the spec's reference file (as bench_report and the peers).
    let p = WmrParams::PAPER;
    let out = LookAhead::PAPER;
    let model = WmrTheta::new(&p);
    let (x, t, th_hat) = wmr_timing_case();
    let sigma = pfaff::paper::SIGMA;
    let dt = 0.02;
    let cfg = pfaff::paper::controller_config(sigma, AdaptationError::Paper, true)
        .map_err(|e| e.to_string())?;
    let reference = Lissajous::TEXT;
    let new_ctl = || {
        AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
            &model,
            &out,
            SparseAdRegressor::<_, _, 3>::new(&model, &out),
            cfg,
            th_hat,
        )
        .map_err(|e| e.to_string())
    };
    let floors = pfaff::paper::THETA_FLOORS;

    // Values first.
    let xs: [f64; 5] = x.into();
    let th0: [f64; 6] = th_hat.into();
    let mut buf = [0.0; 22];
    let status = casadi.call(&xs, &t, &th0, &sigma, &mut buf);
    if status != 0 {
        return Err(format!("{so}: wmr_step returned status {status}"));
    }
    let (ua_cmd, ua_sat, w, th_dot) = Casadi::outputs(&buf);
    let ctl = new_ctl()?;
    let s = ctl.evaluate(t, &x, &reference).map_err(|e| e.to_string())?;
    let mut worst = 0.0f64;
    worst = worst.max(agree("u_cmd", s.ua_cmd.as_slice(), &ua_cmd)?);
    worst = worst.max(agree("u_sat", s.ua_sat.as_slice(), &ua_sat)?);
    let w_pf: Vec<f64> = (0..2)
        .flat_map(|i| (0..6).map(move |j| (i, j)))
        .map(|(i, j)| s.w[(i, j)])
        .collect();
    worst = worst.max(agree("W", &w_pf, w.as_flattened())?);
    worst = worst.max(agree("theta_hat_dot", s.theta_hat_dot.as_slice(), &th_dot)?);

    // The update the carried pairing adds to CasADi's call: pfaff's law.update with the floors.
    let update = |th: &mut [f64; 6], rate: &[f64]| {
        for i in 0..6 {
            th[i] += rate[i] * dt;
        }
        for &(i, lo) in &floors {
            th[i] = th[i].max(lo);
        }
    };
    // The carried update gives the same θ̂ on both sides after one period.
    let mut ctl_c = new_ctl()?;
    ctl_c
        .step(t, &x, &reference, dt)
        .map_err(|e| e.to_string())?;
    let mut th1 = th0;
    update(&mut th1, &th_dot);
    worst = worst.max(agree(
        "theta_hat after one period",
        ctl_c.theta_hat().as_slice(),
        &th1,
    )?);

    // Fixed inputs on both sides.
    let (pf_fixed, ca_fixed, r_fixed) = paired(
        || {
            black_box(&ctl.evaluate(black_box(t), black_box(&x), &reference));
        },
        || {
            black_box(casadi.call(
                black_box(&xs),
                black_box(&t),
                black_box(&th0),
                black_box(&sigma),
                &mut buf,
            ));
            black_box(&buf);
        },
        pairs,
        ms,
    );
    // θ̂ carried on both sides.
    let mut ctl_s = new_ctl()?;
    let mut th_c = th0;
    let (pf_carried, ca_carried, r_carried) = paired(
        || {
            black_box(&ctl_s.step(black_box(t), black_box(&x), &reference, dt));
        },
        || {
            black_box(casadi.call(
                black_box(&xs),
                black_box(&t),
                &th_c,
                black_box(&sigma),
                &mut buf,
            ));
            let rate: [f64; 6] = std::array::from_fn(|i| buf[16 + i]);
            update(&mut th_c, &rate);
            black_box(&buf);
        },
        pairs,
        ms,
    );

    if json {
        println!(
            "{{\"values_max_rel_diff\": {worst:e}, \"pairs\": {pairs}, \"pfaff_fixed_ns\": {pf_fixed:.3}, \"casadi_c_fixed_ns\": {ca_fixed:.3}, \"ratio_fixed\": {r_fixed:.4}, \"pfaff_carried_ns\": {pf_carried:.3}, \"casadi_c_carried_ns\": {ca_carried:.3}, \"ratio_carried\": {r_carried:.4}}}"
        );
    } else {
        println!("values: pfaff and CasADi agree to {worst:.1e} of each quantity's scale");
        println!(
            "{:<58} {:>9} {:>9} {:>6}",
            "pairing (median over interleaved pairs)", "pfaff", "CasADi", "ratio"
        );
        println!(
            "{:<58} {pf_fixed:>9.1} {ca_fixed:>9.1} {r_fixed:>6.2}",
            "fixed x, t, θ̂: evaluate / wmr_step [ns]"
        );
        println!(
            "{:<58} {pf_carried:>9.1} {ca_carried:>9.1} {r_carried:>6.2}",
            "θ̂ carried: step / wmr_step + θ̂ update [ns]"
        );
        println!("ratio_pfaff_ad_over_casadi_c_fixed={r_fixed:.2}");
        println!("ratio_pfaff_ad_over_casadi_c_carried={r_carried:.2}");
    }
    Ok(())
}
