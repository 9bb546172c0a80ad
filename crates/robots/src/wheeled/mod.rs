//! Wheeled robots from any URDF on a planar root: the wheels found in the tree, the no-slip
//! rows of `A(q)` (eq. 2) derived from the kinematics, redundant rows removed and reported,
//! and what the constraints leave (`docs/wheels.md`).
//!
//! The root link moves parallel to the ground: coordinates `root_x`, `root_y`, `root_yaw`
//! (a planar root, [`crate::multibody::RootJoint::Planar`], with the root link's frame as the
//! planar frame at `q = 0`), then every movable joint that is not locked, depth-first. The
//! ground is the horizontal plane under the wheels at `q = 0`.
//!
//! A **wheel** is a `continuous` joint with a horizontal spin axis whose child link has a
//! collision cylinder or sphere (its radius is the wheel's `r`), found automatically or named
//! ([`WheelOptions::wheels`]); the radius may be given where the file has only meshes
//! ([`WheelOptions::wheel_radius`]). The wheel angle stays a coordinate. Each wheel with
//! centre `c` (on the spin axis, in the plane of its collision shape's centre), unit spin axis
//! `a(q)` (horizontal) and forward direction `f = a × ẑ` contributes two rows of eq. (2):
//!
//! ```text
//! lateral:  aᵀ J_c(q) q̇ = 0                 (no sideways velocity of the contact point)
//! rolling:  fᵀ J_c(q) q̇ − r φ̇ = 0           (forward velocity = r × spin rate)
//! ```
//!
//! where `J_c` is the Jacobian of the centre (the contact point's material velocity is
//! `ċ + ω × (−r ẑ)`, and only the spin `φ̇ a` of `ω` has a horizontal part, since every joint
//! carrying a wheel turns about a vertical axis). Rows that are linearly dependent at a generic
//! configuration are removed and named ([`RemovedRow`]); what is left gives `M`, and
//! `K = N − M`.

mod error;
mod system;

use std::collections::BTreeSet;

use nalgebra::{DMatrix, SVector, Vector3};
use pfaff_model::Scalar;
use serde::Serialize;
use urdf_rs::{Geometry, JointType};

pub use error::WheelError;
pub use system::{OutputPart, WheeledOutput, WheeledSystem};

use crate::multibody::kinematics::{body_poses, motion_subspace};
use crate::multibody::model::{JointCoord, JointKind};
use crate::multibody::{MultibodyModel, MultibodyOptions, RootJoint};
use crate::urdf::UrdfDocument;
use crate::urdf::spatial::rpy_matrix;

/// The most coordinates a wheeled robot may have (the analysis runs at this fixed size,
/// allocation-free per evaluation).
pub const MAX_COORDINATES: usize = 24;

/// The fixed size the rows are evaluated at (the model padded with coordinates that move
/// nothing).
const NV: usize = MAX_COORDINATES;

/// Largest angle (rad) between a wheel's spin axis and the root's x or y axis at `q = 0` that
/// is taken as exactly along it (rpy written to 4 decimals is up to 5·10⁻⁵ rad off).
const TOE_TOLERANCE: f64 = 1e-4;

/// Smallest horizontal distance (m) between a free swivel's axis and a wheel's contact point
/// that makes the wheel a castor.
const TRAIL_TOLERANCE: f64 = 1e-6;

/// Relative size below which a row is taken as a combination of the rows kept (and a singular
/// value as zero). Real files give their geometry to a few decimals: `rpy="0 1.5708 0"` moves a
/// 2 cm offset by 8·10⁻⁸ m, which must not make two rows of one axle independent.
const RANK_TOLERANCE: f64 = 1e-6;

/// How to read a URDF file as a wheeled robot.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelOptions {
    /// The root link (default: the unique root of the tree).
    pub base_link: Option<String>,
    /// The wheel joints (default: found automatically).
    pub wheels: Vec<String>,
    /// Radii given by joint name, m (they win over the file's collision shapes).
    pub wheel_radius: Vec<(String, f64)>,
    /// Movable joints held at 0 (no coordinate).
    pub locked: Vec<String>,
    /// The actuated joints (default: the rule of [`WheeledModel::actuated`]).
    pub actuated: Vec<String>,
    /// Steering linkages the file does not have: each makes a follower hinge a function of a
    /// leader hinge, and removes the follower's coordinate ([`Linkage`]).
    pub linkages: Vec<Linkage>,
    /// Largest angle (rad) between a wheel's spin axis and the horizontal plane, or a
    /// carrying joint's axis and the vertical, taken as exact. Default `0.01` rad, as the WMR
    /// loader's (real files write `rpy="-1.57 0 0"`, 8·10⁻⁴ rad short of a quarter turn).
    pub axis_tolerance_rad: f64,
    /// Largest spread of the wheels' lowest points at `q = 0`, m. Default `1e-4`.
    pub ground_tolerance_m: f64,
    /// Turn the frames of the wheels and their hinges so that their axes are exactly
    /// horizontal and vertical, in `M(q)` as in `A(q)` (default `true`). `false`: `M(q)` keeps
    /// the file's axes and only the rows of `A(q)` take them as exact (what
    /// `MobileManipulator` and the WMR loader do).
    pub idealise_frames: bool,
}

impl Default for WheelOptions {
    fn default() -> Self {
        Self {
            base_link: None,
            wheels: Vec::new(),
            wheel_radius: Vec::new(),
            locked: Vec::new(),
            actuated: Vec::new(),
            linkages: Vec::new(),
            axis_tolerance_rad: 0.01,
            ground_tolerance_m: 1e-4,
            idealise_frames: true,
        }
    }
}

/// A steering linkage between two hinges that each steer a wheel (`--ackermann LEADER,FOLLOWER`,
/// `--parallel LEADER,FOLLOWER`): the follower's angle becomes a function of the leader's,
/// and only the leader keeps a coordinate (`docs/wheels.md`, "Linkages").
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Linkage {
    /// The relation.
    pub kind: LinkageKind,
    /// The hinge that keeps its coordinate.
    pub leader: String,
    /// The hinge that follows it.
    pub follower: String,
}

/// The relation of a [`Linkage`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LinkageKind {
    /// The exact Ackermann relation for the file's wheelbase and track: every steered
    /// wheel's axle line meets the rear axle's line at one point (the turning centre).
    Ackermann,
    /// The two hinges turn by the same angle (a parallel, 1:1 linkage).
    Parallel,
}

