//! Joints and their frames, checked when built.
//!
//! [`Axis::from_vector`] and [`Joint::new`] are the only ways to build an
//! axis and a joint, so every value of these types holds: a unit axis;
//! limits with `lower ≤ upper`, neither NaN; a positive speed limit
//! (`+inf` for none); a finite origin. Fields are private and read through
//! `#[inline]` accessors, which cost nothing in the kinematics' loops.

use crate::error::{Error, Result};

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

    /// Whether every entry (rotation and translation) is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.translation.iter().all(|v| v.is_finite())
            && self
                .rotation
                .is_none_or(|r| r.iter().flatten().all(|v| v.is_finite()))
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

/// A joint axis in the joint frame: always a unit vector.
///
/// [`Axis::from_vector`] is the only way to build one, so an `Axis` is
/// unit length by construction. Its direction is kept in a private enum
/// rather than public variants: a public `X { sign }` would also admit a
/// sign of `2.0`. Axis-aligned axes (the common case, and every TEO joint)
/// are told apart so the kinematics can rotate with four products instead
/// of a full Rodrigues formula.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis(Direction);

/// The direction of an [`Axis`]; private so that only
/// [`Axis::from_vector`] builds one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Direction {
    /// `±x`; `sign` is `1.0` or `-1.0`.
    X { sign: f64 },
    /// `±y`; `sign` is `1.0` or `-1.0`.
    Y { sign: f64 },
    /// `±z`; `sign` is `1.0` or `-1.0`.
    Z { sign: f64 },
    /// Any other unit vector.
    General([f64; 3]),
}

impl Axis {
    /// Normalizes `xyz` and recognizes axis-aligned directions. `None` for a
    /// zero (or non-finite) vector.
    #[must_use]
    pub fn from_vector(xyz: [f64; 3]) -> Option<Self> {
        if xyz.iter().any(|v| !v.is_finite()) {
            return None;
        }
        // Components so large that their squares overflow (1e200) are
        // scaled down first; the usual ones are divided by the norm as is.
        let mut xyz = xyz;
        let mut norm = xyz.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm.is_infinite() {
            let largest = xyz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            xyz = xyz.map(|v| v / largest);
            norm = xyz.iter().map(|v| v * v).sum::<f64>().sqrt();
        }
        if norm == 0.0 {
            return None;
        }
        let u = xyz.map(|v| v / norm);
        Some(Self(match u {
            [x, 0.0, 0.0] => Direction::X { sign: x.signum() },
            [0.0, y, 0.0] => Direction::Y { sign: y.signum() },
            [0.0, 0.0, z] => Direction::Z { sign: z.signum() },
            _ => Direction::General(u),
        }))
    }

    /// The unit vector.
    #[inline]
    #[must_use]
    pub fn vector(&self) -> [f64; 3] {
        match self.0 {
            Direction::X { sign } => [sign, 0.0, 0.0],
            Direction::Y { sign } => [0.0, sign, 0.0],
            Direction::Z { sign } => [0.0, 0.0, sign],
            Direction::General(u) => u,
        }
    }

    /// The direction, for the kinematics' per-axis loops.
    #[inline]
    pub(super) fn direction(self) -> Direction {
        self.0
    }
}

/// A moving joint of the chain: limits that form a range, a positive speed
/// limit and a finite origin, checked by [`Joint::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    name: String,
    kind: JointKind,
    axis: Axis,
    origin: Transform,
    lower: f64,
    upper: f64,
    velocity: f64,
}

