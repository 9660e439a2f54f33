//! Recognition: which generalized action a demonstration is, by Dynamic
//! Time Warping (the second part of the CGDA framework).
//!
//! ## Algorithm
//! Given generalized actions A_1..A_K (each a feature trajectory, as
//! [`crate::generalize`] samples it) and a query Q (one demonstration):
//!
//! 1. **Which actions.** Q is compared with every action whose feature
//!    columns Q all has, on that action's columns; its other columns are
//!    ignored. An action with a column Q lacks is skipped and reported.
//! 2. **Time rescaling.** Q and each A_k are mapped to rescaled time
//!    u = (t − t_first)/(t_last − t_first) ∈ [0, 1], as the generalization
//!    does, and resampled at M evenly spaced u, ends included, by linear
//!    interpolation ([`DEFAULT_SAMPLES`]).
//! 3. **Comparable scales.** Each feature f is divided by a scale s_f
//!    ([`Scaling`]). By default the features sharing a unit (the suffix of
//!    their name: `x_mm`, `y_mm` and `z_mm` are all mm) share one scale:
//!    their spread over the actions' resampled trajectories, pooled, i.e.
//!    the root mean square deviation of every such column from its own
//!    mean, over every action that has it. One scale per unit keeps the
//!    geometry (a circle stays round); a unit's spread over all the
//!    actions, rather than each action's own, puts every action on the same
//!    footing: a wide action does not look closer to everything. A column
//!    without a recognized unit is a group of its own. A group that is
//!    constant over every action has nothing to separate; its scale is 1
//!    (its own unit).
//! 4. **Score.** score_k = DTW(Q̃, Ã_k) / (M · √F_k): the multivariate
//!    DTW with Euclidean per-sample cost ([`dtw`]), optionally within a
//!    Sakoe–Chiba band of a fraction of the rescaled duration, divided by
//!    the samples M and by √F_k for the F_k features compared, so that
//!    actions compared on different numbers of features stay comparable
//!    (a deviation of one scale in every feature scores about 1 per
//!    sample, whatever F). The best match is the lowest score; ties go to
//!    the action given first.
//!
//! Leave-one-out evaluation ([`leave_one_out`]) generalizes each action
//! without one of its repetitions, with the others' full generalizations
//! beside it, classifies the repetition left out, and counts the results
//! in a confusion matrix.
//!
//! ## Our interpretation
//! The paper compares the query's trajectory with each generalized one by
//! DTW and does not say how features of different units are weighed, nor
//! how the score is normalized. The lab's code (`CgdaRecognitionLib`)
//! compares raw values, which makes mm outweigh %; we put them on
//! comparable scales as above ([`Scaling::Raw`] is the raw comparison).
//! Rescaling both trajectories to [0, 1] before the DTW follows the
//! generalization's own time rescaling: the DTW then only warps the pace
//! within an action, not its total duration.
//!
//! ## References
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "Action effect
//!   generalization, recognition and execution through Continuous
//!   Goal-Directed Actions", ICRA 2014.
//! - H. Sakoe, S. Chiba, "Dynamic programming algorithm optimization for
//!   spoken word recognition", IEEE Trans. ASSP 26(1), 1978.
//! - `roboticslab-uc3m/xgnitive`, `libraries/CgdaRecognitionLib`: the
//!   lab's DTW recognizer.

pub mod dtw;
mod loo;
#[cfg(test)]
mod tests;

pub use dtw::{Cost, Dtw};
pub use loo::{Confusion, DemonstrationSet, Trial, leave_one_out};

use crate::error::{Error, Field, Result};
use crate::series::TimeSeries;

/// Samples M each trajectory is resampled to: the number `cgda generalize`
/// samples a generalized trajectory at by default, so that a generalization
/// is compared sample for sample.
pub const DEFAULT_SAMPLES: usize = 200;

/// Most samples M per trajectory: a DTW costs M² cells per action.
pub const MAX_SAMPLES: usize = 10_000;