impl Linkage {
    /// The linkage `kind` of `names` = `[LEADER, FOLLOWER]` (as `--ackermann LEADER,FOLLOWER`
    /// gives them): `None` for no names, `Err` with the reason for any other count.
    pub fn from_names(kind: LinkageKind, names: &[String]) -> Result<Option<Self>, String> {
        match names {
            [] => Ok(None),
            [leader, follower] => Ok(Some(Self {
                kind,
                leader: leader.clone(),
                follower: follower.clone(),
            })),
            _ => Err(format!(
                "names {} joints; it takes two, LEADER,FOLLOWER (the steering hinges)",
                names.len()
            )),
        }
    }
}

impl LinkageKind {
    /// The CLI option that names it.
    pub fn option(self) -> &'static str {
        match self {
            Self::Ackermann => "--ackermann",
            Self::Parallel => "--parallel",
        }
    }
}

/// Where a wheel's radius comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RadiusSource {
    /// A `<collision><cylinder>`.
    Cylinder,
    /// A `<collision><sphere>`.
    Sphere,
    /// [`WheelOptions::wheel_radius`].
    Given,
}

/// One wheel found in the tree.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Wheel {
    /// The wheel's (continuous) joint.
    pub joint: String,
    /// Its child link.
    pub link: String,
    /// Radius `r`, m.
    pub radius: f64,
    /// Where `r` comes from.
    pub radius_from: RadiusSource,
    /// Its coordinate's index in `q`.
    pub coordinate: usize,
    /// The unit spin axis in the world frame at `q = 0` (made exactly horizontal).
    pub spin_axis: [f64; 3],
    /// The contact point in the world frame at `q = 0`.
    pub contact_point: [f64; 3],
    /// The movable joints between the root and the wheel (steering hinges, castor swivels,
    /// hitches), root first.
    pub carried_by: Vec<String>,
    /// Whether a `continuous` joint with a vertical axis carries it (a castor: passive).
    pub castor: bool,
    #[serde(skip)]
    body: usize,
    /// The revolute bodies carrying it, and whether each turns about the wheel's own axis.
    #[serde(skip)]
    carriers: Vec<(usize, bool)>,
    /// The centre in the wheel body's frame (on the spin axis).
    #[serde(skip)]
    centre: Vector3<f64>,
    /// The spin axis in the wheel body's frame (unit).
    #[serde(skip)]
    axis: Vector3<f64>,
}

/// The two kinds of no-slip row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RowKind {
    /// No sideways velocity of the contact point.
    Lateral,
    /// Forward velocity of the centre = `r` × spin rate.
    Rolling,
}

impl RowKind {
    fn name(self) -> &'static str {
        match self {
            Self::Lateral => "lateral",
            Self::Rolling => "rolling",
        }
    }
}

/// A row of `A(q)` kept: its wheel and kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintRow {
    /// The wheel joint.
    pub wheel: String,
    /// `lateral` or `rolling`.
    pub kind: RowKind,
}

/// A row removed as a combination of the rows kept, at a generic configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RemovedRow {
    /// The wheel joint.
    pub wheel: String,
    /// `lateral` or `rolling`.
    pub kind: RowKind,
    /// Why: the rows it is a combination of.
    pub reason: String,
}

/// A URDF robot on a planar root with rolling wheels: its tree, wheels and rows.
#[derive(Debug, Clone)]
pub struct WheeledModel {
    model: MultibodyModel,
    padded: MultibodyModel,
    wheels: Vec<Wheel>,
    /// Every candidate row `(wheel index, kind)`, in wheel order, lateral first.
    rows: Vec<(usize, RowKind)>,
    /// Indices into `rows` of those kept.
    kept: Vec<usize>,
    removed: Vec<RemovedRow>,
    rank_at_zero: usize,
    base_mobility: usize,
    actuated: Vec<usize>,
    independent: Option<Vec<usize>>,
    notes: Vec<String>,
    warnings: Vec<String>,
}

/// What `pfaff urdf FILE --json` adds for a wheeled robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheeledReport {
    /// The wheels.
    pub wheels: Vec<Wheel>,
    /// The rows kept and removed.
    pub constraints: ConstraintReport,
    /// Coordinates `N`.
    #[serde(rename = "N")]
    pub n: usize,
    /// Constraints kept `M`.
    #[serde(rename = "M")]
    pub m: usize,
    /// `K = N − M`.
    #[serde(rename = "K")]
    pub k: usize,
    /// `x = [q; v]`: the coordinates, then the pseudo-velocities (the independent velocities,
    /// `<coordinate>_dot`; `v1`… where none are chosen).
    pub state_names: Vec<String>,
    /// `tau_<joint>` for each actuated joint.
    pub input_names: Vec<String>,
    /// The coordinates whose velocities are `v` (`S` by elimination), or `null` with a note.
    pub independent: Option<Vec<String>>,
    /// Dimension of the root's velocity space the rows leave (2 for a differential drive or a
    /// car, 1 for straight motion only, 0 when the root cannot move).
    pub base_mobility: usize,
    /// What the constraints leave, in words (rank changes, straight motion only, …).
    pub notes: Vec<String>,
}

/// The rows kept and removed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    /// The rows of `A(q)`, in order.
    pub kept: Vec<ConstraintRow>,
    /// The rows removed, and why.
    pub removed: Vec<RemovedRow>,
    /// The rank of the kept rows at `q = 0` (less than `M` where the constraints are singular
    /// at `q = 0`).
    pub rank_at_zero: usize,
}

/// A generic configuration (no special angle), deterministic.
fn generic_q(seed: f64) -> SVector<f64, NV> {
    SVector::from_fn(|i, _| ((i as f64 + 1.0) * 1.618_033_988_75 + seed).sin() * 1.1)
}

