//! The Lie-derivative engine, eqs. (11)–(12), by forward-mode AD, for any control-affine
//! system `ẋ = f(x) + g(x) u` with output `y = h(x)`.
//!
//! `L_f h(x) = Dh(x)·f(x)` is one inner dual pass, written generic over the scalar so it can be
//! differentiated again. Outer dual passes around it along `f(x)` and along each `g_k(x)` give
//! `L_f h` (real part), `L_f²h = D(L_f h)·f` and the columns `L_{g_k} L_f h` of `D`. This is the
//! correct route past the "L_f²h seeding trap": seeding a second-order dual along the line
//! `x + t f` would give only `D²h[f, f]` and miss `Dh·(Df·f)`, because `f` must be evaluated at
//! the perturbed point.

use nalgebra::{SMatrix, SVector};
use num_dual::{Dual, Dual64};
use pfaff_model::{ControlAffine, Output, Scalar};

use crate::ControlError;

/// `h`, `L_f h`, `L_f²h` and `D` at one state (eqs. 11–12), in the scalar `T` (`f64` unless
/// said otherwise; a tracing scalar when the engine is traced into expressions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LieDerivatives<const NY: usize, const NU: usize, T = f64> {
    /// `y = h(x)` (eq. 9).
    pub h: SVector<T, NY>,
    /// `ẏ = L_f h` (eq. 11).
    pub lie_f_h: SVector<T, NY>,
    /// `L_f²h` (eq. 11).
    pub lie_f2_h: SVector<T, NY>,
    /// Decoupling matrix `D = L_g L_f h`, `D_jk = L_{g_k} L_f h_j` (eq. 12).
    pub decoupling: SMatrix<T, NY, NU>,
}

/// `(h(x), L_f h(x))` for any scalar: one dual pass seeding `x + ε f(x)` (eq. 11).
#[inline(always)]
pub fn lie_f_h_generic<T, S, O, const NX: usize, const NU: usize, const NY: usize>(
    sys: &S,
    out: &O,
    x: &SVector<T, NX>,
) -> (SVector<T, NY>, SVector<T, NY>)
where
    T: Scalar,
    S: ControlAffine<NX, NU>,
    O: Output<NX, NY>,
{
    let f = sys.drift(x);
    let xd = SVector::<Dual<T>, NX>::from_fn(|i, _| Dual::new(x[i], f[i]));
    let hd = out.output(&xd);
    (hd.map(|d| d.re), hd.map(|d| d.eps))
}

/// Checks a user-given state: all entries finite.
pub fn check_finite<const R: usize>(
    what: &'static str,
    x: &SVector<f64, R>,
) -> Result<(), ControlError> {
    match x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(ControlError::NonFiniteInput { what, index, value }),
        None => Ok(()),
    }
}

/// `h`, `L_f h`, `L_f²h` and `D` at `x`, in one outer AD pass (eqs. 11–12).
///
/// Allocation-free. Errors: a non-finite state, or a non-finite result (e.g. the model's
/// `M₂` is singular at `x`). `D` is not checked for singularity here: see
/// [`decoupling_diagnostic`] and [`crate::invert_decoupling`].
#[inline]
pub fn lie_derivatives<S, O, const NX: usize, const NU: usize, const NY: usize>(
    sys: &S,
    out: &O,
    x: &SVector<f64, NX>,
) -> Result<LieDerivatives<NY, NU>, ControlError>
where
    S: ControlAffine<NX, NU>,
    O: Output<NX, NY>,
{
    check_finite("state x", x)?;
    let lie = lie_derivatives_generic(sys, out, x);
    if lie
        .lie_f2_h
        .iter()
        .chain(lie.decoupling.iter())
        .chain(lie.lie_f_h.iter())
        .any(|v| !v.is_finite())
    {
        return Err(ControlError::NonFinite {
            what: "Lie derivatives (L_f h, L_f^2 h, D)",
        });
    }
    Ok(lie)
}

/// `L_g h` (`NY × NU`): zero in every row for relative degree ≥ 2 (eq. 11).
pub fn lie_g_h<S, O, const NX: usize, const NU: usize, const NY: usize>(
    sys: &S,
    out: &O,
    x: &SVector<f64, NX>,
) -> SMatrix<f64, NY, NU>
where
    S: ControlAffine<NX, NU>,
    O: Output<NX, NY>,
{
    let g = sys.input_fields(x);
    let mut lgh = SMatrix::<f64, NY, NU>::zeros();
    for k in 0..NU {
        let xs = SVector::<Dual64, NX>::from_fn(|i, _| Dual64::new(x[i], g[(i, k)]));
        lgh.set_column(k, &out.output(&xs).map(|d| d.eps));
    }
    lgh
}

