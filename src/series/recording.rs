//! Real recordings: trimming idle time, and what to warn about.
//!
//! ## Idle trimming
//! A person recorded doing an action is usually still for a while before
//! starting and after finishing (the lab's paint logs: 7–34 s of idle
//! lead-in in 86–240 s). Rescaling each repetition's time to [0, 1] would
//! then mix the idle part of one repetition with the motion of another.
//! [`trim_idle`] drops a repetition's *leading* stillness, the samples
//! before the first one whose features differ from the first sample's by
//! more than a threshold, and its *trailing* stillness, the samples after
//! the last one that differs from the last sample's by more than it. The
//! difference is the Euclidean norm over all feature columns, so every
//! column must be in the threshold's unit ([`Stillness`], e.g. `2mm`). The
//! last still sample before the motion and the first after it are kept,
//! so the trimmed repetition starts and ends where the motion does.
//!
//! ## Warnings
//! [`inspect`] looks at the repetitions of one action and reports, without
//! refusing them ([`Warning`]):
//! - two repetitions with equal samples (the same values at the same
//!   times after their first, to a microsecond): a file copied twice, not
//!   two demonstrations;
//! - a repetition whose duration differs from the median by more than a
//!   factor of [`DURATION_FACTOR`] (a recording cut short or left running);
//! - a time step more than [`JUMP_FACTOR`] times the median step (a gap in
//!   the log). Time going backwards is already an error when reading.
//!
//! ## Clocks
//! A YARP `dataDumper` log's times are absolute (seconds since 1970, about
//! 1.7·10⁹); cgda's CSVs and `cgda demos` outputs start near 0. A
//! recording whose first time is at least [`ABSOLUTE_CLOCK_S`] (11.6 days)
//! is taken to be on an absolute clock, and only such recordings are
//! compared: relative clocks say nothing about when a recording was made,
//! so nothing here can fire on them. [`clocks`] looks at the repetitions of
//! one action, recorded one after another in one session:
//! - two repetitions whose clocks overlap were recorded at the same time:
//!   two sensors' logs of one demonstration (an arm log and a paint log),
//!   not two repetitions;
//! - a repetition whose clock is more than [`SESSION_GAP_FACTOR`] times the
//!   median duration away from every other's (the lab's arm logs were
//!   5,285 s off their paint logs) is from another session, or its
//!   computer's clock is off: say by how many seconds.
//!
//! ## Orientation columns
//! [`rotation_flips`] warns about the columns of an orientation feature
//! ([`crate::scene::Orientation`]) that averaging would get wrong: a
//! rotation vector (`rx_deg, ry_deg, rz_deg`) within [`FLIP_MARGIN_DEG`] of
//! 180°, where it flips to the opposite axis, and a quaternion (`qx, qy,
//! qz, qw`) that changes sign between two samples.

use std::fmt;

use super::{TimeSeries, unit};
use crate::error::{Error, Field, Result};
use crate::format::number;

/// A repetition whose duration is more than this factor above or below the
/// median duration is reported.
pub const DURATION_FACTOR: f64 = 1.5;

/// A time step more than this many times the series' median step is
/// reported as a jump.
pub const JUMP_FACTOR: f64 = 10.0;

/// A recording whose first time is at least this (seconds; 11.6 days) is on
/// an absolute clock.
pub const ABSOLUTE_CLOCK_S: f64 = 1e6;

/// A repetition on an absolute clock more than this many median durations
/// away from every other repetition is reported.
pub const SESSION_GAP_FACTOR: f64 = 10.0;

/// A rotation vector closer than this to 180° (degrees) is reported.
pub const FLIP_MARGIN_DEG: f64 = 10.0;

/// A stillness threshold with its unit: features that change by less than
/// `amount` (Euclidean norm over the columns, in `unit`) are still.
#[derive(Debug, Clone, PartialEq)]
pub struct Stillness {
    amount: f64,
    unit: &'static str,
}

