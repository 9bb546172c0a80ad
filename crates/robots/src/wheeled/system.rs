//! A [`WheeledModel`] at fixed sizes: the [`PfaffianSystem`] of eqs. (1)–(4) and the default
//! output `h(q)` (eq. 9).

use nalgebra::{SMatrix, SVector, Vector2};
use pfaff_model::reduction::{NullSpacePattern, StructuredReduction};
use pfaff_model::{OutputMap, PfaffianSystem, Scalar, christoffel_coriolis};

use super::{RowKind, Wheel, WheelError, WheeledModel, wheel_row};
use crate::multibody::MultibodyModel;
use arrayvec::ArrayVec;

use crate::multibody::kinematics::{BodyPose, body_pose, body_poses};
use crate::multibody::model::JointCoord;

/// The most bodies carrying rolling rows whose poses [`WheeledSystem`] keeps on the stack (more
/// take the whole tree's poses).
const CHAIN: usize = 16;

/// A wheeled URDF robot with `N` coordinates, `M` rows and `K` inputs fixed at compile time
/// ([`WheeledModel::sized`]):
///
/// * `M(q)` (eq. 1): the tree's CRBA (every link, wheels spinning); `C(q, q̇)`: Christoffel
///   form of `M` by AD, and the product `C(q, q̇) q̇` by RNEA; `G(q)`: gravity by RNEA (`generalized_forces`);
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
    /// The bodies whose poses the rows read (the row wheels' bodies and their ancestors), in
    /// tree order, and each body's place in that list (`usize::MAX` if not in it).
    chain: Vec<usize>,
    slot: Vec<usize>,
    /// How `S(q)` is computed ([`NullSpace`]).
    null_space: NullSpace<N, K>,
}

/// How a [`WheeledSystem`] computes `S(q)`.
///
/// The rows are invariant under the root's planar motion: with `T(q) = diag(R(ψ)ᵀ, 1, I)` (the
/// root's world velocity `(ẋ, ẏ)` turned into its own frame), `A(q) = A_b(q) T(q)`, where
/// `A_b(q)` is `A` at `q` with the root coordinates `x = y = ψ = 0`. When neither `ẋ` nor `ẏ`
/// is a pseudo-velocity, `T` leaves the independent velocities alone, and the elimination of
/// `A` equals `T⁻¹` times the elimination of `A_b` exactly (`A_d = A_{b,d} T_d`): `S(q) =
/// T(q)⁻¹ S_b(q)`.
#[derive(Debug, Clone)]
enum NullSpace<const N: usize, const K: usize> {
    /// No joint but the root's and the wheels' own spins moves a wheel: `S_b` is constant,
    /// computed once, and `S(q)` costs one `sin_cos` (what a hand-written differential drive
    /// does). Its unit columns are known too ([`NullSpacePattern`]), and the reduction uses
    /// them ([`PfaffianSystem::structured_reduction`]).
    Constant {
        /// `S_b`.
        s_b: SMatrix<f64, N, K>,
        /// The unit columns of `S(q) = T(q)⁻¹ S_b`.
        pattern: NullSpacePattern<K>,
    },
    /// Hinges (steering, castor swivels, hitches) move wheels: `S_b(q)` by elimination of
    /// `A_b(q)`, then turned.
    BodyFrame,
    /// `ẋ` or `ẏ` is a pseudo-velocity: the trait's default, elimination of `A(q)`.
    Elimination,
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
        let rows: Vec<(usize, RowKind)> = self.kept.iter().map(|&r| self.rows[r]).collect();
        let mut wanted = vec![false; self.model.bodies.len()];
        for &(w, _) in &rows {
            let mut b = Some(self.wheels[w].body);
            while let Some(i) = b {
                wanted[i] = true;
                b = self.model.bodies[i].parent;
            }
        }
        let chain: Vec<usize> = (0..wanted.len()).filter(|&i| wanted[i]).collect();
        let mut slot = vec![usize::MAX; wanted.len()];
        for (k, &b) in chain.iter().enumerate() {
            slot[b] = k;
        }
        let chain_moves = chain.iter().any(|&b| {
            b > 2
                && self.model.bodies[b].coord.coordinate().is_some()
                && !rows.iter().any(|&(w, _)| self.wheels[w].body == b)
        });
        let mut system = WheeledSystem {
            n,
            model: self.model.clone(),
            wheels: self.wheels.clone(),
            rows,
            chain,
            slot,
            null_space: NullSpace::Elimination,
            actuated: core::array::from_fn(|k| self.actuated[k]),
            independent: core::array::from_fn(|k| ind[k]),
        };
        if !system.independent.iter().any(|&i| i < 2) {
            system.null_space = if chain_moves {
                NullSpace::BodyFrame
            } else {
                let a_b = system.constraint_matrix(&SVector::<f64, N>::zeros());
                match pfaff_model::null_space_by_elimination(&a_b, &system.independent) {
                    Ok(s_b) => NullSpace::Constant {
                        pattern: constant_pattern(&s_b),
                        s_b,
                    },
                    // Left to the default, which reports it where it is used.
                    Err(_) => NullSpace::Elimination,
                }
            };
        }
        Ok(system)
    }
}

