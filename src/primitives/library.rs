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
    /// Index of its source segment, in its recording.
    pub segment: usize,
    /// Start time of the source segment in its recording, seconds.
    pub start_s: f64,
    /// Issue 31: the recording it was cut from, an index into the
    /// library's `sources`, in a library of several recordings (format 2);
    /// absent in a library of one recording, and for a hold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<usize>,
    /// Relative joint offsets, one row per sample, radians; the first row
    /// is zero.
    pub samples: Vec<Vec<f64>>,
    /// How it was made from the extracted ones, if it was (beyond the
    /// paper, see [`Library::with_reversed`] and [`Library::with_hold`]);
    /// absent for an extracted primitive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derived: Option<Derivation>,
}

/// How a derived primitive was made (the library file's `derived`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Derivation {
    /// Primitive `of`, an extracted one, played backwards: sample k is its
    /// sample m−k minus its last, so it undoes `of`'s motion along the same
    /// path. A guided motion played backwards is as much a motion the arm
    /// can make.
    Reversed {
        /// The id of the primitive reversed.
        of: usize,
    },
    /// The arm held still for τ: every sample zero. Lets the search wait
    /// where the reference does not move, instead of being forced to move.
    Hold,
}

/// `samples` played backwards, relative to the new start: row k is row
/// m−k minus row m.
fn reversed(samples: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let last = &samples[samples.len() - 1];
    samples
        .iter()
        .rev()
        .map(|row| row.iter().zip(last).map(|(v, l)| v - l).collect())
        .collect()
}

/// Issue 31: a library of several recordings names at least two, and
/// every primitive but a hold names one of them (a reversed copy its
/// original's); a library of one names none.
fn check_sources(parts: &LibraryParts, source_name: &str) -> Result<()> {
    let bad = |message: String| format::invalid(source_name, message);
    let n = parts.sources.len();
    if n == 1 {
        return Err(bad(
            "sources names one recording: a library of one recording has no `sources` (its `source` names it)".into(),
        ));
    }
    for (i, p) in parts.primitives.iter().enumerate() {
        let wanted = match p.derived {
            Some(Derivation::Hold) => None,
            Some(Derivation::Reversed { of }) => parts.primitives.get(of).and_then(|q| q.source),
            None => p.source,
        };
        match p.source {
            Some(s) if n == 0 => {
                return Err(bad(format!(
                    "primitives[{i}].source is {s}, but the library has no `sources`"
                )));
            }
            Some(s) if s >= n => {
                return Err(bad(format!(
                    "primitives[{i}].source is {s}: `sources` has {n} recordings (0 to {})",
                    n - 1
                )));
            }
            None if n > 0 && !matches!(p.derived, Some(Derivation::Hold)) => {
                return Err(bad(format!(
                    "primitives[{i}] has no `source`: in a library of several recordings each primitive names its own"
                )));
            }
            _ if p.source != wanted && n > 0 => {
                return Err(bad(format!(
                    "primitives[{i}].source is {:?}: a reversed copy's is its original's, a hold has none",
                    p.source
                )));
            }
            _ => {}
        }
    }
    Ok(())
}

