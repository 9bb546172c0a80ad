//! URDF → the differential-drive WMR parameters of spec S-4 (`r`, `b`, `d`, `m_C`, `m_w`,
//! `I_C`, `I_w`, `I_m`).
//!
//! # What is read (spec S-4 geometry)
//!
//! * **Base**: the root link of the kinematic tree (no joint has it as child), or
//!   [`UrdfOptions::base_link`]. Its frame is the robot frame: x forward, y left, z up.
//! * **Chassis**: the base and every link connected to it through `fixed` joints only (in
//!   either direction, recursively). Their masses, centres of mass and inertia tensors are
//!   composed in the base frame (joint origins down the tree, `R = Rz(yaw) Ry(pitch) Rx(roll)`,
//!   then each `<inertial><origin>`; tensors rotated `R I Rᵀ` and moved to the common centre
//!   of mass `P_C` by the parallel-axis theorem). `m_C` is the total mass, `I_C` the `zz`
//!   entry of the tensor about `P_C`.
//! * **Wheels**: two `continuous` joints hanging from the chassis whose child link has a
//!   `<collision><geometry><cylinder>` (auto-detected), or the joints named in
//!   [`UrdfOptions`]. Right = the one with the smaller `y`. Both spin axes (the joint `<axis>`
//!   after the joint rotation) must be (anti)parallel to the line joining the two joint
//!   origins, and that line must be along the base `y` axis. `b` is half the distance between
//!   the origins, `P₀` their midpoint, `d = (P_C − P₀)·x̂`. `r` is the cylinder radius, `m_w`
//!   the wheel mass (the wheel link plus any link fixed to it, normally none), `I_w = aᵀ I a`
//!   (unit spin axis `a`) and `I_m = ẑᵀ I ẑ` (base vertical), both about the wheel's centre of
//!   mass. Then `m = m_C + 2 m_w`, `I = I_C + m_C d² + 2 m_w b² + 2 I_m`.
//!
//! # Reading: one document, parsed once
//!
//! [`UrdfDocument`] reads the file once (see `docs/urdf.md`): what urdfdom reads is accepted,
//! what is sloppy is a [`UrdfWarning`] (`FILE:LINE: message`; the same kind more than
//! [`REPEAT_LIMIT`] times is one warning with the count), and only what pfaff would read wrongly
//! is refused, naming file, line, element and attribute ([`UrdfError::Xml`],
//! [`UrdfError::Attribute`], [`UrdfError::Element`], [`UrdfError::Xacro`]). Every builder takes
//! the document: [`UrdfDocument::wmr`] (this module), [`UrdfDocument::multibody`],
//! `MobileManipulator::from_document`. [`refuse_warnings`] is strict reading.
//!
//! # What is validated (urdf-rs does not)
//!
//! Unique link and joint names; every joint's parent and child exist; the links form a tree;
//! masses finite and not negative (mass 0 = massless frame, listed in the diagnostics);
//! finite origins; wheel joints continuous with an `<axis>` actually written (urdf-rs silently
//! defaults it to `1 0 0`), coaxial, with equal radii and masses. Inertia tensors are used as
//! given, as Pinocchio uses them: one that is not positive definite or breaks the triangle
//! inequality is a warning; `I_C` must come out positive and `I_w`, `I_m` not negative
//! ([`UrdfError::WmrInertiaNotPositive`]).
//!
//! # What is refused
//!
//! xacro source: any `<xacro:…>` element, or a `${…}`/`$(…)` substitution in an attribute the
//! loaders use, is [`UrdfError::Xacro`], whose message says to expand the file first
//! (`xacro in.urdf.xacro > out.urdf`). The loader does not expand macros, includes, properties
//! or arguments; reading such a file literally would drop what its macros hold. The
//! `xmlns:xacro` declaration alone is not xacro (xacro's own output keeps it), and a
//! substitution where pfaff reads nothing (visuals, `<gazebo>`, comments) is a warning.
//!
//! # What is ignored
//!
//! The loader reads only link names, `<inertial>`, wheel `<collision>` cylinders, and joint
//! names, types, parents, children, `<origin>` and `<axis>`. Explicitly ignored:
//!
//! * `<visual>` elements: meshes, materials, colours, textures; top-level `<material>`;
//! * `<collision>` geometry of every link except the wheel cylinders;
//! * `<gazebo>` tags, sensors and plugins, `<transmission>`, `<ros2_control>`;
//! * joint `<limit>`, `<dynamics>` (damping, friction), `<calibration>`, `<mimic>`,
//!   `<safety_controller>`;
//! * nothing movable but the wheels: a file with any other movable joint (a steering joint,
//!   a caster on a `continuous` joint, an arm) is refused with
//!   [`UrdfError::NotDifferentialDrive`], naming the joints and the mass they move, unless
//!   [`UrdfOptions::fixed_joints`] takes them as fixed at 0 (a warning each) or
//!   [`UrdfOptions::ignore_other_joints`] leaves them and the links below them out (each
//!   listed in [`UrdfDiagnostics::ignored`] with the mass dropped; the mobile manipulator's
//!   base, whose tree models them);
//! * the chassis centre of mass's lateral offset and height: the model puts `P_C` on the
//!   forward axis; the offset is reported in [`UrdfDiagnostics::com_lateral_offset`].

