//! The timing stage's default rate, which a search with time in it and the
//! timing of its path share, and an instance's outcome timed.

use super::{Instance, PointPath, TimedSolution, limit_specs, replay, time_path};
use crate::error::Result;
use crate::execute::Motions;
use crate::primitives::Library;
use crate::search::Outcome;

/// The timing stage's default output rate for `motions`: the library's,
/// rounded to 1 µHz ([`super::time_path`]).
#[must_use]
pub fn default_rate(motions: &Motions) -> f64 {
    (motions.rate * 1e6).round() / 1e6
}

impl Instance {
    /// Times `outcome` (searched in this instance with `library`, bound as
    /// `motions`): each point's sequence, replayed, reaching its target
    /// time, under the task's and the scene's limits at the library's
    /// rate, as `cgda search` times it.
    ///
    /// # Errors
    /// As [`replay`] and [`time_path`].
    pub fn time_outcome(
        &self,
        library: &Library,
        motions: &Motions,
        outcome: &Outcome,
    ) -> Result<TimedSolution> {
        let (_, achieved) = replay(&self.scene, motions, outcome)?;
        let points: Vec<PointPath<'_>> = outcome
            .steps
            .iter()
            .zip(&self.points.times)
            .zip(&achieved)
            .map(|((s, &time_s), a)| PointPath {
                primitives: &s.actions,
                time_s,
                achieved: a,
            })
            .collect();
        let specs = limit_specs(Some(&self.task), &self.scene);
        time_path(&self.scene, library, &points, &specs, None)
    }
}
