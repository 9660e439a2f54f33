//! The primitive library: the validated domain type behind the library
//! file.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::format::{self, VersionedFile, check_finite, check_number, check_positive};

/// One primitive of a library.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Primitive {
    /// 0-based id: its index in the library.
    pub id: usize,
    /// Index of its source segment.
    pub segment: usize,
    /// Start time of the source segment in the guided trajectory, seconds.
    pub start_s: f64,
    /// Relative joint offsets, one row per sample, radians; the first row
    /// is zero.
    pub samples: Vec<Vec<f64>>,
}

/// The fields of a primitive library, unchecked: what [`Library::new`]
/// checks, and what follows `format` in the library file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LibraryParts {
    /// The guided trajectory it came from.
    pub source: String,
    /// Segment length τ, seconds.
    pub tau_s: f64,
    /// Sampling rate, Hz.
    pub rate_hz: f64,
    /// The joints the primitives move, in column order.
    pub joints: Vec<String>,
    /// Selection threshold ξ, radians.
    pub xi_rad: f64,
    /// Number of segments considered.
    pub segments: usize,
    /// Smallest and largest J among the kept primitives' pairs (`null` for
    /// a single primitive).
    pub kept_j_range: Option<(f64, f64)>,
    /// The primitives.
    pub primitives: Vec<Primitive>,
}

/// A primitive library: the input of execution and search.
///
/// Always valid: at least one primitive; every primitive relative (its
/// first sample zero), with the same number of samples (at least 2), one
/// finite value per joint in each; a positive τ, rate and ξ; distinct
/// joints. Built by [`library`](fn@super::library) or
/// [`extract`](super::extract), checked by [`Library::new`], read by
/// [`VersionedFile::from_json`].
#[derive(Debug, Clone, PartialEq)]
pub struct Library {
    parts: LibraryParts,
}

impl VersionedFile for Library {
    const FORMAT: u32 = 1;
    const WHAT: &'static str = "primitive library";
    type Body = LibraryParts;

    fn body(&self) -> &LibraryParts {
        &self.parts
    }

    fn from_body(body: LibraryParts, source_name: &str) -> Result<Self> {
        Self::new(body, source_name)
    }
}

impl Library {
    /// Checks `parts` into a library; `source_name` names them in errors
    /// (the file they came from).
    ///
    /// # Errors
    /// [`Error::InvalidValue`](crate::Error::InvalidValue) naming
    /// `source_name` and the field at fault (see the type's docs for what
    /// is checked).
    pub fn new(parts: LibraryParts, source_name: &str) -> Result<Self> {
        let bad = |message: String| format::invalid(source_name, message);
        check_positive(source_name, "tau_s", parts.tau_s)?;
        check_positive(source_name, "rate_hz", parts.rate_hz)?;
        check_positive(source_name, "xi_rad", parts.xi_rad)?;
        if parts.joints.is_empty() {
            return Err(bad(
                "joints is empty: a library moves at least one joint".into()
            ));
        }
        for (j, name) in parts.joints.iter().enumerate() {
            if parts.joints[..j].contains(name) {
                return Err(bad(format!("joints[{j}]: `{name}` appears twice")));
            }
        }
        if let Some((lo, hi)) = parts.kept_j_range {
            check_finite(source_name, "kept_j_range", &[lo, hi])?;
        }
        let Some(first) = parts.primitives.first() else {
            return Err(bad(
                "primitives is empty: the library has no primitives".into()
            ));
        };
        let (d, m) = (parts.joints.len(), first.samples.len());
        for (i, p) in parts.primitives.iter().enumerate() {
            let at = |rest: &str| bad(format!("primitives[{i}]{rest}"));
            if p.id != i {
                return Err(at(&format!(".id is {}, should be {i}", p.id)));
            }
            check_number(source_name, &format!("primitives[{i}].start_s"), p.start_s)?;
            if p.samples.len() < 2 {
                return Err(at(&format!(
                    ".samples: needs at least 2 samples, got {}",
                    p.samples.len()
                )));
            }
            if p.samples.len() != m {
                return Err(at(&format!(
                    ".samples: {} samples, primitives[0] has {m}; every primitive has the same length",
                    p.samples.len()
                )));
            }
            for (k, sample) in p.samples.iter().enumerate() {
                let field = format!("primitives[{i}].samples[{k}]");
                if sample.len() != d {
                    return Err(bad(format!(
                        "{field} has {} values for {d} joints",
                        sample.len()
                    )));
                }
                check_finite(source_name, &field, sample)?;
            }
            if p.samples[0].iter().any(|v| *v != 0.0) {
                return Err(at(
                    ".samples[0] is not all zeros: a primitive is relative to its first sample",
                ));
            }
        }
        Ok(Self { parts })
    }

    /// The unchecked fields back, e.g. to change one and check again.
    #[must_use]
    pub fn into_parts(self) -> LibraryParts {
        self.parts
    }

