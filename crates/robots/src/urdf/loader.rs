//! URDF text → spec S-4 WMR parameters: parse, validate, aggregate the chassis, measure the
//! axle, and record what is left out.

use nalgebra::Vector3;
use urdf_rs::JointType;

use super::UrdfError;
use super::body::aggregate;
use super::document::UrdfDocument;
use super::inertial::LinkMass;
use super::options::UrdfOptions;
use super::spatial::Pose;
use super::tree::{Tree, joint_kind};
use super::wheels::{self, Wheel, same};
use super::wmr::{Ignored, IgnoredKind, UrdfDiagnostics, UrdfWmr};

/// Relative tolerance within which the two wheels' `r` and `m_w` must agree.
const SAME_INPUT: f64 = 1e-9;
/// Relative tolerance within which `I_w`, `I_m` (which go through rotations) must agree; they
/// are averaged, with a warning if they differ by more than [`SAME_INPUT`].
const SAME_DERIVED: f64 = 1e-6;

/// Angle between two unit vectors' lines (sign-blind), rad.
fn line_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.dot(b).abs().min(1.0).acos()
}

/// Link `l` and every link below it (through fixed joints only, if `rigid`), in tree order.
fn subtree(tree: &Tree<'_>, l: usize, rigid: bool) -> Vec<usize> {
    let mut out = vec![l];
    let mut k = 0;
    while k < out.len() {
        for &j in tree.child_joints(out[k]) {
            if !rigid || tree.robot.joints[j].joint_type == JointType::Fixed {
                out.push(tree.joint_child(j));
            }
        }
        k += 1;
    }
    out
}

