//! pfaff's side of the Pinocchio (C++) peer (`bench/peers/pinocchio_cpp.py`, which drives
//! both and compares them): the same trees, the same states, values and ns/call of the same
//! algorithms.
//!
//! ```text
//! cargo run --release --example pinocchio_peer -- describe-mm
//! cargo run --release --example pinocchio_peer -- values mm|urdf <job.txt>
//! cargo run --release --example pinocchio_peer -- time   mm|urdf <job.txt>
//! cargo run --release --example pinocchio_peer -- paired mm|urdf <job.txt> <libpfaff_pin.so> <pairs>
//! ```
//!
//! * `describe-mm`: the mobile manipulator's tree (TurtleBot3 + OpenMANIPULATOR-X, as
//!   [`MobileManipulator4`] builds it: planar root, wheels, 4 arm joints, grippers locked) as
//!   JSON, for the driver to write the same tree as a URDF for Pinocchio.
//! * `mm`: that tree ([`MobileManipulator4::tree_model`], 9 coordinates); `urdf`: the job's
//!   URDF with a fixed root and the job's locked joints ([`MultibodyModel::from_urdf_file`]).
//! * The job is the text of `bench/peers/pinocchio_cpp/bench.cpp` (the C++ side reads the same
//!   file); its coordinate names must be this model's, in order.
//! * `values`: at every state, JSON of `M` (CRBA), `rnea` (`inverse_dynamics(q, v, a)`), `nle`
//!   (the bias `inverse_dynamics(q, v, 0)` with gravity), `coriolis_plus_gravity`, `gravity`,
//!   `aba` (forward dynamics `M⁻¹(τ − bias)` by Cholesky) and every listed frame's placement.
//! * `time`: JSON of ns/call ([`pfaff::bench::ns_per_call`]) of the same, with `fk` the
//!   allocation-free [`Multibody::frame_placements`] and `aba` the forward dynamics; with
//!   `mm` also `mm_lie`, the mobile manipulator's `L_f h, L_f²h, D` by
//!   [`lie_derivatives_mechanical`] as `examples/bench_report.rs` times it.
//! * `paired`: the same calls, timed in one process beside Pinocchio's: the driver's build of
//!   `bench.cpp` as a shared library is loaded with `dlopen`, and for each algorithm batches of
//!   pfaff's calls and of Pinocchio's (the C++ loop of its `time` mode, one library call per
//!   batch) alternate, the order flipped every pair. JSON of each algorithm's median pfaff and
//!   Pinocchio ns/call and the median per-pair ratio (`mm_lie` against
//!   `computeABADerivatives`). Separate processes do not share a moment of the machine's load,
//!   nor a process's own slow or fast mode; a pair of batches in one process does.

use std::error::Error;
use std::ffi::{CStr, CString, c_char, c_int, c_long, c_void};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use nalgebra::{SMatrix, SVector};
#[path = "support/dl.rs"]
mod dl;

use pfaff::bench::ns_per_call;
use pfaff::control::lie_derivatives_mechanical;
use pfaff::robots::mobile_manipulator::{
    BaseAndJoints, MobileManipulator4, MobileManipulatorOptions,
};
use pfaff::robots::multibody::{
    FramePlacement, Multibody, MultibodyModel, MultibodyOptions, RootJoint,
};

type Res<T> = Result<T, Box<dyn Error>>;

/// The job (see `bench/peers/pinocchio_cpp/bench.cpp` for the format).
struct Job {
    coords: Vec<String>,
    locked: Vec<(String, f64)>,
    frames: Vec<String>,
    target_ms: f64,
    batches: usize,
    timing_state: usize,
    /// `(q, v, a, tau)` per state.
    states: Vec<[Vec<f64>; 4]>,
    urdf: String,
}

/// The job's whitespace-separated tokens, read in order.
struct Tokens(std::vec::IntoIter<String>);