impl Joint {
    /// A joint called `name` that moves as `kind` about or along `axis`.
    ///
    /// `origin` goes from the previous joint's frame (or the base) to this
    /// joint's frame at zero position. `lower` and `upper` are its limits
    /// (rad or m; infinite for none), `velocity` its maximum speed (rad/s
    /// or m/s; `+inf` for none).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the joint and the field, for a NaN
    /// limit, `lower > upper`, a range with no finite value (`lower = +inf`
    /// or `upper = -inf`), a velocity that is NaN, zero or negative, or an
    /// origin with a NaN or infinite entry.
    pub fn new(
        name: impl Into<String>,
        kind: JointKind,
        axis: Axis,
        origin: Transform,
        lower: f64,
        upper: f64,
        velocity: f64,
    ) -> Result<Self> {
        let name = name.into();
        let invalid = |field: &str, message: String| Error::InvalidValue {
            name: format!("joint `{name}`: {field}"),
            message,
        };
        if lower.is_nan() || upper.is_nan() {
            return Err(invalid(
                "limits",
                format!("[{lower}, {upper}] holds NaN; give numbers (infinite for no limit)"),
            ));
        }
        if lower > upper {
            return Err(invalid(
                "limits",
                format!(
                    "lower {lower} is above upper {upper}; the lower limit must not exceed the upper"
                ),
            ));
        }
        if lower == f64::INFINITY || upper == f64::NEG_INFINITY {
            return Err(invalid(
                "limits",
                format!("[{lower}, {upper}] admits no finite value"),
            ));
        }
        if velocity.is_nan() || velocity <= 0.0 {
            return Err(invalid(
                "velocity",
                format!(
                    "{velocity} is not a speed limit; it must be positive (infinite for no limit)"
                ),
            ));
        }
        if !origin.is_finite() {
            return Err(invalid(
                "origin",
                format!("{origin:?} has a NaN or infinite entry; every entry must be finite"),
            ));
        }
        Ok(Self {
            name,
            kind,
            axis,
            origin,
            lower,
            upper,
            velocity,
        })
    }

    /// The joint's name (in a URDF, its `name`).
    #[inline]
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// How it moves.
    #[inline]
    #[must_use]
    pub fn kind(&self) -> JointKind {
        self.kind
    }

    /// The axis in the joint frame.
    #[inline]
    #[must_use]
    pub fn axis(&self) -> Axis {
        self.axis
    }

    /// From the previous joint's frame (or the base) to this joint's frame
    /// at zero position, with any fixed joints in between folded in.
    #[inline]
    #[must_use]
    pub fn origin(&self) -> &Transform {
        &self.origin
    }

    /// Lower limit (rad or m); `-inf` for continuous joints.
    #[inline]
    #[must_use]
    pub fn lower(&self) -> f64 {
        self.lower
    }

    /// Upper limit (rad or m); `+inf` for continuous joints.
    #[inline]
    #[must_use]
    pub fn upper(&self) -> f64 {
        self.upper
    }

    /// Maximum speed (rad/s or m/s); `+inf` if not given.
    #[inline]
    #[must_use]
    pub fn velocity(&self) -> f64 {
        self.velocity
    }