/// The structure of `S(q) = T(q)⁻¹ S_b` (eqs. 3–4) for a constant `S_b`: a column of `S_b`
/// that is `e_r` with `r` not `x` or `y` (an arm joint) is that unit vector at every `q` (the
/// turn mixes rows `x`, `y` only).
fn constant_pattern<const N: usize, const K: usize>(
    s_b: &SMatrix<f64, N, K>,
) -> NullSpacePattern<K> {
    NullSpacePattern::new(core::array::from_fn(|k| {
        let column = s_b.column(k);
        let r = column.iter().position(|&x| x != 0.0)?;
        let only = column.iter().enumerate().all(|(i, &x)| i == r || x == 0.0);
        (r >= 2 && only && column[r] == 1.0).then_some(r)
    }))
}

impl<const N: usize, const M: usize, const K: usize> WheeledSystem<N, M, K> {
    /// The structure of `S(q)` (eqs. 3–4) where it is known when the robot is sized (no hinge
    /// moves a wheel, so `S = T(q)⁻¹ S_b` with `S_b` constant); `None` otherwise.
    pub fn null_space_pattern(&self) -> Option<&NullSpacePattern<K>> {
        match &self.null_space {
            NullSpace::Constant { pattern, .. } => Some(pattern),
            _ => None,
        }
    }

    /// `S_b(q)`: the elimination (eqs. 3–4) of the rows at `x = y = ψ = 0`; `None` where the
    /// independent velocities are not independent.
    #[inline(never)]
    fn body_frame_basis<T: Scalar>(&self, q: &SVector<T, N>) -> Option<SMatrix<T, N, K>> {
        let mut q_b = *q;
        for c in 0..3 {
            q_b[c] = T::zero();
        }
        pfaff_model::null_space_by_elimination(&self.constraint_matrix(&q_b), &self.independent)
            .ok()
    }

    /// `B̄₁ = Sᵀ B` (eq. 5) with `B = [e_{a₁} … e_{a_K}]`: column `k` is row `a_k` of `S`.
    #[inline(always)]
    fn reduced_input<T: Scalar>(&self, s: &SMatrix<T, N, K>) -> SMatrix<T, K, K> {
        let mut b1 = SMatrix::<T, K, K>::zeros();
        for (k, &a) in self.actuated.iter().enumerate() {
            for i in 0..K {
                b1[(i, k)] = s[(a, i)];
            }
        }
        b1
    }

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

