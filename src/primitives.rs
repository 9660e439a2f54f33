//! Stage 2: guided motor primitives (GMP).
//!
//! ## Algorithm (the paper's, exactly)
//! 1. **Segmentation.** The uniform guided trajectory is cut into
//!    consecutive, non-overlapping segments of τ seconds: each holds
//!    m = τ·rate + 1 samples and shares its last sample with the next
//!    segment's first. A tail shorter than τ is dropped. τ must be a whole
//!    number of sample periods: we refuse one that is not (at 12.5 Hz,
//!    0.5 s is 6.25 periods) and name the nearest that are (0.48 s and
//!    0.56 s), rather than silently cut segments of another length than
//!    the one reported.
//! 2. **Relative.** Each segment minus its first sample, so every
//!    primitive starts at the origin of joint space and keeps its shape.
//! 3. **Discrepancy.** J(a, b) = Σ_k ‖a_k − b_k‖₂ over time-aligned samples,
//!    in joint space (radians).
//! 4. **Selection.** In time order: the first segment is kept; each later
//!    one is kept if J ≥ ξ against every primitive kept so far, and
//!    discarded otherwise.
//!
//! ## Choosing ξ for a count
//! The count is **not** monotone in ξ: the selection is greedy, so a larger
//! ξ can discard a segment that would have blocked two others. But the
//! outcome of every comparison J ≥ ξ only changes when ξ crosses a pairwise
//! J value, so the count is constant on each interval (v_i, v_{i+1}] between
//! consecutive distinct pairwise values, and [`xi_for_count`] evaluates it
//! exactly at each v_{i+1}: the largest ξ of its interval. For a count of
//! one, every ξ above the largest J works; we report the next float above
//! it.
//!
//! Comparisons stop summing a pair's J once it reaches ξ: the partial sums
//! only grow, so the outcome is the same as with the full sum.
//!
//! ## References
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "Humanoid robot
//!   imitation through continuous goal-directed actions: an evolutionary
//!   approach", *Advanced Robotics* 29(5), 2015.

mod library;
mod merge;

use rayon::prelude::*;

pub use library::{Derivation, Library, LibraryParts, Primitive};
pub use merge::segment_all;

use crate::error::{Error, Field, Result};
use crate::format::number;

/// Most segments a trajectory is cut into: choosing ξ for a count compares
/// every pair, and evaluates the selection at every pairwise value, which
/// takes a few seconds at 500 segments (the reference experiments have 94).
pub const MAX_SEGMENTS: usize = 500;
/// Most values of ξ in a [`sweep`].
pub const MAX_SWEEP_STEPS: usize = 10_000;
use crate::guide::Guided;

/// Relative segments of a guided trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Segments {
    /// Joint names.
    pub joints: Vec<String>,
    /// Sampling rate, Hz.
    pub rate: f64,
    /// Segment length τ, seconds.
    pub tau: f64,
    /// Samples per segment, m = round(τ·rate) + 1.
    pub samples: usize,
    /// Index of each segment's first sample in its guided trajectory.
    pub starts: Vec<usize>,
    /// Relative samples, `[segment][sample][joint]` flattened.
    pub data: Vec<f64>,
    /// Issue 31: the guided trajectories cut, in order: one for
    /// [`segment`], several for [`segment_all`].
    pub recordings: Vec<String>,
    /// Issue 31: each segment's trajectory, an index into `recordings`.
    pub recording: Vec<usize>,
}

impl Segments {
    /// Number of segments.
    #[must_use]
    pub fn len(&self) -> usize {
        self.starts.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.starts.is_empty()
    }

    /// Segment `s`, `samples × joints` values.
    #[must_use]
    pub fn get(&self, s: usize) -> &[f64] {
        let size = self.samples * self.joints.len();
        &self.data[s * size..(s + 1) * size]
    }

    /// J between segments `a` and `b`.
    #[must_use]
    pub fn discrepancy(&self, a: usize, b: usize) -> f64 {
        discrepancy(self.get(a), self.get(b), self.joints.len(), f64::INFINITY)
    }
}

