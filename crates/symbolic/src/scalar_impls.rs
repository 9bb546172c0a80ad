//! The trait impls that make [`Traced`] a [`pfaff_model::Scalar`]: num-dual's `DualNum`,
//! `DualStruct`, `Mappable`, and the num-traits / std operator traits it requires.

use std::cmp::Ordering;
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};

use crate::graph::{Bin, Fun, Rel};
use crate::trace::Traced;

impl fmt::Debug for Traced {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.node() {
            Some(id) => write!(f, "Traced({:?} @ node {id})", self.value),
            None => write!(f, "Traced({:?}, untracked)", self.value),
        }
    }
}

impl fmt::Display for Traced {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.value, f)
    }
}

impl From<f64> for Traced {
    #[inline]
    fn from(c: f64) -> Self {
        Traced::constant(c)
    }
}

macro_rules! binop {
    ($trt:ident, $mth:ident, $bin:expr, $atrt:ident, $amth:ident) => {
        impl $trt for Traced {
            type Output = Traced;
            #[inline]
            fn $mth(self, rhs: Traced) -> Traced {
                self.binary($bin, rhs)
            }
        }
        impl $trt<&Traced> for Traced {
            type Output = Traced;
            #[inline]
            fn $mth(self, rhs: &Traced) -> Traced {
                self.binary($bin, *rhs)
            }
        }
        impl $trt<Traced> for &Traced {
            type Output = Traced;
            #[inline]
            fn $mth(self, rhs: Traced) -> Traced {
                self.binary($bin, rhs)
            }
        }
        impl $trt<&Traced> for &Traced {
            type Output = Traced;
            #[inline]
            fn $mth(self, rhs: &Traced) -> Traced {
                self.binary($bin, *rhs)
            }
        }
        impl $trt<f64> for Traced {
            type Output = Traced;
            #[inline]
            fn $mth(self, rhs: f64) -> Traced {
                self.binary($bin, Traced::constant(rhs))
            }
        }
        impl $atrt for Traced {
            #[inline]
            fn $amth(&mut self, rhs: Traced) {
                *self = self.binary($bin, rhs);
            }
        }
        impl $atrt<f64> for Traced {
            #[inline]
            fn $amth(&mut self, rhs: f64) {
                *self = self.binary($bin, Traced::constant(rhs));
            }
        }
    };
}

binop!(Add, add, Bin::Add, AddAssign, add_assign);
binop!(Sub, sub, Bin::Sub, SubAssign, sub_assign);
binop!(Mul, mul, Bin::Mul, MulAssign, mul_assign);
binop!(Div, div, Bin::Div, DivAssign, div_assign);

impl Traced {
    /// `a % b` has no node: recorded as unsupported (an export that needs it refuses).
    fn rem_traced(self, rhs: Traced) -> Traced {
        let value = self.value % rhs.value;
        // The divisor's dependence is lost as well; the marker names the operation.
        let _ = rhs;
        self.unsupported("rem (%)", value)
    }
}

impl Rem for Traced {
    type Output = Traced;
    fn rem(self, rhs: Traced) -> Traced {
        self.rem_traced(rhs)
    }
}
impl Rem<&Traced> for Traced {
    type Output = Traced;
    fn rem(self, rhs: &Traced) -> Traced {
        self.rem_traced(*rhs)
    }
}
impl Rem<f64> for Traced {
    type Output = Traced;
    fn rem(self, rhs: f64) -> Traced {
        self.rem_traced(Traced::constant(rhs))
    }
}
impl RemAssign for Traced {
    fn rem_assign(&mut self, rhs: Traced) {
        *self = self.rem_traced(rhs);
    }
}
impl RemAssign<f64> for Traced {
    fn rem_assign(&mut self, rhs: f64) {
        *self = self.rem_traced(Traced::constant(rhs));
    }
}

impl Neg for Traced {
    type Output = Traced;
    #[inline]
    fn neg(self) -> Traced {
        self.unary(Fun::Neg)
    }
}
impl Neg for &Traced {
    type Output = Traced;
    #[inline]
    fn neg(self) -> Traced {
        self.unary(Fun::Neg)
    }
}

impl Inv for Traced {
    type Output = Traced;
    fn inv(self) -> Traced {
        Traced::constant(1.0) / self
    }
}

/// Equality follows the sample values and is recorded as a guard (`=` or `≠`) unless both
/// sides are constants.
impl PartialEq for Traced {
    fn eq(&self, other: &Traced) -> bool {
        self.compare(Rel::Eq, *other)
    }
}
impl PartialEq<f64> for Traced {
    fn eq(&self, other: &f64) -> bool {
        self.compare(Rel::Eq, Traced::constant(*other))
    }
}

