//! Joint speed and acceleration limits: where they come from.
//!
//! - **Speed**: the URDF's `<limit velocity>` (TEO: 30 deg/s for every
//!   joint). A scene or task may declare a lower one; never a higher.
//! - **Acceleration**: URDF has none. In order of precedence: the task's
//!   `[limits]`, the scene's `[limits]`, the robot preset's stated
//!   assumption, and otherwise the fastest the guided recording itself
//!   accelerated any joint (the largest second difference within the
//!   library's primitives): the guide moved the arm that way, so the arm
//!   can; it is no more than that because nothing else is known.
//!
//! A `[limits]` section, in a scene or a task:
//!
//! ```toml
//! [limits]
//! acceleration_deg_s2 = 100.0       # every joint; or one per joint:
//! # acceleration_deg_s2 = { FrontalRightElbow = 60.0 }
//! velocity_deg_s = 20.0             # optional, below the URDF's
//! ```
//!
//! Values are degrees per second (squared) for revolute and continuous
//! joints, millimetres per second (squared) for prismatic ones. A table
//! names some joints; the others take the next source's value.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::Limits;
use crate::error::{Error, Field, Result};
use crate::primitives::Library;
use crate::robot::{Chain, JointKind, Preset};

/// A declared limit: one value for every joint, or some joints' values.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same value for every joint.
    All(f64),
    /// Values by joint name.
    Each(BTreeMap<String, f64>),
}

/// A `[limits]` section.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitSpec {
    /// Speed limits below the URDF's, deg/s (mm/s for prismatic joints).
    pub velocity_deg_s: Option<PerJoint>,
    /// Acceleration limits, deg/s² (mm/s² for prismatic joints).
    pub acceleration_deg_s2: Option<PerJoint>,
}

impl LimitSpec {
    /// Checks the values are positive and finite and name the chain's
    /// joints; `section` names the section in messages (`teo-paint.toml:
    /// [limits]`).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the section and the field.
    pub fn check(&self, chain: &Chain, section: &str) -> Result<()> {
        let fields = [
            ("velocity_deg_s", &self.velocity_deg_s),
            ("acceleration_deg_s2", &self.acceleration_deg_s2),
        ];
        for (field, value) in fields {
            let bad = |message: String| Error::InvalidValue {
                name: format!("{section} {field}"),
                message,
            };
            let values: Vec<(Option<&str>, f64)> = match value {
                None => continue,
                Some(PerJoint::All(v)) => vec![(None, *v)],
                Some(PerJoint::Each(m)) => m.iter().map(|(k, v)| (Some(k.as_str()), *v)).collect(),
            };
            for (joint, v) in values {
                if let Some(joint) = joint
                    && chain.joint_names().all(|n| n != joint)
                {
                    return Err(bad(format!(
                        "no joint `{joint}` in the chain; its joints are: {}",
                        chain.joint_names().collect::<Vec<_>>().join(", ")
                    )));
                }
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(format!(
                        "{v} is not a limit; it must be positive and finite"
                    )));
                }
            }
        }
        Ok(())
    }
}

/// Where a joint's acceleration limit came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A `[limits]` section (its name, e.g. `task teo-paint`).
    Declared(String),
    /// The robot preset's stated assumption.
    Preset(&'static str),
    /// The library's own largest acceleration.
    Library,
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Declared(s) => write!(f, "declared in {s}"),
            Self::Preset(p) => write!(f, "the {p} preset's assumption"),
            Self::Library => f.write_str("the guided recording's largest (the library's)"),
        }
    }
}

/// Limits for every chain joint, and where each acceleration came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The limits, SI units, one per chain joint.
    pub limits: Limits,
    /// Per chain joint, where its acceleration limit came from.
    pub sources: Vec<Source>,
}

/// SI units per declared unit for a joint of `kind`.
fn unit(kind: JointKind) -> f64 {
    match kind {
        JointKind::Prismatic => 1e-3,
        _ => std::f64::consts::PI / 180.0,
    }
}

