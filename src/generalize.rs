//! Stage 1: generalize demonstrations into one feature trajectory.
//!
//! ## Algorithm
//! Given R repetitions of an action, each a time series of F features:
//!
//! 1. **Time rescaling.** Repetition r's time maps to
//!    `u = (t − t_first) / (t_last − t_first)` ∈ [0, 1]. A repetition needs at
//!    least two samples and a positive duration.
//! 2. **Temporal intervals.** With D the mean duration in seconds and
//!    `interval` the interval length (1 s by default, as in the paper),
//!    N = max(2, round(D / interval)). Interval k = 0..N−1 pools the samples
//!    of all repetitions with k/N ≤ u < (k+1)/N; the last one also takes
//!    u = 1. In floating point we compute k = min(⌊u·N⌋, N−1). Its
//!    representative point is the mean feature vector of its samples, at
//!    the interval centre `t_k = (k + ½)/N · D` seconds. An empty interval is
//!    an error.
//! 3. **Linear RBF interpolation.** Per feature, f(t) = Σ_k w_k |t − t_k|,
//!    with the weights solved (LU) so that f passes through every
//!    representative point. This is `scipy.interpolate.Rbf` with
//!    `function='linear'`: no smoothing and no polynomial term. Between the
//!    first and last node f is the piecewise-linear interpolation of the
//!    nodes; outside it extrapolates linearly.
//!
//! The generalized trajectory is then sampled at M evenly spaced times over
//! [0, D], ends included ([`Generalization::sample`]).
//!
//! ## The ends
//! The nodes lie half an interval inside [0, D], so the first and last
//! half interval are outside them. [`Ends::Extrapolate`] (the default) is
//! the paper's and SciPy's linear RBF there: it continues the slope of
//! the first and last pair of nodes, and where the demonstrations level
//! off (a wall fully painted, a circle closing) it overshoots them.
//! [`Ends::Hold`] keeps the end nodes' values there instead,
//! `f(clamp(t, t_0, t_{N−1}))`, which never leaves the range of the
//! interval averages. [`Generalization::farthest`] measures how far the
//! sampled trajectory strays from every repetition (the distance in
//! feature space to the nearest point of any of them), so a caller can
//! warn when that exceeds a distance (a task's ε).
//!
//! ## Our interpretation
//! The paper pools samples by interval in rescaled time and averages them;
//! it does not say what time the average stands at. We put it at the
//! interval centre, in seconds of the mean duration, so the output keeps
//! the demonstrations' time scale.
//!
//! ## References
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "Action effect
//!   generalization, recognition and execution through Continuous
//!   Goal-Directed Actions", ICRA 2014.
//! - `scipy.interpolate.Rbf`, SciPy reference guide.

mod sidecar;

pub use sidecar::GeneralizationParts;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Field, Result};
use crate::format::number;
use crate::series::{MAX_SAMPLES, TimeSeries};

/// What the generalized trajectory is outside its first and last nodes
/// (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ends {
    /// The linear RBF as it is, extrapolating linearly: the paper's and
    /// `scipy.interpolate.Rbf`'s.
    #[default]
    Extrapolate,
    /// The end nodes' values, held to 0 and to D.
    Hold,
}

impl Ends {
    /// The name in files (`extrapolate`, `hold`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Extrapolate => "extrapolate",
            Self::Hold => "hold",
        }
    }
}

/// Where a sampled trajectory is farthest from every repetition
/// ([`Generalization::farthest`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Farthest {
    /// The sample's time, seconds.
    pub time_s: f64,
    /// Its Euclidean distance, in the features' units, to the nearest
    /// point of any repetition ([`distance_to_repetitions`]).
    pub distance: f64,
}

/// Most temporal intervals N a generalization may have: the RBF weights
/// come from an N × N linear solve.
pub const MAX_INTERVALS: usize = 1000;

/// A generalized feature trajectory: the interval averages and the linear
/// RBF through them. Written as the `action.json` sidecar.
///
/// Always consistent: at least one feature and two intervals, N node
/// times, N rows of F averages, N sample counts and F rows of N weights,
/// every value finite, the interval and D positive. Built by
/// [`generalize`], checked by [`Generalization::new`], read by
/// [`VersionedFile::from_json`](crate::format::VersionedFile::from_json).
#[derive(Debug, Clone, PartialEq)]
pub struct Generalization {
    parts: GeneralizationParts,
}