impl WheeledModel {
    /// Reads `doc` as a wheeled robot ([module docs](self)). Read by [`UrdfDocument::load`],
    /// errors name the file and the line of the joint at fault.
    pub fn from_document(doc: &UrdfDocument, opts: &WheelOptions) -> Result<Self, WheelError> {
        let couplings = if opts.linkages.is_empty() {
            Vec::new()
        } else {
            // The linkages' geometry from the robot without them.
            let free = WheelOptions {
                linkages: Vec::new(),
                actuated: Vec::new(),
                ..opts.clone()
            };
            let first = Self::build(doc, &free, &[]).map_err(|e| locate(doc, e))?;
            first.couplings(&opts.linkages)?
        };
        let mut this = Self::build(doc, opts, &couplings).map_err(|e| locate(doc, e))?;
        for (l, law) in &couplings {
            this.notes.insert(
                0,
                match (l.kind, law) {
                    (LinkageKind::Ackermann, JointCoord::Ackermann { law, .. }) => format!(
                        "'{}' follows '{}' by the exact Ackermann relation (--ackermann): \
                     wheelbases {:.6} m and {:.6} m from the rear axle, track {:.6} m",
                        l.follower,
                        l.leader,
                        law.leader_wheelbase.abs(),
                        law.follower_wheelbase.abs(),
                        law.track.abs()
                    ),
                    _ if this.base_mobility == 0 && this.rank_at_zero < this.m() => format!(
                        "'{}' turns with '{}' by the same angle (--parallel): the steered wheels' \
                     axles stay parallel, so they meet the rear axle's line at one point only \
                     when straight; only straight motion is left (at zero steering the rows \
                     have rank {} and the root moves straight; at any other steering angle \
                     rank {} of {} coordinates, and the root cannot move)",
                        l.follower,
                        l.leader,
                        this.rank_at_zero,
                        this.m(),
                        this.n()
                    ),
                    _ => format!(
                        "'{}' turns with '{}' by the same angle (--parallel)",
                        l.follower, l.leader
                    ),
                },
            );
        }
        Ok(this)
    }

    /// Each linkage with the follower's joint value (its leader to be set), from this robot
    /// read without them (its wheels, hinges and rear axle at `q = 0`).
    fn couplings(&self, linkages: &[Linkage]) -> Result<Vec<(Linkage, JointCoord)>, WheelError> {
        let names = self.coordinate_names();
        let q0 = SVector::<f64, NV>::zeros();
        let poses = body_poses(&self.padded, &q0);
        let mut out = Vec::new();
        let mut used: Vec<String> = Vec::new();
        for l in linkages {
            let err = |reason: String| WheelError::Linkage {
                option: l.kind.option(),
                leader: l.leader.clone(),
                follower: l.follower.clone(),
                reason,
            };
            let mut hinge = |name: &str| -> Result<(f64, Vector3<f64>), WheelError> {
                let k = names
                    .iter()
                    .position(|n| n == name)
                    .filter(|&k| k >= 3)
                    .ok_or_else(|| WheelError::UnknownJoint {
                        option: l.kind.option(),
                        joint: name.to_owned(),
                        movable: names[3..].to_vec(),
                    })?;
                if used.iter().any(|u| u == name) {
                    return Err(err(format!("'{name}' is in another linkage already")));
                }
                used.push(name.to_owned());
                let steers = self
                    .wheels
                    .iter()
                    .any(|w| !w.castor && w.carried_by.iter().any(|c| c == name));
                let b = self
                    .padded
                    .bodies
                    .iter()
                    .position(|b| b.coord == JointCoord::Free(k))
                    .ok_or_else(|| err(format!("'{name}' is not a joint of its own")))?;
                let axis = match self.padded.bodies[b].kind {
                    JointKind::Revolute(a) => poses[b].rot * a,
                    _ => Vector3::zeros(),
                };
                if !steers || axis.z.abs() < 0.5 {
                    return Err(err(format!(
                        "'{name}' is not a steering hinge: it is no vertical joint carrying a \
                         wheel that is not a castor"
                    )));
                }
                Ok((axis.z.signum(), poses[b].pos))
            };
            let (sl, pl) = hinge(&l.leader)?;
            let (sf, pf) = hinge(&l.follower)?;
            let coord = match l.kind {
                LinkageKind::Parallel => JointCoord::Mimic {
                    leader: 0,
                    multiplier: sl * sf,
                    offset: 0.0,
                },
                LinkageKind::Ackermann => {
                    let rear: Vec<&Wheel> = self
                        .wheels
                        .iter()
                        // On the root, or on axles of their own axis (a differential's side
                        // gears): the axle line does not move.
                        .filter(|w| !w.castor && w.carriers.iter().all(|&(_, coaxial)| coaxial))
                        .collect();
                    if rear.is_empty() {
                        return Err(err(
                            "no wheel is fixed to the root: there is no rear axle for the \
                             turning centre to lie on"
                                .into(),
                        ));
                    }
                    if rear.iter().any(|w| w.spin_axis[0].abs() > 1e-9) {
                        return Err(err(
                            "the wheels fixed to the root are not on one axle across the \
                             root's x axis"
                                .into(),
                        ));
                    }
                    let x_r =
                        rear.iter().map(|w| w.contact_point[0]).sum::<f64>() / rear.len() as f64;
                    let (ll, lf) = (pl.x - x_r, pf.x - x_r);
                    if ll.abs() < 1e-9 || lf.abs() < 1e-9 {
                        return Err(err(format!(
                            "a hinge is on the rear axle (x = {x_r:.6} m): no wheelbase"
                        )));
                    }
                    // Oriented so the leader's wheelbase is positive: β_f(0) = 0.
                    let o = ll.signum();
                    JointCoord::Ackermann {
                        leader: 0,
                        law: crate::multibody::model::AckermannLaw {
                            leader_wheelbase: o * ll,
                            follower_wheelbase: o * lf,
                            track: o * (pl.y - pf.y),
                            leader_sign: sl,
                            follower_sign: sf,
                        },
                    }
                }
            };
            out.push((l.clone(), coord));
        }
        Ok(out)
    }

