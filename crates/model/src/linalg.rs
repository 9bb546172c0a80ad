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

/// The `L D Lᵀ` factorization of a symmetric positive definite `A` (`L` unit lower
/// triangular, `D` diagonal), generic over the scalar: no square roots and no pivot search, so
/// the only decisions are the checks that every pivot `d_i` is positive and finite (on the
/// scalar's own `>`: a tracing scalar records them as its only conditions). Used for the
/// reduced inertia `M₂ = Sᵀ M S` (eq. 7), which is SPD wherever the model is valid; half the
/// work of [`solve`]'s elimination, and one factorization serves several right-hand sides.
#[derive(Debug, Clone, Copy)]
pub struct Ldlt<T: Scalar, const K: usize> {
    /// `L` below the diagonal; the diagonal holds `1 / d_i`.
    l: SMatrix<T, K, K>,
}

impl<T: Scalar, const K: usize> Ldlt<T, K> {
    /// Factors `A` (only its lower triangle is read). `None` if a pivot `d_i` is not positive
    /// and finite: `A` is not positive definite (or not finite).
    #[inline]
    pub fn new(a: &SMatrix<T, K, K>) -> Option<Self> {
        let mut l = SMatrix::<T, K, K>::zeros();
        let mut d = [T::zero(); K];
        for j in 0..K {
            let mut dj = a[(j, j)];
            for k in 0..j {
                dj -= l[(j, k)] * l[(j, k)] * d[k];
            }
            if !(dj > 0.0 && dj < f64::INFINITY) {
                return None;
            }
            d[j] = dj;
            let inv = dj.recip();
            l[(j, j)] = inv;
            for i in j + 1..K {
                let mut acc = a[(i, j)];
                for k in 0..j {
                    acc -= l[(i, k)] * l[(j, k)] * d[k];
                }
                l[(i, j)] = acc * inv;
            }
        }
        Some(Self { l })
    }

    /// `X = A⁻¹ B`: forward substitution with `L`, scaling by `D⁻¹`, back substitution with
    /// `Lᵀ`.
    #[inline]
    pub fn solve<const C: usize>(&self, b: &SMatrix<T, K, C>) -> SMatrix<T, K, C> {
        let l = &self.l;
        let mut x = *b;
        for c in 0..C {
            for i in 0..K {
                let mut acc = x[(i, c)];
                for k in 0..i {
                    acc -= l[(i, k)] * x[(k, c)];
                }
                x[(i, c)] = acc;
            }
            for i in 0..K {
                x[(i, c)] *= l[(i, i)];
            }
            for i in (0..K).rev() {
                let mut acc = x[(i, c)];
                for k in i + 1..K {
                    acc -= l[(k, i)] * x[(k, c)];
                }
                x[(i, c)] = acc;
            }
        }
        x
    }
}

/// Solves `A X = B` for a symmetric positive definite `A` by [`Ldlt`]; `None` if a pivot is
/// not positive and finite.
#[inline]
pub fn solve_spd<T: Scalar, const K: usize, const C: usize>(
    a: &SMatrix<T, K, K>,
    b: &SMatrix<T, K, C>,
) -> Option<SMatrix<T, K, C>> {
    Ldlt::new(a).map(|f| f.solve(b))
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

    #[test]
    fn ldlt_solves_an_spd_system() {
        // An SPD matrix with off-diagonal coupling, two right-hand sides, against the
        // elimination above.
        let a = Matrix3::new(4.0, 1.0, -0.5, 1.0, 3.0, 0.25, -0.5, 0.25, 2.0);
        let b = nalgebra::Matrix3x2::new(1.0, 0.0, -2.0, 1.0, 0.5, 3.0);
        let x = solve_spd(&a, &b).unwrap();
        assert!((a * x - b).amax() < 1e-14);
        assert!((x - solve(&a, &b).unwrap()).amax() < 1e-14);
    }

    #[test]
    fn ldlt_refuses_what_is_not_positive_definite() {
        // Symmetric but indefinite (eigenvalues 3 and −1), singular, and NaN.
        let indefinite = nalgebra::Matrix2::new(1.0, 2.0, 2.0, 1.0);
        assert!(Ldlt::new(&indefinite).is_none());
        assert!(Ldlt::new(&nalgebra::Matrix2::new(1.0, 1.0, 1.0, 1.0)).is_none());
        assert!(Ldlt::new(&nalgebra::Matrix2::new(f64::NAN, 0.0, 0.0, 1.0)).is_none());
        assert!(Ldlt::new(&nalgebra::Matrix2::new(1.0, 0.0, 0.0, 2.0)).is_some());
    }
}
