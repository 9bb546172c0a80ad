//! A [`WheeledModel`] at fixed sizes: the [`PfaffianSystem`] of eqs. (1)–(4) and the default
//! output `h(q)` (eq. 9).

use nalgebra::{SMatrix, SVector, Vector2};
use pfaff_model::{OutputMap, PfaffianSystem, Scalar, christoffel_coriolis};

use super::{RowKind, Wheel, WheelError, WheeledModel, wheel_row};
use crate::multibody::MultibodyModel;
use crate::multibody::kinematics::body_poses;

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
    pub fn sized<const N: usize, const M: usize, const K: usize>(
        &self,
    ) -> Result<WheeledSystem<N, M, K>, WheelError> {
        if (self.n(), self.m(), self.k()) != (N, M, K) {
            return Err(WheelError::Sizes {
                have: [self.n(), self.m(), self.k()],
                asked: [N, M, K],
            });
        }
        if self.actuated.len() != K {
            return Err(WheelError::Inputs {
                reason: format!(
                    "{} actuated joints for K = {K} pseudo-velocities (N = {N} coordinates, M = \
                     {M} rows); the controller needs K inputs: name them with --actuated",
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
}

impl<const N: usize, const M: usize, const K: usize> PfaffianSystem<N, M, K>
    for WheeledSystem<N, M, K>
{
    /// `M(q)` (eq. 1) by the CRBA of the whole tree.
    #[inline]
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        self.model.with_dof_unchecked::<N>().mass_matrix(q)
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
        self.model.with_dof_unchecked::<N>().gravity(q)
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
}

/// The tracked output of a wheeled robot (eq. 9): parts in order, `K` values in all.
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledOutput<const N: usize, const K: usize> {
    parts: Vec<OutputPart>,
}

impl<const N: usize, const K: usize> WheeledOutput<N, K> {
    /// An output of `parts` (`K` values in all, joints `< N`), or why not.
    pub fn new(parts: Vec<OutputPart>) -> Result<Self, WheelError> {
        let count: usize = parts
            .iter()
            .map(|p| match p {
                OutputPart::RootPoint(_) => 2,
                OutputPart::Joint(_) => 1,
            })
            .sum();
        if count != K
            || parts
                .iter()
                .any(|p| matches!(p, OutputPart::Joint(j) if *j >= N))
        {
            return Err(WheelError::Output {
                reason: format!("{count} outputs for K = {K} inputs"),
            });
        }
        Ok(Self { parts })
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
            }
        }
        y
    }
}

impl WheeledModel {
    /// The default output (eq. 9): the point `look_ahead` m ahead of the drive axle's midpoint
    /// (the mean contact point of the wheels that are neither castors nor steered, in the root
    /// frame at `q = 0`), then every independent coordinate that is not a wheel's (arm joints).
    /// [`WheelError::Output`] when that does not make `K` outputs or `look_ahead` is not
    /// finite and positive.
    pub fn default_output(&self, look_ahead: f64) -> Result<Vec<OutputPart>, WheelError> {
        if !(look_ahead.is_finite() && look_ahead > 0.0) {
            return Err(WheelError::Output {
                reason: format!(
                    "look-ahead {look_ahead} m: must be a positive finite number (L = 0 makes D singular)"
                ),
            });
        }
        let drive: Vec<&Wheel> = self
            .wheels
            .iter()
            .filter(|w| !w.castor && w.carried_by.is_empty())
            .collect();
        if drive.is_empty() {
            return Err(WheelError::Output {
                reason:
                    "no wheel is fixed to the root (all are steered or castors): no drive axle \
                         to put the tracked point ahead of"
                        .into(),
            });
        }
        let count = drive.len() as f64;
        let mid = drive.iter().fold(Vector2::zeros(), |acc, w| {
            acc + Vector2::new(w.contact_point[0], w.contact_point[1])
        }) / count;
        let mut parts = vec![OutputPart::RootPoint(mid + Vector2::new(look_ahead, 0.0))];
        if let Some(ind) = &self.independent {
            for &c in ind {
                if !self.wheels.iter().any(|w| w.coordinate == c) {
                    parts.push(OutputPart::Joint(c));
                }
            }
        }
        let total = 1 + parts.len();
        if total != self.k() {
            return Err(WheelError::Output {
                reason: format!(
                    "the default output (the point ahead of the axle, then the independent \
                     joints that are not wheels) has {total} values for K = {}",
                    self.k()
                ),
            });
        }
        Ok(parts)
    }
}