impl Stillness {
    /// Parses a number followed by a unit, such as `2mm`, `0.5pct` or
    /// `1%`: the unit is one a column name states by its suffix (`mm`,
    /// `m`, `cm`, `pct` or `%`, `deg`, `rad`, `px`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] ([`Field::IdleThreshold`]) for a missing
    /// or unknown unit, or an amount that is not a non-negative number.
    pub fn parse(text: &str) -> Result<Self> {
        let text = text.trim();
        let split = text
            .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+'))
            .unwrap_or(text.len());
        let (amount, suffix) = text.split_at(split);
        let suffix = if suffix.trim() == "%" {
            "pct"
        } else {
            suffix.trim()
        };
        let bad = |message: String| Error::InvalidParameter {
            field: Field::IdleThreshold,
            message,
        };
        let unit = unit(&format!("x_{suffix}"))
            .map(|(_, u)| u)
            .filter(|_| !suffix.is_empty())
            .ok_or_else(|| {
                bad(format!(
                    "`{text}` needs a unit after the number, the unit of the feature columns: such as 2mm, 0.5pct or 1deg"
                ))
            })?;
        let amount: f64 = amount
            .parse()
            .ok()
            .filter(|a: &f64| a.is_finite() && *a >= 0.0)
            .ok_or_else(|| {
                bad(format!(
                    "`{text}` must start with a non-negative number, such as 2mm"
                ))
            })?;
        Ok(Self { amount, unit })
    }

    /// The threshold, in [`Self::unit`].
    #[must_use]
    pub fn amount(&self) -> f64 {
        self.amount
    }

    /// The unit (`mm`, `%`, …).
    #[must_use]
    pub fn unit(&self) -> &'static str {
        self.unit
    }
}

impl fmt::Display for Stillness {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", number(self.amount), self.unit)
    }
}

/// A repetition with its idle lead-in and tail dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Trimmed {
    /// The repetition from the start of its motion to its end.
    pub series: TimeSeries,
    /// Seconds dropped at the start.
    pub lead_s: f64,
    /// Seconds dropped at the end.
    pub tail_s: f64,
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Drops `series`'s leading and trailing stillness (see the module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] ([`Field::IdleThreshold`]) when a column is
/// not in the threshold's unit; [`Error::InvalidValue`] when no sample
/// differs from the first by more than the threshold (nothing moves).
pub fn trim_idle(series: &TimeSeries, still: &Stillness) -> Result<Trimmed> {
    for name in series.names() {
        let column_unit = unit(name).map(|(_, u)| u);
        if column_unit != Some(still.unit) {
            return Err(Error::InvalidParameter {
                field: Field::IdleThreshold,
                message: format!(
                    "{}: column `{name}` is {}, but the threshold {still} is in {}; every feature column must be in the threshold's unit (pick columns, or convert them on read)",
                    series.source(),
                    column_unit
                        .map_or_else(|| "without a unit suffix".to_owned(), |u| format!("in {u}")),
                    still.unit
                ),
            });
        }
    }
    let n = series.len();
    let moves = |i: usize, from: usize| distance(series.row(i), series.row(from)) > still.amount;
    let Some(first_moving) = (0..n).find(|&i| moves(i, 0)) else {
        return Err(Error::InvalidValue {
            name: series.source().to_owned(),
            message: format!(
                "no sample differs from the first by more than {still}: the whole repetition is still; lower the idle threshold or leave the file out"
            ),
        });
    };
    let start = first_moving - 1;
    let end = (start..n)
        .rev()
        .find(|&i| moves(i, n - 1))
        .map_or(n - 1, |i| i + 1);
    let times = series.times();
    let w = series.width();
    let trimmed = TimeSeries {
        source: series.source().to_owned(),
        names: series.names().to_vec(),
        times: times[start..=end].to_vec(),
        values: series.values()[start * w..(end + 1) * w].to_vec(),
    };
    Ok(Trimmed {
        series: trimmed,
        lead_s: times[start] - times[0],
        tail_s: times[n - 1] - times[end],
    })
}