fn declared(spec: Option<&PerJoint>, joint: &str) -> Option<f64> {
    match spec? {
        PerJoint::All(v) => Some(*v),
        PerJoint::Each(m) => m.get(joint).copied(),
    }
}

/// The limits of `chain`'s joints from `specs` (named, highest precedence
/// first), the robot's `preset` and the `library`.
///
/// # Errors
/// [`Error::InvalidParameter`] when no acceleration is known for a joint
/// the library moves (a library that never accelerates and no declared
/// limit).
pub fn resolve(
    chain: &Chain,
    preset: Option<&Preset>,
    specs: &[(String, &LimitSpec)],
    library: &Library,
) -> Result<Resolved> {
    let library_peak = library_acceleration(library);
    let mut velocity = Vec::with_capacity(chain.dof());
    let mut acceleration = Vec::with_capacity(chain.dof());
    let mut sources = Vec::with_capacity(chain.dof());
    for joint in chain.joints() {
        let to_si = unit(joint.kind());
        let lower = specs
            .iter()
            .find_map(|(_, s)| declared(s.velocity_deg_s.as_ref(), joint.name()));
        velocity.push(lower.map_or(joint.velocity(), |v| joint.velocity().min(v * to_si)));
        let (a, source) = if let Some((name, a)) = specs.iter().find_map(|(name, s)| {
            declared(s.acceleration_deg_s2.as_ref(), joint.name()).map(|a| (name, a))
        }) {
            (a * to_si, Source::Declared(name.clone()))
        } else if let Some(a) = preset.and_then(|p| p.acceleration_deg_s2) {
            (a * to_si, Source::Preset(preset.map_or("", |p| p.name)))
        } else if library_peak > 0.0 {
            (library_peak, Source::Library)
        } else {
            return Err(Error::InvalidParameter {
                field: Field::Acceleration,
                message: format!(
                    "no acceleration limit for joint `{}`: the library never accelerates \
                     and none is declared; declare one in the scene's or task's [limits]",
                    joint.name()
                ),
            });
        };
        acceleration.push(a);
        sources.push(source);
    }
    Ok(Resolved {
        limits: Limits::new(velocity, acceleration)?,
        sources,
    })
}

/// The largest acceleration of any joint within the library's
/// primitives, by second differences at its rate (rad/s² or m/s²).
#[must_use]
pub fn library_acceleration(library: &Library) -> f64 {
    let (_, accel) = library_peaks(library);
    accel.into_iter().fold(0.0, f64::max)
}

/// Per library joint, the largest speed and acceleration within its
/// primitives, by differences at its rate.
#[must_use]
pub fn library_peaks(library: &Library) -> (Vec<f64>, Vec<f64>) {
    let dof = library.joints().len();
    let mut speed = vec![0.0; dof];
    let mut accel = vec![0.0; dof];
    let mut flat = Vec::new();
    for p in library.primitives() {
        flat.clear();
        flat.extend(p.samples.iter().flatten());
        super::peaks(&flat, dof, library.rate_hz(), &mut speed, &mut accel);
    }
    (speed, accel)
}

/// A joint that moves faster than its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Excess {
    /// The joint.
    pub joint: String,
    /// Its largest speed, rad/s (m/s).
    pub speed: f64,
    /// Its limit.
    pub limit: f64,
}

/// The joints of `names` whose `speeds` exceed `chain`'s speed limits.
#[must_use]
pub fn speeding(chain: &Chain, names: &[String], speeds: &[f64]) -> Vec<Excess> {
    names
        .iter()
        .zip(speeds)
        .filter_map(|(name, &speed)| {
            let joint = chain.joints().iter().find(|j| j.name() == name)?;
            (speed > joint.velocity()).then(|| Excess {
                joint: name.clone(),
                speed,
                limit: joint.velocity(),
            })
        })
        .collect()
}
