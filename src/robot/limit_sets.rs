//! Named joint-limit sets of a preset, selectable by a scene.
//!
//! A robot's joint limits can come from more than one source: TEO's come
//! from its motor drivers' configuration and from a simulation model
//! (`models/teo-limits.toml` gives both, with their sources). A preset
//! names the file and its default set; a scene picks another with
//! `[robot] limits = "NAME"`, and every stage that reads the chain's
//! limits (the search's joint-limit check, timing, IK, the simulated
//! guide) then sees that set, since it replaces the chain's own.
//!
//! The file: a `format` version and one table per set, joint name →
//! `[lower, upper]` in degrees. A set may name only joints the preset has;
//! a chain's joints it does not name keep the URDF's limits.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::Chain;
use crate::error::{Error, Result};

/// Limit-set file format version.
pub const FORMAT: u32 = 1;

/// The limit sets of one file, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSets {
    sets: BTreeMap<String, BTreeMap<String, [f64; 2]>>,
}

#[derive(Deserialize)]
struct RawFile {
    format: u32,
    #[serde(flatten)]
    sets: BTreeMap<String, BTreeMap<String, [f64; 2]>>,
}

impl LimitSets {
    /// Parses a limit-set file; `source_name` names it in errors.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming the file, for another format, a
    /// set's value that is not `[lower, upper]` in degrees, or a range
    /// with `lower > upper` or a non-finite bound.
    pub fn parse(text: &str, source_name: &str) -> Result<Self> {
        let bad = |message: String| Error::InvalidValue {
            name: source_name.to_owned(),
            message,
        };
        let raw: RawFile =
            toml::from_str(text).map_err(|e| bad(format!("not a valid limit-set file: {e}")))?;
        if raw.format != FORMAT {
            return Err(bad(format!(
                "format {} is not the supported {FORMAT}",
                raw.format
            )));
        }
        for (set, joints) in &raw.sets {
            for (joint, &[lo, hi]) in joints {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(bad(format!(
                        "[{set}] {joint} = [{lo}, {hi}]: give [lower, upper] in degrees, finite, lower ≤ upper"
                    )));
                }
            }
        }
        Ok(Self { sets: raw.sets })
    }

    /// The sets' names, comma-separated, in the file's (sorted) order.
    #[must_use]
    pub fn names(&self) -> String {
        self.sets.keys().cloned().collect::<Vec<_>>().join(", ")
    }

    /// The set called `name`: joint → `[lower, upper]` in degrees.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&BTreeMap<String, [f64; 2]>> {
        self.sets.get(name)
    }

    /// `chain` with the limits of the set `name` on every joint the set
    /// names. `file` and `key` say where the set is listed and where it was
    /// asked for, for the error.
    ///
    /// # Errors
    /// [`Error::UnknownLimitSet`] listing the sets there are;
    /// [`Error::InvalidValue`] for a set that names a joint the chain's
    /// robot does not have (`all_joints`: every joint of the robot, so a
    /// shorter chain's missing joints are not a fault).
    pub fn apply(
        &self,
        chain: Chain,
        name: &str,
        (file, key): (&str, &str),
        all_joints: &[&str],
    ) -> Result<Chain> {
        let set = self.get(name).ok_or_else(|| Error::UnknownLimitSet {
            file: file.to_owned(),
            key: key.to_owned(),
            name: name.to_owned(),
            available: self.names(),
        })?;
        if let Some(joint) = set.keys().find(|j| !all_joints.contains(&j.as_str())) {
            return Err(Error::InvalidValue {
                name: format!("{file}: [{name}]"),
                message: format!(
                    "joint `{joint}` is not one of the robot's joints ({})",
                    all_joints.join(", ")
                ),
            });
        }
        chain.with_limits(|joint| {
            set.get(joint)
                .map(|&[lo, hi]| (lo.to_radians(), hi.to_radians()))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::preset::TEO;

    fn teo_sets() -> LimitSets {
        LimitSets::parse(TEO.limits.unwrap().1, "teo-limits.toml").unwrap()
    }

    #[test]
    fn the_default_set_leaves_the_presets_limits_as_they_are() {
        let chain = TEO.chain(None, None, None).unwrap();
        let names: Vec<&str> = chain.joint_names().collect();
        let same = teo_sets()
            .apply(chain.clone(), "drives", ("f", "k"), &names)
            .unwrap();
        for (a, b) in chain.joints().iter().zip(same.joints()) {
            // The file rounds to 0.1°.
            assert!((a.lower() - b.lower()).abs() < 0.051_f64.to_radians());
            assert!((a.upper() - b.upper()).abs() < 0.051_f64.to_radians());
        }
    }

    #[test]
    fn an_unknown_set_names_the_file_the_key_and_the_sets() {
        let chain = TEO.chain(None, None, None).unwrap();
        let e = teo_sets()
            .apply(
                chain,
                "soft",
                ("models/teo-limits.toml", "[robot] limits"),
                &[],
            )
            .unwrap_err()
            .to_string();
        for part in [
            "soft",
            "models/teo-limits.toml",
            "[robot] limits",
            "bullet_hard, drives",
        ] {
            assert!(e.contains(part), "{part}: {e}");
        }
    }

    #[test]
    fn bad_files_are_refused_naming_the_set_and_joint() {
        let e = LimitSets::parse("format = 1\n[a]\nJ = [2.0, 1.0]\n", "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.toml") && e.contains("[a] J"), "{e}");
        let e = LimitSets::parse("format = 2\n", "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("format 2"), "{e}");
        let chain = TEO.chain(None, None, None).unwrap();
        let sets = LimitSets::parse("format = 1\n[a]\nNoSuch = [1.0, 2.0]\n", "x.toml").unwrap();
        let e = sets
            .apply(chain, "a", ("x.toml", "k"), &["FrontalRightShoulder"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("NoSuch") && e.contains("FrontalRightShoulder"),
            "{e}"
        );
    }
}
