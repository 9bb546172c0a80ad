//! Trace-then-evaluate: the Lie-derivative engine (eqs. 11–12) traced once with `T = Traced`
//! at a sample state, the graph evaluated at 20 random states, equals the `f64` engine there;
//! a branchy model exports with its condition; a model reading `re()` is refused.

use nalgebra::{Matrix1x3, Matrix3, Matrix3x2, SVector};
use pfaff_control::{Reduced, lie_derivatives, lie_derivatives_generic};
use pfaff_model::{OnConfiguration, PfaffianSystem, Scalar};
use pfaff_robots::wmr::{LookAhead, Wmr};
use pfaff_symbolic::{Export, ExportOptions, Matrix, Rel, SymbolicError, Traced, Tracer};

/// A small deterministic generator (SplitMix64), uniform in [lo, hi).
struct Rng(u64);
impl Rng {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn wmr_lie_derivatives_trace_then_evaluate_equals_the_f64_engine() {
    let wmr = Wmr::paper();
    let motor = wmr.params().motor().unwrap();
    let reduced = Reduced::new(&wmr, &motor);
    let output = LookAhead::PAPER;
    let out = OnConfiguration(&output);
    let tracer = Tracer::begin().unwrap();
    let names = ["x0", "y0", "phi", "v", "omega"];
    let sample = [0.4, -0.3, 0.7, 0.5, -0.2];
    let x = SVector::<Traced, 5>::from_fn(|i, _| tracer.var(names[i], sample[i]));
    let lie = lie_derivatives_generic::<Traced, _, _, 5, 2, 2>(&reduced, &out, &x);
    let (h, lf, lf2, d) = (lie.h, lie.lie_f_h, lie.lie_f2_h, lie.decoupling);
    let e = Export::new(
        tracer.finish(),
        vec![
            Matrix::from_smatrix("h", &h),
            Matrix::from_smatrix("Lf_h", &lf),
            Matrix::from_smatrix("Lf2_h", &lf2),
            Matrix::from_smatrix("D", &d),
        ],
    )
    .unwrap();
    assert!(e.stats().op_nodes < 200, "{:?}", e.stats());
    let mut rng = Rng(7);
    for _ in 0..20 {
        let xs: Vec<f64> = (0..5).map(|_| rng.next(-3.0, 3.0)).collect();
        assert!(e.guards_hold(&xs).unwrap());
        let got = e.eval(&xs).unwrap();
        let lie =
            lie_derivatives(&reduced, &out, &SVector::<f64, 5>::from_column_slice(&xs)).unwrap();
        let want: [Vec<f64>; 4] = [
            lie.h.iter().copied().collect(),
            lie.lie_f_h.iter().copied().collect(),
            lie.lie_f2_h.iter().copied().collect(),
            (0..2)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| lie.decoupling[(i, j)])
                .collect(),
        ];
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            for (a, b) in g.iter().zip(w) {
                assert!(close(*a, *b), "output {k} at {xs:?}: {a} vs {b}");
            }
        }
    }
}

/// A unicycle whose yaw inertia is `1 + x` for `x > 0` and `1` otherwise: a model with a branch
/// on the configuration, written once for every scalar. `READ` branches through `re()`.
struct Kinked<const READ: bool>;

impl<const READ: bool> Kinked<READ> {
    fn yaw_inertia<T: Scalar>(q0: T) -> T {
        let positive = if READ { q0.re() > 0.0 } else { q0 > 0.0 };
        if positive { q0 + 1.0 } else { T::one() }
    }
}

impl<const READ: bool> PfaffianSystem<3, 1, 2> for Kinked<READ> {
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3<T> {
        let (z, m) = (T::zero(), T::from(2.0));
        Matrix3::new(m, z, z, z, m, z, z, z, Self::yaw_inertia(q[0]))
    }
    fn coriolis_matrix<T: Scalar>(&self, _q: &SVector<T, 3>, _qd: &SVector<T, 3>) -> Matrix3<T> {
        Matrix3::zeros()
    }
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        let (s, c) = q[2].sin_cos();
        Matrix3x2::new(c, T::zero(), s, T::zero(), T::zero(), T::one())
    }
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix1x3<T> {
        let (s, c) = q[2].sin_cos();
        Matrix1x3::new(-s, c, T::zero())
    }
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 3>) -> Matrix3x2<T> {
        let (s, c) = q[2].sin_cos();
        Matrix3x2::new(c, T::zero(), s, T::zero(), T::zero(), T::one())
    }
}

