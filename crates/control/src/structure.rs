//! [`Structure`]: a scalar that carries, beside the value, whether it is a *structural* zero —
//! made from `T::zero()` by operations that keep an exact zero (`0 · x`, `0 + 0`, `−0`,
//! `sin 0`, …), so zero for every `q` on the path taken — and whether it depends on `q` at all.
//! The mechanical Lie engine evaluates `S(q)` once in this scalar to learn which entries of `S`
//! are structural zeros and which are constants, and then leaves the zeros out of its
//! derivative passes and the constants out of `Ṡ` ([`crate::lie_derivatives_mechanical`]).
//!
//! Every flag is a function of the code alone (a constant `T::from(c)` counts as possibly
//! non-zero, whatever `c` is), so once `S(q)` is inlined the optimizer knows each flag at
//! compile time. The value follows `f64` exactly, so a model that branches on values takes the
//! branch it takes at `q`. Claiming "non-zero" is always safe (the entry is kept); "zero" is
//! claimed only where the value is an exact zero made from `T::zero()`.

use std::cmp::Ordering;
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};

/// A value, whether it may be non-zero (`false`: a structural zero) and whether it may depend
/// on the variables (`false`: a constant).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Structure {
    value: f64,
    nonzero: bool,
    varies: bool,
}

impl Structure {
    /// A variable (a coordinate of `q`): may be non-zero.
    #[inline(always)]
    pub(crate) fn variable(value: f64) -> Self {
        Self {
            value,
            nonzero: true,
            varies: true,
        }
    }

    /// Whether the value is a structural zero.
    #[inline(always)]
    pub(crate) fn is_structural_zero(&self) -> bool {
        !self.nonzero
    }

    /// Whether the value may depend on the variables (a structural zero does not).
    #[inline(always)]
    pub(crate) fn varies(&self) -> bool {
        self.varies
    }

    /// The result of an operation on `a` and `b`: it varies if either does, unless it is a
    /// structural zero.
    #[inline(always)]
    fn of(value: f64, nonzero: bool, a: Self, b: Self) -> Self {
        Self {
            value,
            nonzero,
            varies: nonzero && (a.varies || b.varies),
        }
    }

    /// A function that maps 0 to 0 (odd functions, roots, …): zero stays zero.
    #[inline(always)]
    fn keeps_zero(self, value: f64) -> Self {
        Self::of(value, self.nonzero, self, self)
    }

    /// Any other function of `self`: possibly non-zero.
    #[inline(always)]
    fn func(self, value: f64) -> Self {
        Self::of(value, true, self, self)
    }

    /// A constant: possibly non-zero, not varying.
    #[inline(always)]
    fn any(value: f64) -> Self {
        Self {
            value,
            nonzero: true,
            varies: false,
        }
    }
}

impl fmt::Display for Structure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.value, f)
    }
}

impl From<f64> for Structure {
    /// A constant: possibly non-zero (its value is data, not structure).
    #[inline(always)]
    fn from(c: f64) -> Self {
        Self::any(c)
    }
}

#[inline(always)]
fn add(a: Structure, b: Structure) -> Structure {
    Structure::of(a.value + b.value, a.nonzero || b.nonzero, a, b)
}
#[inline(always)]
fn sub(a: Structure, b: Structure) -> Structure {
    Structure::of(a.value - b.value, a.nonzero || b.nonzero, a, b)
}
#[inline(always)]
fn mul(a: Structure, b: Structure) -> Structure {
    Structure::of(a.value * b.value, a.nonzero && b.nonzero, a, b)
}
/// `0 / b = 0` for a divisor that is not a structural zero; `x / 0` is not structure.
#[inline(always)]
fn div(a: Structure, b: Structure) -> Structure {
    Structure::of(a.value / b.value, a.nonzero || !b.nonzero, a, b)
}
#[inline(always)]
fn rem(a: Structure, b: Structure) -> Structure {
    Structure::of(a.value % b.value, a.nonzero || !b.nonzero, a, b)
}

