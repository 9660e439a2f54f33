//! Robot model: a serial kinematic chain loaded from a URDF.
//!
//! The chain is the path from a base link down to a tip link. Moving joints
//! (`revolute`, `continuous`, `prismatic`) become [`Joint`]s; `fixed`
//! joints on the path fold into the origin of the next moving joint, or
//! into the constant tip transform after the last one. A tool point is an
//! offset in the tip frame. The base link's frame is the world frame.
//!
//! Only kinematics is read: inertia, visuals, collisions, meshes,
//! transmissions and Gazebo tags are ignored, so a URDF whose mesh files
//! are missing loads fine.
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

pub mod ik;
pub mod kinematics;
pub mod preset;
mod urdf;

use std::path::Path;

use crate::error::{Error, Result};

pub use preset::{PRESETS, Preset};
pub use urdf::parse_chain;

/// A rigid transform kept as a row-major rotation plus a translation.
///
/// `rotation` is `None` for the identity, which every TEO origin is; the
/// kinematics skips the matrix product then.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Row-major rotation matrix, or `None` for the identity.
    pub rotation: Option<[[f64; 3]; 3]>,
    /// Translation, metres.
    pub translation: [f64; 3],
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Self = Self {
        rotation: None,
        translation: [0.0; 3],
    };

    /// Maps a point from the child frame into the parent frame.
    #[inline]
    #[must_use]
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let [x, y, z] = self.rotate(p);
        let t = self.translation;
        [x + t[0], y + t[1], z + t[2]]
    }

    /// Rotates a vector (no translation).
    #[inline]
    #[must_use]
    pub fn rotate(&self, p: [f64; 3]) -> [f64; 3] {
        match &self.rotation {
            None => p,
            Some(r) => [
                r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2],
                r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2],
                r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2],
            ],
        }
    }

    /// `self * other`: first `other`, then `self`.
    #[must_use]
    pub fn compose(&self, other: &Self) -> Self {
        let rotation = match (&self.rotation, &other.rotation) {
            (None, r) | (r, None) => *r,
            (Some(a), Some(b)) => {
                let mut m = [[0.0; 3]; 3];
                for (i, row) in m.iter_mut().enumerate() {
                    for (j, cell) in row.iter_mut().enumerate() {
                        *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
                    }
                }
                Some(m)
            }
        };
        Self {
            rotation,
            translation: self.apply(other.translation),
        }
    }
}

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, with limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis, metres.
    Prismatic,
}

/// A joint axis in the joint frame, unit length.
///
/// Axis-aligned axes (the common case, and every TEO joint) are told apart
/// so the kinematics can rotate with four products instead of a full
/// Rodrigues formula; the sign of a negative axis is kept in `sign`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis {
    /// `±x`.
    X {
        /// `1.0` or `-1.0`.
        sign: f64,
    },
    /// `±y`.
    Y {
        /// `1.0` or `-1.0`.
        sign: f64,
    },
    /// `±z`.
    Z {
        /// `1.0` or `-1.0`.
        sign: f64,
    },
    /// Any other unit vector.
    General([f64; 3]),
}

impl Axis {
    /// Normalizes `xyz` and recognizes axis-aligned directions. `None` for a
    /// zero (or non-finite) vector.
    #[must_use]
    pub fn from_vector(xyz: [f64; 3]) -> Option<Self> {
        let norm = xyz.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        let u = xyz.map(|v| v / norm);
        Some(match u {
            [x, 0.0, 0.0] => Self::X { sign: x.signum() },
            [0.0, y, 0.0] => Self::Y { sign: y.signum() },
            [0.0, 0.0, z] => Self::Z { sign: z.signum() },
            _ => Self::General(u),
        })
    }

    /// The unit vector.
    #[must_use]
    pub fn vector(&self) -> [f64; 3] {
        match *self {
            Self::X { sign } => [sign, 0.0, 0.0],
            Self::Y { sign } => [0.0, sign, 0.0],
            Self::Z { sign } => [0.0, 0.0, sign],
            Self::General(u) => u,
        }
    }
}