    fn build(
        doc: &UrdfDocument,
        opts: &WheelOptions,
        couplings: &[(Linkage, JointCoord)],
    ) -> Result<Self, WheelError> {
        check_unique("--wheels", &opts.wheels)?;
        check_unique("--locked", &opts.locked)?;
        check_unique("--actuated", &opts.actuated)?;
        let radius_names: Vec<String> = opts.wheel_radius.iter().map(|(n, _)| n.clone()).collect();
        check_unique("--wheel-radius", &radius_names)?;
        let mb_opts = MultibodyOptions {
            base_link: opts.base_link.clone(),
            root: RootJoint::Planar {
                offset: nalgebra::Isometry3::identity(),
            },
            locked_joints: opts.locked.iter().map(|n| (n.clone(), 0.0)).collect(),
        };
        let mut model = doc.multibody(&mb_opts)?;
        for (l, coord) in couplings {
            let index = |name: &str| {
                model
                    .coordinate_index(name)
                    .ok_or(format!("'{name}' is not a coordinate"))
            };
            index(&l.follower)
                .and_then(|f| Ok((f, index(&l.leader)?)))
                .and_then(|(f, k)| model.couple(f, k, *coord))
                .map_err(|reason| WheelError::Linkage {
                    option: l.kind.option(),
                    leader: l.leader.clone(),
                    follower: l.follower.clone(),
                    reason,
                })?;
        }
        let n = model.nv();
        if n > MAX_COORDINATES {
            return Err(WheelError::TooManyCoordinates {
                n,
                max: MAX_COORDINATES,
            });
        }
        let padded = model.with_padding(NV)?;
        let movable: Vec<String> = model.coordinate_names()[3..].to_vec();
        let coordinate_of = |option: &'static str, name: &str| {
            model
                .coordinate_index(name)
                .filter(|&k| k >= 3)
                .ok_or_else(|| WheelError::UnknownJoint {
                    option,
                    joint: name.to_owned(),
                    movable: movable.clone(),
                })
        };
        for (name, r) in &opts.wheel_radius {
            coordinate_of("--wheel-radius", name)?;
            if !(r.is_finite() && *r > 0.0) {
                return Err(WheelError::BadRadius {
                    joint: name.clone(),
                    radius: *r,
                });
            }
        }
        let urdf_joint = |name: &str| doc.robot.joints.iter().find(|j| j.name == name);
        let q0 = SVector::<f64, NV>::zeros();
        let poses = body_poses(&padded, &q0);
        let tol = opts.axis_tolerance_rad;
        // The candidates: revolute bodies with a coordinate of their own.
        let mut wheels = Vec::new();
        let named: Vec<usize> = opts
            .wheels
            .iter()
            .map(|w| coordinate_of("--wheels", w))
            .collect::<Result<_, _>>()?;
        for (b, body) in padded.bodies.iter().enumerate() {
            let (JointKind::Revolute(axis), JointCoord::Free(k)) = (body.kind, body.coord) else {
                continue;
            };
            if k < 3 || k >= n {
                continue;
            }
            let Some(joint) = urdf_joint(&body.joint_name) else {
                continue;
            };
            let asked = named.contains(&k);
            if !opts.wheels.is_empty() && !asked {
                continue;
            }
            if asked && joint.joint_type != JointType::Continuous {
                return Err(WheelError::NotContinuous {
                    joint: joint.name.clone(),
                    kind: crate::urdf::tree::joint_kind(&joint.joint_type).to_owned(),
                });
            }
            if joint.joint_type != JointType::Continuous {
                continue;
            }
            let world_axis = poses[b].rot * axis;
            let tilt = world_axis.z.abs().min(1.0).asin();
            if tilt > tol {
                if asked {
                    return Err(WheelError::AxisNotHorizontal {
                        joint: joint.name.clone(),
                        tilt_deg: tilt.to_degrees(),
                        tolerance_deg: tol.to_degrees(),
                    });
                }
                continue;
            }
            let a = axis.normalize();
            // The wheel's shape: the largest collision cylinder (along the spin axis) or sphere
            // of the links of the wheel's body (its child link and the links fixed to it).
            let mut shape: Option<(RadiusSource, f64, Vector3<f64>, &str)> = None;
            for l in padded.links.iter().filter(|l| l.body == b) {
                let Some(ul) = doc.robot.links.iter().find(|u| u.name == l.name) else {
                    continue;
                };
                for c in &ul.collision {
                    let centre =
                        (l.pose * nalgebra::Point3::from(Vector3::from(c.origin.xyz.0))).coords;
                    let found = match c.geometry {
                        Geometry::Cylinder { radius, .. } => {
                            let along =
                                l.pose.rotation * (rpy_matrix(c.origin.rpy.0) * Vector3::z());
                            (along.dot(&a).abs() >= tol.cos())
                                .then_some((RadiusSource::Cylinder, radius))
                        }
                        Geometry::Sphere { radius } => Some((RadiusSource::Sphere, radius)),
                        _ => None,
                    };
                    if let Some((src, radius)) = found
                        && shape.is_none_or(|s| radius > s.1)
                    {
                        shape = Some((src, radius, centre, l.name.as_str()));
                    }
                }
            }
            let link_name = &joint.child.link;
            let given = opts
                .wheel_radius
                .iter()
                .find(|(name, _)| name == &joint.name)
                .map(|(_, r)| *r);
            let (radius_from, radius, c_body, shape_link) = match (given, shape) {
                (Some(r), shape) => (
                    RadiusSource::Given,
                    r,
                    shape.map_or(Vector3::zeros(), |s| s.2),
                    shape.map_or(link_name.as_str(), |s| s.3),
                ),
                (None, Some((src, r, centre, l))) => (src, r, centre, l),
                (None, None) if asked => {
                    return Err(WheelError::NoRadius {
                        joint: joint.name.clone(),
                        link: link_name.clone(),
                    });
                }
                (None, None) => continue,
            };
            if !(radius.is_finite() && radius > 0.0) {
                return Err(WheelError::BadRadius {
                    joint: joint.name.clone(),
                    radius,
                });
            }
            // The centre: the shape's centre (body frame) projected onto the spin axis.
            let centre = a * a.dot(&c_body);
            wheels.push(Wheel {
                joint: joint.name.clone(),
                link: shape_link.to_owned(),
                radius,
                radius_from,
                coordinate: k,
                spin_axis: [0.0; 3],
                contact_point: [0.0; 3],
                carried_by: Vec::new(),
                castor: false,
                body: b,
                carriers: Vec::new(),
                centre,
                axis: a,
            });
        }
        if wheels.is_empty() {
            let continuous = movable
                .iter()
                .filter(|c| urdf_joint(c).is_some_and(|j| j.joint_type == JointType::Continuous))
                .cloned()
                .collect();
            return Err(WheelError::NoWheels { continuous });
        }
        // Carriers: every movable joint between the root and the wheel turns about a vertical
        // axis; castors are carried by a continuous one.
        let mut tilting: Vec<Option<WheelError>> = vec![None; wheels.len()];
        for (w, tilt_error) in wheels.iter_mut().zip(&mut tilting) {
            let mut chain = Vec::new();
            // Points on the vertical axes of the continuous joints carrying the wheel.
            let mut swivels: Vec<Vector3<f64>> = Vec::new();
            let mut b = padded.bodies[w.body].parent;
            while let Some(p) = b {
                let body = &padded.bodies[p];
                if let (JointKind::Revolute(axis), Some(_)) = (body.kind, body.coord.coordinate()) {
                    let k = body.coord.coordinate().unwrap_or(usize::MAX);
                    if k >= 3 && k < n {
                        let u = poses[p].rot * axis;
                        let tilt = u.z.abs().min(1.0).acos();
                        // An axle carrying the wheel on its own axis (a differential's side
                        // gear) only adds to its spin.
                        let wheel_pose = &poses[w.body];
                        let c = wheel_pose.pos + wheel_pose.rot * w.centre;
                        let spin = wheel_pose.rot * w.axis;
                        let off = c - poses[p].pos;
                        let coaxial = u.dot(&spin).abs() >= tol.cos()
                            && (off - u * u.dot(&off)).norm() <= TRAIL_TOLERANCE;
                        if coaxial {
                            w.carriers.push((p, true));
                            chain.push(body.joint_name.clone());
                            b = body.parent;
                            continue;
                        }
                        if tilt > tol && tilt_error.is_none() {
                            *tilt_error = Some(WheelError::TiltingCarrier {
                                wheel: w.joint.clone(),
                                joint: body.joint_name.clone(),
                                tilt_deg: tilt.to_degrees(),
                            });
                        }
                        if urdf_joint(&body.joint_name)
                            .is_some_and(|j| j.joint_type == JointType::Continuous)
                        {
                            swivels.push(poses[p].pos);
                        }
                        w.carriers.push((p, false));
                        chain.push(body.joint_name.clone());
                    }
                } else if let (JointKind::Prismatic(axis), Some(k)) =
                    (body.kind, body.coord.coordinate())
                    && k >= 3
                    && k < n
                {
                    let u = poses[p].rot * axis;
                    if u.z.abs() > tol.sin() && tilt_error.is_none() {
                        *tilt_error = Some(WheelError::TiltingCarrier {
                            wheel: w.joint.clone(),
                            joint: body.joint_name.clone(),
                            tilt_deg: 90.0 - u.z.abs().min(1.0).acos().to_degrees(),
                        });
                    }
                    chain.push(body.joint_name.clone());
                }
                b = body.parent;
            }
            chain.reverse();
            w.carried_by = chain;
            let pose = &poses[w.body];
            let u = horizontal(&(pose.rot * w.axis));
            let c = pose.pos + pose.rot * w.centre;
            w.spin_axis = [u.x, u.y, u.z];
            w.contact_point = [c.x, c.y, c.z - w.radius];
            // A castor: a free vertical swivel whose axis is behind or ahead of the contact
            // point along the rolling direction (a trail), so the ground turns it. A swivel
            // through the contact point, or offset only along the spin axis (a scrub offset),
            // is a steering hinge.
            let forward = Vector3::new(u.y, -u.x, 0.0);
            w.castor = swivels
                .iter()
                .any(|p| forward.dot(&(c - p)).abs() > TRAIL_TOLERANCE);
        }
        // Found automatically, the wheels are the candidates whose lowest points are on the
        // lowest plane (a gear or pulley inside the body is not a wheel).
        let mut dropped = Vec::new();
        if opts.wheels.is_empty() {
            let low = wheels
                .iter()
                .map(|w| w.contact_point[2])
                .fold(f64::INFINITY, f64::min);
            let on_ground: Vec<bool> = wheels
                .iter()
                .map(|w| w.contact_point[2] - low <= opts.ground_tolerance_m)
                .collect();
            for (w, &on) in wheels.iter().zip(&on_ground) {
                if !on {
                    dropped.push(format!(
                        "continuous joint '{}' (link '{}', r = {} m) is not taken as a wheel: \
                         its lowest point is {:.6} m above the ground plane of the other wheels \
                         (name it with --wheels to make it one)",
                        w.joint,
                        w.link,
                        w.radius,
                        w.contact_point[2] - low
                    ));
                }
            }
            let mut keep = on_ground.iter();
            wheels.retain(|_| *keep.next().expect("one per wheel"));
            let mut keep = on_ground.iter();
            tilting.retain(|_| *keep.next().expect("one per wheel"));
        }
        // The wheels' carriers turn about vertical axes (the first one that does not).
        if let Some(e) = tilting.into_iter().flatten().next() {
            return Err(e);
        }
        // One ground plane.
        let lowest = wheels
            .iter()
            .map(|w| w.contact_point[2])
            .fold(f64::INFINITY, f64::min);
        let highest = wheels
            .iter()
            .map(|w| w.contact_point[2])
            .fold(f64::NEG_INFINITY, f64::max);
        if highest - lowest > opts.ground_tolerance_m {
            return Err(WheelError::NotOnOnePlane {
                heights: wheels
                    .iter()
                    .map(|w| (w.joint.clone(), w.contact_point[2] - lowest))
                    .collect(),
                tolerance: opts.ground_tolerance_m,
            });
        }
        let rows: Vec<(usize, RowKind)> = (0..wheels.len())
            .flat_map(|w| [(w, RowKind::Lateral), (w, RowKind::Rolling)])
            .collect();
        // The idealisation (docs/wheels.md): the frames of the carrying hinges turned so their
        // axes are exactly vertical, then each wheel's frame turned so its spin axis is exactly
        // horizontal (and within TOE_TOLERANCE of the root's x or y axis, exactly along it):
        // `rpy="-1.57 0 0"` read as the quarter turn it stands for. The bodies turn with their
        // frames (inertia and centre of mass are given in them), in the tree used for A(q) and
        // for M(q) alike.
        let mut padded = padded;
        let q0 = SVector::<f64, NV>::zeros();
        for w in wheels.iter_mut().filter(|_| opts.idealise_frames) {
            for &(c, coaxial) in w.carriers.iter().rev() {
                let poses = body_poses(&padded, &q0);
                let JointKind::Revolute(a) = padded.bodies[c].kind else {
                    continue;
                };
                let world = poses[c].rot * a;
                let target = if coaxial {
                    let spin = horizontal(&(poses[w.body].rot * w.axis));
                    spin * world.dot(&spin).signum()
                } else {
                    Vector3::new(0.0, 0.0, world.z.signum())
                };
                turn_frame(&mut model, &mut padded, &poses, c, &world, &target);
            }
            let poses = body_poses(&padded, &q0);
            let world = poses[w.body].rot * w.axis;
            let mut u = horizontal(&world);
            let toe = TOE_TOLERANCE.sin();
            if u.x.abs() <= toe {
                u = Vector3::new(0.0, u.y.signum(), 0.0);
            } else if u.y.abs() <= toe {
                u = Vector3::new(u.x.signum(), 0.0, 0.0);
            }
            turn_frame(&mut model, &mut padded, &poses, w.body, &world, &u);
        }
        let poses = body_poses(&padded, &q0);
        for w in &mut wheels {
            let pose = &poses[w.body];
            let u = pose.rot * w.axis;
            let c = pose.pos + pose.rot * w.centre;
            w.spin_axis = [u.x, u.y, u.z];
            w.contact_point = [c.x, c.y, c.z - w.radius];
        }
        // Each wheel made axisymmetric about its spin axis (its mass averaged over one turn),
        // so that no wheel angle enters M(q), as for every wheeled robot of pfaff; the largest
        // change is a note.
        let mut averaged: f64 = 0.0;
        for w in &wheels {
            let joint = padded.bodies[w.body].joint_name.clone();
            averaged = averaged.max(model.make_axisymmetric(&joint));
            padded.make_axisymmetric(&joint);
        }
        if averaged > 1e-12 {
            dropped.push(format!(
                "the wheels' inertias are averaged about their spin axes (largest change {averaged:.3e} kg m² or kg m), so that no wheel angle enters M(q)"
            ));
        }
        let mut this = Self {
            model,
            padded,
            wheels,
            rows,
            kept: Vec::new(),
            removed: Vec::new(),
            rank_at_zero: 0,
            base_mobility: 0,
            actuated: Vec::new(),
            independent: None,
            notes: Vec::new(),
            warnings: Vec::new(),
        };
        this.warnings = this.model.warnings().to_vec();
        this.notes = dropped;
        this.select_rows()?;
        this.choose_inputs(opts, &doc.facts.actuated_joints)?;
        Ok(this)
    }

    /// Keeps the rows independent at a generic configuration, in order; names the others.
    fn select_rows(&mut self) -> Result<(), WheelError> {
        let n = self.model.nv();
        let all: Vec<usize> = (0..self.rows.len()).collect();
        // The generic rank: the larger at two generic configurations.
        let (qa, qb) = (generic_q(0.0), generic_q(0.7));
        let (ra, rb) = (self.rank(&all, &qa), self.rank(&all, &qb));
        let q = if ra >= rb { qa } else { qb };
        let a = self.rows_at(&all, &q);
        let mut kept: Vec<usize> = Vec::new();
        let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
        for (i, row) in all.iter().enumerate() {
            let r = a.row(i).transpose().into_owned();
            let scale = r.norm().max(1.0);
            let mut res = r.clone();
            for _ in 0..2 {
                for e in &basis {
                    let c = e.dot(&res);
                    res -= e * c;
                }
            }
            if res.norm() > RANK_TOLERANCE * scale {
                basis.push(res.normalize());
                kept.push(*row);
            } else {
                let (w, kind) = self.rows[*row];
                let reason = self.combination(&kept, &q, &r);
                self.removed.push(RemovedRow {
                    wheel: self.wheels[w].joint.clone(),
                    kind,
                    reason,
                });
            }
        }
        let m = kept.len();
        if m >= n {
            return Err(WheelError::NoMotion {
                wheels: self.wheels.iter().map(|w| w.joint.clone()).collect(),
                rank: m,
                n,
            });
        }
        self.kept = kept;
        self.rank_at_zero = self.rank(&self.kept, &SVector::zeros());
        if self.rank_at_zero < m {
            self.notes.push(format!(
                "at q = 0 the rows have rank {} < M = {m}: the constraints are singular there, \
                 so more motion is possible at q = 0 than at a generic configuration (e.g. \
                 steering hinges with no linkage in the file, or a parallel one)",
                self.rank_at_zero
            ));
        }
        // The root's velocities the rows leave.
        let a = self.rows_at(&self.kept, &q);
        let null = null_space(&a, n);
        let base = null.rows(0, 3).into_owned();
        self.base_mobility = rank_of(&base);
        let yaw_free = null.row(2).amax() > RANK_TOLERANCE;
        match (self.base_mobility, yaw_free) {
            (0, _) => self.notes.push(format!(
                "the root cannot move at a generic configuration (rank {m} of {n}): only \
                 joints move"
            )),
            (1, false) => self.notes.push(format!(
                "only straight motion of the root is left (rank {m} of {n}): it cannot turn"
            )),
            _ => {}
        }
        Ok(())
    }

    /// "a combination of …": the kept rows `row` is made of at `q`.
    fn combination(
        &self,
        kept: &[usize],
        q: &SVector<f64, NV>,
        row: &nalgebra::DVector<f64>,
    ) -> String {
        if kept.is_empty() {
            return "zero at a generic configuration".into();
        }
        let a = self.rows_at(kept, q);
        let svd = a.transpose().svd(true, true);
        let coef = svd
            .solve(row, 1e-12)
            .unwrap_or_else(|_| nalgebra::DVector::zeros(kept.len()));
        let parts: Vec<String> = kept
            .iter()
            .zip(coef.iter())
            .filter(|(_, c)| c.abs() > RANK_TOLERANCE)
            .map(|(&r, &c)| {
                let (w, kind) = self.rows[r];
                let name = format!("the {} row of '{}'", kind.name(), self.wheels[w].joint);
                if (c - 1.0).abs() < RANK_TOLERANCE {
                    name
                } else {
                    format!("{c:.6} × {name}")
                }
            })
            .collect();
        match parts.as_slice() {
            [] => "zero at a generic configuration".into(),
            [one] if !one.contains('×') => format!("the same as {one}"),
            _ => format!("a combination of {}", parts.join(" + ")),
        }
    }

    /// Inputs: the actuated joints and the independent velocities.
    fn choose_inputs(
        &mut self,
        opts: &WheelOptions,
        declared: &[String],
    ) -> Result<(), WheelError> {
        let n = self.model.nv();
        let names = self.model.coordinate_names().to_vec();
        let movable: Vec<String> = names[3..].to_vec();
        // The wheels the file drives (<transmission>, <ros2_control>), if it names any.
        let driven: Vec<&str> = self
            .wheels
            .iter()
            .filter(|w| !w.castor && declared.contains(&w.joint))
            .map(|w| w.joint.as_str())
            .collect();
        let by_file = opts.actuated.is_empty()
            && !driven.is_empty()
            && driven.len() < self.wheels.iter().filter(|w| !w.castor).count();
        if by_file {
            self.notes.push(format!(
                "actuated wheels from the file's <transmission> / <ros2_control> elements: {}; \
                 the other wheels roll passively",
                driven.join(", ")
            ));
        }
        self.actuated = if opts.actuated.is_empty() {
            let castor_swivels: BTreeSet<&str> = self
                .wheels
                .iter()
                .filter(|w| w.castor)
                .flat_map(|w| w.carried_by.iter().map(String::as_str))
                .collect();
            (3..n)
                .filter(|&k| {
                    let name = names[k].as_str();
                    match self.wheels.iter().find(|w| w.coordinate == k) {
                        Some(w) => !w.castor && (!by_file || driven.contains(&w.joint.as_str())),
                        None => !castor_swivels.contains(name),
                    }
                })
                .collect()
        } else {
            opts.actuated
                .iter()
                .map(|a| {
                    self.model
                        .coordinate_index(a)
                        .filter(|&k| k >= 3)
                        .ok_or_else(|| WheelError::UnknownJoint {
                            option: "--actuated",
                            joint: a.clone(),
                            movable: movable.clone(),
                        })
                })
                .collect::<Result<_, _>>()?
        };
        let k = n - self.kept.len();
        if self.actuated.len() != k {
            self.notes.push(format!(
                "{} actuated joints for K = {k} pseudo-velocities: the model evaluates, the \
                 controller needs {k} (name them with --actuated)",
                self.actuated.len()
            ));
            return Ok(());
        }
        let dependent: Vec<usize> = (0..n).filter(|c| !self.actuated.contains(c)).collect();
        let a = self.rows_at(&self.kept, &generic_q(0.0));
        let a_d = DMatrix::from_fn(a.nrows(), dependent.len(), |r, c| a[(r, dependent[c])]);
        if rank_of(&a_d) == dependent.len() {
            self.independent = Some(self.actuated.clone());
        } else {
            self.notes.push(format!(
                "the actuated joints' velocities are not independent under the constraints \
                 (the columns of the other coordinates have rank {} < {})",
                rank_of(&a_d),
                dependent.len()
            ));
        }
        Ok(())
    }

    /// The candidate rows `which` at `q` (padded), as an `len × N` matrix.
    fn rows_at(&self, which: &[usize], q: &SVector<f64, NV>) -> DMatrix<f64> {
        let n = self.model.nv();
        let mut a = DMatrix::zeros(which.len(), n);
        for (i, &r) in which.iter().enumerate() {
            let (w, kind) = self.rows[r];
            let row = self.row(q, w, kind);
            for c in 0..n {
                a[(i, c)] = row[c];
            }
        }
        a
    }

    fn rank(&self, which: &[usize], q: &SVector<f64, NV>) -> usize {
        rank_of(&self.rows_at(which, q))
    }

    /// One no-slip row (module docs) of wheel `w` at `q` (padded size).
    fn row(&self, q: &SVector<f64, NV>, w: usize, kind: RowKind) -> SVector<f64, NV> {
        let poses = body_poses(&self.padded, q);
        wheel_row(&self.padded, q, |i| poses[i], &self.wheels[w], kind)
    }

    /// The wheels.
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// `N`.
    pub fn n(&self) -> usize {
        self.model.nv()
    }

    /// `M`: the rows kept.
    pub fn m(&self) -> usize {
        self.kept.len()
    }

    /// `K = N − M`.
    pub fn k(&self) -> usize {
        self.n() - self.m()
    }

    /// The coordinate names (`root_x`, `root_y`, `root_yaw`, then the joints).
    pub fn coordinate_names(&self) -> &[String] {
        self.model.coordinate_names()
    }

    /// The rows kept, in the order of `A(q)`.
    pub fn rows(&self) -> Vec<ConstraintRow> {
        self.kept
            .iter()
            .map(|&r| {
                let (w, kind) = self.rows[r];
                ConstraintRow {
                    wheel: self.wheels[w].joint.clone(),
                    kind,
                }
            })
            .collect()
    }

    /// The rows removed, and why.
    pub fn removed_rows(&self) -> &[RemovedRow] {
        &self.removed
    }

    /// The actuated joints' coordinates. Default rule (no [`WheelOptions::actuated`]): the
    /// wheels that are not castors — those a `<transmission>` (or a `<ros2_control>` command
    /// interface) of the file names, where it names some but not all of them, else all — and
    /// every other movable joint except castor swivels.
    pub fn actuated(&self) -> &[usize] {
        &self.actuated
    }

    /// The coordinates whose velocities are the pseudo-velocities (`S` by elimination): the
    /// actuated ones when there are `K` of them and they are independent, else `None`.
    pub fn independent(&self) -> Option<&[usize]> {
        self.independent.as_deref()
    }

    /// The rigid-body tree (planar root), for `M(q)`, `C(q, q̇) q̇` and gravity.
    pub fn multibody(&self) -> &MultibodyModel {
        &self.model
    }

    /// The warnings of reading the file and building the tree, one line each.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// `A(q)` (eq. 2) at `q` (`N` entries): the kept rows, `M × N`. `None` if `q` has the
    /// wrong length.
    pub fn constraint_matrix(&self, q: &[f64]) -> Option<DMatrix<f64>> {
        if q.len() != self.n() {
            return None;
        }
        let mut qp = SVector::<f64, NV>::zeros();
        qp.as_mut_slice()[..q.len()].copy_from_slice(q);
        Some(self.rows_at(&self.kept, &qp))
    }

    /// The report `pfaff urdf FILE --json` adds.
    pub fn report(&self) -> WheeledReport {
        let names = self.coordinate_names();
        let v_names: Vec<String> = match &self.independent {
            Some(ind) => ind.iter().map(|&c| format!("{}_dot", names[c])).collect(),
            None => (1..=self.k()).map(|i| format!("v{i}")).collect(),
        };
        WheeledReport {
            wheels: self.wheels.clone(),
            constraints: ConstraintReport {
                kept: self.rows(),
                removed: self.removed.clone(),
                rank_at_zero: self.rank_at_zero,
            },
            n: self.n(),
            m: self.m(),
            k: self.k(),
            state_names: names.iter().cloned().chain(v_names).collect(),
            input_names: self
                .actuated
                .iter()
                .map(|&c| format!("tau_{}", names[c]))
                .collect(),
            independent: self
                .independent
                .as_ref()
                .map(|ind| ind.iter().map(|&c| names[c].clone()).collect()),
            base_mobility: self.base_mobility,
            notes: self.notes.clone(),
        }
    }
}