    /// `C(q, q̇) q̇` (eq. 1) by one recursive Newton–Euler pass (`q̈ = 0`, no gravity): the
    /// product the drift of eq. (8) needs, without the `N` passes of the Christoffel form.
    #[inline]
    fn coriolis_forces<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        q_dot: &SVector<T, N>,
    ) -> SVector<T, N> {
        self.model.with_dof_at_least::<N>().coriolis(q, q_dot)
    }

    /// `C(q, q̇) q̇ + G(q)` in one recursive Newton–Euler pass (`q̈ = 0`, gravity on).
    #[inline]
    fn bias_forces<T: Scalar>(&self, q: &SVector<T, N>, q_dot: &SVector<T, N>) -> SVector<T, N> {
        let z = SVector::<T, N>::zeros();
        self.model
            .with_dof_at_least::<N>()
            .inverse_dynamics(q, q_dot, &z, true)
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
        let mut a = SMatrix::<T, M, N>::zeros();
        if self.chain.len() <= CHAIN {
            // Only the wheels' bodies and their ancestors, on the stack: the rows read no
            // other pose.
            let mut poses: ArrayVec<BodyPose<T>, CHAIN> = ArrayVec::new();
            for &b in &self.chain {
                let body = &self.model.bodies[b];
                let pose = body_pose(body, q, body.parent.map(|p| &poses[self.slot[p]]));
                poses.push(pose);
            }
            for (i, &(w, kind)) in self.rows.iter().enumerate().take(M) {
                let row: SVector<T, N> = wheel_row(
                    &self.model,
                    q,
                    |b| poses[self.slot[b]],
                    &self.wheels[w],
                    kind,
                );
                a.set_row(i, &row.transpose());
            }
        } else {
            let poses = body_poses(&self.model, q);
            for (i, &(w, kind)) in self.rows.iter().enumerate().take(M) {
                let row: SVector<T, N> =
                    wheel_row(&self.model, q, |b| poses[b], &self.wheels[w], kind);
                a.set_row(i, &row.transpose());
            }
        }
        // Padding: each extra coordinate held at rest.
        for (i, c) in (self.rows.len()..M).zip(self.n..N) {
            a[(i, c)] = T::one();
        }
        a
    }

    /// `S(q)` (eqs. 3–4) by elimination with the actuated joints' velocities as `v`: the
    /// trait's default form, computed in the root's frame and turned (`docs/wheels.md`, "Speed"); a
    /// singular `A_d` gives NaN, as the default does.
    #[inline]
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, N>) -> SMatrix<T, N, K> {
        // The rarer forms out of line: the constant one stays a copy and a turn.
        let s_b = match &self.null_space {
            NullSpace::Constant { s_b, .. } => s_b.map(T::from),
            NullSpace::BodyFrame => match self.body_frame_basis(q) {
                Some(s_b) => s_b,
                None => return SMatrix::repeat(T::from(f64::NAN)),
            },
            NullSpace::Elimination => {
                return pfaff_model::null_space_by_elimination(
                    &self.constraint_matrix(q),
                    &self.independent,
                )
                .unwrap_or_else(|_| SMatrix::repeat(T::from(f64::NAN)));
            }
        };
        // [ẋ; ẏ] = R(ψ) [u; w].
        let (sn, cs) = q[2].sin_cos();
        let mut s = s_b;
        for k in 0..K {
            let (u, w) = (s_b[(0, k)], s_b[(1, k)]);
            s[(0, k)] = cs * u - sn * w;
            s[(1, k)] = sn * u + cs * w;
        }
        s
    }

    /// With a constant `S_b` ([`Self::null_space_pattern`]): `M₂ = Sᵀ M S` and
    /// `Sᵀ (M Ṡ v + C q̇ + G)` with the unit columns of `S` read off, the latter from one RNEA
    /// pass at `(q, q̇ = S v, q̈ = Ṡ v)`, and `B̄₁ = Sᵀ B` as rows of `S` (eqs. 5, 7). `Ṡ v` in
    /// closed form: only the turned rows move, `d/dt [ẋ; ẏ] = ψ̇ [−ẏ; ẋ]` with `v` held. `None`
    /// (the dense reduction) otherwise.
    #[inline(always)]
    fn structured_reduction<T: Scalar>(
        &self,
        q: &SVector<T, N>,
        v: &SVector<T, K>,
    ) -> Option<StructuredReduction<T, K>> {
        let pattern = self.null_space_pattern()?;
        let s = self.null_space_basis(q);
        let q_dot = s * v;
        let mut sdot_v = SVector::<T, N>::zeros();
        sdot_v[0] = -(q_dot[2] * q_dot[1]);
        sdot_v[1] = q_dot[2] * q_dot[0];
        let tree = self.model.with_dof_at_least::<N>();
        let m2 = pattern.reduced_inertia(&self.inertia_matrix(q), &s);
        let tau = tree.inverse_dynamics(q, &q_dot, &sdot_v, true);
        Some(StructuredReduction {
            m2,
            forces: pattern.reduced_forces(&s, &tau),
            b1: self.reduced_input(&s),
        })
    }

    /// [`Self::structured_reduction`]'s `M₂` and `B̄₁` (eqs. 5, 7), `forces` zero.
    #[inline(always)]
    fn structured_inertia_input<T: Scalar>(
        &self,
        q: &SVector<T, N>,
    ) -> Option<StructuredReduction<T, K>> {
        let pattern = self.null_space_pattern()?;
        let s = self.null_space_basis(q);
        Some(StructuredReduction {
            m2: pattern.reduced_inertia(&self.inertia_matrix(q), &s),
            forces: SVector::zeros(),
            b1: self.reduced_input(&s),
        })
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
    /// The parts in order; the body points' poses from one forward-kinematics pass for all
    /// of them, out of line.
    #[inline]
    fn output<T: Scalar>(&self, q: &SVector<T, N>) -> SVector<T, K> {
        let mut y = SVector::<T, K>::zeros();
        let mut i = 0;
        let mut body_points = false;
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
                OutputPart::BodyPoint { .. } => {
                    body_points = true;
                    i += 2;
                }
            }
        }
        if body_points {
            self.body_points(q, &mut y);
        }
        y
    }
}

