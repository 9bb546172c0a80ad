//! A mobile manipulator: the differential-drive base of the paper's WMR (eq. 47) carrying an
//! arm, with gravity, built from any URDF tree (beyond the paper).
//!
//! # Coordinates
//!
//! ```text
//! q = [x₀, y₀, φ, q₁ … q_n]          N = 3 + n    (x₀, y₀): wheel-axle midpoint on the ground
//! v = [v, ω, q̇₁ … q̇_n]              K = 2 + n    pseudo-velocities, q̇ = S(q) v (eq. 4)
//! u = [τ_R, τ_L, τ₁ … τ_n]           inputs: joint torques about each URDF joint axis
//! A(q) = [−sin φ, cos φ, 0, 0 …]     one constraint (no lateral slip, eq. 47)
//! ```
//!
//! # The model is the URDF's whole kinetic energy
//!
//! The URDF is loaded as a [`crate::multibody`] tree on a planar root (`x₀, y₀, φ`) whose
//! coordinates are the root pose, the two wheel joints and the arm joints (every other movable
//! joint is locked). With `q_f = [x₀, y₀, φ, θ_R, θ_L, q₁ … q_n]` (wheel angles at 0) and the
//! rolling map `q̇_f = T(q) q̇`,
//!
//! ```text
//! θ̇_R = s_R (cos φ ẋ₀ + sin φ ẏ₀ + b φ̇) / r,   θ̇_L = s_L (cos φ ẋ₀ + sin φ ẏ₀ − b φ̇) / r
//! M(q) = Tᵀ M_f(q_f) T,   G(q) = Tᵀ G_f(q_f),   B(q) = Tᵀ E,   C = Christoffel(M)
//! ```
//!
//! (`s = ±1`: whether a positive joint rotation rolls forward, `E` places each torque on its
//! joint). So `M` includes every link, the spinning wheels too, and gravity acts on the arm
//! through the moving base. After the reduction (eqs. 5–8) this equals the full tree that keeps
//! the wheel joints with the two rolling constraints added ([`FullTree`], tested).
//!
//! The controller's hot path uses [`FastDynamics`]: with `S_f = T S`,
//! `M₂ = S_fᵀ M_f S_f` (composite-rigid-body algorithm) and `C₂ v + G₂ = S_fᵀ RNEA(q_f, S_f v,
//! Ṡ_f v)` (recursive Newton–Euler), the same quantities with no AD.
//!
//! # Outputs
//!
//! [`BaseAndJoints`] (default): `y = [x₀ + L cos φ, y₀ + L sin φ, q₁ … q_n]`. Relative degree
//! `(2, …, 2)` and `D = J S M₂⁻¹ B₂` with `det(J S) = L`, `M₂` positive definite and
//! `det B₂ = −2 b s_R s_L / r²`, so `D` is nonsingular everywhere for `L ≠ 0` (singular set:
//! `L = 0` only). [`TaskSpace`]: `y = [look-ahead point; end-effector position (3); q₄ … q_n]`
//! (square for `n ≥ 3`); `D` is singular where the end-effector position Jacobian of the first
//! three arm joints loses rank (the end effector on the first joint's axis, or a stretched
//! elbow), checked numerically by `decoupling_diagnostic`.

mod build;
mod dynamics;
mod error;
mod full_tree;
mod output;
mod system;

pub use build::{MobileManipulator, MobileManipulatorOptions, arm_joint_names, arm_joint_names_of};
pub use dynamics::{FastDynamics, InputGainRegressor};
pub use error::MobileManipulatorError;
pub use full_tree::FullTree;
pub use output::{BaseAndJoints, TaskSpace};

/// The real TurtleBot3 Waffle Pi + OpenMANIPULATOR-X with its four arm joints (gripper
/// locked): `N = 7`, `K = 6`, full tree `NF = 9`.
pub type MobileManipulator4 = MobileManipulator<7, 6, 9>;
