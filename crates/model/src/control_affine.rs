//! Control-affine systems `ẋ = f(x) + g(x) u` (eq. 8) and outputs `y = h(x)` (eq. 9).

use nalgebra::{SMatrix, SVector};

use crate::Scalar;

/// A control-affine system `ẋ = f(x) + g(x) u`, eq. (8), with `NX` states and `NU` inputs.
///
/// The Lie-derivative engine of `pfaff-control` works on any implementor. Reduced mechanical
/// systems (`x = [q; v]`) are one kind; write others directly.
pub trait ControlAffine<const NX: usize, const NU: usize> {
    /// Drift vector field `f(x)` (eq. 8).
    fn drift<T: Scalar>(&self, x: &SVector<T, NX>) -> SVector<T, NX>;
    /// Input vector fields `g(x) = [g₁ … g_NU]` (eq. 8), `NX × NU`.
    fn input_fields<T: Scalar>(&self, x: &SVector<T, NX>) -> SMatrix<T, NX, NU>;
}

/// An output map `y = h(x)` of a control-affine system (eq. 9), `NY` outputs.
pub trait Output<const NX: usize, const NY: usize> {
    /// `h(x)`.
    fn output<T: Scalar>(&self, x: &SVector<T, NX>) -> SVector<T, NY>;
}

/// An output map of the configuration only, `y = h(q)` (eq. 9), `NY` outputs.
///
/// Implement this for a robot's output; [`OnConfiguration`] lifts it to the state `x = [q; v]`.
pub trait OutputMap<const N: usize, const NY: usize> {
    /// `h(q)`.
    fn output<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, NY>;
}

/// Lifts an [`OutputMap`] `h(q)` to an [`Output`] of `x = [q; v]`: `h(x) = h(x[..N])`.
#[derive(Debug, Clone, Copy)]
pub struct OnConfiguration<'a, H, const N: usize>(pub &'a H);

impl<H: OutputMap<N, NY>, const N: usize, const NX: usize, const NY: usize> Output<NX, NY>
    for OnConfiguration<'_, H, N>
{
    #[inline(always)]
    fn output<T: Scalar>(&self, x: &SVector<T, NX>) -> SVector<T, NY> {
        const { assert!(N <= NX, "the configuration cannot be longer than the state") };
        let q: SVector<T, N> = x.fixed_rows::<N>(0).into_owned();
        self.0.output(&q)
    }
}

/// Splits `x = [q; v]` into `q` (`N`) and `v` (`K`); `NX = N + K` is checked at compile time.
#[inline(always)]
pub fn split_state<T: Scalar, const N: usize, const K: usize, const NX: usize>(
    x: &SVector<T, NX>,
) -> (SVector<T, N>, SVector<T, K>) {
    const { assert!(NX == N + K, "state size must be N + K") };
    (
        x.fixed_rows::<N>(0).into_owned(),
        x.fixed_rows::<K>(N).into_owned(),
    )
}

/// Joins `q` and `v` into `x = [q; v]`; `NX = N + K` is checked at compile time.
#[inline(always)]
pub fn join_state<T: Scalar, const N: usize, const K: usize, const NX: usize>(
    q: &SVector<T, N>,
    v: &SVector<T, K>,
) -> SVector<T, NX> {
    const { assert!(NX == N + K, "state size must be N + K") };
    let mut x = SVector::<T, NX>::zeros();
    x.fixed_rows_mut::<N>(0).copy_from(q);
    x.fixed_rows_mut::<K>(N).copy_from(v);
    x
}