/// How features are put on comparable scales (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scaling {
    /// One scale per unit: the pooled spread of the columns sharing it
    /// over every action (the default).
    #[default]
    PerUnit,
    /// One scale per feature column: its spread over every action.
    PerFeature,
    /// No scaling: every feature in its own unit (the lab's recognizer).
    Raw,
}

impl Scaling {
    /// Every scaling with its name, for front ends.
    pub const ALL: &'static [(&'static str, Self)] = &[
        ("unit", Self::PerUnit),
        ("feature", Self::PerFeature),
        ("raw", Self::Raw),
    ];

    /// The scaling's name in [`Scaling::ALL`].
    #[must_use]
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, s)| *s == self)
            .map_or("unit", |(n, _)| n)
    }
}

/// Recognition settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Samples M per rescaled trajectory.
    pub samples: usize,
    /// Sakoe–Chiba band half-width as a fraction of the rescaled duration
    /// (0 to 1; `None`: no band, as the paper's DTW): a radius of
    /// round(window · (M − 1)) samples.
    pub window: Option<f64>,
    /// How features are scaled.
    pub scaling: Scaling,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            samples: DEFAULT_SAMPLES,
            window: None,
            scaling: Scaling::PerUnit,
        }
    }
}

impl Options {
    fn check(&self) -> Result<()> {
        if !(2..=MAX_SAMPLES).contains(&self.samples) {
            return Err(Error::InvalidParameter {
                field: Field::Samples,
                message: format!(
                    "recognition resamples each trajectory at 2 to {MAX_SAMPLES} samples, got {}",
                    self.samples
                ),
            });
        }
        if let Some(w) = self.window
            && !(w.is_finite() && (0.0..=1.0).contains(&w))
        {
            return Err(Error::InvalidParameter {
                field: Field::Window,
                message: format!("is a fraction of the rescaled duration, from 0 to 1, got {w}"),
            });
        }
        Ok(())
    }

    /// The band's radius in samples.
    fn radius(&self) -> Option<usize> {
        self.window
            .map(|w| (w * (self.samples - 1) as f64).round() as usize)
    }
}

/// A generalized action: its name and its feature trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    /// The action's name.
    pub name: String,
    /// Its generalized trajectory (any time base: it is rescaled).
    pub trajectory: TimeSeries,
}

/// The scale of one feature column.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// The column.
    pub feature: String,
    /// What it is divided by, in its unit.
    pub scale: f64,
    /// The group whose spread it is: the unit, the column's own name, or
    /// `raw`.
    pub group: String,
    /// Whether the group is constant over every action (scale 1).
    pub constant: bool,
}

/// One action's score against a query.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    /// The action.
    pub action: String,
    /// The features compared (the action's).
    pub features: Vec<String>,
    /// The DTW distance between the scaled, rescaled trajectories.
    pub distance: f64,
    /// distance / (M · √F): lower is closer.
    pub score: f64,
}

/// An action a query could not be compared with.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The action.
    pub action: String,
    /// Its columns the query lacks.
    pub missing: Vec<String>,
}

/// A query's scores against every action it shares features with.
#[derive(Debug, Clone, PartialEq)]
pub struct Recognition {
    /// The query's source.
    pub query: String,
    /// One per action compared, in the actions' order.
    pub scores: Vec<Score>,
    /// The actions not compared.
    pub skipped: Vec<Skipped>,
    /// Index in `scores` of the best match (lowest score; ties: first).
    pub best: usize,
}

impl Recognition {
    /// The best match's score.
    #[must_use]
    pub fn best(&self) -> &Score {
        &self.scores[self.best]
    }
}

/// Actions prepared for recognition: each trajectory rescaled, resampled
/// and scaled once.
#[derive(Debug, Clone)]
pub struct Recognizer {
    options: Options,
    actions: Vec<Prepared>,
    scales: Vec<Scale>,
}

#[derive(Debug, Clone)]
struct Prepared {
    name: String,
    features: Vec<String>,
    /// M × F, row-major, scaled.
    values: Vec<f64>,
}

