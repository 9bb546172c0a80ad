//! Seeding and reading forward-mode dual numbers with static dimensions.
//!
//! `L_f h`, `L_f²h` and every column of `D = L_g L_f h` come from *one* outer pass with a
//! vector dual of `NU + 1` directions `[f, g₁, …, g_NU]` around the `L_f h` function (itself one
//! inner dual pass). Stable Rust cannot write `NU + 1` in a type, so [`InputCount`] maps the
//! input count to that dual type; it is implemented for 1 to 12 inputs.

use nalgebra::{Const, SVector};
use num_dual::{Derivative, DualSVec64, DualVec};
use pfaff_model::Scalar;

/// A vector dual number with static direction count, seeded and read by index.
pub trait Directions: Scalar {
    /// The number of directions.
    const COUNT: usize;
    /// `re + Σ_k dirs(k) ε_k`.
    fn seeded(re: f64, dirs: impl Fn(usize) -> f64) -> Self;
    /// Derivative part along direction `k` (0 when the number carries no derivative).
    fn direction(&self, k: usize) -> f64;
    /// The real part.
    fn real(&self) -> f64;
}

impl<const ND: usize> Directions for DualSVec64<ND> {
    const COUNT: usize = ND;
    #[inline(always)]
    fn seeded(re: f64, dirs: impl Fn(usize) -> f64) -> Self {
        DualVec::new(re, Derivative::some(SVector::<f64, ND>::from_fn(|k, _| dirs(k))))
    }
    #[inline(always)]
    fn direction(&self, k: usize) -> f64 {
        match &self.eps.0 {
            Some(e) => e[k],
            None => 0.0,
        }
    }
    #[inline(always)]
    fn real(&self) -> f64 {
        self.re
    }
}

/// Maps an input count `NU` to the vector dual with `NU + 1` directions used by the one-pass
/// Lie-derivative engine (`Const<2>` → `DualSVec64<3>`). Implemented for `NU` = 1…12.
pub trait InputCount {
    /// `DualSVec64<NU + 1>`.
    type OnePass: Directions;
    /// `DualSVec64<NU>`.
    type PerInput: Directions;
}

macro_rules! input_count {
    ($($nu:literal => $nd:literal),*) => {$(
        impl InputCount for Const<$nu> {
            type OnePass = DualSVec64<$nd>;
            type PerInput = DualSVec64<$nu>;
        }
    )*};
}
input_count!(1 => 2, 2 => 3, 3 => 4, 4 => 5, 5 => 6, 6 => 7, 7 => 8, 8 => 9, 9 => 10, 10 => 11, 11 => 12, 12 => 13);

/// Reads the real part and derivative along `k` of a vector of duals.
#[inline(always)]
pub(crate) fn column<D: Directions, const R: usize>(v: &SVector<D, R>, k: usize) -> SVector<f64, R> {
    v.map(|d| d.direction(k))
}

/// Real parts of a vector of duals.
#[inline(always)]
pub(crate) fn reals<D: Directions, const R: usize>(v: &SVector<D, R>) -> SVector<f64, R> {
    v.map(|d| d.real())
}