/// Something odd about a set of recordings, reported but not refused.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// Two repetitions have equal samples.
    Identical {
        /// The earlier file.
        first: String,
        /// The file equal to it.
        second: String,
    },
    /// A repetition's duration is far from the median.
    Duration {
        /// The file.
        source_name: String,
        /// Its duration, seconds.
        seconds: f64,
        /// The median duration, seconds.
        median: f64,
    },
    /// A time step far above the median step.
    TimeJump {
        /// The file.
        source_name: String,
        /// The 1-based index of the sample after the gap.
        sample: usize,
        /// Its time, seconds.
        at: f64,
        /// The step, seconds.
        step: f64,
        /// The median step, seconds.
        median_step: f64,
    },
    /// Two repetitions on absolute clocks were recorded at the same time.
    ClockOverlap {
        /// The one that starts first.
        first: String,
        /// The one that starts while it runs.
        second: String,
        /// How long both run, seconds.
        seconds: f64,
    },
    /// A repetition on an absolute clock is far from every other one.
    ClockGap {
        /// The file.
        source_name: String,
        /// The repetition nearest to it in time.
        nearest: String,
        /// Seconds between the two (from the end of the earlier to the
        /// start of the later).
        seconds: f64,
        /// Signed seconds from the nearest one's start to this one's.
        offset: f64,
        /// The median duration, seconds.
        median: f64,
    },
    /// Orientation columns that averaging would get wrong.
    RotationFlip {
        /// The file.
        source_name: String,
        /// The 1-based index of the first such sample.
        sample: usize,
        /// Its time, seconds.
        at: f64,
        /// What is wrong there.
        what: String,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Identical { first, second } => write!(
                f,
                "{second}: the same samples as {first} (a copy, not another repetition); leave one out"
            ),
            Self::Duration {
                source_name,
                seconds,
                median,
            } => write!(
                f,
                "{source_name}: lasts {seconds:.2} s, more than {DURATION_FACTOR}× from the median {median:.2} s; a recording cut short or left running?"
            ),
            Self::TimeJump {
                source_name,
                sample,
                at,
                step,
                median_step,
            } => write!(
                f,
                "{source_name}: time jumps by {step:.3} s before sample {sample} (t = {at:.3} s), more than {JUMP_FACTOR}× the median step of {median_step:.4} s; a gap in the log?"
            ),
            Self::ClockOverlap {
                first,
                second,
                seconds,
            } => write!(
                f,
                "{second}: recorded at the same time as {first} ({seconds:.2} s overlap on their absolute clocks): repetitions are recorded one after another, so these are two logs of one demonstration (an arm log and a paint log?), not two repetitions; generalize each kind of log on its own"
            ),
            Self::ClockGap {
                source_name,
                nearest,
                seconds,
                offset,
                median,
            } => write!(
                f,
                "{source_name}: its clock is {seconds:.0} s away from the nearest other repetition, {nearest} (starts {offset:+.0} s from it), more than {SESSION_GAP_FACTOR}× the median duration {median:.2} s: a recording of another session, or a computer whose clock is off by that much? Shift its timestamps if the clock is off, or leave it out"
            ),
            Self::RotationFlip {
                source_name,
                sample,
                at,
                what,
            } => write!(
                f,
                "{source_name}: {what} at sample {sample} (t = {at:.3} s), so averaging repetitions there mixes one rotation's two coordinates; give the scene's orientation feature a `reference` near the recorded orientations and record rotation vectors relative to it"
            ),
        }
    }
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n.is_multiple_of(2) {
        f64::midpoint(values[n / 2 - 1], values[n / 2])
    } else {
        values[n / 2]
    }
}

/// Relative times closer than this (a microsecond) are the same: a copy
/// shifted by an absolute offset differs by rounding only.
const SAME_TIME_S: f64 = 1e-6;