impl Recognizer {
    /// Prepares `actions` (see the module docs).
    ///
    /// # Errors
    /// [`Error::NoInput`] for no action, [`Error::InvalidValue`] for two
    /// actions of the same name or an action without feature columns,
    /// [`Error::TooFewSamples`] for a trajectory of one sample, or
    /// [`Error::InvalidParameter`] for bad [`Options`].
    pub fn new(actions: &[Action], options: &Options) -> Result<Self> {
        options.check()?;
        if actions.is_empty() {
            return Err(Error::NoInput {
                what: "action",
                hint: "give at least one generalized action to compare with",
            });
        }
        let mut resampled = Vec::with_capacity(actions.len());
        for (k, action) in actions.iter().enumerate() {
            if actions[..k].iter().any(|a| a.name == action.name) {
                return Err(Error::InvalidValue {
                    name: format!("action `{}`", action.name),
                    message: "is given twice; every action needs its own name".into(),
                });
            }
            let t = &action.trajectory;
            if t.width() == 0 {
                return Err(Error::InvalidValue {
                    name: t.source().to_owned(),
                    message: format!(
                        "(action `{}`) has no feature column besides `t`",
                        action.name
                    ),
                });
            }
            let all: Vec<usize> = (0..t.width()).collect();
            resampled.push(rescale(t, &all, options.samples)?);
        }
        let scales = scales(actions, &resampled, options);
        let prepared = actions
            .iter()
            .zip(resampled)
            .map(|(action, mut values)| {
                let names = action.trajectory.names();
                let divisors: Vec<f64> = names.iter().map(|n| scale_of(&scales, n)).collect();
                for row in values.chunks_exact_mut(names.len()) {
                    for (v, s) in row.iter_mut().zip(&divisors) {
                        *v /= s;
                    }
                }
                Prepared {
                    name: action.name.clone(),
                    features: names.to_vec(),
                    values,
                }
            })
            .collect();
        Ok(Self {
            options: *options,
            actions: prepared,
            scales,
        })
    }

    /// The scale of every feature column of the actions, in the order the
    /// columns first appear.
    #[must_use]
    pub fn scales(&self) -> &[Scale] {
        &self.scales
    }

    /// The settings.
    #[must_use]
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Scores `query` against every action it shares features with.
    ///
    /// # Errors
    /// [`Error::NoCommonFeatures`] if the query lacks a column of every
    /// action; [`Error::TooFewSamples`] for a query of one sample.
    pub fn recognize(&self, query: &TimeSeries) -> Result<Recognition> {
        let m = self.options.samples;
        let mut dtw = Dtw::new(Cost::Euclidean, self.options.radius());
        let mut scores = Vec::new();
        let mut skipped = Vec::new();
        for action in &self.actions {
            let columns: Vec<Option<usize>> =
                action.features.iter().map(|f| query.position(f)).collect();
            if columns.iter().any(Option::is_none) {
                skipped.push(Skipped {
                    action: action.name.clone(),
                    missing: action
                        .features
                        .iter()
                        .zip(&columns)
                        .filter(|(_, c)| c.is_none())
                        .map(|(f, _)| f.clone())
                        .collect(),
                });
                continue;
            }
            let columns: Vec<usize> = columns.into_iter().flatten().collect();
            let mut q = rescale(query, &columns, m)?;
            let f = columns.len();
            for row in q.chunks_exact_mut(f) {
                for (v, name) in row.iter_mut().zip(&action.features) {
                    *v /= scale_of(&self.scales, name);
                }
            }
            let distance = dtw.distance(&q, &action.values, f)?;
            scores.push(Score {
                action: action.name.clone(),
                features: action.features.clone(),
                distance,
                score: distance / (m as f64 * (f as f64).sqrt()),
            });
        }
        if scores.is_empty() {
            return Err(Error::NoCommonFeatures {
                source_name: query.source().to_owned(),
                found: query.names().join(","),
                actions: self
                    .actions
                    .iter()
                    .map(|a| format!("{}: {}", a.name, a.features.join(",")))
                    .collect::<Vec<_>>()
                    .join("; "),
            });
        }
        let best = (0..scores.len())
            .min_by(|&i, &j| scores[i].score.total_cmp(&scores[j].score).then(i.cmp(&j)))
            .unwrap_or(0);
        Ok(Recognition {
            query: query.source().to_owned(),
            scores,
            skipped,
            best,
        })
    }
}