/// See [`UrdfDocument::wmr`].
pub(crate) fn build(doc: &UrdfDocument, opts: &UrdfOptions) -> Result<UrdfWmr, UrdfError> {
    let tol = opts.axis_tolerance_rad;
    if !(tol.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&tol)) {
        return Err(UrdfError::InvalidOption {
            name: "axis_tolerance_rad",
            value: tol,
            requirement: "finite, >= 0 and < pi/2",
        });
    }
    let (facts, masses) = (&doc.facts, &doc.masses[..]);
    // The joints asked to be fixed: movable ones of the file, not a named wheel.
    let mut as_fixed = doc.robot.clone();
    let mut fixed_asked = Vec::new();
    for (i, name) in opts.fixed_joints.iter().enumerate() {
        let bad = |reason: &str| UrdfError::InvalidFixedJoint {
            joint: name.clone(),
            reason: reason.to_owned(),
        };
        let Some(j) = as_fixed.joints.iter().position(|j| &j.name == name) else {
            return Err(bad("does not exist"));
        };
        if opts.fixed_joints[..i].contains(name) {
            return Err(bad("is named twice"));
        }
        if doc.robot.joints[j].joint_type == JointType::Fixed {
            return Err(bad("is fixed already"));
        }
        if [&opts.right_wheel_joint, &opts.left_wheel_joint]
            .iter()
            .any(|w| w.as_deref() == Some(name.as_str()))
        {
            return Err(bad("is named as a drive wheel"));
        }
        as_fixed.joints[j].joint_type = JointType::Fixed;
        fixed_asked.push(j);
    }
    let robot = &as_fixed;
    let tree = Tree::build(robot, opts.base_link.as_deref())?;
    let mut warnings = Vec::new();
    let name = |l: usize| robot.links[l].name.clone();
    let joint_name = |j: usize| robot.joints[j].name.clone();

    // Chassis: the base and every link fixed to it.
    let chassis = aggregate(
        &tree,
        tree.fixed_component(tree.base),
        &Pose::identity(),
        masses,
    );
    let mut in_chassis = vec![false; robot.links.len()];
    chassis.links.iter().for_each(|&l| in_chassis[l] = true);

    // Wheels, sorted right (smaller y) then left.
    let (pair, named) = wheels::select(&tree, &in_chassis, opts)?;
    let w0 = wheels::analyse(doc, &tree, pair[0], facts, masses, tol, &mut warnings)?;
    let w1 = wheels::analyse(doc, &tree, pair[1], facts, masses, tol, &mut warnings)?;
    let [right, left]: [Wheel; 2] = if w0.origin.y <= w1.origin.y {
        [w0, w1]
    } else {
        [w1, w0]
    };
    let (rj, lj) = (joint_name(right.joint), joint_name(left.joint));
    let axle = left.origin - right.origin;
    let Some(u) = axle.try_normalize(1e-12) else {
        return Err(UrdfError::WheelsCoincide {
            right: rj,
            left: lj,
        });
    };
    let lateral = line_angle(&u, &Vector3::y());
    if lateral > tol {
        return Err(UrdfError::AxleNotLateral {
            right: rj,
            left: lj,
            angle_rad: lateral,
        });
    }
    let swapped = matches!(named[0], Some(j) if j != right.joint)
        || matches!(named[1], Some(j) if j != left.joint);
    if swapped {
        // In the user's terms: the joint they called right (on the left), then the other.
        return Err(UrdfError::WheelsSwapped {
            right: lj,
            left: rj,
        });
    }
    let misalignment = line_angle(&right.axis, &u).max(line_angle(&left.axis, &u));
    if misalignment > tol {
        return Err(UrdfError::NotCoaxial {
            right: rj,
            left: lj,
            angle_rad: misalignment,
        });
    }

    // Common wheel quantities.
    let (rl, ll) = (name(right.link), name(left.link));
    let mismatch = |quantity, a: f64, b: f64| UrdfError::WheelMismatch {
        right: rl.clone(),
        left: ll.clone(),
        quantity,
        right_value: a,
        left_value: b,
    };
    let (rm, lm) = (right.body.props.mass, left.body.props.mass);
    if !same(right.radius, left.radius, SAME_INPUT) {
        return Err(mismatch("r", right.radius, left.radius));
    }
    if !same(rm, lm, SAME_INPUT) {
        return Err(mismatch("m_w", rm, lm));
    }
    let mut common = |quantity: &'static str, a: f64, b: f64| {
        if !same(a, b, SAME_DERIVED) {
            return Err(mismatch(quantity, a, b));
        }
        if !same(a, b, SAME_INPUT) {
            warnings.push(doc.warning(
                doc.joint_line(right.joint),
                "wheels differ slightly",
                format!("wheels differ slightly in {quantity}: {a:e} vs {b:e}; mean used"),
            ));
        }
        Ok(0.5 * (a + b))
    };
    let i_w = common("i_w", right.i_w, left.i_w)?;
    let i_m = common("i_m", right.i_m, left.i_m)?;

    // Chassis relative to the axle midpoint.
    let m_c = chassis.props.mass;
    if m_c.is_nan() || m_c <= 0.0 {
        return Err(UrdfError::NoChassisMass {
            base: name(tree.base),
        });
    }
    let i_c = chassis.props.inertia[(2, 2)];
    let wheel_links: Vec<String> = right
        .body
        .links
        .iter()
        .chain(&left.body.links)
        .map(|&l| name(l))
        .collect();
    for (quantity, value, requirement, links) in [
        (
            "i_c",
            i_c,
            "> 0",
            chassis.links.iter().map(|&l| name(l)).collect(),
        ),
        ("i_w", i_w, ">= 0", wheel_links.clone()),
        ("i_m", i_m, ">= 0", wheel_links),
    ] {
        // NaN is refused too.
        let bad = if requirement == "> 0" {
            value.is_nan() || value <= 0.0
        } else {
            value.is_nan() || value < 0.0
        };
        if bad {
            return Err(UrdfError::WmrInertiaNotPositive {
                quantity,
                value,
                requirement,
                links,
            });
        }
    }
    let p0 = (right.origin + left.origin) * 0.5;
    let offset = chassis.props.com - p0;
    let wheel_com_offset = [right.com_offset, left.com_offset];
    for (wheel, link, off) in [
        (&rl, right.link, wheel_com_offset[0]),
        (&ll, left.link, wheel_com_offset[1]),
    ] {
        if off > 1e-9 {
            warnings.push(doc.warning(
                doc.link_line(link),
                "wheel centre of mass off its joint",
                format!(
                    "wheel '{wheel}': centre of mass {off:e} m from the joint origin (model \
                     assumes 0)"
                ),
            ));
        }
    }

    // Everything else in the file is ignored, and said so.
    let mut modelled = in_chassis;
    right
        .body
        .links
        .iter()
        .chain(&left.body.links)
        .for_each(|&l| modelled[l] = true);
    // The joints taken as fixed, and what that drops: said on stderr.
    for &j in &fixed_asked {
        let moved = subtree(&tree, tree.joint_child(j), true);
        let mass: f64 = moved.iter().map(|&l| masses[l].mass()).sum();
        let original = &doc.robot.joints[j];
        warnings.push(doc.warning(
            doc.joint_line(j),
            "movable joint taken as fixed",
            format!(
                "{} joint '{}' taken as fixed at 0, as asked: link(s) {} ({mass:.3} kg) move rigidly \
                 with its parent; its motion is not modelled",
                joint_kind(&original.joint_type),
                original.name,
                moved
                    .iter()
                    .map(|&l| format!("'{}'", name(l)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    let mut ignored = Vec::new();
    let mut ignored_mass = 0.0;
    let other_joints: Vec<usize> = (0..robot.joints.len())
        .filter(|&j| {
            robot.joints[j].joint_type != JointType::Fixed && j != right.joint && j != left.joint
        })
        .collect();
    if !other_joints.is_empty() && !opts.ignore_other_joints {
        let mut moved: Vec<usize> = Vec::new();
        for &j in &other_joints {
            for l in subtree(&tree, tree.joint_child(j), false) {
                if !moved.contains(&l) && !modelled[l] {
                    moved.push(l);
                }
            }
        }
        moved.sort_unstable();
        return Err(UrdfError::NotDifferentialDrive {
            source_name: doc.source_name().to_owned(),
            joints: other_joints.iter().map(|&j| joint_name(j)).collect(),
            links: moved.iter().map(|&l| name(l)).collect(),
            mass: moved.iter().map(|&l| masses[l].mass()).sum(),
            total_mass: masses.iter().map(LinkMass::mass).sum(),
        });
    }
    for (j, joint) in robot.joints.iter().enumerate() {
        if joint.joint_type != JointType::Fixed && j != right.joint && j != left.joint {
            let reason = format!(
                "{} joint: a degree of freedom the WMR model does not have; its child subtree is ignored",
                joint_kind(&joint.joint_type)
            );
            ignored.push(Ignored {
                kind: IgnoredKind::Joint,
                name: joint.name.clone(),
                reason,
            });
        }
    }
    for l in (0..robot.links.len()).filter(|&l| !modelled[l]) {
        let mut reason = match tree.pose(l) {
            None => "not connected to the base's kinematic tree".to_owned(),
            Some(_) => {
                // The movable joint nearest the modelled bodies on the way up.
                let (mut at, mut movable) = (l, None);
                while let Some(j) = tree.parent_joint(at) {
                    if robot.joints[j].joint_type != JointType::Fixed {
                        movable = Some(j);
                    }
                    at = tree.joint_parent(j);
                    if modelled[at] {
                        break;
                    }
                }
                match movable {
                    Some(j) => format!("below the non-wheel movable joint '{}'", joint_name(j)),
                    None => "not rigidly attached to the base".to_owned(),
                }
            }
        };
        let mass = masses[l].mass();
        if mass > 0.0 {
            reason.push_str(&format!("; its mass {mass} kg is not counted"));
            ignored_mass += mass;
        }
        ignored.push(Ignored {
            kind: IgnoredKind::Link,
            name: name(l),
            reason,
        });
    }

    let forward_sign = [&right, &left].map(|w| if w.axis.y >= 0.0 { 1.0 } else { -1.0 });
    let zero_mass_links = (0..robot.links.len())
        .filter(|&l| match masses[l] {
            LinkMass::ZeroMass => true,
            LinkMass::Body(p) => p.mass == 0.0,
            LinkMass::Absent => false,
        })
        .map(name)
        .collect();
    let diagnostics = UrdfDiagnostics {
        robot_name: robot.name.clone(),
        base_link: name(tree.base),
        chassis_links: chassis.links.iter().map(|&l| name(l)).collect(),
        wheel_links: [&right, &left].map(|w| w.body.links.iter().map(|&l| name(l)).collect()),
        zero_mass_links,
        chassis_com: chassis.props.com.into(),
        axle_midpoint: p0.into(),
        com_lateral_offset: offset.y,
        com_height_above_axle: offset.z,
        axis_misalignment_rad: misalignment,
        forward_sign,
        wheel_com_offset,
        ignored,
        ignored_mass,
        warnings: warnings.iter().map(ToString::to_string).collect(),
    };
    Ok(UrdfWmr {
        r: right.radius,
        b: 0.5 * axle.norm(),
        d: offset.x,
        m_c,
        m_w: rm,
        i_c,
        i_w,
        i_m,
        wheel_joints: [rj, lj],
        diagnostics,
        warnings: doc.with_warnings(warnings),
    })
}