/// Generalizes repetitions of one action (see the module docs).
///
/// # Errors
/// [`Error::NoInput`], [`Error::TooFewSamples`],
/// [`Error::ColumnMismatch`] ([`Error::UnitMismatch`] when the columns
/// differ only in their units), [`Error::EmptyInterval`],
/// [`Error::SingularSystem`], [`Error::InvalidValue`] for repetitions
/// without a feature column, or [`Error::InvalidParameter`] for a
/// non-positive interval or one that makes more than [`MAX_INTERVALS`]
/// intervals.
pub fn generalize(repetitions: &[TimeSeries], interval: f64) -> Result<Generalization> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::Interval,
            message: format!("must be a positive number of seconds, got {interval}"),
        });
    }
    let Some(first) = repetitions.first() else {
        return Err(Error::NoInput {
            what: "demonstration",
            hint: "pass one file per repetition",
        });
    };
    for rep in repetitions {
        if rep.len() < 2 {
            return Err(Error::TooFewSamples {
                source_name: rep.source().to_owned(),
                found: rep.len(),
            });
        }
        if rep.names() != first.names() {
            return Err(crate::series::column_mismatch(
                rep.source(),
                rep.names(),
                first.names(),
                first.source(),
            ));
        }
    }
    let width = first.width();
    if width == 0 {
        return Err(Error::InvalidValue {
            name: first.source().to_owned(),
            message: "has no feature column besides `t`: nothing to generalize".into(),
        });
    }
    // Times increase strictly (TimeSeries guarantees it), so with two
    // samples every duration is positive.
    let durations: Vec<f64> = repetitions.iter().map(duration).collect();
    let d = durations.iter().sum::<f64>() / durations.len() as f64;
    // Checked before the cast: the RBF solve is N × N.
    let intervals = (d / interval).round();
    if intervals.is_nan() || intervals > MAX_INTERVALS as f64 {
        return Err(Error::InvalidParameter {
            field: Field::Interval,
            message: format!(
                "{} s over a mean duration of {} s makes {} intervals; at most {MAX_INTERVALS} are supported",
                number(interval),
                number(d),
                number(intervals)
            ),
        });
    }
    let n = (intervals as usize).max(2);

    let mut sums = vec![0.0; n * width];
    let mut counts = vec![0usize; n];
    for (rep, dur) in repetitions.iter().zip(&durations) {
        let t0 = rep.times()[0];
        for (i, t) in rep.times().iter().enumerate() {
            let u = (t - t0) / dur;
            let k = ((u * n as f64) as usize).min(n - 1);
            counts[k] += 1;
            for (s, v) in sums[k * width..(k + 1) * width].iter_mut().zip(rep.row(i)) {
                *s += v;
            }
        }
    }
    if let Some(k) = counts.iter().position(|c| *c == 0) {
        return Err(Error::EmptyInterval {
            index: k,
            count: n,
            start: k as f64 / n as f64,
            end: (k + 1) as f64 / n as f64,
            seconds: d / n as f64,
            interval,
        });
    }
    let averages: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            sums[k * width..(k + 1) * width]
                .iter()
                .map(|s| s / counts[k] as f64)
                .collect()
        })
        .collect();
    let node_times: Vec<f64> = (0..n).map(|k| (k as f64 + 0.5) / n as f64 * d).collect();
    let weights = rbf_weights(&node_times, &averages, width)?;
    // Consistent by construction; the weights are checked finite above.
    Ok(Generalization {
        parts: GeneralizationParts {
            inputs: repetitions.iter().map(|r| r.source().to_owned()).collect(),
            features: first.names().to_vec(),
            interval_s: interval,
            duration_s: d,
            intervals: n,
            node_times_s: node_times,
            averages,
            samples: counts,
            weights,
            ends: Ends::Extrapolate,
        },
    })
}

fn duration(rep: &TimeSeries) -> f64 {
    rep.times()[rep.len() - 1] - rep.times()[0]
}

/// Solves Σ_l w_l |t_k − t_l| = y_k for each feature, with one LU.
fn rbf_weights(nodes: &[f64], values: &[Vec<f64>], width: usize) -> Result<Vec<Vec<f64>>> {
    let n = nodes.len();
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| (nodes[i] - nodes[j]).abs());
    let lu = a.lu();
    let singular = || Error::SingularSystem {
        what: "linear RBF through the interval averages".into(),
    };
    (0..width)
        .map(|f| {
            let y = nalgebra::DVector::from_fn(n, |k, _| values[k][f]);
            let w = lu.solve(&y).ok_or_else(singular)?;
            if w.iter().all(|v| v.is_finite()) {
                Ok(w.iter().copied().collect())
            } else {
                Err(singular())
            }
        })
        .collect()
}

