//! Robot model: a serial kinematic chain loaded from a URDF.
//!
//! The chain is the path from a base link down to a tip link. Moving joints
//! (`revolute`, `continuous`, `prismatic`) become [`Joint`]s; `fixed`
//! joints on the path fold into the origin of the next moving joint, or
//! into the constant tip transform after the last one. A tool point is an
//! offset in the tip frame. The base link's frame is the world frame.
//!
//! [`Chain`], [`Joint`] and [`Axis`] are checked when built
//! ([`Chain::new`], [`Joint::new`], [`Axis::from_vector`]) and read through
//! accessors: a chain in hand has a unit axis per joint, limits with
//! `lower ≤ upper`, positive speed limits, finite offsets and distinct
//! joint names.
//!
//! The chain reads kinematics only: inertia, visuals, collisions, meshes,
//! transmissions and Gazebo tags are ignored, so a URDF whose mesh files
//! are missing loads as a chain. The body the obstacle check tests is read
//! apart, from the links' `<collision>` geometry ([`collision`]).
//!
//! Embedded robots are [`Preset`]s: the right arm of the humanoid TEO
//! ([`preset::TEO`]), from its public `OpenRAVE` model (`models/teo.urdf`).
//!
//! Forward kinematics lives in [`kinematics`].
//!
//! ## References
//! - URDF joint specification, <https://wiki.ros.org/urdf/XML/joint>.
//! - S. Martínez et al., "TEO: full-size humanoid robot design powered by a
//!   fuel cell system", *Cybernetics and Systems* 43(3), 2012.

mod chain;
pub mod collision;
pub mod ik;
mod joint;
pub mod kinematics;
pub mod lever;
pub mod limit_sets;
pub mod preset;
mod urdf;

use std::path::Path;

use crate::error::Result;

pub use chain::Chain;
pub use joint::{Axis, Joint, JointKind, Transform};
pub use preset::{PRESETS, Preset};
pub use urdf::parse_chain;

/// Which robot to load: an embedded preset or a URDF file. A path is
/// always a path: a file named `teo` is a file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RobotSource<'a> {
    /// An embedded robot.
    Preset(&'static Preset),
    /// A URDF file.
    Urdf(&'a Path),
}

/// Loads a chain. For a preset, `base`, `tip` and `tool` default to the
/// preset's (see [`Preset::chain`]); for a URDF, to its root link, its only
/// leaf link (an error lists the leaves if there are several) and the tip
/// link's origin.
///
/// # Errors
/// [`Error::Io`](crate::Error::Io),
/// [`Error::MalformedUrdf`](crate::Error::MalformedUrdf),
/// [`Error::UnknownLink`](crate::Error::UnknownLink),
/// [`Error::NoPath`](crate::Error::NoPath),
/// [`Error::ZeroAxis`](crate::Error::ZeroAxis),
/// [`Error::UnsupportedJoint`](crate::Error::UnsupportedJoint);
/// [`Error::InvalidValue`](crate::Error::InvalidValue) for a joint or chain
/// its constructor refuses (see [`Joint::new`], [`Chain::new`]) or a
/// non-finite `tool`.
pub fn load(
    source: &RobotSource<'_>,
    base: Option<&str>,
    tip: Option<&str>,
    tool: Option<[f64; 3]>,
) -> Result<Chain> {
    match source {
        RobotSource::Preset(preset) => preset.chain(base, tip, tool),
        RobotSource::Urdf(path) => {
            let text = crate::input::read_text(path)?;
            let chain = parse_chain(&text, &path.display().to_string(), base, tip)?;
            match tool {
                Some(t) => chain.with_tool(t),
                None => Ok(chain),
            }
        }
    }
}

/// The embedded TEO right arm with its hand tool point.
///
/// # Panics
/// Never: the embedded model is checked by the tests.
#[must_use]
pub fn teo() -> Chain {
    preset::TEO
        .chain(None, None, None)
        .expect("the embedded TEO model is valid")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn teo_has_six_joints_with_limits_from_degrees() {
        let chain = teo();
        let names: Vec<_> = chain.joint_names().collect();
        assert_eq!(
            names,
            [
                "FrontalRightShoulder",
                "SagittalRightShoulder",
                "AxialRightShoulder",
                "FrontalRightElbow",
                "AxialRightWrist",
                "FrontalRightWrist"
            ]
        );
        let deg = [
            (-98.1, 106.0),
            (-75.5, 22.4),
            (-80.1, 57.0),
            (-99.6, 98.4),
            (-80.4, 99.6),
            (-115.1, 44.7),
        ];
        for (j, (lo, hi)) in chain.joints().iter().zip(deg) {
            approx::assert_relative_eq!(j.lower(), f64::to_radians(lo), epsilon = 1e-15);
            approx::assert_relative_eq!(j.upper(), f64::to_radians(hi), epsilon = 1e-15);
            approx::assert_relative_eq!(j.velocity(), 30f64.to_radians(), epsilon = 1e-15);
            assert_eq!(j.kind(), JointKind::Revolute);
            assert!(j.origin().rotation.is_none());
        }
        assert_eq!(chain.tool(), preset::TEO.tool);
    }

    #[test]
    fn limits_check_names_the_joint() {
        let chain = teo();
        let mut q = vec![0.0; 6];
        assert!(chain.check_limits(&q).is_ok());
        q[3] = -2.0; // below -99.6 deg
        let e = chain.check_limits(&q).unwrap_err();
        assert!(
            matches!(&e, Error::OutOfLimits { joint, .. } if joint == "FrontalRightElbow"),
            "{e}"
        );
        assert!(chain.check_limits(&[0.0; 5]).is_err());
    }

    #[test]
    fn unknown_joint_lists_the_chain() {
        let e = teo().joint_index("Elbow", "input.csv").unwrap_err();
        assert!(e.to_string().contains("FrontalRightElbow"), "{e}");
    }
}
