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
        let d = Matrix2::new(
            a * c - l * b * s,
            a * c + l * b * s,
            a * s + l * b * c,
            a * s - l * b * c,
        );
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
pub fn reduced_matrices(
    p: &crate::wmr::WmrParams,
    omega: f64,
) -> (Matrix2<f64>, Matrix2<f64>, Matrix2<f64>) {
    let (r, b) = (p.r, p.b);
    let m2 = Matrix2::new(p.reduced_mass(), 0.0, 0.0, p.reduced_inertia());
    let mcdw = p.m_c * p.d * omega;
    let c2 = Matrix2::new(
        2.0 * p.k2 / (r * r),
        -mcdw,
        mcdw,
        2.0 * b * b * p.k2 / (r * r),
    );
    let b2 = Matrix2::new(1.0, 1.0, b, -b) * (p.k1 / r);
    (m2, c2, b2)
}

/// Inputs of the closed-form control step that are not the state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    /// `β₁`.
    pub beta1: f64,
    /// `β₂`.
    pub beta2: f64,
    /// `α`.
    pub alpha: f64,
    /// `diag(Γ)`.
    pub gamma: Vector6<f64>,
    /// `σ`.
    pub sigma: f64,
    /// `u_max`, V.
    pub u_max: f64,
    /// Floors on `θ̂₁`, `θ̂₃` (spec S-7.1).
    pub floors: [f64; 2],
    /// Controller period, s.
    pub dt: f64,
}

/// What the closed-form control step returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedStep {
    /// `u_cmd` (eq. 14).
    pub ua_cmd: Vector2<f64>,
    /// `clip(u_cmd, ±u_max)`.
    pub ua_sat: Vector2<f64>,
    /// `W(x, u_sat)`.
    pub w: SMatrix<f64, 2, 6>,
    /// `ε = ė + α e`.
    pub eps: Vector2<f64>,
    /// `θ̂̇ = Γ (Wᵀ ε − σ θ̂)`.
    pub theta_hat_dot: Vector6<f64>,
    /// `θ̂` after the Euler update and the floors.
    pub theta_hat_next: Vector6<f64>,
}

impl ClosedForm {
    /// The whole control step of spec S-5/S-6 (steps 2–5, paper error `ε = ė + α e`) written
    /// out by hand, for benchmarks and cross-checks: `a = (JS)⁻¹ (η − d/dt(JS) v) − n(θ̂)`,
    /// `u_R = (a_v/θ̂₁ + a_ω/θ̂₃)/(2k₁)`, `u_L = (a_v/θ̂₁ − a_ω/θ̂₃)/(2k₁)`.
    #[inline(always)]
    pub fn control_step(
        &self,
        x: &State,
        yr: &[Vector2<f64>; 3],
        theta_hat: &Vector6<f64>,
        st: &StepSettings,
    ) -> ClosedStep {
        let (s, c) = x[2].sin_cos();
        let (v, w, l) = (x[3], x[4], self.l);
        let e = Vector2::new(x[0] + l * c, x[1] + l * s) - yr[0];
        let ed = Vector2::new(v * c - l * w * s, v * s + l * w * c) - yr[1];
        let eta = yr[2] - ed * st.beta1 - e * st.beta2;
        let r = eta - Vector2::new(-v * w * s - l * w * w * c, v * w * c - l * w * w * s);
        let n = self.n(theta_hat, v, w);
        let a_v = c * r[0] + s * r[1] - n[0];
        let a_w = (-s * r[0] + c * r[1]) / l - n[1];
        let (p, q) = (a_v / theta_hat[0], a_w / theta_hat[2]);
        let ua_cmd = Vector2::new(p + q, p - q) / (2.0 * self.k1);
        let ua_sat = ua_cmd.map(|u| u.clamp(-st.u_max, st.u_max));
        let wm = self.regressor(x, &ua_sat);
        let eps = ed + e * st.alpha;
        let theta_hat_dot = st
            .gamma
            .component_mul(&(wm.transpose() * eps - theta_hat * st.sigma));
        let mut theta_hat_next = theta_hat + theta_hat_dot * st.dt;
        theta_hat_next[0] = theta_hat_next[0].max(st.floors[0]);
        theta_hat_next[2] = theta_hat_next[2].max(st.floors[1]);
        ClosedStep {
            ua_cmd,
            ua_sat,
            w: wm,
            eps,
            theta_hat_dot,
            theta_hat_next,
        }
    }
}
