//! Small dense linear algebra generic over [`Scalar`] (nested duals are not `RealField`, so
//! nalgebra's decompositions do not apply to them).

use nalgebra::SMatrix;

use crate::Scalar;

/// Solves `A X = B` for `X` by Gaussian elimination with partial pivoting on the real parts.
///
/// Returns `None` when a pivot's real part is zero or not finite (singular `A`). The pivot
/// order depends only on real parts, so `f64` and dual evaluations take the same path and the
/// derivative parts are those of `A⁻¹ B`. The pivot is the entry of largest square, compared
/// with the scalar's own `>` (not through `re()`), so a tracing scalar records the pivot
/// choices as conditions instead of an opaque read of the numbers.
pub fn solve<T: Scalar, const K: usize, const C: usize>(
    a: &SMatrix<T, K, K>,
    b: &SMatrix<T, K, C>,
) -> Option<SMatrix<T, K, C>> {
    let mut a = *a;
    let mut x = *b;
    for col in 0..K {
        let mut piv = col;
        let square = |x: T| x * x;
        let mut best = square(a[(col, col)]);
        for row in col + 1..K {
            let v = square(a[(row, col)]);
            if v > best {
                best = v;
                piv = row;
            }
        }
        // Zero, infinite or NaN pivot (the square of a finite non-zero pivot is > 0 and < ∞
        // unless it over- or underflows, far outside any model's range).
        let usable = best > 0.0 && best < f64::INFINITY;
        if !usable {
            return None;
        }
        if piv != col {
            a.swap_rows(col, piv);
            x.swap_rows(col, piv);
        }
        let inv = a[(col, col)].recip();
        for row in col + 1..K {
            let factor = a[(row, col)] * inv;
            for k in col..K {
                let v = a[(col, k)];
                a[(row, k)] -= factor * v;
            }
            for k in 0..C {
                let v = x[(col, k)];
                x[(row, k)] -= factor * v;
            }
        }
    }
    for col in (0..K).rev() {
        let inv = a[(col, col)].recip();
        for k in 0..C {
            let mut acc = x[(col, k)];
            for j in col + 1..K {
                acc -= a[(col, j)] * x[(j, k)];
            }
            x[(col, k)] = acc * inv;
        }
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn solves_a_pivoting_system() {
        // First pivot is zero: needs a row swap.
        let a = Matrix3::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x_true = Vector3::new(1.0, -2.0, 0.5);
        let b = a * x_true;
        let x = solve(&a, &b).unwrap();
        assert!((x - x_true).norm() < 1e-14);
    }

    #[test]
    fn singular_is_none() {
        let a = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
        assert!(solve(&a, &Vector3::new(1.0, 1.0, 1.0)).is_none());
    }
}