macro_rules! binop {
    ($trt:ident, $mth:ident, $f:ident, $atrt:ident, $amth:ident) => {
        impl $trt for Structure {
            type Output = Structure;
            #[inline(always)]
            fn $mth(self, rhs: Structure) -> Structure {
                $f(self, rhs)
            }
        }
        impl $trt<&Structure> for Structure {
            type Output = Structure;
            #[inline(always)]
            fn $mth(self, rhs: &Structure) -> Structure {
                $f(self, *rhs)
            }
        }
        impl $trt<f64> for Structure {
            type Output = Structure;
            #[inline(always)]
            fn $mth(self, rhs: f64) -> Structure {
                $f(self, Structure::from(rhs))
            }
        }
        impl $atrt for Structure {
            #[inline(always)]
            fn $amth(&mut self, rhs: Structure) {
                *self = $f(*self, rhs);
            }
        }
        impl $atrt<&Structure> for Structure {
            #[inline(always)]
            fn $amth(&mut self, rhs: &Structure) {
                *self = $f(*self, *rhs);
            }
        }
        impl $atrt<f64> for Structure {
            #[inline(always)]
            fn $amth(&mut self, rhs: f64) {
                *self = $f(*self, Structure::from(rhs));
            }
        }
    };
}

binop!(Add, add, add, AddAssign, add_assign);
binop!(Sub, sub, sub, SubAssign, sub_assign);
binop!(Mul, mul, mul, MulAssign, mul_assign);
binop!(Div, div, div, DivAssign, div_assign);
binop!(Rem, rem, rem, RemAssign, rem_assign);

impl Neg for Structure {
    type Output = Structure;
    #[inline(always)]
    fn neg(self) -> Structure {
        self.keeps_zero(-self.value)
    }
}

impl Inv for Structure {
    type Output = Structure;
    #[inline(always)]
    fn inv(self) -> Structure {
        self.func(1.0 / self.value)
    }
}

impl PartialEq for Structure {
    #[inline(always)]
    fn eq(&self, other: &Structure) -> bool {
        self.value == other.value
    }
}
impl PartialEq<f64> for Structure {
    #[inline(always)]
    fn eq(&self, other: &f64) -> bool {
        self.value == *other
    }
}
impl PartialOrd for Structure {
    #[inline(always)]
    fn partial_cmp(&self, other: &Structure) -> Option<Ordering> {
        self.value.partial_cmp(&other.value)
    }
}
impl PartialOrd<f64> for Structure {
    #[inline(always)]
    fn partial_cmp(&self, other: &f64) -> Option<Ordering> {
        self.value.partial_cmp(other)
    }
}

impl Zero for Structure {
    /// The structural zero.
    #[inline(always)]
    fn zero() -> Structure {
        Structure {
            value: 0.0,
            nonzero: false,
            varies: false,
        }
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.value == 0.0
    }
}

impl One for Structure {
    #[inline(always)]
    fn one() -> Structure {
        Structure::any(1.0)
    }
}

impl Num for Structure {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Structure, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Structure::any)
    }
}

impl Signed for Structure {
    #[inline(always)]
    fn abs(&self) -> Structure {
        self.keeps_zero(self.value.abs())
    }
    #[inline(always)]
    fn abs_sub(&self, other: &Structure) -> Structure {
        Structure::of(
            Signed::abs_sub(&self.value, &other.value),
            self.nonzero || other.nonzero,
            *self,
            *other,
        )
    }
    #[inline(always)]
    fn signum(&self) -> Structure {
        self.func(Signed::signum(&self.value))
    }
    #[inline(always)]
    fn is_positive(&self) -> bool {
        Signed::is_positive(&self.value)
    }
    #[inline(always)]
    fn is_negative(&self) -> bool {
        Signed::is_negative(&self.value)
    }
}

impl Sum for Structure {
    fn sum<I: Iterator<Item = Structure>>(iter: I) -> Structure {
        iter.fold(Structure::zero(), add)
    }
}
impl<'a> Sum<&'a Structure> for Structure {
    fn sum<I: Iterator<Item = &'a Structure>>(iter: I) -> Structure {
        iter.fold(Structure::zero(), |a, b| add(a, *b))
    }
}
impl Product for Structure {
    fn product<I: Iterator<Item = Structure>>(iter: I) -> Structure {
        iter.fold(Structure::one(), mul)
    }
}
impl<'a> Product<&'a Structure> for Structure {
    fn product<I: Iterator<Item = &'a Structure>>(iter: I) -> Structure {
        iter.fold(Structure::one(), |a, b| mul(a, *b))
    }
}

impl FromPrimitive for Structure {
    fn from_i64(n: i64) -> Option<Structure> {
        f64::from_i64(n).map(Structure::any)
    }
    fn from_u64(n: u64) -> Option<Structure> {
        f64::from_u64(n).map(Structure::any)
    }
    fn from_f64(n: f64) -> Option<Structure> {
        Some(Structure::any(n))
    }
}