/// Orderings follow the sample values and are recorded as guards unless both sides are
/// constants.
impl PartialOrd for Traced {
    fn partial_cmp(&self, other: &Traced) -> Option<Ordering> {
        cmp(*self, *other)
    }
    fn lt(&self, other: &Traced) -> bool {
        self.compare(Rel::Lt, *other)
    }
    fn le(&self, other: &Traced) -> bool {
        self.compare(Rel::Le, *other)
    }
    fn gt(&self, other: &Traced) -> bool {
        self.compare(Rel::Gt, *other)
    }
    fn ge(&self, other: &Traced) -> bool {
        self.compare(Rel::Ge, *other)
    }
}
impl PartialOrd<f64> for Traced {
    fn partial_cmp(&self, other: &f64) -> Option<Ordering> {
        cmp(*self, Traced::constant(*other))
    }
    fn lt(&self, other: &f64) -> bool {
        self.compare(Rel::Lt, Traced::constant(*other))
    }
    fn le(&self, other: &f64) -> bool {
        self.compare(Rel::Le, Traced::constant(*other))
    }
    fn gt(&self, other: &f64) -> bool {
        self.compare(Rel::Gt, Traced::constant(*other))
    }
    fn ge(&self, other: &f64) -> bool {
        self.compare(Rel::Ge, Traced::constant(*other))
    }
}

fn cmp(a: Traced, b: Traced) -> Option<Ordering> {
    let o = a.value.partial_cmp(&b.value)?;
    let rel = match o {
        Ordering::Less => Rel::Lt,
        Ordering::Equal => Rel::Eq,
        Ordering::Greater => Rel::Gt,
    };
    a.compare(rel, b);
    Some(o)
}

impl Zero for Traced {
    fn zero() -> Traced {
        Traced::constant(0.0)
    }
    /// `x = 0` at the sample, recorded as a guard unless `x` is a constant.
    fn is_zero(&self) -> bool {
        self.compare(Rel::Eq, Traced::constant(0.0))
    }
}

impl One for Traced {
    fn one() -> Traced {
        Traced::constant(1.0)
    }
    /// `x = 1` at the sample, recorded as a guard unless `x` is a constant.
    fn is_one(&self) -> bool {
        self.compare(Rel::Eq, Traced::constant(1.0))
    }
}

impl Num for Traced {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Traced, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Traced::constant)
    }
}

impl Signed for Traced {
    fn abs(&self) -> Traced {
        self.unary(Fun::Abs)
    }
    fn abs_sub(&self, other: &Traced) -> Traced {
        if self.compare(Rel::Gt, *other) {
            *self - *other
        } else {
            Traced::constant(0.0)
        }
    }
    /// `±1` by the sign bit, as `f64`'s `Signed::signum`; records `x ≥ 0` or `x < 0`.
    fn signum(&self) -> Traced {
        if self.value.is_nan() {
            return Traced::constant(f64::NAN);
        }
        if self.is_positive() {
            Traced::constant(1.0)
        } else {
            Traced::constant(-1.0)
        }
    }
    /// The sign bit, as `f64`'s `Signed::is_positive` (`+0` counts); records `x ≥ 0` or `x < 0`.
    fn is_positive(&self) -> bool {
        let p = self.value.is_sign_positive();
        self.assume(if p { Rel::Ge } else { Rel::Lt }, Traced::constant(0.0));
        p
    }
    /// The sign bit, as `f64`'s `Signed::is_negative`; records `x < 0` or `x ≥ 0`.
    fn is_negative(&self) -> bool {
        let n = self.value.is_sign_negative();
        self.assume(if n { Rel::Lt } else { Rel::Ge }, Traced::constant(0.0));
        n
    }
}

impl Sum for Traced {
    fn sum<I: Iterator<Item = Traced>>(iter: I) -> Traced {
        iter.fold(Traced::constant(0.0), |a, b| a + b)
    }
}
impl<'a> Sum<&'a Traced> for Traced {
    fn sum<I: Iterator<Item = &'a Traced>>(iter: I) -> Traced {
        iter.fold(Traced::constant(0.0), |a, b| a + *b)
    }
}
impl Product for Traced {
    fn product<I: Iterator<Item = Traced>>(iter: I) -> Traced {
        iter.fold(Traced::constant(1.0), |a, b| a * b)
    }
}
impl<'a> Product<&'a Traced> for Traced {
    fn product<I: Iterator<Item = &'a Traced>>(iter: I) -> Traced {
        iter.fold(Traced::constant(1.0), |a, b| a * *b)
    }
}

