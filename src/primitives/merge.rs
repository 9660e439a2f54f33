//! Several guided recordings, one library (issue 31).
//!
//! A person who guides the arm again, where a library could not reach,
//! makes a second recording; its primitives join the first's under the
//! same rule. [`segment_all`] cuts every recording at the same τ and
//! joins their segments into one list, in a stated order: the recordings
//! in the order given, each one's segments in time order. The selection
//! ([`select`](super::select), and ξ for a count,
//! [`xi_for_count`](super::xi_for_count)) then runs once over that list,
//! the paper's greedy rule unchanged: the same ξ for every recording, and
//! a segment of a later recording is kept only if its J to every primitive
//! kept so far, from any recording, is at least ξ. The library names its
//! recordings and each primitive's ([`super::library`]).
//!
//! Recordings that move other joints (names, order or number) or that were
//! sampled at another rate cannot share a library: their primitives would
//! not be comparable sample by sample.

use super::{MAX_SEGMENTS, Segments, segment};
use crate::error::{Error, Field, Result};
use crate::format::number;
use crate::guide::Guided;

/// How far two recordings' rates may differ, relatively: rounding only
/// (a rate measured from timestamps carries some).
const RATE_TOLERANCE: f64 = 1e-9;

/// A rate measured from a file's timestamps (49.99999999999996 Hz) as
/// messages show it: nine decimals at most.
fn shown(rate: f64) -> String {
    number((rate * 1e9).round() / 1e9)
}

