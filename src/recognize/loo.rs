//! Leave-one-out evaluation of recognition over demonstration sets.

use super::{Action, Options, Recognizer};
use crate::error::{Error, Result};
use crate::generalize::generalize;
use crate::series::TimeSeries;

/// The repetitions of one action.
#[derive(Debug, Clone, PartialEq)]
pub struct DemonstrationSet {
    /// The action's name.
    pub name: String,
    /// Its repetitions (at least 2, the same columns).
    pub repetitions: Vec<TimeSeries>,
}

/// One repetition left out and classified.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Index of its action.
    pub action: usize,
    /// The repetition's source.
    pub repetition: String,
    /// Index of the action it was recognized as.
    pub predicted: usize,
    /// Its score against each action (`None`: not compared, a column
    /// missing).
    pub scores: Vec<Option<f64>>,
}

/// The result of [`leave_one_out`].
#[derive(Debug, Clone, PartialEq)]
pub struct Confusion {
    /// The actions, in the order given.
    pub actions: Vec<String>,
    /// `counts[true][predicted]`: repetitions of action `true` recognized
    /// as `predicted`.
    pub counts: Vec<Vec<usize>>,
    /// Every repetition, in order: action by action, repetition by
    /// repetition.
    pub trials: Vec<Trial>,
}

impl Confusion {
    /// Repetitions recognized as their own action.
    #[must_use]
    pub fn correct(&self) -> usize {
        (0..self.actions.len()).map(|k| self.counts[k][k]).sum()
    }

    /// Repetitions classified.
    #[must_use]
    pub fn total(&self) -> usize {
        self.trials.len()
    }
}

/// Leave-one-out recognition: for each repetition of each action, the
/// action is generalized (with `interval`, as [`generalize`]) without it,
/// every other action with all its repetitions, and the repetition is
/// recognized among those generalizations (see the module docs of
/// [`crate::recognize`]). The generalizations are sampled at
/// [`Options::samples`] over their duration.
///
/// # Errors
/// [`Error::NoInput`] for no set; [`Error::InvalidValue`] for a set with
/// fewer than 2 repetitions or two sets of one name; any error of
/// [`generalize`], [`Recognizer::new`] or [`Recognizer::recognize`].
pub fn leave_one_out(
    sets: &[DemonstrationSet],
    interval: f64,
    options: &Options,
) -> Result<Confusion> {
    if sets.is_empty() {
        return Err(Error::NoInput {
            what: "demonstration set",
            hint: "give one set of repetitions per action",
        });
    }
    for set in sets {
        if set.repetitions.len() < 2 {
            return Err(Error::InvalidValue {
                name: format!("action `{}`", set.name),
                message: format!(
                    "has {} repetition(s); leaving one out needs at least 2",
                    set.repetitions.len()
                ),
            });
        }
    }
    let full = sets
        .iter()
        .map(|set| {
            Ok(Action {
                name: set.name.clone(),
                trajectory: generalize(&set.repetitions, interval)?.sample(options.samples)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let mut counts = vec![vec![0; sets.len()]; sets.len()];
    let mut trials = Vec::new();
    for (k, set) in sets.iter().enumerate() {
        for (r, held_out) in set.repetitions.iter().enumerate() {
            let rest: Vec<TimeSeries> = set
                .repetitions
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != r)
                .map(|(_, s)| s.clone())
                .collect();
            let mut actions = full.clone();
            actions[k].trajectory = generalize(&rest, interval)?.sample(options.samples)?;
            let recognition = Recognizer::new(&actions, options)?.recognize(held_out)?;
            let mut scores = vec![None; sets.len()];
            for s in &recognition.scores {
                if let Some(i) = sets.iter().position(|set| set.name == s.action) {
                    scores[i] = Some(s.score);
                }
            }
            let predicted = sets
                .iter()
                .position(|set| set.name == recognition.best().action)
                .unwrap_or(k);
            counts[k][predicted] += 1;
            trials.push(Trial {
                action: k,
                repetition: held_out.source().to_owned(),
                predicted,
                scores,
            });
        }
    }
    Ok(Confusion {
        actions: sets.iter().map(|s| s.name.clone()).collect(),
        counts,
        trials,
    })
}
