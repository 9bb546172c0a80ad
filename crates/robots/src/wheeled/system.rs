//! A [`WheeledModel`] at fixed sizes: the [`PfaffianSystem`] of eqs. (1)–(4) and the default
//! output `h(q)` (eq. 9).

use nalgebra::{SMatrix, SVector, Vector2};
use pfaff_model::{OutputMap, PfaffianSystem, Scalar, christoffel_coriolis};

use super::{RowKind, Wheel, WheelError, WheeledModel, wheel_row};
use crate::multibody::MultibodyModel;
use crate::multibody::kinematics::body_poses;
use crate::multibody::model::JointCoord;

/// A wheeled URDF robot with `N` coordinates, `M` rows and `K` inputs fixed at compile time
/// ([`WheeledModel::sized`]):
///
/// * `M(q)` (eq. 1): the tree's CRBA (every link, wheels spinning); `C(q, q̇)`: Christoffel
///   form of `M` by AD; `G(q)`: gravity by RNEA (`generalized_forces`);
/// * `B(q)`: the actuated joints' torques about their own axes, `B = [e_{a₁} … e_{a_K}]`;
/// * `A(q)` (eq. 2): the rows kept ([`WheeledModel::rows`]);
/// * `S(q)` (eqs. 3–4): by elimination (the trait's default) with the actuated joints'
///   velocities as `v` ([`WheeledModel::independent`]).
#[derive(Debug, Clone)]
pub struct WheeledSystem<const N: usize, const M: usize, const K: usize> {
    /// The robot's own coordinates (`N − n` padding ones follow them).
    n: usize,
    model: MultibodyModel,
    wheels: Vec<Wheel>,
    rows: Vec<(usize, RowKind)>,
    actuated: [usize; K],
    independent: [usize; K],
}

impl WheeledModel {
    /// This robot at the sizes `N = n()`, `M = m()`, `K = k()`, with `K` actuated joints whose
    /// velocities are independent; otherwise [`WheelError::Sizes`] or
    /// [`WheelError::Inputs`] (naming both counts, or why the velocities are not
    /// independent).
    ///
    /// `N` may exceed `n()` (with `M − m() = N − n()`): the robot is padded with `N − n()`
    /// coordinates of unit mass, each held at rest by a row `e_iᵀ q̇ = 0`, that nothing else
    /// touches. Its motion, `M₂`, `D` and the Lie derivatives are the robot's exactly; one
    /// compiled size then serves every robot with the same `K` (`docs/wheels.md`, "Sizes").
    pub fn sized<const N: usize, const M: usize, const K: usize>(
        &self,
    ) -> Result<WheeledSystem<N, M, K>, WheelError> {
        let (n, m) = (self.n(), self.m());
        if K != self.k() || N < n || M < m || N - n != M - m {
            return Err(WheelError::Sizes {
                have: [n, m, self.k()],
                asked: [N, M, K],
            });
        }
        if self.actuated.len() != K {
            return Err(WheelError::Inputs {
                reason: format!(
                    "{} actuated joints for K = {K} pseudo-velocities (N = {n} coordinates, M = \
                     {m} rows); the controller needs K inputs: name them with --actuated",
                    self.actuated.len()
                ),
            });
        }
        let Some(ind) = &self.independent else {
            return Err(WheelError::Inputs {
                reason: "the actuated joints' velocities are not independent under the rolling \
                         constraints; name others with --actuated"
                    .into(),
            });
        };
        Ok(WheeledSystem {
            n,
            model: self.model.clone(),
            wheels: self.wheels.clone(),
            rows: self.kept.iter().map(|&r| self.rows[r]).collect(),
            actuated: core::array::from_fn(|k| self.actuated[k]),
            independent: core::array::from_fn(|k| ind[k]),
        })
    }
}

impl<const N: usize, const M: usize, const K: usize> WheeledSystem<N, M, K> {
    /// The rigid-body tree (planar root, idealised axes).
    pub fn multibody(&self) -> &MultibodyModel {
        &self.model
    }

    /// The robot's own coordinates (the first ones of `q`; `N − n` padding ones follow).
    pub fn n(&self) -> usize {
        self.n
    }
}