impl Tokens {
    fn next(&mut self, what: &str) -> Res<String> {
        self.0
            .next()
            .ok_or_else(|| format!("job: expected {what}").into())
    }

    fn num(&mut self, what: &str) -> Res<f64> {
        let s = self.next(what)?;
        s.parse::<f64>()
            .map_err(|_| format!("job: expected a number for {what}, got '{s}'").into())
    }

    fn count(&mut self, what: &str) -> Res<usize> {
        let x = self.num(what)?;
        if x >= 0.0 && x.fract() == 0.0 && x < 1e9 {
            Ok(x as usize)
        } else {
            Err(format!("job: {what} must be a count, got {x}").into())
        }
    }

    fn expect(&mut self, key: &str) -> Res<()> {
        let s = self.next(key)?;
        if s == key {
            Ok(())
        } else {
            Err(format!("job: expected '{key}', got '{s}'").into())
        }
    }
}

fn read_job(path: &str) -> Res<Job> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("job {path}: {e}"))?;
    let tokens: Vec<String> = text.split_whitespace().map(str::to_owned).collect();
    let mut t = Tokens(tokens.into_iter());
    t.expect("urdf")?;
    let urdf = t.next("urdf path")?;
    t.expect("coords")?;
    let n = t.count("coords count")?;
    let coords = (0..n)
        .map(|_| t.next("coordinate name"))
        .collect::<Res<Vec<_>>>()?;
    t.expect("lock")?;
    let m = t.count("lock count")?;
    let mut locked = Vec::new();
    for _ in 0..m {
        let name = t.next("locked joint")?;
        locked.push((name, t.num("locked value")?));
    }
    t.expect("frames")?;
    let k = t.count("frames count")?;
    let frames = (0..k)
        .map(|_| t.next("frame name"))
        .collect::<Res<Vec<_>>>()?;
    t.expect("timing")?;
    let target_ms = t.num("target_ms")?;
    let batches = t.count("batches")?;
    let timing_state = t.count("timing state")?;
    t.expect("states")?;
    let s = t.count("states count")?;
    let mut states = Vec::new();
    for _ in 0..s {
        let mut vecs: [Vec<f64>; 4] = Default::default();
        for x in &mut vecs {
            for _ in 0..n {
                x.push(t.num("state value")?);
            }
        }
        states.push(vecs);
    }
    if timing_state >= states.len() {
        return Err("job: need at least one state and a valid timing state".into());
    }
    Ok(Job {
        coords,
        locked,
        frames,
        target_ms,
        batches,
        timing_state,
        states,
        urdf,
    })
}

fn mobile_manipulator() -> Res<MobileManipulator4> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/urdf/turtlebot3_manipulation.urdf");
    Ok(MobileManipulator4::from_urdf_file(
        &path,
        &MobileManipulatorOptions::default(),
    )?)
}

fn json_vec(x: &[f64]) -> String {
    let items: Vec<String> = x.iter().map(|v| format!("{v:e}")).collect();
    format!("[{}]", items.join(", "))
}

fn json_str(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

fn describe_mm() -> Res<()> {
    let mm = mobile_manipulator()?;
    let tree = mm.tree_model();
    let RootJoint::Planar { offset } = tree.root() else {
        return Err("the mobile manipulator's tree has no planar root".into());
    };
    let r = offset.rotation.to_rotation_matrix();
    let rot: Vec<f64> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| r[(i, j)])
        .collect();
    let names = |v: &[String]| -> String {
        let s: Vec<String> = v.iter().map(|n| json_str(n)).collect();
        format!("[{}]", s.join(", "))
    };
    let links: Vec<String> = tree.link_names().iter().map(|n| n.to_string()).collect();
    println!(
        "{{\"urdf\": \"data/urdf/turtlebot3_manipulation.urdf\", \"base_link\": {}, \
         \"offset_translation\": {}, \"offset_rotation\": {}, \"coords\": {}, \
         \"locked_at_zero\": {}, \"wheel_joints\": {}, \"links\": {}, \"gravity\": {:e}}}",
        json_str(&mm.base().diagnostics.base_link),
        json_vec(offset.translation.vector.as_slice()),
        json_vec(&rot),
        names(tree.coordinate_names()),
        names(mm.locked_joints()),
        names(mm.wheel_joints()),
        names(&links),
        tree.gravity(),
    );
    Ok(())
}

