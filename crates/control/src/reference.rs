//! Reference trajectories `y_r(t)` with `ẏ_r`, `ÿ_r` (eq. 10).

use nalgebra::{SVector, Vector2};

/// `y_r`, `ẏ_r`, `ÿ_r` at one time (eq. 10), in the scalar `T` (`f64` unless said otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample<const NY: usize, T = f64> {
    /// `y_r(t)`.
    pub y: SVector<T, NY>,
    /// `ẏ_r(t)`.
    pub y_dot: SVector<T, NY>,
    /// `ÿ_r(t)`.
    pub y_ddot: SVector<T, NY>,
}

/// A smooth bounded reference with bounded first and second derivatives (eq. 10).
pub trait Reference<const NY: usize> {
    /// The reference at time `t` (s).
    fn sample(&self, t: f64) -> ReferenceSample<NY>;
}

/// The paper's reference, eq. (51): `y_r = [x_g + R sin(2 ω_r t), y_g + R sin(ω_r t)]`, a 1:2
/// Lissajous figure-of-eight (the paper calls it "circular").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lissajous {
    /// Centre `x_g`, m.
    pub xg: f64,
    /// Centre `y_g`, m.
    pub yg: f64,
    /// Amplitude `R`, m.
    pub r: f64,
    /// Base frequency `ω_r`, rad/s.
    pub wr: f64,
}

impl Lissajous {
    /// The text's values `(x_g, y_g, R, ω_r) = (10, 25, 7.5, 0.05)` (spec S-6, nominal).
    pub const TEXT: Self = Self {
        xg: 10.0,
        yg: 25.0,
        r: 7.5,
        wr: 0.05,
    };
    /// The figure-consistent values `(2.5, 5.5, 2.5, 0.05)` (spec S-6, ambiguity 9).
    pub const FIGURE: Self = Self {
        xg: 2.5,
        yg: 5.5,
        r: 2.5,
        wr: 0.05,
    };
}

impl Reference<2> for Lissajous {
    #[inline]
    fn sample(&self, t: f64) -> ReferenceSample<2> {
        let (s1, c1) = (self.wr * t).sin_cos();
        // sin 2a = 2 sin a cos a, cos 2a = cos² a − sin² a: one transcendental call, not two.
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        let (r, w) = (self.r, self.wr);
        ReferenceSample {
            y: Vector2::new(self.xg + r * s2, self.yg + r * s1),
            y_dot: Vector2::new(2.0 * r * w * c2, r * w * c1),
            y_ddot: Vector2::new(-4.0 * r * w * w * s2, -r * w * w * s1),
        }
    }
}

/// A circle `y_r = c + ρ [cos(ω t + φ₀), sin(ω t + φ₀)]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre, m.
    pub center: Vector2<f64>,
    /// Radius `ρ`, m.
    pub radius: f64,
    /// Angular rate `ω`, rad/s (positive: counter-clockwise).
    pub omega: f64,
    /// Phase `φ₀`, rad.
    pub phase: f64,
}

impl Reference<2> for Circle {
    fn sample(&self, t: f64) -> ReferenceSample<2> {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let (rho, w) = (self.radius, self.omega);
        ReferenceSample {
            y: self.center + Vector2::new(c, s) * rho,
            y_dot: Vector2::new(-s, c) * (rho * w),
            y_ddot: Vector2::new(-c, -s) * (rho * w * w),
        }
    }
}

/// A straight line at constant velocity, `y_r = p₀ + u t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine<const NY: usize> {
    /// Start point `p₀`.
    pub start: SVector<f64, NY>,
    /// Velocity `u`.
    pub velocity: SVector<f64, NY>,
}

impl<const NY: usize> Reference<NY> for StraightLine<NY> {
    fn sample(&self, t: f64) -> ReferenceSample<NY> {
        ReferenceSample {
            y: self.start + self.velocity * t,
            y_dot: self.velocity,
            y_ddot: SVector::zeros(),
        }
    }
}

/// A user closure `t ↦ (y_r, ẏ_r, ÿ_r)`.
#[derive(Clone, Copy)]
pub struct FromFn<F>(pub F);

impl<F> core::fmt::Debug for FromFn<F> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("FromFn(..)")
    }
}

impl<F: Fn(f64) -> ReferenceSample<NY>, const NY: usize> Reference<NY> for FromFn<F> {
    fn sample(&self, t: f64) -> ReferenceSample<NY> {
        (self.0)(t)
    }
}

impl<R: Reference<NY> + ?Sized, const NY: usize> Reference<NY> for &R {
    fn sample(&self, t: f64) -> ReferenceSample<NY> {
        (**self).sample(t)
    }
}