/// One no-slip row (module docs) of `wheel` at the configuration whose body poses are
/// `poses`, for any scalar and any size `NV ≥ model.nv()`, allocation-free:
/// `Σ_k d · (v_k + w_k × c − r w_k × ẑ) q̇_k` with `d = a` (lateral) or `f = a × ẑ` (rolling).
pub(crate) fn wheel_row<T: Scalar, const NV: usize>(
    model: &MultibodyModel,
    q: &SVector<T, NV>,
    pose_of: impl Fn(usize) -> crate::multibody::kinematics::BodyPose<T>,
    wheel: &Wheel,
    kind: RowKind,
) -> SVector<T, NV> {
    let pose = &pose_of(wheel.body);
    let centre = pose.pos + pose.rot * wheel.centre.map(T::from);
    let axis = pose.rot * wheel.axis.map(T::from);
    // Horizontal at q = 0 by construction (the idealisation), and so at every q, since every
    // carrying joint turns about a vertical axis or the wheel's own.
    let norm = (axis.x * axis.x + axis.y * axis.y).sqrt();
    let (ax, ay) = (axis.x / norm, axis.y / norm);
    // f = a × ẑ = (a_y, −a_x, 0).
    let (dx, dy) = match kind {
        RowKind::Lateral => (ax, ay),
        RowKind::Rolling => (ay, -ax),
    };
    let r = T::from(wheel.radius);
    let contact = centre - nalgebra::Vector3::new(T::zero(), T::zero(), r);
    let mut row = SVector::<T, NV>::zeros();
    let mut b = Some(wheel.body);
    while let Some(i) = b {
        let body = &model.bodies[i];
        if let Some((k, weight)) = body.coord.rate_column(q) {
            let pose_i = pose_of(i);
            let s = motion_subspace(body, &pose_i);
            // The velocity of the wheel's material point at the contact for a unit joint rate.
            // A hinge (vertical) or axle (horizontal) is taken with its axis exactly so, as
            // validated within the axis tolerance: a no-op for the idealised tree, and the
            // rows' idealisation where the frames keep the file's axes
            // (`WheelOptions::idealise_frames = false`).
            let v = match body.kind {
                JointKind::Revolute(_) => {
                    let w = s.w;
                    let ideal = if w.z.re().abs() >= HORIZONTAL_OR_VERTICAL {
                        nalgebra::Vector3::new(T::zero(), T::zero(), w.z / w.z.abs())
                    } else {
                        let n = (w.x * w.x + w.y * w.y).sqrt();
                        nalgebra::Vector3::new(w.x / n, w.y / n, T::zero())
                    };
                    ideal.cross(&(contact - pose_i.pos))
                }
                _ => s.v,
            };
            row[k] += (v.x * dx + v.y * dy) * weight;
        }
        b = body.parent;
    }
    row
}