/// The Euclidean distance (features' units) from `value` to the nearest
/// point of any repetition's polyline (its samples joined by straight
/// segments, in feature space, whatever their times).
#[must_use]
pub fn distance_to_repetitions(value: &[f64], repetitions: &[TimeSeries]) -> f64 {
    let mut best = f64::INFINITY;
    for rep in repetitions {
        for i in 0..rep.len() {
            let a = rep.row(i);
            let b = rep.row((i + 1).min(rep.len() - 1));
            // The nearest point of segment a→b: a + w (b − a), w ∈ [0, 1].
            let (mut ab, mut av) = (0.0, 0.0);
            for ((a, b), v) in a.iter().zip(b).zip(value) {
                ab += (b - a) * (b - a);
                av += (v - a) * (b - a);
            }
            let w = if ab > 0.0 {
                (av / ab).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d2: f64 = a
                .iter()
                .zip(b)
                .zip(value)
                .map(|((a, b), v)| {
                    let p = a + w * (b - a);
                    (v - p) * (v - p)
                })
                .sum();
            best = best.min(d2);
        }
    }
    best.sqrt()
}

impl Generalization {
    /// Number of features.
    #[must_use]
    pub fn width(&self) -> usize {
        self.parts.features.len()
    }

    /// The generalized features at time `t` (seconds), into `out`.
    ///
    /// # Panics
    /// If `out.len()` differs from the number of features.
    pub fn evaluate_into(&self, t: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.width(), "one output per feature");
        let nodes = &self.parts.node_times_s;
        let t = match self.parts.ends {
            Ends::Extrapolate => t,
            Ends::Hold => t.clamp(nodes[0], nodes[nodes.len() - 1]),
        };
        for (o, w) in out.iter_mut().zip(&self.parts.weights) {
            *o = w
                .iter()
                .zip(&self.parts.node_times_s)
                .map(|(w, tk)| w * (t - tk).abs())
                .sum();
        }
    }

    /// The generalized features at time `t` (seconds).
    #[must_use]
    pub fn evaluate(&self, t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.width()];
        self.evaluate_into(t, &mut out);
        out
    }

    /// The same generalization with `ends` outside its end nodes.
    #[must_use]
    pub fn with_ends(mut self, ends: Ends) -> Self {
        self.parts.ends = ends;
        self
    }

    /// What it is outside its end nodes.
    #[must_use]
    pub fn ends(&self) -> Ends {
        self.parts.ends
    }

    /// Over `m` evenly spaced samples of [0, D] (those of
    /// [`Self::sample`]), the one farthest from every repetition: per
    /// sample, [`distance_to_repetitions`], the distance in feature space
    /// to the nearest point of any repetition (times aside: a target the
    /// demonstrations reached at another moment is still one they
    /// reached).
    ///
    /// # Errors
    /// As [`Self::sample`]; [`Error::ColumnMismatch`] when a repetition's
    /// columns are not the generalization's; [`Error::TooFewSamples`] for
    /// a repetition with fewer than two samples.
    pub fn farthest(&self, repetitions: &[TimeSeries], m: usize) -> Result<Farthest> {
        let sampled = self.sample(m)?;
        for rep in repetitions {
            if rep.names() != self.features() {
                return Err(crate::series::column_mismatch(
                    rep.source(),
                    rep.names(),
                    self.features(),
                    "the generalization",
                ));
            }
            if rep.len() < 2 {
                return Err(Error::TooFewSamples {
                    source_name: rep.source().to_owned(),
                    found: rep.len(),
                });
            }
        }
        let mut worst = Farthest {
            time_s: 0.0,
            distance: 0.0,
        };
        for (i, t) in sampled.times().iter().enumerate() {
            let nearest = distance_to_repetitions(sampled.row(i), repetitions);
            if nearest > worst.distance {
                worst = Farthest {
                    time_s: *t,
                    distance: nearest,
                };
            }
        }
        Ok(worst)
    }

    /// The trajectory at `m` evenly spaced times over [0, D], both ends
    /// included.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `m < 2` or `m` is above
    /// [`MAX_SAMPLES`].
    pub fn sample(&self, m: usize) -> Result<TimeSeries> {
        if m < 2 {
            return Err(Error::InvalidParameter {
                field: Field::Samples,
                message: format!("needs at least 2 samples to include both ends, got {m}"),
            });
        }
        if m > MAX_SAMPLES {
            return Err(Error::InvalidParameter {
                field: Field::Samples,
                message: format!("{m} samples; at most {MAX_SAMPLES} are supported"),
            });
        }
        let times: Vec<f64> = (0..m)
            .map(|i| self.parts.duration_s * i as f64 / (m - 1) as f64)
            .collect();
        let mut values = vec![0.0; m * self.width()];
        for (t, row) in times.iter().zip(values.chunks_exact_mut(self.width())) {
            self.evaluate_into(*t, row);
        }
        TimeSeries::new("generalized", self.parts.features.clone(), times, values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::VersionedFile;
    use crate::series::{ReadOptions, parse};
    use proptest::prelude::*;

    fn series(name: &str, times: &[f64], values: &[f64], width: usize) -> TimeSeries {
        let names = (0..width).map(|i| format!("f{i}")).collect();
        TimeSeries::new(name, names, times.to_vec(), values.to_vec()).unwrap()
    }

    /// Golden values from SciPy: see `tools/generalize_golden.py`.
    fn check_golden(inputs: &[&str], expected: &str, name: &str) {
        let reps: Vec<TimeSeries> = inputs
            .iter()
            .enumerate()
            .map(|(i, text)| {
                parse(text, &format!("{name} rep {i}"), &ReadOptions::default()).unwrap()
            })
            .collect();
        let g = generalize(&reps, 1.0).unwrap();
        let expected: serde_json::Value = serde_json::from_str(expected).unwrap();
        let averages: Vec<Vec<f64>> = serde_json::from_value(expected["averages"].clone()).unwrap();
        let times: Vec<f64> = serde_json::from_value(expected["times"].clone()).unwrap();
        let values: Vec<Vec<f64>> = serde_json::from_value(expected["values"].clone()).unwrap();
        assert_eq!(g.intervals(), averages.len(), "{name}: N");
        for (a, b) in g.averages().iter().flatten().zip(averages.iter().flatten()) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{name}: average {a} vs {b}"
            );
        }
        let hold_values: Vec<Vec<f64>> =
            serde_json::from_value(expected["hold_values"].clone()).unwrap();
        assert_eq!(g.ends(), Ends::Extrapolate, "the paper's by default");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        for (g, values, ends) in [
            (g.clone(), &values, "extrapolate"),
            (g.clone().with_ends(Ends::Hold), &hold_values, "hold"),
        ] {
            assert_eq!(g.ends().name(), ends);
            let sampled = g.sample(times.len()).unwrap();
            for (i, (t, row)) in times.iter().zip(values).enumerate() {
                assert!((sampled.times()[i] - t).abs() < 1e-12);
                for (a, b) in sampled.row(i).iter().zip(row) {
                    assert!(close(*a, *b), "{name} {ends} at t={t}: {a} vs {b}");
                }
            }
            let farthest = g.farthest(&reps, times.len()).unwrap();
            let want = &expected["farthest"][ends];
            // Where nothing strays (the distance is rounding), any time is
            // the farthest.
            if farthest.distance > 1e-9 {
                assert!(close(farthest.time_s, want["time_s"].as_f64().unwrap()));
            }
            let distance = want["distance"].as_f64().unwrap();
            assert!(
                (farthest.distance - distance).abs() <= 1e-9 * distance.max(1.0),
                "{name} {ends}: {farthest:?} vs {want}"
            );
        }
        // Holding differs from extrapolating only outside the end nodes.
        let (first, last) = (g.node_times_s()[0], g.node_times_s()[g.intervals() - 1]);
        let held = g.clone().with_ends(Ends::Hold);
        for t in [first, 0.5 * (first + last), last] {
            assert_eq!(held.evaluate(t), g.evaluate(t));
        }
        assert_eq!(held.evaluate(0.0), held.evaluate(first));
        assert_ne!(held.evaluate(0.0), g.evaluate(0.0));
    }

    #[test]
    fn spatial_matches_scipy() {
        check_golden(
            &[
                include_str!("../tests/fixtures/generalize/clean_0.csv"),
                include_str!("../tests/fixtures/generalize/clean_1.csv"),
                include_str!("../tests/fixtures/generalize/clean_2.csv"),
            ],
            include_str!("../tests/fixtures/generalize/clean_expected.json"),
            "clean",
        );
    }

    #[test]
    fn one_feature_matches_scipy() {
        check_golden(
            &[
                include_str!("../tests/fixtures/generalize/paint_0.csv"),
                include_str!("../tests/fixtures/generalize/paint_1.csv"),
            ],
            include_str!("../tests/fixtures/generalize/paint_expected.json"),
            "paint",
        );
    }

    #[test]
    fn interval_count_and_node_times() {
        // 10.4 s: N = 10 intervals of 1.04 s.
        let times: Vec<f64> = (0..=104).map(|i| f64::from(i) * 0.1).collect();
        let values: Vec<f64> = times.iter().map(|t| t * 2.0).collect();
        let g = generalize(&[series("a", &times, &values, 1)], 1.0).unwrap();
        assert_eq!(g.intervals(), 10);
        assert!((g.node_times_s()[0] - 0.52).abs() < 1e-12);
        assert_eq!(g.samples().iter().sum::<usize>(), 105);
        // Short actions still get two intervals.
        let g = generalize(
            &[series("b", &[0.0, 0.1, 0.2, 0.3], &[0.0, 1.0, 2.0, 3.0], 1)],
            1.0,
        )
        .unwrap();
        assert_eq!(g.intervals(), 2);
    }

    #[test]
    fn sample_counts_are_capped() {
        let g = generalize(
            &[series("b", &[0.0, 0.1, 0.2, 0.3], &[0.0, 1.0, 2.0, 3.0], 1)],
            1.0,
        )
        .unwrap();
        assert_eq!(g.sample(MAX_SAMPLES).unwrap().len(), MAX_SAMPLES);
        for m in [MAX_SAMPLES + 1, usize::MAX] {
            let e = g.sample(m).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter {
                        field: Field::Samples,
                        ..
                    }
                ) && e.to_string().contains("at most 1000000"),
                "{e}"
            );
        }
    }

    #[test]
    fn sidecar_round_trips_the_ends_and_reads_old_files_as_extrapolating() {
        let reps = [series("a", &[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 3.0, 3.0], 1)];
        let g = generalize(&reps, 1.0).unwrap().with_ends(Ends::Hold);
        let text = g.to_json();
        assert!(text.contains(r#""ends": "hold""#), "{text}");
        let back = Generalization::from_json(&text, "a.json").unwrap();
        assert_eq!(back, g);
        assert_eq!(back.evaluate(0.0), back.evaluate(back.node_times_s()[0]));
        let old = text.replace(r#","ends": "hold""#, "").replace(
            r#",
  "ends": "hold""#,
            "",
        );
        assert!(!old.contains("ends"), "{old}");
        let old = Generalization::from_json(&old, "old.json").unwrap();
        assert_eq!(old.ends(), Ends::Extrapolate);
        // A repetition with other columns is refused.
        let other = [series("b", &[0.0, 1.0], &[0.0, 1.0, 2.0, 3.0], 2)];
        assert!(g.farthest(&other, 10).is_err());
    }

    #[test]
    fn sidecar_round_trips_and_reevaluates() {
        let times: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.1).collect();
        let values: Vec<f64> = times.iter().flat_map(|t| [t.sin(), t * t]).collect();
        let g = generalize(&[series("a", &times, &values, 2)], 0.5).unwrap();
        let back = Generalization::from_json(&g.to_json(), "a.json").unwrap();
        assert_eq!(back, g);
        assert_eq!(back.evaluate(1.234), g.evaluate(1.234));
        assert!(
            Generalization::from_json("{}", "x.json")
                .unwrap_err()
                .to_string()
                .contains("x.json")
        );
    }

    #[test]
    fn bad_inputs() {
        let ok = series("ok.csv", &[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0], 1);
        assert!(matches!(generalize(&[], 1.0), Err(Error::NoInput { .. })));
        let single = series("one.csv", &[0.0], &[1.0], 1);
        let e = generalize(&[ok.clone(), single], 1.0).unwrap_err();
        assert!(
            matches!(e, Error::TooFewSamples { .. }) && e.to_string().contains("one.csv"),
            "{e}"
        );
        let other = TimeSeries::new(
            "other.csv",
            vec!["g".into()],
            vec![0.0, 1.0],
            vec![0.0, 1.0],
        )
        .unwrap();
        let e = generalize(&[ok.clone(), other], 1.0).unwrap_err();
        assert!(
            matches!(e, Error::ColumnMismatch { .. }) && e.to_string().contains("other.csv"),
            "{e}"
        );
        // Two samples 10 s apart, 1 s intervals: the middle ones are empty.
        let sparse = series("sparse.csv", &[0.0, 10.0], &[0.0, 1.0], 1);
        let e = generalize(&[sparse], 1.0).unwrap_err();
        assert!(matches!(e, Error::EmptyInterval { index: 1, .. }), "{e}");
        assert!(e.to_string().contains("larger interval (now 1 s)"), "{e}");
        assert!(generalize(&[ok], 0.0).is_err());
        // Only a `t` column: nothing to average (was a panic in `sample`).
        let bare = series("bare.csv", &[0.0, 1.0, 2.0], &[], 0);
        let e = generalize(&[bare], 1.0).unwrap_err();
        assert!(
            matches!(e, Error::InvalidValue { .. }) && e.to_string().contains("bare.csv"),
            "{e}"
        );
        // 10¹² s at 1 s would be 10¹² intervals and an N × N solve (was an
        // allocation abort).
        let long = series("long.csv", &[0.0, 1e12], &[0.0, 1.0], 1);
        let e = generalize(&[long], 1.0).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::Interval,
                    ..
                }
            ) && e.to_string().contains("at most 1000"),
            "{e}"
        );
    }

    fn repetition() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
        // Times on a 1/64 s grid keep the arithmetic exact under shifts.
        (60usize..200, prop::collection::vec(-50.0f64..50.0, 200)).prop_map(|(len, v)| {
            let times = (0..len).map(|i| i as f64 / 16.0).collect();
            (times, v[..len].to_vec())
        })
    }

    proptest! {
        #[test]
        fn single_repetition_passes_through_its_averages((times, values) in repetition()) {
            let g = generalize(&[series("r", &times, &values, 1)], 1.0).unwrap();
            for (t, a) in g.node_times_s().iter().zip(g.averages()) {
                let v = g.evaluate(*t)[0];
                prop_assert!((v - a[0]).abs() < 1e-9 * a[0].abs().max(1.0), "{} vs {}", v, a[0]);
            }
        }

        #[test]
        fn order_of_repetitions_does_not_matter(reps in prop::collection::vec(repetition(), 2..5)) {
            let mut series_list: Vec<TimeSeries> = reps.iter().enumerate()
                .map(|(i, (t, v))| series(&format!("r{i}"), t, v, 1)).collect();
            let a = generalize(&series_list, 1.0).unwrap();
            series_list.reverse();
            let b = generalize(&series_list, 1.0).unwrap();
            prop_assert_eq!(a.intervals(), b.intervals());
            for t in [0.0, 0.3, 1.7, a.duration_s()] {
                let (x, y) = (a.evaluate(t)[0], b.evaluate(t)[0]);
                prop_assert!((x - y).abs() < 1e-9, "{} vs {}", x, y);
            }
        }

        #[test]
        fn shifting_time_changes_nothing((times, values) in repetition(), shift in -1000i32..1000) {
            let shifted: Vec<f64> = times.iter().map(|t| t + f64::from(shift)).collect();
            let a = generalize(&[series("r", &times, &values, 1)], 1.0).unwrap();
            let b = generalize(&[series("r", &shifted, &values, 1)], 1.0).unwrap();
            prop_assert_eq!(a.averages(), b.averages());
            prop_assert_eq!(a.weights(), b.weights());
        }

        #[test]
        fn inside_the_nodes_it_is_piecewise_linear((times, values) in repetition(), u in 0.0f64..1.0) {
            let g = generalize(&[series("r", &times, &values, 1)], 1.0).unwrap();
            let nodes = g.node_times_s();
            let t = nodes[0] + u * (nodes[nodes.len() - 1] - nodes[0]);
            let k = nodes.iter().rposition(|n| *n <= t).unwrap().min(nodes.len() - 2);
            let (t0, t1) = (nodes[k], nodes[k + 1]);
            let (y0, y1) = (g.averages()[k][0], g.averages()[k + 1][0]);
            let linear = y0 + (y1 - y0) * (t - t0) / (t1 - t0);
            prop_assert!((g.evaluate(t)[0] - linear).abs() < 1e-8, "{} vs {}", g.evaluate(t)[0], linear);
        }
    }
}