fn trace_kinked<const READ: bool>(options: ExportOptions) -> Result<Export, SymbolicError> {
    let sys = Kinked::<READ>;
    let reduced = Reduced::new(&sys, &pfaff_model::DirectTorque);
    let output = LookAhead { l: 0.2 };
    let out = OnConfiguration(&output);
    let tracer = Tracer::begin()?;
    let sample = [0.5, 0.1, 0.3, 1.0, 0.4];
    let x = SVector::<Traced, 5>::from_fn(|i, _| tracer.var(&format!("x{i}"), sample[i]));
    let lie = lie_derivatives_generic::<Traced, _, _, 5, 2, 2>(&reduced, &out, &x);
    let (lf2, d) = (lie.lie_f2_h, lie.decoupling);
    Export::with_options(
        tracer.finish(),
        vec![
            Matrix::from_smatrix("Lf2_h", &lf2),
            Matrix::from_smatrix("D", &d),
        ],
        options,
    )
}

#[test]
fn a_branch_on_a_traced_value_is_exported_with_its_condition() {
    let e = trace_kinked::<false>(ExportOptions::default()).unwrap();
    let x0 = e.var_names().iter().position(|n| n == "x0").unwrap() as u32;
    let on_x0 = e.guards().iter().any(|g| {
        g.rel == Rel::Gt && matches!(e.ops()[g.lhs as usize], pfaff_symbolic::Op::Var(k) if k == x0)
    });
    assert!(on_x0, "guard x0 > 0 recorded: {:?}", e.guards());
    let py = pfaff_symbolic::emit_sympy(&e);
    assert!(py.contains("sympy.Gt(x0, sympy.Integer(0))"), "{py}");
    assert!(pfaff_symbolic::emit_latex(&e).contains(r"\text{valid where } x_{0} > 0"));
    let rust = pfaff_symbolic::emit_rust(&e, "kinked").unwrap();
    assert!(rust.contains("valid &= x[0] > 0.0;"), "{rust}");
    // Where the condition holds the export is the model; where it fails it says so.
    let sys = Kinked::<false>;
    let reduced = Reduced::new(&sys, &pfaff_model::DirectTorque);
    let output = LookAhead { l: 0.2 };
    let out = OnConfiguration(&output);
    let mut rng = Rng(11);
    for _ in 0..20 {
        let xs: Vec<f64> = (0..5).map(|_| rng.next(-2.0, 2.0)).collect();
        let holds = e.guards_hold(&xs).unwrap();
        assert_eq!(holds, xs[0] > 0.0, "{xs:?}");
        if holds {
            let lie = lie_derivatives(&reduced, &out, &SVector::<f64, 5>::from_column_slice(&xs))
                .unwrap();
            let got = e.eval(&xs).unwrap();
            for (a, b) in got[0].iter().zip(lie.lie_f2_h.iter()) {
                assert!(close(*a, *b), "{a} vs {b}");
            }
        }
    }
}

#[test]
fn a_branch_through_re_is_refused_with_a_clear_error() {
    let err = trace_kinked::<true>(ExportOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, SymbolicError::ValueReads { .. }), "{msg}");
    assert!(
        msg.contains("re()") && msg.contains("allow_value_reads"),
        "{msg}"
    );
    let e = trace_kinked::<true>(ExportOptions {
        allow_value_reads: true,
    })
    .unwrap();
    assert!(!e.value_reads().is_empty());
}

#[test]
fn dual_numbers_over_traced_record_both_parts() {
    // d/dx (x sin x) = sin x + x cos x, by one Dual<Traced> pass.
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.8);
    let d = num_dual::Dual::new(x, Traced::from(1.0));
    let y = d * num_dual::DualNum::sin(&d);
    let e = Export::new(t.finish(), vec![Matrix::column("dy", &[y.eps])]).unwrap();
    for a in [0.8, -1.3, 2.9] {
        let got = e.eval(&[a]).unwrap()[0][0];
        assert!(close(got, a.sin() + a * a.cos()));
    }
}