/// `|w_z|` of a unit joint axis above which it is taken as vertical (below: horizontal);
/// every carrying joint is within the axis tolerance of one or the other.
const HORIZONTAL_OR_VERTICAL: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Turns body `b`'s frame (at `q = 0`, world poses `poses`) by the smallest rotation taking
/// the world vector `from` to `to`, in the model and its padded copy: its placement in its
/// parent becomes `R_pᵀ Q R_p P`. Its inertia, centre of mass and children turn with it.
fn turn_frame(
    model: &mut MultibodyModel,
    padded: &mut MultibodyModel,
    poses: &crate::multibody::kinematics::Poses<f64>,
    b: usize,
    from: &Vector3<f64>,
    to: &Vector3<f64>,
) {
    let Some(q) = nalgebra::Rotation3::rotation_between(from, to) else {
        return;
    };
    let parent = padded.bodies[b]
        .parent
        .map_or(nalgebra::Matrix3::identity(), |p| poses[p].rot);
    for m in [model, padded] {
        let body = &mut m.bodies[b];
        let turned = parent.transpose() * q.matrix() * parent * body.placement_rot;
        body.set_placement_rot(turned);
        body.placement.rotation = nalgebra::UnitQuaternion::from_matrix(&turned);
    }
}

/// `u` with its vertical part removed, unit.
fn horizontal(u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(u.x, u.y, 0.0).normalize()
}

