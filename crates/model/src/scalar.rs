//! The scalar type robot code is written in.
//!
//! Robot code is written once, generic over `T: Scalar`, and runs with `f64` and with
//! `num-dual`'s forward-mode dual numbers, nested to any depth (`Dual<DualSVec64<3>>` …).
//! `Scalar` is a blanket alias of `num_dual::DualNum<Primitive = f64> + Copy`, so no
//! robot author ever implements it. Branch only on the real part (`x.re()`), so that `f64`
//! and dual evaluations take the same path.
//!
//! Why the model crate depends on `num-dual` although it does no differentiation itself: the
//! generic reduction needs `Ṡ` along `q̇ = S v` inside code that is itself generic over the
//! scalar, i.e. it must add one more dual level to an arbitrary `T`. Only a scalar bound that
//! *is* the AD crate's trait can express "`Dual<T>` is a scalar whenever `T` is"; an AD-free
//! trait would need its own dual type (hand-writing what num-dual does).

use nalgebra::{SMatrix, SVector};
pub use num_dual::{DualNum, DualStruct};

/// A real scalar: `f64`, or a (possibly nested) dual number over `f64`.
///
/// Provides, through `num_dual::DualNum`: `+ - * /`, `sin_cos`, `sqrt`, `tanh`, `recip`,
/// `powi`, `T::from(f64)` and `x.re()` (with `DualStruct` in scope). nalgebra's statically
/// sized products, transposes and sums of `SMatrix<T, R, C>` work with no allocator bounds.
pub trait Scalar: DualNum<Primitive = f64> + Copy + Send + Sync {}

impl<T: DualNum<Primitive = f64> + Copy + Send + Sync> Scalar for T {}

/// The constant `x` as a scalar `T` (all derivative parts zero).
#[inline(always)]
pub fn c<T: Scalar>(x: f64) -> T {
    T::from(x)
}

/// Converts a real matrix to constants of the scalar type `T`.
#[inline(always)]
pub fn lift<T: Scalar, const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> SMatrix<T, R, C> {
    m.map(T::from)
}

/// Converts a real vector to constants of the scalar type `T`.
#[inline(always)]
pub fn lift_vec<T: Scalar, const R: usize>(v: &SVector<f64, R>) -> SVector<T, R> {
    v.map(T::from)
}

/// The real parts of a matrix of scalars.
#[inline(always)]
pub fn real_part<T: Scalar, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
) -> SMatrix<f64, R, C> {
    m.map(|x| x.re())
}

/// A [`Scalar`] with `min` and `max` as operations rather than branches: what saturation
/// (`clip(u, ±u_max)`) and box projection (spec S-7.1) need in code that is generic over the
/// scalar and may be traced. A tracing scalar records one `min`/`max` node instead of a branch
/// on its sample value.
///
/// `f64` implements them by one comparison each that keeps a NaN `self`
/// (`x.max_of(lo)` is `if x < lo { lo } else { x }`), unlike `f64::max`, which would replace a
/// NaN by the bound: saturation and projection never hide a NaN, and the controller's `f64`
/// step is the same code as its traced form. For a NaN-free bound `lo ≤ hi`,
/// `x.max_of(lo).min_of(hi)` is `x.clamp(lo, hi)`, a NaN `x` included.
pub trait MinMax: Scalar {
    /// `min(self, other)`.
    fn min_of(self, other: Self) -> Self;
    /// `max(self, other)`.
    fn max_of(self, other: Self) -> Self;
}

impl MinMax for f64 {
    #[inline(always)]
    fn min_of(self, other: f64) -> f64 {
        if self > other { other } else { self }
    }
    #[inline(always)]
    fn max_of(self, other: f64) -> f64 {
        if self < other { other } else { self }
    }
}
