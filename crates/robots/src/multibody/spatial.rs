//! Spatial (6-D) motion and force vectors and rigid-body inertias in world ("ground")
//! coordinates, about the world origin (Featherstone, *Rigid Body Dynamics Algorithms*, 2008,
//! ch. 2), generic over the scalar. Plücker order is (angular, linear).

use nalgebra::{Matrix3, Vector3};
use pfaff_model::Scalar;

/// A spatial motion vector `v̂ = (ω, v_O)`: angular velocity and the velocity of the body point
/// at the world origin.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Motion<T: Scalar> {
    pub(crate) w: Vector3<T>,
    pub(crate) v: Vector3<T>,
}

/// A spatial force vector `f̂ = (n_O, f)`: moment about the world origin and force.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Force<T: Scalar> {
    pub(crate) n: Vector3<T>,
    pub(crate) f: Vector3<T>,
}

impl<T: Scalar> Motion<T> {
    pub(crate) fn zero() -> Self {
        Self {
            w: Vector3::zeros(),
            v: Vector3::zeros(),
        }
    }

    pub(crate) fn scale(&self, s: T) -> Self {
        Self {
            w: self.w * s,
            v: self.v * s,
        }
    }

    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            w: self.w + o.w,
            v: self.v + o.v,
        }
    }

    /// `v × m` (Featherstone eq. 2.31, motion cross product).
    pub(crate) fn cross_motion(&self, m: &Self) -> Self {
        Self {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }

    /// `v ×* f` (Featherstone eq. 2.32, force cross product).
    pub(crate) fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }

    /// The scalar product `m · f` (power).
    pub(crate) fn dot(&self, f: &Force<T>) -> T {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

impl<T: Scalar> Force<T> {
    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            n: self.n + o.n,
            f: self.f + o.f,
        }
    }
}

/// A spatial inertia about the world origin (Featherstone eq. 2.63) in compact form: mass `m`,
/// first moment `h = m c`, and rotational inertia about the origin `I_O = I_c + m(|c|²E − c cᵀ)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inertia<T: Scalar> {
    pub(crate) m: T,
    pub(crate) h: Vector3<T>,
    pub(crate) i: Matrix3<T>,
}

impl<T: Scalar> Inertia<T> {
    pub(crate) fn zero() -> Self {
        Self {
            m: T::zero(),
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }

    pub(crate) fn add(&self, o: &Self) -> Self {
        Self {
            m: self.m + o.m,
            h: self.h + o.h,
            i: self.i + o.i,
        }
    }

    /// `I v̂`: `n = I_O ω + h × v_O`, `f = m v_O − h × ω`.
    pub(crate) fn apply(&self, v: &Motion<T>) -> Force<T> {
        Force {
            n: self.i * v.w + self.h.cross(&v.v),
            f: v.v * self.m - self.h.cross(&v.w),
        }
    }
}

/// The constant matrix `m` in the scalar type `T`.
pub(crate) fn lift3<T: Scalar>(m: &Matrix3<f64>) -> Matrix3<T> {
    m.map(T::from)
}

/// The constant vector `v` in the scalar type `T`.
pub(crate) fn lift_v<T: Scalar>(v: &Vector3<f64>) -> Vector3<T> {
    v.map(T::from)
}