/// Vector relative degree at `x` (eq. 11): `[2; NY]` if `L_g h = 0`, every row of `D` is
/// non-zero and `D` is nonsingular; otherwise a [`ControlError::RelativeDegree`] naming the
/// first channel that is not (degree 1 where `L_g h_j ≠ 0`; "> 2" where row `j` of `D`
/// vanishes or lies in the span of the other rows), so a rank-deficient `D` is never reported
/// as relative degree 2. Entries count as zero below `tol` (relative to `σ_max(D)` for the rank).
pub fn relative_degree<S, O, const NX: usize, const NU: usize, const NY: usize>(
    sys: &S,
    out: &O,
    x: &SVector<f64, NX>,
    tol: f64,
) -> Result<[usize; NY], ControlError>
where
    S: ControlAffine<NX, NU>,
    O: Output<NX, NY>,
{
    let lgh = lie_g_h(sys, out, x);
    let lie = lie_derivatives(sys, out, x)?;
    for j in 0..NY {
        let row = lgh.row(j).amax();
        if row > tol {
            return Err(ControlError::RelativeDegree {
                channel: j,
                found: 1,
                detail: format!("max |L_g h_{j}| = {row:e} > {tol:e}"),
            });
        }
        let drow = lie.decoupling.row(j).amax();
        if drow <= tol {
            return Err(ControlError::RelativeDegree {
                channel: j,
                found: 3,
                detail: format!(
                    "row {j} of D = L_g L_f h vanishes (max {drow:e}): degree > 2 or undefined"
                ),
            });
        }
    }
    // Rank: remove one row at a time; the channel whose row is dependent on the others is named.
    let d = nalgebra::DMatrix::from_column_slice(NY, NU, lie.decoupling.as_slice());
    let sv = d.clone().singular_values();
    let (smin, smax) = (sv.min(), sv.max());
    if NY > 0 && (NY > NU || smin <= tol * smax) {
        let channel = (0..NY)
            .find(|&j| {
                let others = d.clone().remove_row(j);
                let r_full = d.rank(tol * smax);
                others.rank(tol * smax) == r_full
            })
            .unwrap_or(NY - 1);
        return Err(ControlError::RelativeDegree {
            channel,
            found: 3,
            detail: format!(
                "D = L_g L_f h is rank deficient (sigma_min/sigma_max = {:e}): row {channel} depends on the others, so the vector relative degree is not (2, …, 2)",
                smin / smax
            ),
        });
    }
    Ok([2; NY])
}

/// Singularity diagnostic of a decoupling matrix (eq. 12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecouplingDiagnostic {
    /// Smallest singular value.
    pub sigma_min: f64,
    /// Largest singular value.
    pub sigma_max: f64,
    /// Condition number `σ_max / σ_min` (∞ when singular).
    pub condition: f64,
    /// Determinant.
    pub determinant: f64,
}

/// Smallest/largest singular value, condition number and determinant of `D` (a diagnostic,
/// not for the control loop: it allocates for the SVD). A `D` with a non-finite entry gives
/// NaN in every field.
pub fn decoupling_diagnostic<const K: usize>(d: &SMatrix<f64, K, K>) -> DecouplingDiagnostic {
    if d.iter().any(|v| !v.is_finite()) {
        let nan = f64::NAN;
        return DecouplingDiagnostic {
            sigma_min: nan,
            sigma_max: nan,
            condition: nan,
            determinant: nan,
        };
    }
    let d = nalgebra::DMatrix::from_column_slice(K, K, d.as_slice());
    let sv = d.clone().singular_values();
    let sigma_min = sv.min();
    let sigma_max = sv.max();
    let condition = if sigma_min > 0.0 {
        sigma_max / sigma_min
    } else {
        f64::INFINITY
    };
    DecouplingDiagnostic {
        sigma_min,
        sigma_max,
        condition,
        determinant: d.determinant(),
    }
}