/// How far τ·rate may be from a whole number of samples: rounding only.
const WHOLE_SAMPLES_TOLERANCE: f64 = 1e-6;

/// Refuses a τ that is not a whole number of sample periods at `rate`:
/// rounding it to the sample grid would make segments of another length
/// than the one asked for and reported (at 12.5 Hz, 0.5 s would be
/// 0.48 s). The message gives the nearest lengths that are whole.
fn check_whole_samples(tau: f64, rate: f64, step: usize) -> Result<()> {
    let samples = tau * rate;
    if (samples - step as f64).abs() <= WHOLE_SAMPLES_TOLERANCE * samples.max(1.0) {
        return Ok(());
    }
    let below = (samples.floor() as usize).max(1);
    // A rate measured from a file's timestamps carries rounding
    // (12.49999999999999 Hz): messages show nine decimals at most.
    let shown = |x: f64| number((x * 1e9).round() / 1e9);
    let length = |k: usize| format!("{} s ({k} samples)", shown(k as f64 / rate));
    Err(Error::InvalidParameter {
        field: Field::Tau,
        message: format!(
            "{} s is {} sample periods at {} Hz, not a whole number, so the segments could not last {} s; pass {} or {}, or resample the trajectory to a rate that makes it whole",
            number(tau),
            shown(samples),
            shown(rate),
            number(tau),
            length(below),
            length(below + 1)
        ),
    })
}

/// Cuts a guided trajectory into relative segments of `tau` seconds, a
/// whole number of sample periods.
///
/// # Errors
/// [`Error::InvalidParameter`] if τ is not positive, is shorter than one
/// sample, is not a whole number of sample periods (the message gives
/// the nearest that are), or is longer than the whole trajectory.
pub fn segment(guided: &Guided, tau: f64) -> Result<Segments> {
    if !(tau.is_finite() && tau > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::Tau,
            message: format!("must be a positive number of seconds, got {tau}"),
        });
    }
    let step = (tau * guided.rate).round() as usize;
    if step == 0 {
        return Err(Error::InvalidParameter {
            field: Field::Tau,
            message: format!("{tau} s is shorter than one sample at {} Hz", guided.rate),
        });
    }
    check_whole_samples(tau, guided.rate, step)?;
    let n = guided.len();
    let count = n.saturating_sub(1) / step;
    if count > MAX_SEGMENTS {
        return Err(Error::InvalidParameter {
            field: Field::Tau,
            message: format!(
                "{tau} s over {}'s {:.3} s makes {count} segments; at most {MAX_SEGMENTS} are supported (use a longer segment)",
                guided.source,
                guided.duration()
            ),
        });
    }
    if count == 0 {
        return Err(Error::InvalidParameter {
            field: Field::Tau,
            message: format!(
                "{}: the trajectory lasts {:.3} s, shorter than one segment of {tau} s",
                guided.source,
                guided.duration()
            ),
        });
    }
    let d = guided.joints.len();
    let mut data = Vec::with_capacity(count * (step + 1) * d);
    let starts: Vec<usize> = (0..count).map(|s| s * step).collect();
    for &start in &starts {
        let origin = guided.sample(start);
        for k in 0..=step {
            data.extend(
                guided
                    .sample(start + k)
                    .iter()
                    .zip(origin)
                    .map(|(v, o)| v - o),
            );
        }
    }
    Ok(Segments {
        joints: guided.joints.clone(),
        rate: guided.rate,
        tau,
        samples: step + 1,
        recording: vec![0; starts.len()],
        starts,
        data,
        recordings: vec![guided.source.clone()],
    })
}

/// J(a, b) = Σ_k ‖a_k − b_k‖₂ for two segments of `d` joints, summed in
/// sample order; stops as soon as the partial sum reaches `stop`.
#[must_use]
pub fn discrepancy(a: &[f64], b: &[f64], d: usize, stop: f64) -> f64 {
    let mut j = 0.0;
    for (x, y) in a.chunks_exact(d).zip(b.chunks_exact(d)) {
        j += x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q) * (p - q))
            .sum::<f64>()
            .sqrt();
        if j >= stop {
            break;
        }
    }
    j
}

