//! Matrices and vectors as JSON: arrays of rows, full-precision floats.

use nalgebra::{SMatrix, SVector};

/// A matrix as an array of rows.
pub fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

/// A vector as an array.
pub fn vector<const R: usize>(v: &SVector<f64, R>) -> Vec<f64> {
    v.iter().copied().collect()
}

/// The first of the named `values` that is not finite (JSON has no infinity or NaN: serde
/// writes them as `null`), with its value; `None` if all are finite.
pub fn first_non_finite<S>(values: impl IntoIterator<Item = (S, f64)>) -> Option<(S, f64)> {
    values.into_iter().find(|(_, x)| !x.is_finite())
}