    /// Whether `value` is finite and within `[lower, upper]`: an unlimited
    /// joint admits every finite value, and no joint NaN or an infinity.
    #[inline]
    #[must_use]
    pub fn admits(&self, value: f64) -> bool {
        value.is_finite() && value >= self.lower && value <= self.upper
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    #[test]
    fn axis_recognition() {
        assert_eq!(
            Axis::from_vector([0.0, 0.0, -2.0]),
            Some(Axis(Direction::Z { sign: -1.0 }))
        );
        assert_eq!(
            Axis::from_vector([0.0, 3.0, 0.0]),
            Some(Axis(Direction::Y { sign: 1.0 }))
        );
        assert!(matches!(
            Axis::from_vector([1.0, 1.0, 0.0]),
            Some(Axis(Direction::General(_)))
        ));
        assert_eq!(Axis::from_vector([0.0; 3]), None);
        assert_eq!(Axis::from_vector([f64::NAN, 0.0, 1.0]), None);
        assert_eq!(Axis::from_vector([0.0, f64::INFINITY, 0.0]), None);
        // Squares that overflow are no zero axis.
        assert_eq!(
            Axis::from_vector([0.0, 0.0, 1e200]),
            Some(Axis(Direction::Z { sign: 1.0 }))
        );
        let Some(Axis(Direction::General(u))) = Axis::from_vector([1e200, -1e200, 0.0]) else {
            panic!("a general axis");
        };
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((u[0] - h).abs() < 1e-15 && (u[1] + h).abs() < 1e-15 && u[2] == 0.0);
    }

    /// A revolute joint `elbow` about z with these limits.
    fn joint(lower: f64, upper: f64, velocity: f64) -> Result<Joint> {
        Joint::new(
            "elbow",
            JointKind::Revolute,
            Axis::from_vector([0.0, 0.0, 1.0]).unwrap(),
            Transform::IDENTITY,
            lower,
            upper,
            velocity,
        )
    }

    /// The error's name and message, checking it names the joint or chain
    /// and no command-line flag.
    pub(in crate::robot) fn refusal(
        r: Result<impl std::fmt::Debug>,
        names: &str,
        field: &str,
    ) -> String {
        let e = r.unwrap_err();
        let Error::InvalidValue { name, message } = &e else {
            panic!("not InvalidValue: {e}");
        };
        assert!(name.contains(names) && name.contains(field), "{e}");
        assert!(!e.to_string().contains("--"), "{e}");
        message.clone()
    }

    #[test]
    fn joint_accepts_limits_in_order_and_no_limits() {
        let j = joint(-1.0, 1.0, 2.0).unwrap();
        assert_eq!((j.name(), j.kind()), ("elbow", JointKind::Revolute));
        assert_eq!((j.lower(), j.upper(), j.velocity()), (-1.0, 1.0, 2.0));
        assert_eq!(j.axis().vector(), [0.0, 0.0, 1.0]);
        assert!(j.admits(1.0) && !j.admits(1.5));
        assert!(joint(0.5, 0.5, 1.0).is_ok());
        let free = joint(f64::NEG_INFINITY, f64::INFINITY, f64::INFINITY).unwrap();
        assert!(free.admits(1e9) && free.admits(-f64::MAX));
        assert!(!free.admits(f64::INFINITY) && !free.admits(f64::NAN));
    }

    #[test]
    fn joint_refuses_lower_above_upper() {
        let m = refusal(joint(1.0, -1.0, 1.0), "joint `elbow`", "limits");
        assert!(m.contains("lower 1 is above upper -1"), "{m}");
    }

    #[test]
    fn joint_refuses_nan_limits() {
        for (lo, hi) in [(f64::NAN, 1.0), (-1.0, f64::NAN), (f64::NAN, f64::NAN)] {
            let m = refusal(joint(lo, hi, 1.0), "joint `elbow`", "limits");
            assert!(m.contains("NaN"), "{m}");
        }
    }

    #[test]
    fn joint_refuses_a_range_with_no_finite_value() {
        for (lo, hi) in [
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ] {
            refusal(joint(lo, hi, 1.0), "joint `elbow`", "limits");
        }
    }

    #[test]
    fn joint_refuses_a_velocity_that_is_not_positive() {
        for v in [0.0, -0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
            let m = refusal(joint(-1.0, 1.0, v), "joint `elbow`", "velocity");
            assert!(m.contains("positive"), "{v}: {m}");
        }
    }

    #[test]
    fn joint_refuses_a_non_finite_origin() {
        let axis = Axis::from_vector([1.0, 0.0, 0.0]).unwrap();
        let shifted = Transform {
            rotation: None,
            translation: [0.0, f64::NAN, 0.0],
        };
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        r[2][1] = f64::INFINITY;
        let turned = Transform {
            rotation: Some(r),
            translation: [0.0; 3],
        };
        for origin in [shifted, turned] {
            let j = Joint::new("wrist", JointKind::Revolute, axis, origin, -1.0, 1.0, 1.0);
            refusal(j, "joint `wrist`", "origin");
        }
    }
}
