//! The kinematic tree of a parsed URDF: referential integrity (which urdf-rs does not check),
//! the base link, and every link's pose in the base frame (spec S-4: x forward, y left, z up).

use std::collections::{HashMap, VecDeque};

use urdf_rs::{Joint, JointType, Robot};

use super::UrdfError;
use super::spatial::{Pose, pose_from_xyz_rpy};

/// Links and joints by index, with parent/child relations and poses in the base frame.
#[derive(Debug)]
pub(crate) struct Tree<'a> {
    /// The parsed file.
    pub(crate) robot: &'a Robot,
    links: HashMap<&'a str, usize>,
    joints: HashMap<&'a str, usize>,
    /// Per link: the joint that has it as child.
    parent: Vec<Option<usize>>,
    /// Per link: the joints that have it as parent.
    children: Vec<Vec<usize>>,
    /// The base link's index.
    pub(crate) base: usize,
    /// Per link: its pose in the base frame (`base ← link`), `None` outside the base's tree.
    pose: Vec<Option<Pose>>,
}

/// A joint origin: `xyz` finite and within [`super::MAX_MAGNITUDE`], `rpy` finite.
fn check_origin(owner: &str, origin: &urdf_rs::Pose) -> Result<(), UrdfError> {
    super::check_magnitude(owner, "origin xyz", &origin.xyz.0)?;
    if !origin.rpy.0.iter().all(|x| x.is_finite()) {
        return Err(UrdfError::NonFinite {
            owner: owner.to_owned(),
            field: "origin rpy",
        });
    }
    Ok(())
}

/// The joint's `<origin>` as a pose `parent ← child`.
pub(crate) fn joint_pose(joint: &Joint) -> Pose {
    pose_from_xyz_rpy(joint.origin.xyz.0, joint.origin.rpy.0)
}

/// The URDF spelling of a joint type.
pub(crate) fn joint_kind(kind: &JointType) -> &'static str {
    match kind {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

impl<'a> Tree<'a> {
    /// Checks names and references, finds the base (`base_link`, or the unique root), and
    /// composes joint origins down the tree into poses in the base frame.
    pub(crate) fn build(robot: &'a Robot, base_link: Option<&str>) -> Result<Self, UrdfError> {
        let mut links = HashMap::new();
        for (i, link) in robot.links.iter().enumerate() {
            if links.insert(link.name.as_str(), i).is_some() {
                return Err(UrdfError::DuplicateLink {
                    name: link.name.clone(),
                });
            }
        }
        let mut joints = HashMap::new();
        let mut parent: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children = vec![Vec::new(); robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            if joints.insert(joint.name.as_str(), j).is_some() {
                return Err(UrdfError::DuplicateJoint {
                    name: joint.name.clone(),
                });
            }
            check_origin(&joint.name, &joint.origin)?;
            let find = |link: &str| {
                links
                    .get(link)
                    .copied()
                    .ok_or_else(|| UrdfError::MissingLink {
                        joint: joint.name.clone(),
                        link: link.to_owned(),
                    })
            };
            let (p, c) = (find(&joint.parent.link)?, find(&joint.child.link)?);
            if p == c {
                return Err(UrdfError::KinematicLoop {
                    links: vec![joint.child.link.clone()],
                });
            }
            if let Some(other) = parent[c] {
                let joints = vec![robot.joints[other].name.clone(), joint.name.clone()];
                return Err(UrdfError::MultipleParents {
                    link: joint.child.link.clone(),
                    joints,
                });
            }
            parent[c] = Some(j);
            children[p].push(j);
        }
        let child_link = |j: usize| links[robot.joints[j].child.link.as_str()];
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent[l].is_none())
            .collect();
        // Every link must hang below some root; the others sit on a loop.
        let mut reached = vec![false; robot.links.len()];
        let mut queue: VecDeque<usize> = roots.iter().copied().collect();
        while let Some(l) = queue.pop_front() {
            reached[l] = true;
            queue.extend(children[l].iter().map(|&j| child_link(j)));
        }
        let looped: Vec<String> = (0..robot.links.len())
            .filter(|&l| !reached[l])
            .map(|l| robot.links[l].name.clone())
            .collect();
        if !looped.is_empty() {
            return Err(UrdfError::KinematicLoop { links: looped });
        }
        let base = match base_link {
            Some(name) => *links.get(name).ok_or_else(|| UrdfError::BaseLinkNotFound {
                link: name.to_owned(),
            })?,
            None => match roots.as_slice() {
                [] => return Err(UrdfError::NoBaseLink),
                [root] => *root,
                _ => {
                    let candidates = roots.iter().map(|&l| robot.links[l].name.clone()).collect();
                    return Err(UrdfError::AmbiguousBase { candidates });
                }
            },
        };
        // Poses from the root of the base's tree, then re-expressed in the base frame.
        let mut root = base;
        while let Some(j) = parent[root] {
            root = links[robot.joints[j].parent.link.as_str()];
        }
        let mut in_root: Vec<Option<Pose>> = vec![None; robot.links.len()];
        in_root[root] = Some(Pose::identity());
        let mut queue = VecDeque::from([root]);
        while let Some(l) = queue.pop_front() {
            let Some(here) = in_root[l] else { continue };
            for &j in &children[l] {
                let c = child_link(j);
                in_root[c] = Some(here * joint_pose(&robot.joints[j]));
                queue.push_back(c);
            }
        }
        let base_from_root = in_root[base].unwrap_or_else(Pose::identity).inverse();
        let pose = in_root
            .iter()
            .map(|p| p.map(|p| base_from_root * p))
            .collect();
        Ok(Self {
            robot,
            links,
            joints,
            parent,
            children,
            base,
            pose,
        })
    }

    /// The joints having link `l` as parent, in file order.
    pub(crate) fn child_joints(&self, l: usize) -> &[usize] {
        &self.children[l]
    }

    /// A joint's index by name.
    pub(crate) fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.get(name).copied()
    }

    /// The parent link of joint `j`.
    pub(crate) fn joint_parent(&self, j: usize) -> usize {
        self.links[self.robot.joints[j].parent.link.as_str()]
    }

    /// The child link of joint `j`.
    pub(crate) fn joint_child(&self, j: usize) -> usize {
        self.links[self.robot.joints[j].child.link.as_str()]
    }

    /// Link `l`'s pose in the base frame; `None` if it is not in the base's tree.
    pub(crate) fn pose(&self, l: usize) -> Option<Pose> {
        self.pose[l]
    }

    /// The joint having link `l` as child.
    pub(crate) fn parent_joint(&self, l: usize) -> Option<usize> {
        self.parent[l]
    }

    /// The links reachable from `start` through fixed joints only, in either direction,
    /// `start` first.
    pub(crate) fn fixed_component(&self, start: usize) -> Vec<usize> {
        let mut seen = vec![false; self.robot.links.len()];
        let mut out = Vec::new();
        let mut queue = VecDeque::from([start]);
        seen[start] = true;
        while let Some(l) = queue.pop_front() {
            out.push(l);
            let up = self.parent[l].map(|j| (j, self.joint_parent(j)));
            let down = self.children[l].iter().map(|&j| (j, self.joint_child(j)));
            for (j, next) in up.into_iter().chain(down) {
                if self.robot.joints[j].joint_type == JointType::Fixed && !seen[next] {
                    seen[next] = true;
                    queue.push_back(next);
                }
            }
        }
        out
    }
}