impl<const N: usize, const M: usize, const K: usize> PfaffianSystem<N, M, K>
    for WheeledSystem<N, M, K>
{
    /// `M(q)` (eq. 1) by the CRBA of the whole tree.
    #[inline]
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        let mut m = self.model.with_dof_at_least::<N>().mass_matrix(q);
        for i in self.n..N {
            m[(i, i)] = T::one();
        }
        m
    }

    /// `C(q, q̇)` (eq. 1) in Christoffel form from `M(q)` by AD (`N` dual passes), so that
    /// `Ṁ − 2C` is skew-symmetric.
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        q_dot: &SVector<T, N>,
    ) -> SMatrix<T, N, N> {
        christoffel_coriolis(|qd| self.inertia_matrix(qd), q, q_dot)
    }

    /// `B = [e_{a₁} … e_{a_K}]`: each input is the torque (or force) of one actuated joint.
    fn input_matrix<T: Scalar>(&self, _q: &SVector<T, N>) -> SMatrix<T, N, K> {
        let mut b = SMatrix::<T, N, K>::zeros();
        for (k, &a) in self.actuated.iter().enumerate() {
            b[(a, k)] = T::one();
        }
        b
    }

    /// `A(q)` (eq. 2): the rolling rows kept, in order.
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, M, N> {
        let poses = body_poses(&self.model, q);
        let mut a = SMatrix::<T, M, N>::zeros();
        for (i, &(w, kind)) in self.rows.iter().enumerate().take(M) {
            let row: SVector<T, N> = wheel_row(&self.model, &poses, &self.wheels[w], kind);
            a.set_row(i, &row.transpose());
        }
        // Padding: each extra coordinate held at rest.
        for (i, c) in (self.rows.len()..M).zip(self.n..N) {
            a[(i, c)] = T::one();
        }
        a
    }

    /// The actuated joints (the default `S` eliminates the others).
    fn independent_velocities(&self) -> [usize; K] {
        self.independent
    }

    /// `G(q)`: gravity (`g = 9.81 m/s²` along `−z`) on every link, by RNEA.
    fn generalized_forces<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        _q_dot: &SVector<T, N>,
    ) -> SVector<T, N> {
        self.model.with_dof_at_least::<N>().gravity(q)
    }
}

/// One part of a wheeled robot's output `y = h(q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutputPart {
    /// A point fixed to the root link, at `(x, y)` in its frame: two outputs, its world `x`
    /// and `y`.
    RootPoint(Vector2<f64>),
    /// A joint's coordinate (index in `q`): one output.
    Joint(usize),
    /// A point fixed to a rigid body of the tree (index into the tree's bodies), at `offset`
    /// in its frame: two outputs, its world `x` and `y` (a point ahead of a steered wheel).
    BodyPoint {
        /// The body.
        body: usize,
        /// The point in the body's frame, m.
        offset: nalgebra::Vector3<f64>,
    },
}

/// The tracked output of a wheeled robot (eq. 9): parts in order, `K` values in all.
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledOutput<const N: usize, const K: usize> {
    parts: Vec<OutputPart>,
    model: MultibodyModel,
}

impl<const N: usize, const K: usize> WheeledOutput<N, K> {
    /// An output of `parts` on `system`'s tree (`K` values in all, joints `< N`), or why not.
    pub fn new<const M: usize>(
        system: &WheeledSystem<N, M, K>,
        parts: Vec<OutputPart>,
    ) -> Result<Self, WheelError> {
        let model = system.multibody().clone();
        let count: usize = parts
            .iter()
            .map(|p| match p {
                OutputPart::Joint(_) => 1,
                _ => 2,
            })
            .sum();
        let bad = parts.iter().any(|p| match p {
            OutputPart::Joint(j) => *j >= N,
            OutputPart::BodyPoint { body, .. } => *body >= model.body_count(),
            OutputPart::RootPoint(_) => false,
        });
        if count != K || bad {
            return Err(WheelError::Output {
                reason: format!("{count} outputs for K = {K} inputs"),
            });
        }
        Ok(Self { parts, model })
    }

    /// Its parts.
    pub fn parts(&self) -> &[OutputPart] {
        &self.parts
    }
}