/// The indices of the segments kept at threshold ξ, in time order.
#[must_use]
pub fn select(segments: &Segments, xi: f64) -> Vec<usize> {
    let d = segments.joints.len();
    let mut kept: Vec<usize> = Vec::new();
    for s in 0..segments.len() {
        let a = segments.get(s);
        if kept
            .iter()
            .all(|&k| discrepancy(a, segments.get(k), d, xi) >= xi)
        {
            kept.push(s);
        }
    }
    kept
}

/// Every pairwise J, condensed: entry for (i, j), i < j, at
/// `i * (2n − i − 1) / 2 + (j − i − 1)`.
#[must_use]
pub fn pairwise(segments: &Segments) -> Vec<f64> {
    let n = segments.len();
    (0..n)
        .into_par_iter()
        .flat_map_iter(|i| (i + 1..n).map(move |j| segments.discrepancy(i, j)))
        .collect()
}

fn condensed(n: usize, i: usize, j: usize) -> usize {
    let (i, j) = if i < j { (i, j) } else { (j, i) };
    i * (2 * n - i - 1) / 2 + (j - i - 1)
}

fn count_with(matrix: &[f64], n: usize, xi: f64) -> usize {
    let mut kept: Vec<usize> = Vec::new();
    for s in 0..n {
        if kept.iter().all(|&k| matrix[condensed(n, s, k)] >= xi) {
            kept.push(s);
        }
    }
    kept.len()
}

/// The ξ chosen for a requested count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CountChoice {
    /// The threshold.
    pub xi: f64,
    /// The count it gives.
    pub count: usize,
    /// Whether that is the requested count (otherwise the nearest below).
    pub exact: bool,
}

/// The largest ξ that keeps exactly `wanted` primitives, or, if none
/// does, the largest ξ giving the nearest count below (see module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] for `wanted == 0` or more than the segments.
pub fn xi_for_count(segments: &Segments, wanted: usize) -> Result<CountChoice> {
    let n = segments.len();
    if wanted == 0 || wanted > n {
        return Err(Error::InvalidParameter {
            field: Field::Count,
            message: format!("must be between 1 and the number of segments, {n}; got {wanted}"),
        });
    }
    Ok(choose_xi(&pairwise(segments), n, wanted))
}

/// [`xi_for_count`] on a condensed J matrix of `n` segments.
fn choose_xi(matrix: &[f64], n: usize, wanted: usize) -> CountChoice {
    let mut candidates = matrix.to_vec();
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    // Above the largest J only the first segment stays.
    candidates.push(candidates.last().map_or(1.0, |top| top.next_up()));
    let counts: Vec<usize> = candidates
        .par_iter()
        .map(|&xi| count_with(matrix, n, xi))
        .collect();
    let (xi, count) = candidates
        .iter()
        .zip(&counts)
        .filter(|(_, c)| **c <= wanted)
        .max_by(|a, b| a.1.cmp(b.1).then(a.0.total_cmp(b.0)))
        .map(|(xi, c)| (*xi, *c))
        .expect("the last candidate keeps exactly one segment");
    CountChoice {
        xi,
        count,
        exact: count == wanted,
    }
}

/// Primitive counts for `steps` evenly spaced ξ from the smallest to just
/// above the largest pairwise J.
///
/// # Errors
/// [`Error::InvalidParameter`] for fewer than 2 or more than
/// [`MAX_SWEEP_STEPS`] steps.
pub fn sweep(segments: &Segments, steps: usize) -> Result<Vec<(f64, usize)>> {
    if !(2..=MAX_SWEEP_STEPS).contains(&steps) {
        return Err(Error::InvalidParameter {
            field: Field::Steps,
            message: format!("must be between 2 and {MAX_SWEEP_STEPS} values of ξ, got {steps}"),
        });
    }
    let n = segments.len();
    let matrix = pairwise(segments);
    let (lo, hi) = matrix
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
    if matrix.is_empty() {
        return Ok(vec![(0.0, n)]);
    }
    Ok((0..steps)
        .into_par_iter()
        .map(|i| {
            let xi = lo + (hi * 1.02 - lo) * i as f64 / (steps - 1) as f64;
            (xi, count_with(&matrix, n, xi))
        })
        .collect())
}

