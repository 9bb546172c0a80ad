//! A front-steered car: the kinematic bicycle with dynamics (beyond the paper, whose robot is
//! the WMR; the paper's eqs. (1)–(12) apply unchanged, with `N = 4`, `M = 2`, `K = 2`).
//!
//! `q = [x, y, θ, φ]` (rear-axle midpoint, heading, steering angle), two no-lateral-slip
//! constraints (rear and front wheel), `v = [v_r, φ̇]`, `u_a = [F, τ_s]` (drive force, steering
//! torque). [`Car`] holds `M`, `C`, `B`, `A`, `S`; [`SteeredLookAhead`] is the output with a
//! nonsingular decoupling matrix, [`RearLookAhead`] the chassis point, whose `D` is singular
//! everywhere.
//!
//! # The decoupling matrix and its singular set (derived by hand)
//!
//! `h` depends on `q` only and `g(x) = [0; M₂⁻¹ B₂]` acts on `v` only (eq. 8), so `L_g h = 0`,
//! `L_f h = J S v` and `D = L_g L_f h = J S M₂⁻¹ B₂` (eqs. 11–12), `J = ∂h/∂q`. From `M`, `B`,
//! `S` of [`Car`], with `t = tan φ` (eq. 7):
//!
//! ```text
//! M₂ = Sᵀ M S = [[m + (I_z + m a² + I_s) t²/ℓ², I_s t/ℓ],
//!                [I_s t/ℓ,                      I_s    ]]
//! det M₂ = I_s (m + (I_z + m a²) t²/ℓ²) > 0,          B₂ = Sᵀ B K_u = K_u  (Sᵀ B = I)
//! ```
//!
//! [`SteeredLookAhead`], with `e∥ = [cos(θ+φ), sin(θ+φ)]`, `e⊥ = [−sin(θ+φ), cos(θ+φ)]` and
//! `cos θ − sin θ tan φ = cos(θ+φ)/cos φ`, `sin θ + cos θ tan φ = sin(θ+φ)/cos φ`:
//!
//! ```text
//! J S = [e∥ / cos φ + (L t/ℓ) e⊥,  L e⊥]       columns in the basis (e∥, e⊥): (1/cos φ, L t/ℓ), (0, L)
//! det(J S) = L / cos φ
//! det D = det(J S) det K_u / det M₂ = L cos φ det K_u / (I_s (m cos²φ + (I_z + m a²) sin²φ / ℓ²))
//! ```
//!
//! so on the chart `|φ| < π/2` of `S(q)`, `D` is singular exactly on `{L = 0}` (the output is
//! then the front-axle point, which moves only along `e∥`), and `det D → 0` like `cos φ` as
//! `|φ| → π/2`. It does not depend on `x`, `y`, `θ` or `v`.
//!
//! [`RearLookAhead`] (`y = [x + L cos θ, y + L sin θ]`): `J S = [w, 0]`, since `φ̇` moves no
//! chassis point, so `D = w (M₂⁻¹ B₂)₁,:` has rank one: singular everywhere, for every `L`.
//! Each row of `D` is non-zero, but no vector relative degree exists:
//! `pfaff_control::relative_degree` checks the rank of `D` too and reports it.
//!
//! # Example
//!
//! ```rust
//! use nalgebra::{Vector2, Vector4};
//! use pfaff_control::{Reduced, decoupling_diagnostic, lie_derivatives, relative_degree};
//! use pfaff_model::{DirectTorque, OnConfiguration, join_state};
//! use pfaff_robots::car::{Car, CarParams, SteeredLookAhead};
//!
//! let p = CarParams::TYPICAL; // ℓ = 0.5, m = 20, a = 0.25, I_z = 0.6, I_s = 0.02
//! let car = Car::new(p)?;
//! let l = 0.2;
//! let output = SteeredLookAhead::new(&car, l)?;
//! let out = OnConfiguration(&output);
//! let reduced = Reduced::new(&car, &DirectTorque); // τ = u_a: K_u = I
//!
//! let (theta, phi) = (0.3, std::f64::consts::FRAC_PI_4);
//! let (v_r, phi_dot) = (1.0, 0.5);
//! let x = join_state::<f64, 4, 2, 6>(&Vector4::new(1.0, 2.0, theta, phi), &Vector2::new(v_r, phi_dot));
//!
//! let lie = lie_derivatives(&reduced, &out, &x)?;
//! assert_eq!(relative_degree(&reduced, &out, &x, 1e-9)?, [2, 2]);
//!
//! // L_f h = J S v = v_r (e∥ / cos φ + (L tan φ / ℓ) e⊥) + φ̇ L e⊥
//! let (s, c) = (theta + phi).sin_cos();
//! let (e_par, e_perp) = (Vector2::new(c, s), Vector2::new(-s, c));
//! let lf_h = e_par * (v_r / phi.cos()) + e_perp * (v_r * l * phi.tan() / p.wheelbase + phi_dot * l);
//! assert!((lie.lie_f_h - lf_h).norm() < 1e-12);
//!
//! // det D = L cos φ / (I_s (m cos²φ + (I_z + m a²) sin²φ / ℓ²)) = 0.516136… here
//! let (sp, cp) = phi.sin_cos();
//! let j_rear = p.yaw_inertia + p.mass * p.com_offset * p.com_offset;
//! let det = l * cp / (p.steer_inertia * (p.mass * cp * cp + j_rear * sp * sp / (p.wheelbase * p.wheelbase)));
//! let diag = decoupling_diagnostic(&lie.decoupling);
//! assert!((diag.determinant - det).abs() < 1e-12 * det);
//! assert!((det - 0.516_136).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod model;
mod output;
mod params;

pub use model::Car;
pub use output::{RearLookAhead, SteeredLookAhead};
pub use params::CarParams;
