//! A run's outcome timed: which points were met on time.

use crate::error::Result;
use crate::execute::Motions;
use crate::primitives::Library;
use crate::search::Outcome;
use crate::task::{Instance, default_rate};

/// What timing a run's path said of its points, against the task's late
/// tolerance (default one output sample).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timeliness {
    /// Points met and, timed, no later than `t_k` plus the tolerance.
    pub met_on_time: usize,
    /// Points timed later than `t_k` plus the tolerance, met or not.
    pub late_points: usize,
    /// The largest lateness, seconds (0 when none is late).
    pub max_lateness_s: f64,
}

impl Timeliness {
    /// Times `outcome` (searched in `instance` with `library`, bound as
    /// `motions`) under the task's and scene's limits at the library's
    /// rate, as `cgda search` does.
    ///
    /// # Errors
    /// As [`Instance::time_outcome`].
    pub fn of(
        instance: &Instance,
        library: &Library,
        motions: &Motions,
        outcome: &Outcome,
    ) -> Result<Self> {
        let timed = instance.time_outcome(library, motions, outcome)?;
        let tolerance = instance
            .task
            .search
            .late_tolerance_s
            .unwrap_or(1.0 / default_rate(motions))
            * (1.0 + 1e-9);
        let mut out = Self::default();
        for (step, p) in outcome.steps.iter().zip(&timed.points) {
            if p.lateness_s > tolerance {
                out.late_points += 1;
                out.max_lateness_s = out.max_lateness_s.max(p.lateness_s);
            } else if step.met {
                out.met_on_time += 1;
            }
        }
        Ok(out)
    }

    /// What a finished run ([`crate::pipeline::Run`]) judged of its
    /// points: the same counts as [`Timeliness::of`] its outcome, read
    /// off the solution the run already timed.
    #[must_use]
    pub fn of_run(run: &crate::pipeline::Run) -> Self {
        let tolerance = run.solution.late_tolerance_s.unwrap_or(0.0) * (1.0 + 1e-9);
        let mut out = Self::default();
        for p in &run.solution.points {
            let late = p.lateness_s.unwrap_or(0.0);
            if late > tolerance {
                out.late_points += 1;
                out.max_lateness_s = out.max_lateness_s.max(late);
            } else if p.met {
                out.met_on_time += 1;
            }
        }
        out
    }
}