impl<const N: usize, const K: usize> WheeledOutput<N, K> {
    /// The world `x`, `y` of every [`OutputPart::BodyPoint`] into its place in `y`.
    #[inline(never)]
    fn body_points<T: Scalar>(&self, q: &SVector<T, N>, y: &mut SVector<T, K>) {
        let poses = body_poses(&self.model, q);
        let mut i = 0;
        for part in &self.parts {
            match *part {
                OutputPart::Joint(_) => i += 1,
                OutputPart::RootPoint(_) => i += 2,
                OutputPart::BodyPoint { body, offset } => {
                    let p = poses[body].pos + poses[body].rot * offset.map(T::from);
                    y[i] = p.x;
                    y[i + 1] = p.y;
                    i += 2;
                }
            }
        }
    }
}

impl WheeledModel {
    /// An output (eq. 9) from a spec: parts separated by `,`, each either `LINK@X:Y:Z` (or
    /// `LINK@X:Y`, `Z = 0`): the world `x`, `y` of the point `(X, Y, Z)` m of the URDF link
    /// `LINK`'s frame (any link, fixed ones included), two outputs; or `JOINT`: that joint's
    /// coordinate, one output. `K` values in all, else [`WheelError::Output`] naming the
    /// part at fault.
    pub fn output_from_spec(&self, spec: &str) -> Result<Vec<OutputPart>, WheelError> {
        let bad = |reason: String| WheelError::Output { reason };
        let names = self.coordinate_names();
        let mut parts = Vec::new();
        for part in spec.split(',').map(str::trim) {
            if let Some((link, point)) = part.split_once('@') {
                let l = self
                    .model
                    .links
                    .iter()
                    .find(|l| l.name == link.trim())
                    .ok_or_else(|| {
                        bad(format!(
                            "'{part}': no link '{}' in the file (links: {})",
                            link.trim(),
                            self.model.link_names().join(", ")
                        ))
                    })?;
                let xyz: Vec<f64> = point
                    .split(':')
                    .map(|v| v.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .ok()
                    .filter(|v: &Vec<f64>| {
                        (2..=3).contains(&v.len()) && v.iter().all(|x| x.is_finite())
                    })
                    .ok_or_else(|| {
                        bad(format!(
                            "'{part}': the point must be X:Y or X:Y:Z, finite numbers in m in \
                             the link's frame"
                        ))
                    })?;
                let p = nalgebra::Point3::new(xyz[0], xyz[1], xyz.get(2).copied().unwrap_or(0.0));
                parts.push(OutputPart::BodyPoint {
                    body: l.body,
                    offset: (l.pose * p).coords,
                });
            } else {
                let c = names
                    .iter()
                    .position(|n| n == part)
                    .filter(|&c| c >= 3)
                    .ok_or_else(|| {
                        bad(format!(
                            "'{part}': not a joint coordinate (joints: {}); a point is \
                             LINK@X:Y:Z",
                            names[3..].join(", ")
                        ))
                    })?;
                parts.push(OutputPart::Joint(c));
            }
        }
        let count: usize = parts
            .iter()
            .map(|p| {
                if matches!(p, OutputPart::Joint(_)) {
                    1
                } else {
                    2
                }
            })
            .sum();
        if count != self.k() {
            return Err(bad(format!(
                "'{spec}' has {count} values for K = {} inputs (a point gives two, its x and \
                 y; a joint one)",
                self.k()
            )));
        }
        Ok(parts)
    }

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