mod body;
mod document;
pub(crate) mod error;
pub(crate) mod inertial;
mod loader;
mod options;
pub(crate) mod reader;
pub(crate) mod spatial;
pub(crate) mod tree;
mod warning;
mod wheels;
mod wmr;

use std::path::Path;

pub use document::{MAX_URDF_BYTES, UrdfDocument, refuse_warnings};
pub use error::UrdfError;
pub(crate) use warning::condense as condense_warnings;
pub use warning::{REPEAT_LIMIT, UrdfWarning};

/// The largest magnitude the loaders accept for a length (m), mass (kg), inertia (kg m²), axis
/// component or mimic factor: 10⁹. Beyond it, finite inputs overflow in the composed mass
/// properties (`1e308` in an origin gives an infinite chassis inertia); no real robot comes
/// near it. Larger values are [`UrdfError::TooLarge`].
pub const MAX_MAGNITUDE: f64 = 1e9;

/// Checks that every value is finite ([`UrdfError::NonFinite`]) and within
/// [`MAX_MAGNITUDE`] ([`UrdfError::TooLarge`]).
pub(crate) fn check_magnitude(
    owner: &str,
    field: &'static str,
    values: &[f64],
) -> Result<(), UrdfError> {
    for &value in values {
        if !value.is_finite() {
            return Err(UrdfError::NonFinite {
                owner: owner.to_owned(),
                field,
            });
        }
        if value.abs() > MAX_MAGNITUDE {
            return Err(UrdfError::TooLarge {
                owner: owner.to_owned(),
                field,
                value,
                limit: MAX_MAGNITUDE,
            });
        }
    }
    Ok(())
}

/// How errors and warnings name text given directly rather than as a file.
pub(crate) const URDF_TEXT: &str = "URDF text";
pub use options::UrdfOptions;
pub use wmr::{Ignored, IgnoredKind, UrdfDiagnostics, UrdfSummary, UrdfWmr};

/// Reads the URDF file at `path` as the spec S-4 WMR (see the [module docs](self)):
/// [`UrdfDocument::load`] then [`UrdfDocument::wmr`]; the warnings are in
/// [`UrdfWmr::warnings`].
pub fn load_wmr_urdf(path: &Path, opts: &UrdfOptions) -> Result<UrdfWmr, UrdfError> {
    UrdfDocument::load(path)?.wmr(opts)
}

/// Reads URDF text as the spec S-4 WMR (see the [module docs](self)), named `URDF text` in
/// messages: [`UrdfDocument::parse`] then [`UrdfDocument::wmr`].
///
/// Never panics: any text, including xacro source (refused with [`UrdfError::Xacro`]) and
/// non-finite or huge numbers, gives `Ok` or a typed error
/// (`crates/robots/tests/it/fuzz_urdf.rs`).
pub fn parse_wmr_urdf(xml: &str, opts: &UrdfOptions) -> Result<UrdfWmr, UrdfError> {
    UrdfDocument::parse(xml, URDF_TEXT)?.wmr(opts)
}