/// The fields of a primitive library, unchecked: what [`Library::new`]
/// checks, and what follows `format` in the library file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LibraryParts {
    /// The guided trajectory it came from (for several, their names
    /// joined by `+`).
    pub source: String,
    /// Issue 31: the guided recordings it was cut from, in the order their
    /// segments were selected, when there are several (format 2); empty
    /// (and not written) for one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sources: Vec<String>,
    /// Segment length τ, seconds.
    pub tau_s: f64,
    /// Sampling rate, Hz.
    pub rate_hz: f64,
    /// The joints the primitives move, in column order.
    pub joints: Vec<String>,
    /// Selection threshold ξ, radians.
    pub xi_rad: f64,
    /// Number of segments considered (of every recording).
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
    /// 2 (issue 31): a library of several recordings, with `sources` and
    /// each primitive's `source`. A library of one recording has neither
    /// and is still written as format 1, byte for byte as before, so that
    /// every earlier reader reads it; an earlier reader refuses a format 2
    /// file by its number rather than take its segment indices and start
    /// times for one recording's.
    const FORMAT: u32 = 2;
    const WHAT: &'static str = "primitive library";
    type Body = LibraryParts;

    fn body(&self) -> &LibraryParts {
        &self.parts
    }

    fn from_body(body: LibraryParts, source_name: &str) -> Result<Self> {
        Self::new(body, source_name)
    }

    fn to_json(&self) -> String {
        let format = if self.parts.sources.is_empty() {
            1
        } else {
            Self::FORMAT
        };
        format::versioned_json(format, &self.parts)
    }

    /// Format 1: the same fields, without `sources` (refused if there).
    fn from_older(format: u32, text: &str, source_name: &str) -> Option<Result<Self>> {
        (format == 1).then(|| {
            let parts: LibraryParts = serde_json::from_str(text).map_err(|e| {
                format::invalid(source_name, format!("not a valid primitive library: {e}"))
            })?;
            if !parts.sources.is_empty() {
                return Err(format::invalid(
                    source_name,
                    "sources: a format 1 library has one recording; a library of several is format 2".into(),
                ));
            }
            Self::new(parts, source_name)
        })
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
        check_sources(&parts, source_name)?;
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
            match p.derived {
                Some(Derivation::Hold) if p.samples.iter().flatten().any(|v| *v != 0.0) => {
                    return Err(at(
                        ".samples: a hold primitive (derived.kind = \"hold\") is all zeros",
                    ));
                }
                None | Some(Derivation::Hold) => {}
                Some(Derivation::Reversed { of }) => {
                    let source = parts.primitives[..i]
                        .get(of)
                        .filter(|q| q.derived.is_none())
                        .ok_or_else(|| {
                            at(&format!(
                                ".derived.of is {of}: it names an extracted primitive before this one"
                            ))
                        })?;
                    if reversed(&source.samples) != p.samples {
                        return Err(at(&format!(
                            ".samples are not primitives[{of}] played backwards, as derived says"
                        )));
                    }
                }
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

    /// The recordings it was cut from, when there are several (empty for
    /// one: [`source`](Self::source) names it); a primitive's
    /// [`Primitive::source`] indexes them.
    #[must_use]
    pub fn sources(&self) -> &[String] {
        &self.parts.sources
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

    /// The library with a time-reversed copy of each extracted primitive
    /// appended, in id order, marked [`Derivation::Reversed`] (beyond the
    /// paper: its libraries hold extracted primitives only). A library that
    /// already has them is returned unchanged.
    #[must_use]
    pub fn with_reversed(mut self) -> Self {
        let p = &self.parts.primitives;
        if p.iter()
            .any(|q| matches!(q.derived, Some(Derivation::Reversed { .. })))
        {
            return self;
        }
        let copies: Vec<Primitive> = p
            .iter()
            .filter(|q| q.derived.is_none())
            .enumerate()
            .map(|(k, q)| Primitive {
                id: p.len() + k,
                segment: q.segment,
                start_s: q.start_s,
                source: q.source,
                samples: reversed(&q.samples),
                derived: Some(Derivation::Reversed { of: q.id }),
            })
            .collect();
        self.parts.primitives.extend(copies);
        self
    }

    /// The library with a hold primitive appended (all zeros, τ long),
    /// marked [`Derivation::Hold`] (beyond the paper). A library that
    /// already has one is returned unchanged.
    #[must_use]
    pub fn with_hold(mut self) -> Self {
        let p = &self.parts.primitives;
        if p.iter().any(|q| q.derived == Some(Derivation::Hold)) {
            return self;
        }
        let hold = Primitive {
            id: p.len(),
            segment: p[0].segment,
            start_s: p[0].start_s,
            source: None,
            samples: vec![vec![0.0; self.parts.joints.len()]; p[0].samples.len()],
            derived: Some(Derivation::Hold),
        };
        self.parts.primitives.push(hold);
        self
    }

    /// How many primitives were extracted, not derived.
    #[must_use]
    pub fn extracted(&self) -> usize {
        self.parts
            .primitives
            .iter()
            .filter(|q| q.derived.is_none())
            .count()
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
            (|v| v["format"] = json!(3), "primitive library format 3"),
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

    #[test]
    fn reversed_copies_undo_their_source_and_are_checked() {
        let lib = extracted();
        let n = lib.len();
        let both = lib.clone().with_reversed();
        assert_eq!(both.len(), 2 * n);
        assert_eq!(both.extracted(), n);
        assert_eq!(both.clone().with_reversed(), both, "added once");
        for (p, r) in both.primitives()[..n].iter().zip(&both.primitives()[n..]) {
            assert_eq!(r.derived, Some(Derivation::Reversed { of: p.id }));
            assert_eq!(r.segment, p.segment);
            // Played after its source, the copy brings the joints back along
            // the same samples: source end + copy's k-th = source's (m−k)-th.
            let m = p.samples.len() - 1;
            for (k, row) in r.samples.iter().enumerate() {
                for (j, v) in row.iter().enumerate() {
                    let back = p.samples[m][j] + v;
                    assert!((back - p.samples[m - k][j]).abs() < 1e-15, "{back}");
                }
            }
        }
        // The file keeps the mark, and extracted primitives have none.
        let json = both.to_json();
        assert!(json.contains("\"kind\": \"reversed\""), "{json}");
        assert_eq!(Library::from_json(&json, "lib.json").unwrap(), both);
        assert!(!lib.to_json().contains("derived"));
        // A copy that is not its source reversed, or names a later or
        // derived primitive, is refused with the field.
        let tampered = edited(&json, |v| v["primitives"][n]["samples"][1][0] = 0.5.into());
        let e = Library::from_json(&tampered, "lib.json").unwrap_err();
        assert!(
            e.to_string().contains(&format!(
                "primitives[{n}].samples are not primitives[0] played backwards"
            )),
            "{e}"
        );
        for of in [n, n + 1, 10 * n] {
            let bad = edited(&json, |v| v["primitives"][n]["derived"]["of"] = of.into());
            let e = Library::from_json(&bad, "lib.json").unwrap_err();
            assert!(
                e.to_string()
                    .contains(&format!("primitives[{n}].derived.of is {of}")),
                "{e}"
            );
        }
        let bad = edited(&json, |v| {
            v["primitives"][n]["derived"]["kind"] = "mirror".into();
        });
        assert!(Library::from_json(&bad, "lib.json").is_err());
    }

    #[test]
    fn a_hold_keeps_the_arm_still_and_is_checked() {
        let lib = extracted().with_hold();
        let hold = lib.primitives().last().unwrap();
        assert_eq!(hold.derived, Some(Derivation::Hold));
        assert_eq!(hold.samples.len(), lib.samples());
        assert!(hold.samples.iter().flatten().all(|v| *v == 0.0));
        assert_eq!(lib.clone().with_hold(), lib, "added once");
        assert_eq!(lib.extracted(), lib.len() - 1);
        // Reversing after a hold copies the extracted ones only.
        let both = lib.clone().with_reversed();
        assert_eq!(both.len(), 2 * lib.len() - 1);
        let json = lib.to_json();
        let k = lib.len() - 1;
        let moved = edited(&json, |v| v["primitives"][k]["samples"][2][1] = 0.01.into());
        let e = Library::from_json(&moved, "lib.json").unwrap_err();
        assert!(
            e.to_string()
                .contains(&format!("primitives[{k}].samples: a hold primitive")),
            "{e}"
        );
    }
}
