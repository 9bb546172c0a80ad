//! Hand-derived closed forms of the WMR quantities (spec S-4/S-5), for tests and benchmarks
//! only: the library computes all of these generically by AD. Nothing here is used by the
//! controller.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2, Vector6};

/// The WMR state `x = [x₀, y₀, φ, v, ω]`.
pub type State = SVector<f64, 5>;

/// `h`, `L_f h`, `L_f²h` and `D` of eqs. (11)–(12) for the WMR with the look-ahead output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrLie {
    /// `h(q)` (eq. 49).
    pub h: Vector2<f64>,
    /// `L_f h = J S v` (eq. 11).
    pub lf_h: Vector2<f64>,
    /// `L_f²h = d/dt(J S) v + J S n(θ)` (spec S-5).
    pub lf2_h: Vector2<f64>,
    /// `D = k₁ J S [[θ₁, θ₁], [θ₃, −θ₃]]` (eq. 12, spec S-5).
    pub d: Matrix2<f64>,
}

/// The closed forms of spec S-5 at `θ`, motor constants `k1`, `k2`, look-ahead `l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedForm {
    /// `k₁`, N m / V.
    pub k1: f64,
    /// `k₂`, N m s / rad.
    pub k2: f64,
    /// Look-ahead `L`, m.
    pub l: f64,
}

impl ClosedForm {
    /// Drift accelerations `n(θ) = [θ₂ ω² − 2 k₂ θ₄ v, −2 k₂ θ₅ ω − θ₆ v ω]` (spec S-5).
    #[inline(always)]
    pub fn n(&self, theta: &Vector6<f64>, v: f64, w: f64) -> Vector2<f64> {
        Vector2::new(
            theta[1] * w * w - 2.0 * self.k2 * theta[3] * v,
            -2.0 * self.k2 * theta[4] * w - theta[5] * v * w,
        )
    }

    /// `f(x)` of eq. (8): `[v c, v s, ω, n(θ)]`.
    pub fn drift(&self, theta: &Vector6<f64>, x: &State) -> State {
        let (s, c) = x[2].sin_cos();
        let n = self.n(theta, x[3], x[4]);
        State::from([x[3] * c, x[3] * s, x[4], n[0], n[1]])
    }

    /// `g(x)` of eq. (8): zeros above `k₁ [[θ₁, θ₁], [θ₃, −θ₃]]`.
    pub fn input_fields(&self, theta: &Vector6<f64>) -> SMatrix<f64, 5, 2> {
        let mut g = SMatrix::<f64, 5, 2>::zeros();
        g[(3, 0)] = self.k1 * theta[0];
        g[(3, 1)] = self.k1 * theta[0];
        g[(4, 0)] = self.k1 * theta[2];
        g[(4, 1)] = -self.k1 * theta[2];
        g
    }

    /// `h`, `L_f h`, `L_f²h`, `D` (spec S-5), one `sin_cos`.
    #[inline(always)]
    pub fn lie(&self, theta: &Vector6<f64>, x: &State) -> WmrLie {
        let (s, c) = x[2].sin_cos();
        let (v, w, l) = (x[3], x[4], self.l);
        let h = Vector2::new(x[0] + l * c, x[1] + l * s);
        let lf_h = Vector2::new(v * c - l * w * s, v * s + l * w * c);
        let n = self.n(theta, v, w);
        // d/dt(JS) v + JS n
        let lf2_h = Vector2::new(
            -v * w * s - l * w * w * c + c * n[0] - l * s * n[1],
            v * w * c - l * w * w * s + s * n[0] + l * c * n[1],
        );
        let (a, b) = (self.k1 * theta[0], self.k1 * theta[2]);
        let d = Matrix2::new(a * c - l * b * s, a * c + l * b * s, a * s + l * b * c, a * s - l * b * c);
        WmrLie { h, lf_h, lf2_h, d }
    }

    /// The regressor `W = J S Y` (spec S-5), entry by entry, at input `ua = [u_R, u_L]`.
    #[inline(always)]
    pub fn regressor(&self, x: &State, ua: &Vector2<f64>) -> SMatrix<f64, 2, 6> {
        let (s, c) = x[2].sin_cos();
        let (v, w, l, k1, k2) = (x[3], x[4], self.l, self.k1, self.k2);
        let (us, ud) = (ua[0] + ua[1], ua[0] - ua[1]);
        SMatrix::<f64, 2, 6>::from_row_slice(&[
            k1 * us * c,
            w * w * c,
            -l * k1 * ud * s,
            -2.0 * k2 * v * c,
            2.0 * k2 * l * w * s,
            l * v * w * s,
            k1 * us * s,
            w * w * s,
            l * k1 * ud * c,
            -2.0 * k2 * v * s,
            -2.0 * k2 * l * w * c,
            -l * v * w * c,
        ])
    }
}

/// `M₂ = diag(m̄, Ī)`, `C₂ = [[2k₂/r², −m_C d ω], [m_C d ω, 2b²k₂/r²]]`, `B₂ = (k₁/r)[[1, 1], [b, −b]]`
/// (eq. 48 as reconstructed in spec S-4).
pub fn reduced_matrices(p: &crate::wmr::WmrParams, omega: f64) -> (Matrix2<f64>, Matrix2<f64>, Matrix2<f64>) {
    let (r, b) = (p.r, p.b);
    let m2 = Matrix2::new(p.reduced_mass(), 0.0, 0.0, p.reduced_inertia());
    let mcdw = p.m_c * p.d * omega;
    let c2 = Matrix2::new(2.0 * p.k2 / (r * r), -mcdw, mcdw, 2.0 * b * b * p.k2 / (r * r));
    let b2 = Matrix2::new(1.0, 1.0, b, -b) * (p.k1 / r);
    (m2, c2, b2)
}