fn same_samples(a: &TimeSeries, b: &TimeSeries) -> bool {
    a.names() == b.names()
        && a.len() == b.len()
        && a.values() == b.values()
        && a.times()
            .iter()
            .zip(b.times())
            .all(|(ta, tb)| ((ta - a.times()[0]) - (tb - b.times()[0])).abs() <= SAME_TIME_S)
}

/// The time jumps of one series (see the module docs); none for fewer
/// than three samples.
#[must_use]
pub fn time_jumps(series: &TimeSeries) -> Vec<Warning> {
    let t = series.times();
    if t.len() < 3 {
        return Vec::new();
    }
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let median_step = median(steps.clone());
    steps
        .iter()
        .enumerate()
        .filter(|&(_, &s)| s > JUMP_FACTOR * median_step)
        .map(|(i, &step)| Warning::TimeJump {
            source_name: series.source().to_owned(),
            sample: i + 2,
            at: t[i + 1],
            step,
            median_step,
        })
        .collect()
}

/// Pairs of repetitions with equal samples: each later one with the
/// first one it equals.
#[must_use]
pub fn identical(repetitions: &[TimeSeries]) -> Vec<Warning> {
    repetitions
        .iter()
        .enumerate()
        .filter_map(|(j, b)| {
            repetitions[..j]
                .iter()
                .find(|a| same_samples(a, b))
                .map(|a| Warning::Identical {
                    first: a.source().to_owned(),
                    second: b.source().to_owned(),
                })
        })
        .collect()
}

/// The repetitions whose duration is more than [`DURATION_FACTOR`] above
/// or below the median duration.
#[must_use]
pub fn durations(repetitions: &[TimeSeries]) -> Vec<Warning> {
    let duration = |s: &TimeSeries| match s.times() {
        [first, .., last] => last - first,
        _ => 0.0,
    };
    if repetitions.is_empty() {
        return Vec::new();
    }
    let median = median(repetitions.iter().map(duration).collect());
    repetitions
        .iter()
        .filter_map(|rep| {
            let seconds = duration(rep);
            (seconds > DURATION_FACTOR * median || seconds * DURATION_FACTOR < median).then(|| {
                Warning::Duration {
                    source_name: rep.source().to_owned(),
                    seconds,
                    median,
                }
            })
        })
        .collect()
}

/// The time range of a recording on an absolute clock (see the module
/// docs), or `None`.
fn absolute_span(series: &TimeSeries) -> Option<(f64, f64)> {
    match series.times() {
        [first, .., last] if *first >= ABSOLUTE_CLOCK_S => Some((*first, *last)),
        [only] if *only >= ABSOLUTE_CLOCK_S => Some((*only, *only)),
        _ => None,
    }
}

/// Repetitions on absolute clocks that overlap, and those far from every
/// other one (see the module docs); nothing for relative clocks.
#[must_use]
pub fn clocks(repetitions: &[TimeSeries]) -> Vec<Warning> {
    let mut spans: Vec<(f64, f64, &str)> = repetitions
        .iter()
        .filter_map(|r| absolute_span(r).map(|(a, b)| (a, b, r.source())))
        .collect();
    if spans.len() < 2 {
        return Vec::new();
    }
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut warnings = Vec::new();
    for (i, (start, _, name)) in spans.iter().enumerate() {
        if let Some((_, end, first)) = spans[..i].iter().find(|(_, end, _)| end > start) {
            warnings.push(Warning::ClockOverlap {
                first: (*first).to_owned(),
                second: (*name).to_owned(),
                seconds: end.min(spans[i].1) - start,
            });
        }
    }
    let median = median(spans.iter().map(|(a, b, _)| b - a).collect());
    let gap = |a: &(f64, f64, &str), b: &(f64, f64, &str)| (b.0 - a.1).max(a.0 - b.1).max(0.0);
    for (i, span) in spans.iter().enumerate() {
        let nearest = spans
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, other)| (gap(span, other), other))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((seconds, other)) = nearest
            && seconds > SESSION_GAP_FACTOR * median
        {
            warnings.push(Warning::ClockGap {
                source_name: span.2.to_owned(),
                nearest: other.2.to_owned(),
                seconds,
                offset: span.0 - other.0,
                median,
            });
        }
    }
    warnings
}