/// Cuts every recording into relative segments of `tau` seconds and joins
/// them, the recordings in the order given (see the module docs); each
/// segment keeps its start in its own recording, and
/// [`Segments::recording`] says which.
///
/// # Errors
/// [`Error::InvalidValue`] for no recording; as [`segment`] for each
/// ([`Error::InvalidParameter`], and for more than [`MAX_SEGMENTS`]
/// segments in all);
/// [`Error::RecordingsDisagree`] naming the first recording whose joints or
/// rate differ from the first one's.
pub fn segment_all(guided: &[Guided], tau: f64) -> Result<Segments> {
    let Some(first) = guided.first() else {
        return Err(Error::InvalidValue {
            name: "guided recordings".into(),
            message: "none to cut: give at least one".into(),
        });
    };
    for g in &guided[1..] {
        if g.joints != first.joints {
            return Err(Error::RecordingsDisagree {
                source_name: g.source.clone(),
                first: first.source.clone(),
                differs: format!(
                    "moves the joints {}, but {} moves {} (record the same joints, or select the same columns of each)",
                    g.joints.join(","),
                    first.source,
                    first.joints.join(",")
                ),
            });
        }
        if (g.rate - first.rate).abs() > RATE_TOLERANCE * first.rate {
            return Err(Error::RecordingsDisagree {
                source_name: g.source.clone(),
                first: first.source.clone(),
                differs: format!(
                    "is sampled at {} Hz, but {} at {} Hz (resample them to one rate)",
                    shown(g.rate),
                    first.source,
                    shown(first.rate)
                ),
            });
        }
    }
    let mut all = segment(first, tau)?;
    for (r, g) in guided.iter().enumerate().skip(1) {
        let s = segment(g, tau)?;
        all.starts.extend_from_slice(&s.starts);
        all.data.extend_from_slice(&s.data);
        all.recording.extend(std::iter::repeat_n(r, s.len()));
        all.recordings.push(g.source.clone());
    }
    if all.len() > MAX_SEGMENTS {
        return Err(Error::InvalidParameter {
            field: Field::Tau,
            message: format!(
                "{tau} s over {} recordings makes {} segments; at most {MAX_SEGMENTS} are supported (use a longer segment, or fewer recordings)",
                guided.len(),
                all.len()
            ),
        });
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{library, select, xi_for_count};
    use crate::robot;
    use crate::series::{ReadOptions, read};

    /// A fixture recording, read as `cgda primitives` reads it.
    fn fixture(name: &str) -> Guided {
        let path = format!("{}/tests/fixtures/merge/{name}", env!("CARGO_MANIFEST_DIR"));
        let series = read(std::path::Path::new(&path), &ReadOptions::default()).unwrap();
        let (g, warnings) =
            Guided::from_series(&series, &robot::teo(), crate::guide::ReadOptions::default())
                .unwrap();
        assert!(warnings.is_empty());
        g
    }

    /// The golden selection of `tools/merge_primitives.py` (NumPy, from the
    /// CSV files alone): for each count, the largest ξ that keeps it over
    /// the union of the two recordings' segments, and the kept segments as
    /// (recording, segment in it).
    #[test]
    fn one_xi_over_two_recordings_matches_numpy() {
        let a = fixture("guided-a.csv");
        let b = fixture("guided-b.csv");
        let all = segment_all(&[a.clone(), b.clone()], 0.5).unwrap();
        assert_eq!(
            all.len(),
            segment(&a, 0.5).unwrap().len() + segment(&b, 0.5).unwrap().len()
        );
        let golden = std::fs::read_to_string(format!(
            "{}/tests/fixtures/merge/golden.csv",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let mut checked = 0;
        for line in golden.lines().filter(|l| !l.starts_with('#')).skip(1) {
            // count,xi_rad,kept ("r:s r:s ...")
            let cells: Vec<&str> = line.split(',').collect();
            let count: usize = cells[0].parse().unwrap();
            let xi: f64 = cells[1].parse().unwrap();
            let kept: Vec<(usize, usize)> = cells[2]
                .split(' ')
                .map(|p| {
                    let (r, s) = p.split_once(':').unwrap();
                    (r.parse().unwrap(), s.parse().unwrap())
                })
                .collect();
            let choice = xi_for_count(&all, count).unwrap();
            assert!(
                (choice.xi - xi).abs() <= 1e-9 * xi,
                "count {count}: ξ {} against NumPy's {xi}",
                choice.xi
            );
            let lib = library(&all, choice.xi, "a+b").unwrap();
            assert_eq!(lib.sources(), [a.source.clone(), b.source.clone()]);
            let got: Vec<(usize, usize)> = lib
                .primitives()
                .iter()
                .map(|p| (p.source.unwrap(), p.segment))
                .collect();
            assert_eq!(got, kept, "count {count}");
            // Each primitive is its recording's segment, and starts there.
            for p in lib.primitives() {
                let g = [&a, &b][p.source.unwrap()];
                let k = (p.start_s * g.rate).round() as usize;
                assert_eq!(k, p.segment * 25);
                for (i, row) in p.samples.iter().enumerate() {
                    for (j, v) in row.iter().enumerate() {
                        let want = g.sample(k + i)[j] - g.sample(k)[j];
                        assert!((v - want).abs() < 1e-12);
                    }
                }
            }
            checked += 1;
        }
        assert!(checked >= 3, "{checked} golden rows");
        // Both recordings contribute at the golden counts' ξ, and the
        // selection is the plain one over the joined list.
        let kept = select(&all, xi_for_count(&all, 20).unwrap().xi);
        assert!(kept.iter().any(|&s| all.recording[s] == 0));
        assert!(kept.iter().any(|&s| all.recording[s] == 1));
    }

    #[test]
    fn the_library_file_records_each_primitives_recording() {
        let a = fixture("guided-a.csv");
        let b = fixture("guided-b.csv");
        let all = segment_all(&[a.clone(), b], 0.5).unwrap();
        let lib = library(&all, xi_for_count(&all, 10).unwrap().xi, "a+b")
            .unwrap()
            .with_reversed()
            .with_hold();
        let json = crate::format::VersionedFile::to_json(&lib);
        assert!(json.starts_with("{\n  \"format\": 2,"), "{json}");
        let back: crate::primitives::Library =
            crate::format::VersionedFile::from_json(&json, "lib.json").unwrap();
        assert_eq!(back, lib);
        // One recording: format 1, no `sources`, as before.
        let single = library(&segment(&a, 0.5).unwrap(), 1.0, &a.source).unwrap();
        let json1 = crate::format::VersionedFile::to_json(&single);
        assert!(json1.starts_with("{\n  \"format\": 1,") && !json1.contains("\"source\": 0"));
        assert!(!json1.contains("sources"));
        // A primitive naming a recording the library lacks is refused.
        let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
        v["primitives"][0]["source"] = 5.into();
        let e = <crate::primitives::Library as crate::format::VersionedFile>::from_json(
            &v.to_string(),
            "lib.json",
        )
        .unwrap_err();
        assert!(e.to_string().contains("primitives[0].source is 5"), "{e}");
        let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
        v["format"] = 1.into();
        let e = <crate::primitives::Library as crate::format::VersionedFile>::from_json(
            &v.to_string(),
            "lib.json",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("a format 1 library has one recording"),
            "{e}"
        );
    }

    #[test]
    fn recordings_of_other_joints_or_rates_are_refused_by_name() {
        let a = fixture("guided-a.csv");
        let mut b = fixture("guided-b.csv");
        b.rate = 25.0;
        let e = segment_all(&[a.clone(), b], 0.5).unwrap_err();
        assert!(matches!(e, Error::RecordingsDisagree { .. }), "{e}");
        let text = e.to_string();
        assert!(
            text.contains("is sampled at 25 Hz") && text.contains("50 Hz"),
            "{text}"
        );
        let mut c = fixture("guided-b.csv");
        c.source = "c.csv".into();
        c.joints.swap(0, 1);
        let e = segment_all(&[a, c], 0.5).unwrap_err().to_string();
        assert!(e.starts_with("c.csv: moves the joints"), "{e}");
        assert!(segment_all(&[], 0.5).is_err());
    }
}
