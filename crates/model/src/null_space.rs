//! Null-space helpers for eq. (3): check a given `S(q)`, or compute an orthonormal one from `A(q)`.

use faer::MatRef;
use nalgebra::SMatrix;

use crate::ModelError;

/// Singular values of an `R × C` matrix, largest first (faer's SVD).
fn singular_values<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    matrix: &'static str,
) -> Result<Vec<f64>, ModelError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::NonFinite { what: matrix });
    }
    let view = MatRef::from_column_major_slice(m.as_slice(), R, C);
    view.singular_values()
        .map_err(|_| ModelError::NoConvergence { matrix })
}

/// Checks eq. (3) for a given basis: `max |(A S)_ij| ≤ tol`, and `S` has full column rank
/// (smallest singular value `> tol`).
pub fn check_null_space_basis<const M: usize, const N: usize, const K: usize>(
    a: &SMatrix<f64, M, N>,
    s: &SMatrix<f64, N, K>,
    tol: f64,
) -> Result<(), ModelError> {
    const { assert!(M + K == N, "K = N - M") };
    let residual = (a * s).abs().max();
    if residual.is_nan() || residual > tol {
        return Err(ModelError::NotInNullSpace {
            residual,
            tolerance: tol,
        });
    }
    let sv = singular_values(s, "S(q)")?;
    let sigma_min = sv.iter().copied().fold(f64::INFINITY, f64::min);
    if sigma_min <= tol {
        return Err(ModelError::RankDeficient {
            matrix: "S(q)",
            sigma_min,
            tolerance: tol,
        });
    }
    Ok(())
}

/// An orthonormal basis `S` of the null space of `A` (eq. 3), `N × K` with `K = N − M`, from
/// faer's full SVD `A = U Σ Vᵀ`: the last `K` columns of `V`. `A` must have full row rank
/// (its `M`-th singular value `> tol · σ₁`), or a [`ModelError::RankDeficient`] says so.
///
/// For users who only have `A(q)`: f64 only (an SVD is not differentiable in this form), so a
/// closed-form `S(q)` is still needed for the AD reduction.
pub fn orthonormal_null_space<const M: usize, const N: usize, const K: usize>(
    a: &SMatrix<f64, M, N>,
    tol: f64,
) -> Result<SMatrix<f64, N, K>, ModelError> {
    const { assert!(M + K == N, "K = N - M") };
    if a.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::NonFinite { what: "A(q)" });
    }
    let view = MatRef::from_column_major_slice(a.as_slice(), M, N);
    let svd = view
        .svd()
        .map_err(|_| ModelError::NoConvergence { matrix: "A(q)" })?;
    let s = svd.S().column_vector();
    let sigma_max = if M > 0 { s[0] } else { 0.0 };
    if M > 0 {
        let sigma_min = s[M - 1];
        if sigma_min <= tol * sigma_max.max(1.0) {
            return Err(ModelError::RankDeficient {
                matrix: "A(q)",
                sigma_min,
                tolerance: tol,
            });
        }
    }
    let v = svd.V();
    Ok(SMatrix::<f64, N, K>::from_fn(|i, j| v[(i, M + j)]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1x3, Matrix3x2};

    #[test]
    fn computed_basis_is_orthonormal_and_annihilated() {
        let phi: f64 = 0.7;
        let a = Matrix1x3::new(-phi.sin(), phi.cos(), 0.0);
        let s: Matrix3x2<f64> = orthonormal_null_space(&a, 1e-12).unwrap();
        assert!((a * s).norm() < 1e-14);
        assert!((s.transpose() * s - nalgebra::Matrix2::identity()).norm() < 1e-14);
        check_null_space_basis(&a, &s, 1e-12).unwrap();
    }

    #[test]
    fn wrong_basis_is_rejected() {
        let a = Matrix1x3::new(0.0, 1.0, 0.0);
        let s = Matrix3x2::new(1.0, 0.0, 1.0, 0.0, 0.0, 1.0);
        assert!(matches!(
            check_null_space_basis(&a, &s, 1e-9),
            Err(ModelError::NotInNullSpace { .. })
        ));
        let rank1 = Matrix3x2::new(1.0, 2.0, 0.0, 0.0, 0.0, 0.0);
        assert!(matches!(
            check_null_space_basis(&a, &rank1, 1e-9),
            Err(ModelError::RankDeficient { .. })
        ));
        let zero = Matrix1x3::zeros();
        assert!(matches!(
            orthonormal_null_space::<1, 3, 2>(&zero, 1e-12),
            Err(ModelError::RankDeficient { .. })
        ));
    }
}