/// A series' orientation columns that averaging would get wrong (see the
/// module docs): its first sample of a rotation vector within
/// [`FLIP_MARGIN_DEG`] of 180°, and its first quaternion sign change.
#[must_use]
pub fn rotation_flips(series: &TimeSeries) -> Vec<Warning> {
    let columns = |names: &[&str]| -> Option<Vec<usize>> {
        names.iter().map(|n| series.position(n)).collect()
    };
    let warn = |i: usize, what: String| Warning::RotationFlip {
        source_name: series.source().to_owned(),
        sample: i + 1,
        at: series.times()[i],
        what,
    };
    let mut warnings = Vec::new();
    if let Some(r) = columns(&["rx_deg", "ry_deg", "rz_deg"]) {
        let angle = |i: usize| {
            let row = series.row(i);
            r.iter().map(|&c| row[c] * row[c]).sum::<f64>().sqrt()
        };
        if let Some(i) = (0..series.len()).find(|&i| angle(i) > 180.0 - FLIP_MARGIN_DEG) {
            warnings.push(warn(
                i,
                format!(
                    "the rotation vector (rx_deg, ry_deg, rz_deg) turns {:.1}°, within {FLIP_MARGIN_DEG}° of 180° where it flips to the opposite axis,",
                    angle(i)
                ),
            ));
        }
    }
    if let Some(q) = columns(&["qx", "qy", "qz", "qw"]) {
        let dot = |i: usize, j: usize| {
            let (a, b) = (series.row(i), series.row(j));
            q.iter().map(|&c| a[c] * b[c]).sum::<f64>()
        };
        if let Some(i) = (1..series.len()).find(|&i| dot(i - 1, i) < 0.0) {
            warnings.push(warn(
                i,
                "the quaternion (qx, qy, qz, qw) changes sign (q and -q are one rotation)".into(),
            ));
        }
    }
    warnings
}