/// A moving joint of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// The axis in the joint frame.
    pub axis: Axis,
    /// From the previous joint's frame (or the base) to this joint's frame
    /// at zero position, with any fixed joints in between folded in.
    pub origin: Transform,
    /// Lower limit (rad or m); `-inf` for continuous joints.
    pub lower: f64,
    /// Upper limit (rad or m); `+inf` for continuous joints.
    pub upper: f64,
    /// Maximum speed (rad/s or m/s) from the URDF; `+inf` if not given.
    pub velocity: f64,
}

impl Joint {
    /// Whether `value` is within `[lower, upper]`.
    #[must_use]
    pub fn admits(&self, value: f64) -> bool {
        value >= self.lower && value <= self.upper
    }
}

/// A serial kinematic chain from a base link to a tip link, plus a tool
/// point in the tip frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The robot's name from the URDF.
    pub robot: String,
    /// Base link: its frame is the world frame.
    pub base: String,
    /// Tip link.
    pub tip: String,
    /// Moving joints from base to tip.
    pub joints: Vec<Joint>,
    /// From the last moving joint's frame to the tip link's frame.
    pub tip_offset: Transform,
    /// Tool point in the tip frame, metres.
    pub tool: [f64; 3],
}

impl Chain {
    /// Number of moving joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Joint names, base to tip.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// The index of a joint by name.
    ///
    /// # Errors
    /// [`Error::UnknownJoint`], listing the chain's joints.
    pub fn joint_index(&self, name: &str, context: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownJoint {
                context: context.to_owned(),
                name: name.to_owned(),
                available: self.joint_names().collect::<Vec<_>>().join(", "),
            })
    }

    /// Checks a configuration against the joint limits.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] for a wrong-sized vector,
    /// [`Error::OutOfLimits`] naming the first joint outside its limits.
    pub fn check_limits(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(Error::LengthMismatch {
                what: "joint values for the chain".into(),
                expected: self.dof(),
                found: q.len(),
            });
        }
        match self.joints.iter().zip(q).find(|(j, v)| !j.admits(**v)) {
            None => Ok(()),
            Some((j, &value)) => Err(Error::OutOfLimits {
                joint: j.name.clone(),
                value,
                lower: j.lower,
                upper: j.upper,
            }),
        }
    }

    /// Replaces the tool point.
    #[must_use]
    pub fn with_tool(mut self, tool: [f64; 3]) -> Self {
        self.tool = tool;
        self
    }
}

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
/// [`Error::Io`], [`Error::MalformedUrdf`], [`Error::UnknownLink`],
/// [`Error::NoPath`], [`Error::ZeroAxis`], [`Error::UnsupportedJoint`].
pub fn load(
    source: &RobotSource<'_>,
    base: Option<&str>,
    tip: Option<&str>,
    tool: Option<[f64; 3]>,
) -> Result<Chain> {
    match source {
        RobotSource::Preset(preset) => preset.chain(base, tip, tool),
        RobotSource::Urdf(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| Error::io(*path, e))?;
            let chain = parse_chain(&text, &path.display().to_string(), base, tip)?;
            Ok(match tool {
                Some(t) => chain.with_tool(t),
                None => chain,
            })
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
        for (j, (lo, hi)) in chain.joints.iter().zip(deg) {
            approx::assert_relative_eq!(j.lower, f64::to_radians(lo), epsilon = 1e-15);
            approx::assert_relative_eq!(j.upper, f64::to_radians(hi), epsilon = 1e-15);
            approx::assert_relative_eq!(j.velocity, 30f64.to_radians(), epsilon = 1e-15);
            assert_eq!(j.kind, JointKind::Revolute);
            assert!(j.origin.rotation.is_none());
        }
        assert_eq!(chain.tool, preset::TEO.tool);
    }

    #[test]
    fn axis_recognition() {
        assert_eq!(
            Axis::from_vector([0.0, 0.0, -2.0]),
            Some(Axis::Z { sign: -1.0 })
        );
        assert_eq!(
            Axis::from_vector([0.0, 3.0, 0.0]),
            Some(Axis::Y { sign: 1.0 })
        );
        assert!(matches!(
            Axis::from_vector([1.0, 1.0, 0.0]),
            Some(Axis::General(_))
        ));
        assert_eq!(Axis::from_vector([0.0; 3]), None);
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
