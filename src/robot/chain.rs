//! The serial chain, checked when built.
//!
//! [`Chain::new`] is the only way to build a chain, so every chain has
//! joints with distinct names (each checked by [`Joint::new`]) and a
//! finite tip offset and tool point. Fields are private and read through
//! `#[inline]` accessors.

use super::{Joint, Transform};
use crate::error::{Error, Result};

/// The farthest a tool point may sit from its tip link, per axis: 100 m.
/// No arm holds a longer tool; the cap keeps squared distances in mm
/// (the search's costs) far from overflow.
pub const MAX_TOOL_M: f64 = 100.0;

/// A serial kinematic chain from a base link to a tip link, plus a tool
/// point in the tip frame: joints with distinct names and finite offsets,
/// checked by [`Chain::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    robot: String,
    base: String,
    tip: String,
    joints: Vec<Joint>,
    tip_offset: Transform,
    tool: [f64; 3],
}

impl Chain {
    /// The chain of robot `robot` from link `base` (its frame is the world
    /// frame) to link `tip`, through `joints` (the moving joints, base
    /// first), with `tip_offset` from the last moving joint's frame to the
    /// tip link's frame and the tool point `tool` (metres, tip frame).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the chain and the field, for two
    /// joints of the same name, or a tip offset or tool point with a NaN or
    /// infinite entry.
    pub fn new(
        robot: impl Into<String>,
        base: impl Into<String>,
        tip: impl Into<String>,
        joints: Vec<Joint>,
        tip_offset: Transform,
        tool: [f64; 3],
    ) -> Result<Self> {
        let chain = Self {
            robot: robot.into(),
            base: base.into(),
            tip: tip.into(),
            joints,
            tip_offset,
            tool: [0.0; 3],
        };
        if let Some((k, j)) = chain
            .joints
            .iter()
            .enumerate()
            .find(|(k, j)| chain.joints[..*k].iter().any(|i| i.name() == j.name()))
        {
            return Err(chain.invalid(
                "joints",
                format!(
                    "joint `{}` appears more than once (position {k}); joint names must be unique",
                    j.name()
                ),
            ));
        }
        if !tip_offset.is_finite() {
            return Err(chain.invalid(
                "tip offset",
                format!("{tip_offset:?} has a NaN or infinite entry; every entry must be finite"),
            ));
        }
        chain.with_tool(tool)
    }

    /// An error about `field` of this chain.
    fn invalid(&self, field: &str, message: String) -> Error {
        Error::InvalidValue {
            name: format!(
                "robot `{}`, chain `{}` → `{}`: {field}",
                self.robot, self.base, self.tip
            ),
            message,
        }
    }

    /// The robot's name (in a URDF, the `<robot>`'s `name`).
    #[inline]
    #[must_use]
    pub fn robot(&self) -> &str {
        &self.robot
    }

    /// Base link: its frame is the world frame.
    #[inline]
    #[must_use]
    pub fn base(&self) -> &str {
        &self.base
    }

    /// Tip link.
    #[inline]
    #[must_use]
    pub fn tip(&self) -> &str {
        &self.tip
    }

    /// Moving joints from base to tip.
    #[inline]
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// From the last moving joint's frame to the tip link's frame.
    #[inline]
    #[must_use]
    pub fn tip_offset(&self) -> &Transform {
        &self.tip_offset
    }

    /// Tool point in the tip frame, metres.
    #[inline]
    #[must_use]
    pub fn tool(&self) -> [f64; 3] {
        self.tool
    }