/// `M⁻¹(τ − bias)` by Cholesky, the bias `C q̇ + G` by one RNEA with `q̈ = 0`.
fn forward_dynamics<const NV: usize>(
    mb: &Multibody<'_, NV>,
    q: &SVector<f64, NV>,
    v: &SVector<f64, NV>,
    tau: &SVector<f64, NV>,
) -> Option<SVector<f64, NV>> {
    let m = mb.mass_matrix(q);
    let bias = mb.inverse_dynamics(q, v, &SVector::zeros(), true);
    m.cholesky().map(|c| c.solve(&(tau - bias)))
}

fn run<const NV: usize>(
    model: &MultibodyModel,
    job: &Job,
    mode: &str,
    mm: bool,
    paired: Option<(&Pinocchio, usize)>,
) -> Res<()> {
    let mb = model.with_dof::<NV>()?;
    if model.coordinate_names() != job.coords.as_slice() {
        return Err(format!(
            "the job's coordinates {:?} are not the model's {:?}",
            job.coords,
            model.coordinate_names()
        )
        .into());
    }
    let link_ids = job
        .frames
        .iter()
        .map(|f| {
            model
                .link_index(f)
                .ok_or_else(|| format!("no link '{f}' in the model"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let sv = |x: &[f64]| SVector::<f64, NV>::from_column_slice(x);
    let mut frames = vec![FramePlacement::<f64>::identity(); model.link_names().len()];
    match mode {
        "values" => {
            let mut out = Vec::new();
            for [q, v, a, tau] in &job.states {
                let (q, v, a, tau) = (sv(q), sv(v), sv(a), sv(tau));
                let m: SMatrix<f64, NV, NV> = mb.mass_matrix(&q);
                let m_rows: Vec<f64> = (0..NV)
                    .flat_map(|i| (0..NV).map(move |j| (i, j)))
                    .map(|(i, j)| m[(i, j)])
                    .collect();
                let rnea = mb.inverse_dynamics(&q, &v, &a, true);
                let nle = mb.inverse_dynamics(&q, &v, &SVector::zeros(), true);
                let cg = mb.coriolis(&q, &v) + mb.gravity(&q);
                let g = mb.gravity(&q);
                let fd = forward_dynamics(&mb, &q, &v, &tau)
                    .ok_or("M(q) is not positive definite at a job state")?;
                mb.frame_placements(&q, &mut frames)?;
                let mut f = Vec::new();
                for &l in &link_ids {
                    let p = &frames[l];
                    for i in 0..3 {
                        for j in 0..3 {
                            f.push(p.rotation[(i, j)]);
                        }
                    }
                    f.extend_from_slice(p.translation.as_slice());
                }
                out.push(format!(
                    "{{\"M\": {}, \"rnea\": {}, \"nle\": {}, \"coriolis_plus_gravity\": {}, \
                     \"gravity\": {}, \"aba\": {}, \"frames\": {}}}",
                    json_vec(&m_rows),
                    json_vec(rnea.as_slice()),
                    json_vec(nle.as_slice()),
                    json_vec(cg.as_slice()),
                    json_vec(g.as_slice()),
                    json_vec(fd.as_slice()),
                    json_vec(&f)
                ));
            }
            println!("{{\"nv\": {NV}, \"states\": [\n{}\n]}}", out.join(",\n"));
        }
        "time" => {
            let mut rows = TimeRows {
                batches: job.batches,
                target_ms: job.target_ms,
                rows: Vec::new(),
            };
            algorithms(&mb, job, &mut frames, mm, &mut rows)?;
            let items: Vec<String> = rows
                .rows
                .iter()
                .map(|(k, ns)| format!("\"{k}\": {ns:.3}"))
                .collect();
            println!("{{\"nv\": {NV}, \"ns\": {{{}}}}}", items.join(", "));
        }
        "paired" => {
            let (pin, pairs) =
                paired.ok_or("paired: the library and the pair count are missing")?;
            let mut rows = PairedRows {
                pin,
                pairs,
                target_ms: job.target_ms,
                rows: Vec::new(),
            };
            algorithms(&mb, job, &mut frames, mm, &mut rows)?;
            let items: Vec<String> = rows
                .rows
                .iter()
                .map(|(k, p, n, r)| {
                    format!(
                        "\"{k}\": {{\"pfaff_ns\": {p:.3}, \"pinocchio_ns\": {n:.3}, \"ratio\": {r:.4}}}"
                    )
                })
                .collect();
            println!(
                "{{\"nv\": {NV}, \"pairs\": {pairs}, \"paired\": {{{}}}}}",
                items.join(", ")
            );
        }
        other => return Err(format!("unknown mode '{other}' (values|time|paired)").into()),
    }
    Ok(())
}

/// What is done with each timed call: timed alone (`time`) or in pairs of batches with
/// Pinocchio's (`paired`). `pin` is the algorithm's number in `bench.cpp`'s `run_alg`.
trait Visit {
    fn visit<F: FnMut()>(&mut self, name: &'static str, pin: c_int, f: F) -> Res<()>;
}

/// The timed calls at the job's timing state, in the order of `bench.cpp`'s rows: CRBA,
/// `rnea`, `nle`, gravity, `fk` (the allocation-free frame placements), `aba` (forward
/// dynamics by Cholesky) and, with `mm`, the mobile manipulator's `L_f h, L_f²h, D` by the
/// mechanical engine at the state and outputs of `examples/bench_report.rs` (set against
/// `computeABADerivatives`).
fn algorithms<const NV: usize, V: Visit>(
    mb: &Multibody<'_, NV>,
    job: &Job,
    frames: &mut [FramePlacement<f64>],
    mm: bool,
    out: &mut V,
) -> Res<()> {
    let sv = |x: &[f64]| SVector::<f64, NV>::from_column_slice(x);
    let [q, v, a, tau] = &job.states[job.timing_state];
    let (q, v, a, tau) = (sv(q), sv(v), sv(a), sv(tau));
    let z = SVector::<f64, NV>::zeros();
    out.visit("crba", 0, || {
        black_box(mb.mass_matrix(black_box(&q)));
    })?;
    out.visit("rnea", 1, || {
        black_box(mb.inverse_dynamics(black_box(&q), black_box(&v), black_box(&a), true));
    })?;
    out.visit("nle", 2, || {
        black_box(mb.inverse_dynamics(black_box(&q), black_box(&v), black_box(&z), true));
    })?;
    out.visit("gravity", 3, || {
        black_box(mb.gravity(black_box(&q)));
    })?;
    out.visit("fk", 4, || {
        let r = mb.frame_placements(black_box(&q), frames);
        black_box((r.is_ok(), &*frames));
    })?;
    out.visit("aba", 5, || {
        black_box(forward_dynamics(
            mb,
            black_box(&q),
            black_box(&v),
            black_box(&tau),
        ));
    })?;
    if mm {
        let mm = mobile_manipulator()?;
        let out_map = BaseAndJoints::default();
        let q = SVector::<f64, 7>::from_column_slice(&[0.5, -0.3, 0.4, 0.2, -0.4, 0.3, 0.5]);
        let v = SVector::<f64, 6>::from_column_slice(&[0.15, 0.2, 0.1, -0.2, 0.15, 0.05]);
        let ones = SVector::<f64, 6>::from_element(1.0);
        out.visit("mm_lie", 6, || {
            black_box(lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(
                &mm,
                black_box(&ones),
                &out_map,
                black_box(&q),
                black_box(&v),
            ));
        })?;
    }
    Ok(())
}

/// `time`: ns/call of each, alone ([`ns_per_call`]).
struct TimeRows {
    batches: usize,
    target_ms: f64,
    rows: Vec<(&'static str, f64)>,
}

impl Visit for TimeRows {
    fn visit<F: FnMut()>(&mut self, name: &'static str, _pin: c_int, f: F) -> Res<()> {
        self.rows
            .push((name, ns_per_call(f, self.batches, self.target_ms)));
        Ok(())
    }
}

/// `paired`: per algorithm, `pairs` pairs of batches (each ≈ `target_ms`), pfaff's and
/// Pinocchio's alternating, the order flipped every pair; the medians of pfaff's and
/// Pinocchio's ns/call and of the per-pair ratio.
struct PairedRows<'p> {
    pin: &'p Pinocchio,
    pairs: usize,
    target_ms: f64,
    rows: Vec<(&'static str, f64, f64, f64)>,
}

impl Visit for PairedRows<'_> {
    fn visit<F: FnMut()>(&mut self, name: &'static str, pin: c_int, mut f: F) -> Res<()> {
        let ms = self.target_ms;
        let n_pfaff = calibrate(|n| Ok(batch(&mut f, n)), ms)?;
        let n_pin = calibrate(|n| self.pin.batch(pin, n), ms)?;
        let (mut tp, mut tn, mut r) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..self.pairs {
            let (x, y) = if k % 2 == 0 {
                let x = batch(&mut f, n_pfaff);
                (x, self.pin.batch(pin, n_pin)?)
            } else {
                let y = self.pin.batch(pin, n_pin)?;
                (batch(&mut f, n_pfaff), y)
            };
            tp.push(x);
            tn.push(y);
            r.push(x / y);
        }
        self.rows
            .push((name, median(&mut tp), median(&mut tn), median(&mut r)));
        Ok(())
    }
}

/// The iteration count that makes a batch ≈ `target_ms` (`ns_for(n)`: ns/call of a batch of
/// `n`): quadruple from 1 until a batch takes a quarter of it, then scale (the method of
/// [`ns_per_call`] and of `bench.cpp`).
fn calibrate(mut ns_for: impl FnMut(u64) -> Res<f64>, target_ms: f64) -> Res<u64> {
    let mut n = 1u64;
    loop {
        let ms = ns_for(n)? * n as f64 * 1e-6;
        if ms >= target_ms / 4.0 || n >= 1 << 30 {
            return Ok(((n as f64) * target_ms / ms.max(1e-6)).ceil().max(1.0) as u64);
        }
        n *= 4;
    }
}

/// ns/call of a batch of `iters` calls of `f`.
fn batch(f: &mut impl FnMut(), iters: u64) -> f64 {
    let t = Instant::now();
    for _ in 0..iters {
        f();
    }
    t.elapsed().as_secs_f64() * 1e9 / iters as f64
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `void* pfaff_pin_open(const char* job, char* err, int err_len)`.
type OpenFn = unsafe extern "C" fn(*const c_char, *mut c_char, c_int) -> *mut c_void;
/// `int pfaff_pin_run(void* handle, int alg, long iters)`.
type RunFn = unsafe extern "C" fn(*mut c_void, c_int, c_long) -> c_int;
/// `void pfaff_pin_close(void* handle)`.
type CloseFn = unsafe extern "C" fn(*mut c_void);

/// Pinocchio's side, from `bench.cpp` built as a shared library: the job's reduced model at
/// its timing state.
struct Pinocchio {
    handle: *mut c_void,
    run: RunFn,
    close: CloseFn,
}

impl Pinocchio {
    fn load(so: &str, job: &str) -> Res<Self> {
        let c_job = CString::new(job).map_err(|_| format!("{job}: path contains NUL"))?;
        let lib = dl::Library::open(so)?;
        let sym = |name: &str| lib.symbol(name);
        // SAFETY: the three symbols have the types `bench.cpp` declares (extern "C", written
        // above as OpenFn, RunFn, CloseFn); `open` gets NUL-terminated strings and the length of
        // its error buffer.
        unsafe {
            let open: OpenFn = std::mem::transmute::<*mut c_void, OpenFn>(sym("pfaff_pin_open")?);
            let run: RunFn = std::mem::transmute::<*mut c_void, RunFn>(sym("pfaff_pin_run")?);
            let close: CloseFn =
                std::mem::transmute::<*mut c_void, CloseFn>(sym("pfaff_pin_close")?);
            let mut err = [0 as c_char; 512];
            let handle = open(c_job.as_ptr(), err.as_mut_ptr(), err.len() as c_int);
            if handle.is_null() {
                let msg = CStr::from_ptr(err.as_ptr()).to_string_lossy();
                return Err(format!("{so}: cannot load the job {job}: {msg}").into());
            }
            Ok(Self { handle, run, close })
        }
    }

    /// ns/call of a batch of `iters` calls of algorithm `alg`, looped in C++.
    fn batch(&self, alg: c_int, iters: u64) -> Res<f64> {
        let n = c_long::try_from(iters)?;
        let t = Instant::now();
        // SAFETY: `handle` is the live handle from `pfaff_pin_open` (closed only on drop).
        let rc = unsafe { (self.run)(self.handle, alg, n) };
        let ns = t.elapsed().as_secs_f64() * 1e9 / iters as f64;
        if rc != 0 {
            return Err(format!("pfaff_pin_run: unknown algorithm {alg}").into());
        }
        Ok(ns)
    }
}

impl Drop for Pinocchio {
    fn drop(&mut self) {
        // SAFETY: the handle came from `pfaff_pin_open` and is closed once.
        unsafe { (self.close)(self.handle) }
    }
}

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: pinocchio_peer describe-mm | (values|time) (mm|urdf) <job.txt> \
                 | paired (mm|urdf) <job.txt> <libpfaff_pin.so> <pairs>";
    let (mode, tree, job_path, paired) = match args.as_slice() {
        [d] if d == "describe-mm" => return describe_mm(),
        [mode, tree, job] if mode != "paired" => (mode, tree, job, None),
        [mode, tree, job, so, pairs] if mode == "paired" => {
            let pairs = pairs
                .parse::<usize>()
                .ok()
                .filter(|&p| p > 0)
                .ok_or_else(|| format!("pairs must be a positive count, got '{pairs}'"))?;
            (mode, tree, job, Some((so, pairs)))
        }
        _ => return Err(usage.into()),
    };
    let pin = match paired {
        Some((so, pairs)) => Some((Pinocchio::load(so, job_path)?, pairs)),
        None => None,
    };
    let paired = pin.as_ref().map(|(p, n)| (p, *n));
    let job = read_job(job_path)?;
    let (model, mm) = match tree.as_str() {
        "mm" => (mobile_manipulator()?.tree_model().clone(), true),
        "urdf" => (
            MultibodyModel::from_urdf_file(
                Path::new(&job.urdf),
                &MultibodyOptions {
                    locked_joints: job.locked.clone(),
                    ..MultibodyOptions::default()
                },
            )?,
            false,
        ),
        other => return Err(format!("unknown tree '{other}' (mm|urdf); {usage}").into()),
    };
    match model.nv() {
        7 => run::<7>(&model, &job, mode, mm, paired),
        9 => run::<9>(&model, &job, mode, mm, paired),
        30 => run::<30>(&model, &job, mode, mm, paired),
        n => Err(format!("nv = {n}: this example is built for 7, 9 and 30").into()),
    }
}
