//! `S(q)` from `A(q)` by elimination (eqs. 3–4), generic over the scalar, so that `Ṡ`, the Lie
//! derivatives and the regressor work by AD for a robot that gives only `A(q)`.
//!
//! Split the coordinates into `K` *independent* ones `i` (whose velocities become the
//! pseudo-velocities `v = q̇_i`) and `M = N − K` *dependent* ones `d`. Then
//! `A q̇ = A_d q̇_d + A_i q̇_i = 0` gives `q̇_d = −A_d⁻¹ A_i v`, so
//!
//! ```text
//! S = P [ I_K ; −A_d⁻¹ A_i ]        (P puts the rows back in q order)
//! ```
//!
//! with `A S = A_i − A_d A_d⁻¹ A_i = 0`. The solve is [`crate::linalg::solve`] (partial pivoting
//! on real parts), so dual numbers carry the derivatives of `A_d⁻¹ A_i` exactly. It fails only
//! where `A_d` is singular: the chosen velocities are not independent there (for a
//! differential drive whose wheel angles are the independent ones: never; for a car whose
//! independent velocities are the rear-wheel spin and the steering rate: never, with the base
//! coordinates dependent).

use nalgebra::SMatrix;

use crate::{ModelError, Scalar, linalg};

/// `S(q)` (eqs. 3–4) from `A(q)`, with the velocities of the coordinates `independent` (in
/// this order) as the pseudo-velocities: `S[independent[k], :] = e_kᵀ`, the other rows
/// `−A_d⁻¹ A_i` (module docs).
///
/// Errors: [`ModelError::IndependentVelocities`] when `independent` repeats a coordinate or
/// names one `≥ N`, or `M + K ≠ N`; [`ModelError::DependentVelocitiesSingular`] (without a
/// configuration: see [`null_space_basis_by_elimination`]) where `A_d` is singular.
pub fn null_space_by_elimination<T: Scalar, const M: usize, const N: usize, const K: usize>(
    a: &SMatrix<T, M, N>,
    independent: &[usize; K],
) -> Result<SMatrix<T, N, K>, ModelError> {
    let dependent = dependent_coordinates::<N, K>(independent)?;
    if dependent.len() != M {
        return Err(ModelError::IndependentVelocities {
            reason: format!(
                "{K} independent velocities and {M} constraints for {N} coordinates (M + K must be N)"
            ),
        });
    }
    let a_d = SMatrix::<T, M, M>::from_fn(|r, c| a[(r, dependent[c])]);
    let a_i = SMatrix::<T, M, K>::from_fn(|r, c| a[(r, independent[c])]);
    let x = linalg::solve(&a_d, &a_i).ok_or_else(|| {
        ModelError::DependentVelocitiesSingular(Box::new(crate::DependentVelocities {
            independent: independent.to_vec(),
            dependent: dependent.clone(),
            configuration: None,
        }))
    })?;
    let mut s = SMatrix::<T, N, K>::zeros();
    for (k, &i) in independent.iter().enumerate() {
        s[(i, k)] = T::one();
    }
    for (j, &d) in dependent.iter().enumerate() {
        for k in 0..K {
            s[(d, k)] = -x[(j, k)];
        }
    }
    Ok(s)
}

/// [`null_space_by_elimination`] of a system's `A(q)` at `q`, with `q` named in the error where
/// the chosen velocities are not independent.
pub fn null_space_basis_by_elimination<
    Sys: crate::PfaffianSystem<N, M, K> + ?Sized,
    T: Scalar,
    const N: usize,
    const M: usize,
    const K: usize,
>(
    system: &Sys,
    q: &nalgebra::SVector<T, N>,
    independent: &[usize; K],
) -> Result<SMatrix<T, N, K>, ModelError> {
    null_space_by_elimination(&system.constraint_matrix(q), independent).map_err(|e| match e {
        ModelError::DependentVelocitiesSingular(mut d) => {
            d.configuration = Some(q.iter().map(|v| v.re()).collect());
            ModelError::DependentVelocitiesSingular(d)
        }
        e => e,
    })
}

/// The coordinates not in `independent`, ascending; an error for a repeated or out-of-range one.
fn dependent_coordinates<const N: usize, const K: usize>(
    independent: &[usize; K],
) -> Result<Vec<usize>, ModelError> {
    let mut taken = [false; N];
    for &i in independent {
        if i >= N {
            return Err(ModelError::IndependentVelocities {
                reason: format!("coordinate {i} does not exist (N = {N})"),
            });
        }
        if std::mem::replace(&mut taken[i], true) {
            return Err(ModelError::IndependentVelocities {
                reason: format!("coordinate {i} is listed twice"),
            });
        }
    }
    Ok((0..N).filter(|&i| !taken[i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2x4, SMatrix};

    #[test]
    fn the_basis_annihilates_a_and_is_the_identity_on_the_independent_rows() {
        let a = Matrix2x4::new(1.0, 2.0, 0.5, -1.0, 0.0, 1.0, 3.0, 2.0);
        let s: SMatrix<f64, 4, 2> = null_space_by_elimination(&a, &[3, 0]).unwrap();
        assert!((a * s).amax() < 1e-15, "{}", a * s);
        assert_eq!(
            (s[(3, 0)], s[(3, 1)], s[(0, 0)], s[(0, 1)]),
            (1.0, 0.0, 0.0, 1.0)
        );
        // By hand: A_d = [2 0.5; 1 3] (columns q1, q2), A_i = [−1 1; 2 0] (columns q3, q0),
        // det A_d = 5.5, so row q1 of S = −(first row of A_d⁻¹ A_i) = −[3 −0.5] A_i / 5.5.
        let det = 2.0 * 3.0 - 0.5 * 1.0;
        let s1 = [4.0 / det, -3.0 / det];
        assert!((s[(1, 0)] - s1[0]).abs() < 1e-15 && (s[(1, 1)] - s1[1]).abs() < 1e-15);
    }

    #[test]
    fn bad_choices_are_typed_errors() {
        let a = Matrix2x4::new(1.0, 2.0, 0.5, -1.0, 0.0, 1.0, 3.0, 2.0);
        let e = null_space_by_elimination::<f64, 2, 4, 2>(&a, &[1, 1]).unwrap_err();
        assert!(
            e.to_string().contains("coordinate 1 is listed twice"),
            "{e}"
        );
        let e = null_space_by_elimination::<f64, 2, 4, 2>(&a, &[0, 7]).unwrap_err();
        assert!(e.to_string().contains("coordinate 7 does not exist"), "{e}");
        // Column 3 twice column 2: with q0, q1 independent, A_d = [0.5 1; 3 6] is singular.
        let b = Matrix2x4::new(1.0, 2.0, 0.5, 1.0, 0.0, 1.0, 3.0, 6.0);
        let e = null_space_by_elimination::<f64, 2, 4, 2>(&b, &[0, 1]).unwrap_err();
        assert_eq!(
            e,
            ModelError::DependentVelocitiesSingular(Box::new(crate::DependentVelocities {
                independent: vec![0, 1],
                dependent: vec![2, 3],
                configuration: None
            }))
        );
    }
}