/// `D⁻¹`, or a typed error: [`ControlError::NonFinite`] if `D` has a non-finite entry,
/// The default largest condition estimate of `D` (or `D̂`) accepted, by every command and
/// robot: beyond it the state is treated as singular (`D⁻¹`, and the law (14) with it, are
/// meaningless). A scenario's `controller.max_condition` may set another for its runs.
pub const MAX_CONDITION: f64 = 1e12;

/// [`ControlError::SingularDecoupling`] if `D` is not invertible or its Frobenius condition
/// estimate `‖D‖_F ‖D⁻¹‖_F` (an upper bound of the 2-norm condition number, cheap and
/// allocation-free for the control loop) exceeds `max_condition`. `D` is scaled by its largest
/// entry before inverting, so a well-conditioned but tiny (or huge) `D` is not mistaken for a
/// singular one. `which` names the matrix in the error (`"D"`, `"D_hat"`).
#[inline(always)]
pub fn invert_decoupling<const K: usize>(
    d: &SMatrix<f64, K, K>,
    which: &'static str,
    max_condition: f64,
) -> Result<SMatrix<f64, K, K>, ControlError> {
    let scale = d.amax();
    if !scale.is_finite() {
        return Err(ControlError::NonFinite { what: which });
    }
    #[cold]
    #[inline(never)]
    fn singular_error<const K: usize>(
        d: &SMatrix<f64, K, K>,
        which: &'static str,
        limit: f64,
    ) -> ControlError {
        let diag = decoupling_diagnostic(d);
        ControlError::SingularDecoupling {
            which,
            sigma_min: diag.sigma_min,
            condition: diag.condition,
            limit,
        }
    }
    let singular = || singular_error(d, which, max_condition);
    if scale == 0.0 {
        return Err(singular());
    }
    let unit = d / scale;
    let inv_unit = unit.try_inverse().ok_or_else(singular)?;
    // cond_F² = ‖D‖²_F ‖D⁻¹‖²_F (scale-free), compared squared to avoid two square roots.
    let cond_sq = unit.norm_squared() * inv_unit.norm_squared();
    if cond_sq.is_nan() || cond_sq > max_condition * max_condition {
        return Err(singular());
    }
    Ok(inv_unit / scale)
}

/// `h`, `L_f h`, `L_f²h` and `D` at `x` (eqs. 11–12) for any scalar `T`, without the
/// finiteness checks of [`lie_derivatives`]: the one general engine. `T = f64` is the hot path
/// of a caller that has checked already; `T = pfaff_symbolic::Traced` traces the engine into
/// expressions; a dual `T` differentiates it again. Allocation-free.
///
/// `NU + 1` scalar outer passes (`Dual<T>` around the inner `Dual<Dual<T>>`), one per
/// direction `f, g₁, …, g_NU`. A single vector-dual pass (`DualSVec64<NU + 1>`) does the same
/// arithmetic, but num-dual stores its derivative part as an `Option`, and on the WMR that
/// pass measured ~4× slower than these plain scalar passes, whose identical real-part work
/// (one `sin_cos`) the optimizer shares.
#[inline(always)]
pub fn lie_derivatives_generic<T, S, O, const NX: usize, const NU: usize, const NY: usize>(
    sys: &S,
    out: &O,
    x: &SVector<T, NX>,
) -> LieDerivatives<NY, NU, T>
where
    T: Scalar,
    S: ControlAffine<NX, NU>,
    O: Output<NX, NY>,
{
    let f = sys.drift(x);
    let g = sys.input_fields(x);
    // (h, L_f h) at x + ε dir: the derivative parts are Dh·dir and D(L_f h)·dir.
    let pass = |dir: &SVector<T, NX>| {
        let xs = x.zip_map(dir, Dual::new);
        lie_f_h_generic::<Dual<T>, S, O, NX, NU, NY>(sys, out, &xs)
    };
    let (h, lf_h) = pass(&f);
    let mut decoupling = SMatrix::<T, NY, NU>::zeros();
    for k in 0..NU {
        let (_, lk) = pass(&g.column(k).into_owned());
        decoupling.set_column(k, &lk.map(|d| d.eps));
    }
    LieDerivatives {
        h: h.map(|d| d.re),
        lie_f_h: lf_h.map(|d| d.re),
        lie_f2_h: lf_h.map(|d| d.eps),
        decoupling,
    }
}