/// Segments the trajectory and keeps the primitives at threshold ξ.
///
/// # Errors
/// As [`segment`]; [`Error::InvalidParameter`] for a non-positive ξ.
pub fn extract(guided: &Guided, tau: f64, xi: f64) -> Result<Library> {
    let segments = segment(guided, tau)?;
    library(&segments, xi, &guided.source)
}

/// The library of the segments kept at ξ. Segments of several
/// recordings ([`segment_all`]) give a library that names them
/// ([`Library::sources`]) and each primitive's.
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-positive ξ.
pub fn library(segments: &Segments, xi: f64, source: &str) -> Result<Library> {
    if !(xi.is_finite() && xi > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::Xi,
            message: format!("must be a positive discrepancy in radians, got {xi}"),
        });
    }
    let kept = select(segments, xi);
    let d = segments.joints.len();
    let mut range: Option<(f64, f64)> = None;
    for (a, &i) in kept.iter().enumerate() {
        for &j in &kept[a + 1..] {
            let v = segments.discrepancy(i, j);
            range = Some(range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
        }
    }
    let several = segments.recordings.len() > 1;
    // A segment's index in its own recording: its place among the
    // segments of that recording.
    let first: Vec<usize> = (0..segments.recordings.len())
        .map(|r| segments.recording.iter().position(|&x| x == r).unwrap_or(0))
        .collect();
    let primitives = kept
        .iter()
        .enumerate()
        .map(|(id, &s)| Primitive {
            id,
            segment: s - first[segments.recording[s]],
            start_s: segments.starts[s] as f64 / segments.rate,
            source: several.then_some(segments.recording[s]),
            samples: segments
                .get(s)
                .chunks_exact(d)
                .map(<[f64]>::to_vec)
                .collect(),
            derived: None,
        })
        .collect();
    Library::new(
        LibraryParts {
            source: source.to_owned(),
            sources: if several {
                segments.recordings.clone()
            } else {
                Vec::new()
            },
            tau_s: segments.tau,
            rate_hz: segments.rate,
            joints: segments.joints.clone(),
            xi_rad: xi,
            segments: segments.len(),
            kept_j_range: range,
            primitives,
        },
        source,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guide::{SimulateOptions, simulate};
    use crate::robot::{self, preset::TEO};
    use proptest::prelude::*;

    fn guided(seed: u64, duration: f64) -> Guided {
        let options = SimulateOptions {
            duration,
            seed,
            ..SimulateOptions::for_preset(&TEO)
        };
        simulate(&robot::teo(), &options).unwrap()
    }

    #[test]
    fn forty_seven_seconds_give_94_and_47_segments() {
        let g = guided(1, 47.0);
        let half = segment(&g, 0.5).unwrap();
        assert_eq!((half.len(), half.samples), (94, 26));
        let one = segment(&g, 1.0).unwrap();
        assert_eq!((one.len(), one.samples), (47, 51));
        // Segments share their end sample with the next one's start.
        assert_eq!(half.starts[1], 25);
    }

    #[test]
    fn a_tau_off_the_sample_grid_is_refused_naming_the_nearest() {
        let g = guided(1, 10.0);
        // 0.51 s at 50 Hz is 25.5 periods: rounding would cut 0.52 s.
        let e = segment(&g, 0.51).unwrap_err();
        let text = e.to_string();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::Tau,
                    ..
                }
            ) && text.contains("25.5 sample periods at 50 Hz")
                && text.contains("0.5 s (25 samples) or 0.52 s (26 samples)"),
            "{text}"
        );
        // Whole numbers of periods, rounding errors included, are kept.
        for tau in [0.02, 0.06, 0.5, 0.1 + 0.2, 1.0] {
            let s = segment(&g, tau).unwrap();
            assert!(((s.samples - 1) as f64 / 50.0 - tau).abs() < 1e-12, "{tau}");
        }
    }

    #[test]
    fn segment_and_sweep_sizes_are_capped() {
        let g = guided(1, 47.0);
        // 47 s at 50 Hz: τ = 0.06 s gives 783 segments, τ = 0.1 s 470.
        let e = segment(&g, 0.06).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::Tau,
                    ..
                }
            ) && e.to_string().contains("783 segments; at most 500"),
            "{e}"
        );
        assert_eq!(segment(&g, 0.1).unwrap().len(), 470);
        let segments = segment(&g, 0.5).unwrap();
        assert_eq!(sweep(&segments, 2).unwrap().len(), 2);
        for steps in [0, 1, MAX_SWEEP_STEPS + 1, usize::MAX] {
            let e = sweep(&segments, steps).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter {
                        field: Field::Steps,
                        ..
                    }
                ),
                "{e}"
            );
        }
    }

    /// The rule as the paper states it, with nothing clever.
    fn plain_selection(segments: &Segments, xi: f64) -> Vec<usize> {
        let mut kept: Vec<usize> = vec![0];
        for s in 1..segments.len() {
            let mut keep = true;
            for &k in &kept {
                let mut j = 0.0;
                for t in 0..segments.samples {
                    let mut sq = 0.0;
                    for q in 0..segments.joints.len() {
                        let i = t * segments.joints.len() + q;
                        sq += (segments.get(s)[i] - segments.get(k)[i]).powi(2);
                    }
                    j += sq.sqrt();
                }
                if j < xi {
                    keep = false;
                }
            }
            if keep {
                kept.push(s);
            }
        }
        kept
    }

    #[test]
    fn selection_agrees_with_a_plain_double_loop() {
        for seed in 1..6 {
            let segments = segment(&guided(seed, 30.0), 0.5).unwrap();
            let matrix = pairwise(&segments);
            let mut sorted = matrix.clone();
            sorted.sort_by(f64::total_cmp);
            for q in [0.05, 0.3, 0.5, 0.8] {
                let xi = sorted[(q * (sorted.len() - 1) as f64) as usize];
                let fast = select(&segments, xi);
                assert_eq!(fast, plain_selection(&segments, xi), "seed {seed}, xi {xi}");
                assert_eq!(fast.len(), count_with(&matrix, segments.len(), xi));
            }
        }
    }

    /// Segments of one joint and two samples: the origin, then `p`.
    fn toy(points: &[f64]) -> Segments {
        let data = points.iter().flat_map(|p| [0.0, *p]).collect();
        Segments {
            joints: vec!["q".into()],
            rate: 1.0,
            tau: 1.0,
            samples: 2,
            starts: (0..points.len()).collect(),
            data,
            recordings: vec!["toy".into()],
            recording: vec![0; points.len()],
        }
    }

    #[test]
    fn count_is_not_monotone_in_xi() {
        // A hand-made J matrix for a, b, c, d:
        //   (a,b) (a,c) (a,d) (b,c) (b,d) (c,d)
        let m = vec![1.2, 2.0, 2.0, 0.9, 0.9, 1.6];
        // ξ = 1: b is kept (J(a,b) = 1.2) and blocks c and d (0.9): 2.
        // ξ = 1.5: b is out, so c and d (1.6 apart) both get in: 3.
        assert_eq!(count_with(&m, 4, 1.0), 2);
        assert_eq!(count_with(&m, 4, 1.5), 3);
        assert_eq!(
            choose_xi(&m, 4, 3),
            CountChoice {
                xi: 1.6,
                count: 3,
                exact: true
            },
            "largest ξ giving 3"
        );
        assert_eq!(choose_xi(&m, 4, 2).xi, 2.0);
    }

    #[test]
    fn count_search_on_points_of_a_line() {
        // Points 0, 3, 6: J = 3, 6, 3.
        let s = toy(&[0.0, 3.0, 6.0]);
        assert_eq!(select(&s, 3.0).len(), 3);
        assert_eq!(select(&s, 4.0).len(), 2);
        let c = xi_for_count(&s, 3).unwrap();
        assert!(c.exact && c.xi == 3.0, "{c:?}");
        let c = xi_for_count(&s, 2).unwrap();
        assert!(c.exact && c.xi == 6.0, "{c:?}");
        let c = xi_for_count(&s, 1).unwrap();
        assert!(c.exact && c.xi > 6.0);
        assert!(xi_for_count(&s, 4).is_err());
        assert!(xi_for_count(&s, 0).is_err());
    }

    #[test]
    fn unreachable_count_gives_the_nearest_below() {
        // Points 0, 1, 2, 3, 4: ξ ≤ 1 keeps all 5, ξ ∈ (1, 2] keeps 0, 2, 4,
        // ξ ∈ (2, 3] keeps 0, 3, (3, 4] keeps 0, 4: no ξ keeps 4.
        let s = toy(&[0.0, 1.0, 2.0, 3.0, 4.0]);
        let c = xi_for_count(&s, 4).unwrap();
        assert_eq!(
            c,
            CountChoice {
                xi: 2.0,
                count: 3,
                exact: false
            }
        );
    }

    #[test]
    fn bad_parameters() {
        let g = guided(1, 2.0);
        assert!(segment(&g, 0.0).is_err());
        assert!(segment(&g, -1.0).is_err());
        assert!(
            segment(&g, 5.0)
                .unwrap_err()
                .to_string()
                .contains("shorter than one segment")
        );
        assert!(extract(&g, 0.5, 0.0).is_err());
        assert!(extract(&g, 0.5, -2.0).is_err());
    }

    fn random_segments() -> impl Strategy<Value = Segments> {
        (2usize..25, 1usize..4, 2usize..6).prop_flat_map(|(n, d, m)| {
            prop::collection::vec(-1.0f64..1.0, n * d * (m - 1)).prop_map(move |v| {
                let mut data = Vec::with_capacity(n * m * d);
                for s in 0..n {
                    data.extend(std::iter::repeat_n(0.0, d));
                    data.extend_from_slice(&v[s * d * (m - 1)..(s + 1) * d * (m - 1)]);
                }
                Segments {
                    joints: (0..d).map(|j| format!("q{j}")).collect(),
                    rate: 10.0,
                    tau: 0.1 * (m - 1) as f64,
                    samples: m,
                    starts: (0..n).collect(),
                    data,
                    recordings: vec!["random".into()],
                    recording: vec![0; n],
                }
            })
        })
    }

    proptest! {
        #[test]
        fn selection_invariants(s in random_segments(), q in 0.0f64..1.0) {
            let matrix = pairwise(&s);
            let hi = matrix.iter().copied().fold(0.0, f64::max);
            let lo = matrix.iter().copied().fold(f64::INFINITY, f64::min);
            let xi = lo + q * (hi - lo);
            let kept = select(&s, xi);
            for (a, &i) in kept.iter().enumerate() {
                for &j in &kept[a + 1..] {
                    prop_assert!(s.discrepancy(i, j) >= xi);
                }
            }
            for d in (0..s.len()).filter(|d| !kept.contains(d)) {
                prop_assert!(kept.iter().any(|&k| k < d && s.discrepancy(d, k) < xi));
            }
            prop_assert_eq!(select(&s, hi.next_up()).len(), 1);
            prop_assert_eq!(select(&s, lo).len(), s.len());
            for i in 0..s.len() {
                prop_assert!(s.get(i)[..s.joints.len()].iter().all(|v| *v == 0.0));
            }
        }

        #[test]
        fn count_search_hits_every_reachable_count(s in random_segments()) {
            let matrix = pairwise(&s);
            let mut reachable: Vec<usize> = matrix.iter().map(|&xi| count_with(&matrix, s.len(), xi)).collect();
            reachable.push(1);
            reachable.sort_unstable();
            reachable.dedup();
            for n in 1..=s.len() {
                let c = xi_for_count(&s, n).unwrap();
                prop_assert_eq!(select(&s, c.xi).len(), c.count);
                prop_assert_eq!(c.exact, reachable.contains(&n));
                if c.exact {
                    prop_assert_eq!(c.count, n);
                } else {
                    prop_assert!(c.count < n);
                }
            }
        }
    }
}