impl DualStruct for Structure {
    type Real = f64;
    type Inner = Structure;
    #[inline(always)]
    fn re(&self) -> f64 {
        self.value
    }
    #[inline(always)]
    fn from_inner(inner: &Structure) -> Structure {
        *inner
    }
}

impl Mappable<Structure> for Structure {
    type Output<O> = O;
    fn map_dual<M: Fn(Structure) -> O, O>(self, f: M) -> O {
        f(self)
    }
}

/// Functions that map 0 to 0 keep a structural zero; the others give "possibly non-zero".
macro_rules! keeps_zero {
    ($($f:ident),*) => {$(
        #[inline(always)]
        fn $f(&self) -> Structure {
            self.keeps_zero(self.value.$f())
        }
    )*};
}
macro_rules! func {
    ($($f:ident),*) => {$(
        #[inline(always)]
        fn $f(&self) -> Structure {
            self.func(self.value.$f())
        }
    )*};
}

impl DualNum for Structure {
    type Primitive = f64;
    const NDERIV: usize = 0;
    type InnerDual = Structure;

    #[inline(always)]
    fn from_re(re: Structure) -> Structure {
        re
    }
    #[inline(always)]
    fn scale(self, factor: &Structure) -> Structure {
        mul(self, *factor)
    }
    #[inline(always)]
    fn recip(&self) -> Structure {
        self.func(self.value.recip())
    }
    #[inline(always)]
    fn powi(&self, n: i32) -> Structure {
        // x⁰ = 1; a positive power of a zero is zero; a negative one is not structure.
        if n == 0 {
            return Structure::any(self.value.powi(n));
        }
        Structure::of(self.value.powi(n), self.nonzero || n < 0, *self, *self)
    }
    #[inline(always)]
    fn powf(&self, n: f64) -> Structure {
        let nonzero = self.nonzero || n.is_nan() || n <= 0.0;
        Structure::of(self.value.powf(n), nonzero, *self, *self)
    }
    keeps_zero!(
        sqrt, cbrt, exp_m1, ln_1p, sin, tan, asin, atan, sinh, tanh, asinh, atanh
    );
    func!(exp, exp2, ln, log2, log10, cos, acos, cosh, acosh);
    #[inline(always)]
    fn log(&self, base: f64) -> Structure {
        self.func(self.value.log(base))
    }
    #[inline(always)]
    fn sin_cos(&self) -> (Structure, Structure) {
        let (s, c) = self.value.sin_cos();
        (self.keeps_zero(s), self.func(c))
    }
    #[inline(always)]
    fn atan2(&self, other: Structure) -> Structure {
        Structure::of(self.value.atan2(other.value), true, *self, other)
    }
    fn sph_j0(&self) -> Structure {
        self.func(self.value.sph_j0())
    }
    fn sph_j1(&self) -> Structure {
        self.keeps_zero(self.value.sph_j1())
    }
    fn sph_j2(&self) -> Structure {
        self.keeps_zero(self.value.sph_j2())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_is_kept_only_by_operations_that_keep_an_exact_zero() {
        let z = Structure::zero();
        let x = Structure::variable(0.7);
        let c = Structure::from(0.0);
        assert!(z.is_structural_zero());
        assert!((z * x).is_structural_zero());
        assert!((z + z).is_structural_zero());
        assert!((-z).is_structural_zero());
        assert!(z.sin().is_structural_zero());
        assert!((z / x).is_structural_zero());
        assert!(z.powi(3).is_structural_zero());
        // A constant 0.0 is data, not structure; so are cos 0, z⁰, 1/0 and x + 0.
        assert!(!c.is_structural_zero());
        assert!(!z.cos().is_structural_zero());
        assert!(!z.powi(0).is_structural_zero());
        assert!(!(x / z).is_structural_zero());
        assert!(!(x + z).is_structural_zero());
        assert!(!x.is_structural_zero());
        // What varies: the variables and what is made from them, but not 0 · x or x⁰.
        assert!(x.varies() && (x * c).varies() && x.cos().varies() && (c / x).varies());
        assert!(!c.varies() && !(c * c + Structure::one()).varies() && !c.cos().varies());
        assert!(!(z * x).varies() && !x.powi(0).varies() && !z.varies());
        // The value follows f64.
        assert_eq!((x * x + Structure::from(2.0)).re(), 0.7 * 0.7 + 2.0);
    }
}