impl FromPrimitive for Traced {
    fn from_i64(n: i64) -> Option<Traced> {
        f64::from_i64(n).map(Traced::constant)
    }
    fn from_u64(n: u64) -> Option<Traced> {
        f64::from_u64(n).map(Traced::constant)
    }
    fn from_f64(n: f64) -> Option<Traced> {
        Some(Traced::constant(n))
    }
}

impl DualStruct for Traced {
    type Real = f64;
    type Inner = Traced;
    /// The sample value; on a non-constant node this is an opaque value read, recorded so that
    /// an export can refuse (what the caller does with the number is invisible to the trace).
    fn re(&self) -> f64 {
        self.read()
    }
    fn from_inner(inner: &Traced) -> Traced {
        *inner
    }
}

impl Mappable<Traced> for Traced {
    type Output<O> = O;
    fn map_dual<M: Fn(Traced) -> O, O>(self, f: M) -> O {
        f(self)
    }
}

impl DualNum for Traced {
    type Primitive = f64;
    const NDERIV: usize = 0;
    type InnerDual = Traced;

    fn from_re(re: Traced) -> Traced {
        re
    }
    fn scale(self, factor: &Traced) -> Traced {
        self * *factor
    }
    fn recip(&self) -> Traced {
        Traced::constant(1.0) / *self
    }
    fn powi(&self, n: i32) -> Traced {
        Traced::powi(*self, n)
    }
    fn powf(&self, n: f64) -> Traced {
        Traced::powf(*self, n)
    }
    fn sqrt(&self) -> Traced {
        self.unary(Fun::Sqrt)
    }
    fn cbrt(&self) -> Traced {
        self.unary(Fun::Cbrt)
    }
    fn exp(&self) -> Traced {
        self.unary(Fun::Exp)
    }
    fn exp2(&self) -> Traced {
        self.unary(Fun::Exp2)
    }
    fn exp_m1(&self) -> Traced {
        self.unary(Fun::ExpM1)
    }
    fn ln(&self) -> Traced {
        self.unary(Fun::Ln)
    }
    /// `ln x / ln base`.
    fn log(&self, base: f64) -> Traced {
        self.unary(Fun::Ln) / Traced::constant(base.ln())
    }
    fn log2(&self) -> Traced {
        self.unary(Fun::Log2)
    }
    fn log10(&self) -> Traced {
        self.unary(Fun::Log10)
    }
    fn ln_1p(&self) -> Traced {
        self.unary(Fun::Ln1p)
    }
    fn sin(&self) -> Traced {
        self.unary(Fun::Sin)
    }
    fn cos(&self) -> Traced {
        self.unary(Fun::Cos)
    }
    fn tan(&self) -> Traced {
        self.unary(Fun::Tan)
    }
    fn sin_cos(&self) -> (Traced, Traced) {
        (self.unary(Fun::Sin), self.unary(Fun::Cos))
    }
    fn asin(&self) -> Traced {
        self.unary(Fun::Asin)
    }
    fn acos(&self) -> Traced {
        self.unary(Fun::Acos)
    }
    fn atan(&self) -> Traced {
        self.unary(Fun::Atan)
    }
    fn atan2(&self, other: Traced) -> Traced {
        self.binary(Bin::Atan2, other)
    }
    fn sinh(&self) -> Traced {
        self.unary(Fun::Sinh)
    }
    fn cosh(&self) -> Traced {
        self.unary(Fun::Cosh)
    }
    fn tanh(&self) -> Traced {
        self.unary(Fun::Tanh)
    }
    fn asinh(&self) -> Traced {
        self.unary(Fun::Asinh)
    }
    fn acosh(&self) -> Traced {
        self.unary(Fun::Acosh)
    }
    fn atanh(&self) -> Traced {
        self.unary(Fun::Atanh)
    }
    fn sph_j0(&self) -> Traced {
        self.unsupported("sph_j0", self.value.sph_j0())
    }
    fn sph_j1(&self) -> Traced {
        self.unsupported("sph_j1", self.value.sph_j1())
    }
    fn sph_j2(&self) -> Traced {
        self.unsupported("sph_j2", self.value.sph_j2())
    }
}

impl Traced {
    /// `min(self, other)` as one node (no guard: the emitters print `min`).
    pub fn min(self, other: Traced) -> Traced {
        self.binary(Bin::Min, other)
    }

    /// `max(self, other)` as one node (no guard: the emitters print `max`).
    pub fn max(self, other: Traced) -> Traced {
        self.binary(Bin::Max, other)
    }
}

impl pfaff_model::MinMax for Traced {
    /// One `min` node ([`Traced::min`]).
    fn min_of(self, other: Traced) -> Traced {
        self.min(other)
    }
    /// One `max` node ([`Traced::max`]).
    fn max_of(self, other: Traced) -> Traced {
        self.max(other)
    }
}