impl<const N: usize, const K: usize> OutputMap<N, K> for WheeledOutput<N, K> {
    fn output<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, K> {
        let mut y = SVector::<T, K>::zeros();
        let mut i = 0;
        for part in &self.parts {
            match *part {
                OutputPart::RootPoint(p) => {
                    let (s, c) = q[2].sin_cos();
                    let (px, py) = (T::from(p.x), T::from(p.y));
                    y[i] = q[0] + c * px - s * py;
                    y[i + 1] = q[1] + s * px + c * py;
                    i += 2;
                }
                OutputPart::Joint(j) => {
                    y[i] = q[j];
                    i += 1;
                }
                OutputPart::BodyPoint { body, offset } => {
                    let poses = body_poses(&self.model, q);
                    let p = poses[body].pos + poses[body].rot * offset.map(T::from);
                    y[i] = p.x;
                    y[i + 1] = p.y;
                    i += 2;
                }
            }
        }
        y
    }
}

impl WheeledModel {
    /// The default output (eq. 9):
    ///
    /// * with a steering hinge among the independent coordinates (a joint carrying a wheel
    ///   that is not a castor): the point `look_ahead` m ahead of that steered wheel's contact
    ///   point, fixed to the hinge's body, as `SteeredLookAhead` of the car;
    /// * otherwise the point `look_ahead` m ahead of the drive axle's midpoint (the mean
    ///   contact point of the wheels fixed to the root), fixed to the root;
    ///
    /// then every other independent coordinate that is neither a wheel's nor a steering
    /// hinge's (arm joints). [`WheelError::Output`] when that does not make `K` outputs or
    /// `look_ahead` is not finite and positive.
    pub fn default_output(&self, look_ahead: f64) -> Result<Vec<OutputPart>, WheelError> {
        if !(look_ahead.is_finite() && look_ahead > 0.0) {
            return Err(WheelError::Output {
                reason: format!(
                    "look-ahead {look_ahead} m: must be a positive finite number (L = 0 makes \
                     D singular)"
                ),
            });
        }
        let ind: Vec<usize> = self.independent.clone().unwrap_or_default();
        let names = self.coordinate_names();
        let hinge_of = |c: usize| {
            self.wheels
                .iter()
                .find(|w| !w.castor && w.carried_by.iter().any(|j| names[c] == *j))
        };
        let steered = ind.iter().find_map(|&c| hinge_of(c).map(|w| (c, w)));
        let mut parts = match steered {
            Some((c, w)) => {
                // The hinge's body, and the point ahead of the wheel's contact in its frame.
                let body = self
                    .model
                    .bodies
                    .iter()
                    .position(|b| matches!(b.coord, JointCoord::Free(k) if k == c))
                    .ok_or_else(|| WheelError::Output {
                        reason: format!("no body moves coordinate {c}"),
                    })?;
                let q0 = SVector::<f64, { super::MAX_COORDINATES }>::zeros();
                let poses = body_poses(&self.padded, &q0);
                let mut f = nalgebra::Vector3::new(w.spin_axis[1], -w.spin_axis[0], 0.0);
                if f.x < 0.0 {
                    f = -f;
                }
                let point = nalgebra::Vector3::from(w.contact_point) + f * look_ahead;
                let offset = poses[body].rot.transpose() * (point - poses[body].pos);
                vec![OutputPart::BodyPoint { body, offset }]
            }
            None => {
                let drive: Vec<&Wheel> = self
                    .wheels
                    .iter()
                    .filter(|w| !w.castor && w.carried_by.is_empty())
                    .collect();
                if drive.is_empty() {
                    return Err(WheelError::Output {
                        reason: "no wheel is fixed to the root and none is steered by an \
                                 independent joint: no point to track"
                            .into(),
                    });
                }
                let count = drive.len() as f64;
                let mid = drive.iter().fold(Vector2::zeros(), |acc, w| {
                    acc + Vector2::new(w.contact_point[0], w.contact_point[1])
                }) / count;
                vec![OutputPart::RootPoint(mid + Vector2::new(look_ahead, 0.0))]
            }
        };
        for &c in &ind {
            if !self.wheels.iter().any(|w| w.coordinate == c) && hinge_of(c).is_none() {
                parts.push(OutputPart::Joint(c));
            }
        }
        let total = 1 + parts.len();
        if total != self.k() {
            return Err(WheelError::Output {
                reason: format!(
                    "the default output (the tracked point, then the independent joints that \
                     are neither wheels nor steering hinges) has {total} values for K = {}",
                    self.k()
                ),
            });
        }
        Ok(parts)
    }
}