    /// Number of moving joints.
    #[inline]
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Joint names, base to tip.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(Joint::name)
    }

    /// The index of a joint by name.
    ///
    /// # Errors
    /// [`Error::UnknownJoint`], listing the chain's joints.
    pub fn joint_index(&self, name: &str, context: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name() == name)
            .ok_or_else(|| Error::UnknownJoint {
                context: context.to_owned(),
                name: name.to_owned(),
                available: self.joint_names().collect::<Vec<_>>().join(", "),
            })
    }

    /// The index of the joint a file's column names, like
    /// [`Chain::joint_index`], but a missing joint is reported with the
    /// chain it was looked up in (robot, base, tip), since the fault may be
    /// the chain rather than the file.
    ///
    /// # Errors
    /// [`Error::NotInChain`], listing the chain's joints.
    pub fn file_joint_index(&self, name: &str, file: &str) -> Result<usize> {
        self.joint_index(name, file).map_err(|_| Error::NotInChain {
            context: file.to_owned(),
            name: name.to_owned(),
            available: self.joint_names().collect::<Vec<_>>().join(", "),
            chain: Box::new(crate::error::ChainName {
                robot: self.robot.clone(),
                base: self.base().to_owned(),
                tip: self.tip().to_owned(),
            }),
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
                joint: j.name().to_owned(),
                value,
                lower: j.lower(),
                upper: j.upper(),
            }),
        }
    }

    /// Replaces the tool point (metres, tip frame).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the chain, for a NaN or infinite
    /// coordinate.
    pub fn with_tool(mut self, tool: [f64; 3]) -> Result<Self> {
        if tool.iter().any(|v| !v.is_finite()) {
            return Err(self.invalid(
                "tool point",
                format!("{tool:?} has a NaN or infinite coordinate; give a point in metres"),
            ));
        }
        if tool.iter().any(|v| v.abs() > MAX_TOOL_M) {
            // 1e300 m was accepted and gave the search infinite costs.
            return Err(self.invalid(
                "tool point",
                format!(
                    "{tool:?} is more than {MAX_TOOL_M} m from the tip link on an axis; give the tool point in metres"
                ),
            ));
        }
        self.tool = tool;
        Ok(self)
    }
    /// The chain with new limits on the joints `limits` gives them for
    /// (`(lower, upper)` in the joint's units); the others keep theirs.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the joint, for limits
    /// [`Joint::new`] refuses.
    pub fn with_limits(mut self, limits: impl Fn(&str) -> Option<(f64, f64)>) -> Result<Self> {
        for joint in &mut self.joints {
            if let Some((lower, upper)) = limits(joint.name()) {
                *joint = Joint::new(
                    joint.name(),
                    joint.kind(),
                    joint.axis(),
                    *joint.origin(),
                    lower,
                    upper,
                    joint.velocity(),
                )?;
            }
        }
        Ok(self)
    }

    /// The first `k` joints, ending at the frame of joint `k - 1` (no tip
    /// offset, no tool): where that joint sits, for drawing the arm. A
    /// prefix of a valid chain is valid.
    pub(super) fn prefix(&self, k: usize) -> Self {
        Self {
            joints: self.joints[..k].to_vec(),
            tip_offset: Transform::IDENTITY,
            tool: [0.0; 3],
            ..self.clone()
        }
    }

    /// The chain with the tool point at the tip link's origin.
    pub(super) fn without_tool(&self) -> Self {
        Self {
            tool: [0.0; 3],
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::joint::tests::refusal;
    use crate::robot::{Axis, JointKind};

    fn chain(names: &[&str], tip_offset: Transform, tool: [f64; 3]) -> Result<Chain> {
        let z = Axis::from_vector([0.0, 0.0, 1.0]).unwrap();
        let joints = names
            .iter()
            .map(|n| {
                let (lower, upper, velocity) = (-1.0, 1.0, 1.0);
                Joint::new(
                    *n,
                    JointKind::Revolute,
                    z,
                    Transform::IDENTITY,
                    lower,
                    upper,
                    velocity,
                )
                .unwrap()
            })
            .collect();
        Chain::new("arm", "base", "hand", joints, tip_offset, tool)
    }

    #[test]
    fn chain_reads_back_what_it_was_given() {
        let offset = Transform {
            rotation: None,
            translation: [0.0, 0.0, 0.1],
        };
        let c = chain(&["a", "b"], offset, [0.0, 0.0, 0.2]).unwrap();
        assert_eq!((c.robot(), c.base(), c.tip()), ("arm", "base", "hand"));
        assert_eq!(c.joint_names().collect::<Vec<_>>(), ["a", "b"]);
        assert_eq!(c.joints().len(), c.dof());
        assert_eq!((*c.tip_offset(), c.tool()), (offset, [0.0, 0.0, 0.2]));
    }

    #[test]
    fn chain_refuses_duplicate_joint_names() {
        let r = chain(&["a", "b", "a"], Transform::IDENTITY, [0.0; 3]);
        let m = refusal(r, "robot `arm`, chain `base` → `hand`", "joints");
        assert!(m.contains("joint `a` appears more than once"), "{m}");
    }

    #[test]
    fn chain_refuses_a_non_finite_tool_point_or_tip_offset() {
        let at = "robot `arm`, chain `base` → `hand`";
        let bad = [0.0, f64::INFINITY, 0.0];
        refusal(chain(&["a"], Transform::IDENTITY, bad), at, "tool point");
        let c = chain(&["a"], Transform::IDENTITY, [0.0; 3]).unwrap();
        refusal(c.clone().with_tool([f64::NAN, 0.0, 0.0]), at, "tool point");
        // Once accepted, with infinite search costs.
        let m = refusal(c.clone().with_tool([1e300, 0.0, 0.0]), at, "tool point");
        assert!(m.contains("more than 100 m from the tip link"), "{m}");
        assert!(c.clone().with_tool([0.0, 0.0, -MAX_TOOL_M]).is_ok());
        assert_eq!(
            c.with_tool([1.0, 2.0, 3.0]).unwrap().tool(),
            [1.0, 2.0, 3.0]
        );
        let offset = Transform {
            rotation: None,
            translation: [f64::NAN; 3],
        };
        refusal(chain(&["a"], offset, [0.0; 3]), at, "tip offset");
    }
}