/// `series`' `columns` at `m` evenly spaced rescaled times u ∈ [0, 1],
/// by linear interpolation; row-major, `m × columns.len()`.
fn rescale(series: &TimeSeries, columns: &[usize], m: usize) -> Result<Vec<f64>> {
    let n = series.len();
    if n < 2 {
        return Err(Error::TooFewSamples {
            source_name: series.source().to_owned(),
            found: n,
        });
    }
    let times = series.times();
    let (t0, t1) = (times[0], times[n - 1]);
    let mut out = Vec::with_capacity(m * columns.len());
    let mut k = 0;
    for i in 0..m {
        // Ends exactly: the first and last samples.
        let t = if i + 1 == m {
            t1
        } else {
            t0 + (t1 - t0) * (i as f64 / (m - 1) as f64)
        };
        while k + 2 < n && times[k + 1] <= t {
            k += 1;
        }
        let (ta, tb) = (times[k], times[k + 1]);
        let s = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        let (ra, rb) = (series.row(k), series.row(k + 1));
        out.extend(columns.iter().map(|&c| ra[c] + s * (rb[c] - ra[c])));
    }
    Ok(out)
}

fn scale_of(scales: &[Scale], feature: &str) -> f64 {
    scales
        .iter()
        .find(|s| s.feature == feature)
        .map_or(1.0, |s| s.scale)
}

/// The group a column's scale is pooled over.
fn group(name: &str, scaling: Scaling) -> String {
    match scaling {
        Scaling::PerUnit => {
            crate::series::unit(name).map_or_else(|| name.to_owned(), |(_, unit)| unit.to_owned())
        }
        Scaling::PerFeature => name.to_owned(),
        Scaling::Raw => "raw".to_owned(),
    }
}

/// Every column's scale (see the module docs), from the actions'
/// resampled trajectories.
fn scales(actions: &[Action], resampled: &[Vec<f64>], options: &Options) -> Vec<Scale> {
    let mut features: Vec<String> = Vec::new();
    for a in actions {
        for n in a.trajectory.names() {
            if !features.contains(n) {
                features.push(n.clone());
            }
        }
    }
    // Each column's values over every action that has it, and their mean.
    let pooled: Vec<(Vec<f64>, f64)> = features
        .iter()
        .map(|feature| {
            let mut values = Vec::new();
            for (a, v) in actions.iter().zip(resampled) {
                let names = a.trajectory.names();
                if let Some(j) = names.iter().position(|n| n == feature) {
                    values.extend(v.iter().skip(j).step_by(names.len()));
                }
            }
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            (values, mean)
        })
        .collect();
    let groups: Vec<String> = features.iter().map(|f| group(f, options.scaling)).collect();
    features
        .iter()
        .zip(&groups)
        .map(|(feature, g)| {
            if options.scaling == Scaling::Raw {
                return Scale {
                    feature: feature.clone(),
                    scale: 1.0,
                    group: g.clone(),
                    constant: false,
                };
            }
            let (mut squares, mut count, mut magnitude) = (0.0, 0usize, 0.0f64);
            for ((values, mu), _) in pooled.iter().zip(&groups).filter(|(_, h)| *h == g) {
                for v in values {
                    squares += (v - mu) * (v - mu);
                    count += 1;
                    magnitude = magnitude.max(v.abs());
                }
            }
            let spread = (squares / count as f64).sqrt();
            // Below rounding of the values themselves: constant.
            let constant = !(spread > 1e-12 * magnitude && spread.is_finite());
            Scale {
                feature: feature.clone(),
                scale: if constant { 1.0 } else { spread },
                group: g.clone(),
                constant,
            }
        })
        .collect()
}