    /// The guided trajectory it came from.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.parts.source
    }

    /// Segment length τ, seconds.
    #[must_use]
    pub fn tau_s(&self) -> f64 {
        self.parts.tau_s
    }

    /// Sampling rate, Hz.
    #[must_use]
    pub fn rate_hz(&self) -> f64 {
        self.parts.rate_hz
    }

    /// The joints the primitives move, in column order.
    #[must_use]
    pub fn joints(&self) -> &[String] {
        &self.parts.joints
    }

    /// Selection threshold ξ, radians.
    #[must_use]
    pub fn xi_rad(&self) -> f64 {
        self.parts.xi_rad
    }

    /// Number of segments considered.
    #[must_use]
    pub fn segments(&self) -> usize {
        self.parts.segments
    }

    /// Smallest and largest J among the kept primitives' pairs (none for a
    /// single primitive).
    #[must_use]
    pub fn kept_j_range(&self) -> Option<(f64, f64)> {
        self.parts.kept_j_range
    }

    /// The primitives, in id order.
    #[must_use]
    pub fn primitives(&self) -> &[Primitive] {
        &self.parts.primitives
    }

    /// Samples per primitive, the same for all.
    #[must_use]
    pub fn samples(&self) -> usize {
        self.parts.primitives[0].samples.len()
    }

    /// Number of primitives (at least one).
    #[must_use]
    pub fn len(&self) -> usize {
        self.parts.primitives.len()
    }

    /// Whether the library is empty: never, it is checked.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.parts.primitives.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use crate::guide::{SimulateOptions, simulate};
    use crate::primitives::extract;
    use crate::robot::{self, preset::TEO};

    /// A library of 0.5 s primitives from 20 s of simulated guidance of
    /// TEO's shoulder and elbow.
    fn extracted() -> Library {
        let options = SimulateOptions {
            duration: 20.0,
            seed: 3,
            ..SimulateOptions::for_preset(&TEO)
        };
        extract(&simulate(&robot::teo(), &options).unwrap(), 0.5, 1.0).unwrap()
    }

    /// `json` with `edit` applied to its parsed value.
    fn edited(json: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
        let mut value: serde_json::Value = serde_json::from_str(json).unwrap();
        edit(&mut value);
        serde_json::to_string_pretty(&value).unwrap()
    }

    #[test]
    fn library_file_round_trips_and_is_checked() {
        let lib = extracted();
        assert!(lib.len() > 1);
        let back = Library::from_json(&lib.to_json(), "lib.json").unwrap();
        assert_eq!(back, lib);
        let json = lib.to_json();
        let broken = edited(&json, |v| v["primitives"][1]["samples"][0][0] = 0.1.into());
        let e = Library::from_json(&broken, "lib.json").unwrap_err();
        assert!(e.to_string().contains("primitives[1]"), "{e}");
        let broken = edited(&json, |v| {
            v["primitives"][0]["samples"][3]
                .as_array_mut()
                .unwrap()
                .pop();
        });
        assert!(Library::from_json(&broken, "lib.json").is_err());
        assert!(Library::from_json("{\"format\": 9}", "lib.json").is_err());
    }

    #[test]
    fn bad_library_files_name_the_file_and_the_field() {
        use serde_json::{Value, json};
        type Edit = fn(&mut Value);
        let json = extracted().to_json();
        let cases: &[(Edit, &str)] = &[
            (|v| v["primitives"] = json!([]), "no primitives"),
            (|v| v["tau_s"] = json!(0.0), "tau_s must be a positive"),
            (|v| v["tau_s"] = json!(-0.5), "tau_s must be a positive"),
            (|v| v["rate_hz"] = json!(0), "rate_hz must be a positive"),
            (|v| v["xi_rad"] = json!(-1.0), "xi_rad must be a positive"),
            (|v| v["joints"] = json!([]), "joints is empty"),
            (
                |v| v["joints"][1] = v["joints"][0].clone(),
                "joints[1]: `FrontalRightShoulder` appears twice",
            ),
            (
                |v| v["primitives"][1]["id"] = json!(7),
                "primitives[1].id is 7",
            ),
            (
                |v| {
                    let p = v["primitives"][1]["samples"].as_array_mut().unwrap();
                    p.pop();
                },
                "primitives[1].samples: 25 samples, primitives[0] has 26",
            ),
            (
                |v| v["primitives"][0]["samples"] = json!([[0.0, 0.0, 0.0, 0.0]]),
                "primitives[0].samples: needs at least 2 samples",
            ),
            (
                |v| {
                    v["primitives"][1]["samples"][4]
                        .as_array_mut()
                        .unwrap()
                        .push(json!(0.0));
                },
                "primitives[1].samples[4] has 5 values for 4 joints",
            ),
            (
                |v| v["primitives"][1]["samples"][0][2] = json!(0.5),
                "primitives[1].samples[0] is not all zeros",
            ),
            // A mistyped field is serde's error, with the line and column.
            (
                |v| v["primitives"][0]["start_s"] = json!("soon"),
                "not a valid primitive library: invalid type: string \"soon\", expected f64 at line",
            ),
            (|v| v["format"] = json!(2), "primitive library format 2"),
        ];
        for (edit, needle) in cases {
            let text = edited(&json, edit);
            let e = Library::from_json(&text, "bad.json").unwrap_err();
            let message = e.to_string();
            assert!(
                matches!(e, Error::InvalidValue { .. })
                    && message.starts_with("bad.json: ")
                    && message.contains(needle),
                "{message} (wanted {needle})"
            );
        }
        // JSON has no NaN: a non-finite value only comes from code.
        let mut parts = Library::from_json(&json, "ok.json").unwrap().into_parts();
        parts.primitives[1].samples[3][2] = f64::NAN;
        let e = Library::new(parts.clone(), "built")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("built: ")
                && e.contains("primitives[1].samples[3][2] must be a finite number"),
            "{e}"
        );
        parts.primitives[1].samples[3][2] = 0.0;
        parts.kept_j_range = Some((0.5, f64::INFINITY));
        let e = Library::new(parts, "built").unwrap_err().to_string();
        assert!(e.contains("kept_j_range[1] must be a finite number"), "{e}");
    }
}