/// Numerical rank (relative tolerance [`RANK_TOLERANCE`]).
fn rank_of(a: &DMatrix<f64>) -> usize {
    if a.nrows() == 0 || a.ncols() == 0 {
        return 0;
    }
    let sv = a.clone().svd(false, false).singular_values;
    let top = sv.amax();
    if top == 0.0 {
        return 0;
    }
    sv.iter()
        .filter(|&&s| s > RANK_TOLERANCE * top.max(1.0))
        .count()
}

/// A basis of the null space of `a` (`n` columns), `n × (n − rank)`, by reduced row echelon
/// form with partial pivoting (exact where the rows are: an SVD's null vectors carry errors of
/// `√ε` relative size, which would hide a locked root).
fn null_space(a: &DMatrix<f64>, n: usize) -> DMatrix<f64> {
    let mut m = a.clone();
    let scale = m.amax().max(1.0);
    let mut pivots: Vec<usize> = Vec::new();
    let mut row = 0;
    for col in 0..n {
        if row == m.nrows() {
            break;
        }
        let (best, value) = (row..m.nrows())
            .map(|r| (r, m[(r, col)].abs()))
            .fold((row, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if value <= RANK_TOLERANCE * scale {
            continue;
        }
        m.swap_rows(row, best);
        let p = m[(row, col)];
        for c in 0..n {
            m[(row, c)] /= p;
        }
        for r in 0..m.nrows() {
            if r != row {
                let f = m[(r, col)];
                if f != 0.0 {
                    for c in 0..n {
                        let v = m[(row, c)];
                        m[(r, c)] -= f * v;
                    }
                }
            }
        }
        pivots.push(col);
        row += 1;
    }
    let free: Vec<usize> = (0..n).filter(|c| !pivots.contains(c)).collect();
    let mut basis = DMatrix::zeros(n, free.len());
    for (j, &f) in free.iter().enumerate() {
        basis[(f, j)] = 1.0;
        for (i, &p) in pivots.iter().enumerate() {
            basis[(p, j)] = -m[(i, f)];
        }
    }
    basis
}

fn check_unique(option: &'static str, names: &[String]) -> Result<(), WheelError> {
    let mut seen = BTreeSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(WheelError::Duplicate {
                option,
                joint: n.clone(),
            });
        }
    }
    Ok(())
}

/// `e` with the file and the line of the joint it names, for a document read from a file.
fn locate(doc: &UrdfDocument, e: WheelError) -> WheelError {
    if !doc.is_file() || matches!(e, WheelError::Multibody(_)) {
        return e;
    }
    let joint = match &e {
        WheelError::UnknownJoint { joint, .. }
        | WheelError::Duplicate { joint, .. }
        | WheelError::NotContinuous { joint, .. }
        | WheelError::AxisNotHorizontal { joint, .. }
        | WheelError::NoRadius { joint, .. }
        | WheelError::BadRadius { joint, .. } => Some(joint.as_str()),
        WheelError::TiltingCarrier { joint, .. } => Some(joint.as_str()),
        WheelError::NotOnOnePlane { heights, .. } => heights
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(w, _)| w.as_str()),
        _ => None,
    };
    let line = joint
        .and_then(|j| doc.robot.joints.iter().position(|x| x.name == j))
        .map_or(0, |j| doc.joint_line(j));
    WheelError::InFile {
        source_name: doc.source_name().to_owned(),
        line,
        error: Box::new(e),
    }
}
