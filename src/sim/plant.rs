//! The true plant of the simulation (spec S-4 "Explicit plant equations", S-6): the WMR with
//! wheel friction `F(X v)`, wheel disturbance torques `τ_d` and saturated inputs.

use nalgebra::{Vector2, Vector5, Vector6};
use pfaff_robots::wmr::WmrParams;

/// A plant `ẋ = F(t, x, u)` advanced by the integrators.
pub trait Plant<const NX: usize, const NU: usize> {
    /// `ẋ` at time `t`, state `x` and (held) input `u`.
    fn derivative(
        &self,
        t: f64,
        x: &nalgebra::SVector<f64, NX>,
        u: &nalgebra::SVector<f64, NU>,
    ) -> nalgebra::SVector<f64, NX>;
}

/// Per-wheel shaft friction `F_i = c_v ω_i + c_c tanh(ω_i / ε_s)` (spec S-6), N m, with shaft
/// speeds `ω = X v`. It satisfies the paper's bound `|F_i| ≤ 0.9 |ω_i| + 0.75`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Viscous coefficient `c_v`, N m s / rad (spec S-6: 0.9).
    pub viscous: f64,
    /// Coulomb level `c_c`, N m (spec S-6: 0.75).
    pub coulomb: f64,
    /// Smoothing speed `ε_s`, rad/s (spec S-6: 0.1; Euler at dt = 0.02 needs `ε_s > 0.035`).
    pub smoothing: f64,
}

impl Friction {
    /// The spec's law (S-6): `0.9 ω + 0.75 tanh(ω / 0.1)`.
    pub const SPEC: Self = Self {
        viscous: 0.9,
        coulomb: 0.75,
        smoothing: 0.1,
    };

    /// `F(ω)` for one shaft.
    #[inline(always)]
    pub fn torque(&self, shaft_speed: f64) -> f64 {
        self.viscous * shaft_speed + self.coulomb * (shaft_speed / self.smoothing).tanh()
    }
}

/// Wheel disturbance torques `τ_d = [A sin(ω_d t), A sin(ω_d t)]`, N m (spec S-6: A = 10,
/// ω_d = 3 rad/s), entering as `d = B(q) τ_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelDisturbance {
    /// Amplitude `A`, N m.
    pub amplitude: f64,
    /// Angular frequency `ω_d`, rad/s.
    pub frequency: f64,
}

impl WheelDisturbance {
    /// The spec's `10 sin 3t` on both wheels.
    pub const SPEC: Self = Self {
        amplitude: 10.0,
        frequency: 3.0,
    };
}

/// The WMR plant of spec S-4, with the true `θ`:
///
/// ```text
/// ẋ₀ = v cos φ,  ẏ₀ = v sin φ,  φ̇ = ω
/// v̇ = k₁ θ₁ (u_R + u_L) + θ₂ ω² − 2 k₂ θ₄ v − θ₁ (q_R + q_L)
/// ω̇ = k₁ θ₃ (u_R − u_L) − 2 k₂ θ₅ ω − θ₆ v ω − θ₃ (q_R − q_L)
/// q = F(X v) + τ_d
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WmrPlant {
    theta: Vector6<f64>,
    k1: f64,
    k2: f64,
    r: f64,
    b: f64,
    /// Shaft friction, or none.
    pub friction: Option<Friction>,
    /// Wheel disturbance torques, or none.
    pub disturbance: Option<WheelDisturbance>,
}

impl WmrPlant {
    /// The plant of a robot, with optional friction and disturbance.
    pub fn new(
        params: &WmrParams,
        friction: Option<Friction>,
        disturbance: Option<WheelDisturbance>,
    ) -> Self {
        Self {
            theta: params.theta(),
            k1: params.k1,
            k2: params.k2,
            r: params.r,
            b: params.b,
            friction,
            disturbance,
        }
    }

    /// The wheel-level torques `q = F(X v) + τ_d` (N m) at time `t`.
    #[inline(always)]
    pub fn wheel_loads(&self, t: f64, v: f64, w: f64) -> Vector2<f64> {
        let mut q = Vector2::zeros();
        if let Some(f) = &self.friction {
            // X v = (1/r) [v + b ω, v − b ω]
            q += Vector2::new(
                f.torque((v + self.b * w) / self.r),
                f.torque((v - self.b * w) / self.r),
            );
        }
        if let Some(d) = &self.disturbance {
            q += Vector2::repeat(d.amplitude * (d.frequency * t).sin());
        }
        q
    }
}

impl Plant<5, 2> for WmrPlant {
    #[inline(always)]
    fn derivative(&self, t: f64, x: &Vector5<f64>, u: &Vector2<f64>) -> Vector5<f64> {
        let (s, c) = x[2].sin_cos();
        let (v, w) = (x[3], x[4]);
        let th = &self.theta;
        let q = self.wheel_loads(t, v, w);
        let v_dot = self.k1 * th[0] * (u[0] + u[1]) + th[1] * w * w
            - 2.0 * self.k2 * th[3] * v
            - th[0] * (q[0] + q[1]);
        let w_dot = self.k1 * th[2] * (u[0] - u[1])
            - 2.0 * self.k2 * th[4] * w
            - th[5] * v * w
            - th[2] * (q[0] - q[1]);
        Vector5::new(v * c, v * s, w, v_dot, w_dot)
    }
}

/// Any control-affine system `ẋ = f(x) + g(x) u` (e.g. [`pfaff_control::Reduced`]) as a plant,
/// for robots other than the paper's WMR.
#[derive(Debug, Clone, Copy)]
pub struct AffinePlant<S>(pub S);

impl<S: pfaff_model::ControlAffine<NX, NU>, const NX: usize, const NU: usize> Plant<NX, NU>
    for AffinePlant<S>
{
    fn derivative(
        &self,
        _t: f64,
        x: &nalgebra::SVector<f64, NX>,
        u: &nalgebra::SVector<f64, NU>,
    ) -> nalgebra::SVector<f64, NX> {
        self.0.drift(x) + self.0.input_fields(x) * u
    }
}
