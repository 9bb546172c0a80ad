//! # pfaff-symbolic
//!
//! Symbolic export for pfaff: trace the unchanged trait impls of a robot, the reduction
//! (eqs. 5–8 of Shojaei et al., ISME2010) and the Lie-derivative engine (eqs. 11–12) into an
//! expression graph, and print it for SymPy, LaTeX or Rust.
//!
//! * [`Traced`] is a `Copy` scalar — a value at the sample point and a node id in a
//!   thread-local arena — implementing everything [`pfaff_model::Scalar`] needs, so generic
//!   code runs with `T = Traced` and with dual numbers over it (`Dual<Traced>`,
//!   `Dual<Dual<Traced>>`). A [`Tracer`] owns the arena while it lives.
//! * Recording hash-conses (same operation on the same children ⇒ same node; `+` and `·`
//!   with ordered children), folds constants and simplifies `x·0 → 0`, `x·1 → x`, `x·(−1) → −x`,
//!   `x+0 → x`, `x−0 → x`, `0−x → −x`, `x−x → 0`, `−(−x) → x`, `x/1 → x`, `0/x → 0`
//!   (the `·0`, `0/x` and `x−x` rules assume finite values, as a symbolic system does).
//! * A branch taken on a traced value (`<`, `==`, `is_positive`, …) follows the sample and is
//!   recorded as a [`Guard`]; exports list them (SymPy `conditions`, LaTeX "valid where",
//!   Rust returns `false`). Reading a traced value as a plain `f64` ([`num_dual::DualStruct::re`])
//!   is a [`ValueRead`]: an [`Export`] refuses it unless [`ExportOptions::allow_value_reads`].
//! * [`Export`] keeps only the nodes the requested outputs (and guards) need;
//!   [`Export::eval`] evaluates them at other inputs (trace-then-evaluate);
//!   [`emit_sympy`], [`emit_latex`], [`emit_rust`] print them.
//!
//! ```
//! use pfaff_symbolic::{Export, Matrix, Tracer, emit_rust};
//!
//! let tracer = Tracer::begin()?;
//! let x = tracer.var("x", 2.0);
//! let y = (x * x + 0.0) * 1.0; // simplified to one node x²·… on the fly
//! let export = Export::new(tracer.finish(), vec![Matrix::column("y", &[y])])?;
//! assert_eq!(export.stats().op_nodes, 1);
//! assert_eq!(export.eval(&[3.0])?, vec![vec![9.0]]);
//! assert!(emit_rust(&export, "square")?.contains("let t1 = x[0] * x[0];"));
//! # Ok::<(), pfaff_symbolic::SymbolicError>(())
//! ```

mod emit;
mod error;
mod export;
mod graph;
mod scalar_impls;
mod trace;

pub use emit::{emit_latex, emit_rust, emit_sympy, latex_name};
pub use error::SymbolicError;
pub use export::{Export, ExportOptions, ExportStats, Matrix, OutputMatrix};
pub use graph::{Bin, Fun, Graph, Guard, NodeId, Op, Rel, ValueRead};
pub use trace::{Traced, Tracer};

/// The README example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

#[cfg(test)]
mod tests {
    use super::*;
    use pfaff_model::Scalar;

    fn assert_scalar<T: Scalar>() {}

    #[test]
    fn traced_and_duals_over_it_are_scalars() {
        assert_scalar::<Traced>();
        assert_scalar::<num_dual::Dual<Traced>>();
        assert_scalar::<num_dual::Dual<num_dual::Dual<Traced>>>();
    }
}