/// Everything [`Warning`] reports about the repetitions of one action:
/// [`identical`], [`durations`], [`clocks`], then each one's
/// [`time_jumps`] and [`rotation_flips`].
#[must_use]
pub fn inspect(repetitions: &[TimeSeries]) -> Vec<Warning> {
    let mut warnings = identical(repetitions);
    warnings.extend(durations(repetitions));
    warnings.extend(clocks(repetitions));
    warnings.extend(repetitions.iter().flat_map(time_jumps));
    warnings.extend(repetitions.iter().flat_map(rotation_flips));
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x_mm` still at 0 for `idle` samples, a ramp of 10 mm per sample for
    /// `moving`, then still for `tail`; 10 Hz.
    fn ramp(idle: usize, moving: usize, tail: usize) -> TimeSeries {
        let mut x = vec![0.0; idle];
        x.extend((1..=moving).map(|i| 10.0 * i as f64));
        x.extend(std::iter::repeat_n(10.0 * moving as f64, tail));
        let times = (0..x.len()).map(|i| i as f64 / 10.0).collect();
        TimeSeries::new("rep.csv", vec!["x_mm".into()], times, x).unwrap()
    }

    #[test]
    fn the_idle_lead_in_and_tail_are_dropped_keeping_the_motions_ends() {
        let t = trim_idle(&ramp(30, 20, 15), &Stillness::parse("2mm").unwrap()).unwrap();
        // Samples 0..29 are still; 29 (the last still one) is kept.
        assert!((t.lead_s - 2.9).abs() < 1e-12, "{}", t.lead_s);
        // Samples 49..64 are the final value; 49 is the motion's last.
        assert!((t.tail_s - 1.5).abs() < 1e-12, "{}", t.tail_s);
        assert_eq!(t.series.len(), 21);
        assert_eq!(t.series.row(0), [0.0]);
        assert_eq!(t.series.row(20), [200.0]);
    }

    #[test]
    fn a_series_that_moves_from_the_start_is_kept_whole() {
        let s = ramp(1, 20, 0);
        let t = trim_idle(&s, &Stillness::parse("2mm").unwrap()).unwrap();
        assert_eq!((t.lead_s, t.tail_s), (0.0, 0.0));
        assert_eq!(t.series, s);
    }

    #[test]
    fn a_still_series_or_a_threshold_in_another_unit_is_refused() {
        let e = trim_idle(&ramp(5, 1, 0), &Stillness::parse("20mm").unwrap()).unwrap_err();
        assert!(
            e.to_string().contains("the whole repetition is still"),
            "{e}"
        );
        let e = trim_idle(&ramp(5, 5, 0), &Stillness::parse("2pct").unwrap()).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::IdleThreshold,
                    ..
                }
            ) && e.to_string().contains("`x_mm` is in mm"),
            "{e}"
        );
    }

    #[test]
    fn thresholds_need_a_number_and_a_unit() {
        assert_eq!(Stillness::parse("1%").unwrap().unit(), "%");
        assert_eq!(Stillness::parse("0.5 pct").unwrap().amount(), 0.5);
        for bad in ["2", "mm", "-1mm", "2furlongs", "nanmm"] {
            let e = Stillness::parse(bad).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter {
                        field: Field::IdleThreshold,
                        ..
                    }
                ),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn copies_durations_and_gaps_are_reported() {
        let a = ramp(5, 20, 5);
        let b = TimeSeries::new(
            "copy.csv",
            a.names().to_vec(),
            a.times().iter().map(|t| t + 5285.0).collect(),
            a.values().to_vec(),
        )
        .unwrap();
        let short = ramp(0, 10, 0);
        let mut gap = ramp(5, 20, 5);
        for t in &mut gap.times[20..] {
            *t += 3.0;
        }
        gap.source = "gap.csv".into();
        let w = inspect(&[a, b, short, gap]);
        assert!(
            w.contains(&Warning::Identical {
                first: "rep.csv".into(),
                second: "copy.csv".into()
            }),
            "{w:?}"
        );
        assert!(
            w.iter().any(
                |w| matches!(w, Warning::Duration { seconds, .. } if (seconds - 0.9).abs() < 1e-9)
            ),
            "{w:?}"
        );
        let jumps: Vec<_> = w
            .iter()
            .filter(|w| matches!(w, Warning::TimeJump { .. }))
            .collect();
        assert_eq!(jumps.len(), 1, "{w:?}");
        let text = jumps[0].to_string();
        assert!(
            text.starts_with("gap.csv: time jumps by 3.100 s before sample 21"),
            "{text}"
        );
    }

    /// `ramp(5, 20, 5)` (2.9 s) starting at `start` seconds.
    fn at(start: f64, name: &str) -> TimeSeries {
        let r = ramp(5, 20, 5);
        TimeSeries::new(
            name,
            r.names().to_vec(),
            r.times().iter().map(|t| t + start).collect(),
            r.values().to_vec(),
        )
        .unwrap()
    }

    #[test]
    fn absolute_clocks_far_apart_or_overlapping_are_reported() {
        const T0: f64 = 1.7e9;
        // One session: a repetition every 10 s, one 5,285 s off.
        let session: Vec<TimeSeries> = (0..4)
            .map(|i| at(T0 + 10.0 * f64::from(i), &format!("rep{i}.log")))
            .chain([at(T0 + 30.0 + 5285.0, "late.log")])
            .collect();
        let w = clocks(&session);
        assert_eq!(w.len(), 1, "{w:?}");
        let Warning::ClockGap {
            source_name,
            nearest,
            seconds,
            offset,
            median,
        } = &w[0]
        else {
            panic!("{w:?}");
        };
        assert_eq!(
            (source_name.as_str(), nearest.as_str()),
            ("late.log", "rep3.log")
        );
        // rep3 ends 2.9 s after it starts at T0 + 30 s.
        assert!((seconds - 5282.1).abs() < 1e-6 && (offset - 5285.0).abs() < 1e-6);
        assert!((median - 2.9).abs() < 1e-6);
        let text = w[0].to_string();
        assert!(
            text.starts_with("late.log: its clock is 5282 s away from the nearest other repetition, rep3.log (starts +5285 s from it)"),
            "{text}"
        );
        assert!(text.contains("Shift its timestamps"), "{text}");
        // Two logs of one demonstration given as two repetitions.
        let w = clocks(&[at(T0, "arm.log"), at(T0 + 1.0, "paint.log")]);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            matches!(&w[0], Warning::ClockOverlap { first, second, seconds }
                if first == "arm.log" && second == "paint.log" && (seconds - 1.9).abs() < 1e-6),
            "{w:?}"
        );
        assert!(
            w[0].to_string()
                .contains("generalize each kind of log on its own")
        );
        // The same 5,285 s on relative clocks (starting near 0, as cgda's
        // CSVs and `cgda demos` do) says nothing.
        let relative: Vec<TimeSeries> = (0..4)
            .map(|i| at(f64::from(i) * 0.1, &format!("rel{i}.csv")))
            .chain([at(5285.0, "late.csv")])
            .collect();
        assert!(clocks(&relative).is_empty());
    }

    #[test]
    fn rotation_vectors_near_180_degrees_and_quaternion_sign_changes_are_reported() {
        let series = |names: &[&str], rows: &[&[f64]]| {
            TimeSeries::new(
                "rot.csv",
                names.iter().map(|n| (*n).to_owned()).collect(),
                (0..rows.len()).map(|i| i as f64 * 0.5).collect(),
                rows.concat(),
            )
            .unwrap()
        };
        let r = ["rx_deg", "ry_deg", "rz_deg"];
        let w = rotation_flips(&series(
            &r,
            &[&[0.0, 0.0, 90.0], &[0.0, 120.0, 100.0], &[0.0, 0.0, 171.0]],
        ));
        assert_eq!(w.len(), 1, "{w:?}");
        let text = w[0].to_string();
        assert!(
            text.starts_with("rot.csv: the rotation vector (rx_deg, ry_deg, rz_deg) turns 171.0°, within 10° of 180°") && text.contains("sample 3 (t = 1.000 s)") && text.contains("`reference`"),
            "{text}"
        );
        assert!(rotation_flips(&series(&r, &[&[0.0, 0.0, 90.0], &[0.0, 0.0, 169.0]])).is_empty());
        let q = ["qx", "qy", "qz", "qw"];
        let w = rotation_flips(&series(
            &q,
            &[
                &[0.0, 0.0, 0.7, 0.71],
                &[0.0, 0.0, 0.72, 0.69],
                &[0.0, 0.0, -0.73, -0.68],
            ],
        ));
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].to_string().contains("changes sign") && w[0].to_string().contains("sample 3"));
        assert!(
            rotation_flips(&series(
                &q,
                &[&[0.0, 0.0, 0.7, 0.71], &[0.0, 0.0, 0.72, 0.69]]
            ))
            .is_empty()
        );
        // Other columns are not orientation columns.
        assert!(rotation_flips(&ramp(5, 20, 5)).is_empty());
    }

    #[test]
    fn ordinary_repetitions_raise_no_warning() {
        assert!(inspect(&[ramp(5, 20, 5), ramp(3, 22, 4), ramp(0, 25, 1)]).is_empty());
    }
}
