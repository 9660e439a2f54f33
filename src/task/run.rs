//! A task instance searched with a library: the steps `cgda demo` and
//! `cgda sweep` share (bind the library to the scene, plug both into the
//! generic search, run an engine by name).

use std::sync::atomic::AtomicBool;

use super::timed::limit_specs;
use super::{Instance, SceneProblem};
use crate::error::Result;
use crate::execute::Motions;
use crate::primitives::Library;
use crate::search::{self, Observer, Outcome};
use crate::timing::limits;

impl Instance {
    /// Binds `library` (called `library_name` in messages) to the
    /// instance's scene and runs the registered engine `engine` over its
    /// points with `options` (and the task's corridor, if it has one); returns the bound motions (for replaying the
    /// outcome) and the outcome. Time is in the search as the task says
    /// ([`super::SearchSettings::timing`]).
    ///
    /// # Errors
    /// As [`Motions::bind`], [`SceneProblem::with_corridor`] and
    /// [`search::search_named`].
    pub fn search(
        &self,
        library: &Library,
        library_name: &str,
        engine: &str,
        options: &search::Options,
        observer: &dyn Observer,
        stop: &AtomicBool,
    ) -> Result<(Motions, Outcome)> {
        self.search_timed(
            library,
            library_name,
            engine,
            options,
            self.task.search.timing,
            observer,
            stop,
        )
    }

    /// As [`search`](Self::search), with time in the search when `timing`
    /// whatever the task says: under the timing stage's limits for the
    /// task and scene ([`limit_specs`]), at the library's rate (rounded
    /// to 1 µHz, as the timing stage's default), with the task's
    /// tolerance.
    ///
    /// # Errors
    /// As [`search`](Self::search), and the limits' errors
    /// ([`limits::resolve`]).
    // The search's arguments, and the one switch.
    #[allow(clippy::too_many_arguments)]
    pub fn search_timed(
        &self,
        library: &Library,
        library_name: &str,
        engine: &str,
        options: &search::Options,
        timing: bool,
        observer: &dyn Observer,
        stop: &AtomicBool,
    ) -> Result<(Motions, Outcome)> {
        let motions = Motions::bind(&self.scene, library, library_name)?;
        let mut problem = SceneProblem::new(&self.scene, &motions, &self.points);
        if let Some(limit) = self.task.search.corridor_mm {
            problem = problem.with_corridor(&self.reference, limit)?;
        }
        if timing {
            let specs = limit_specs(Some(&self.task), &self.scene);
            let resolved = limits::resolve(&self.scene.chain, self.scene.preset, &specs, library)?;
            problem = problem
                .with_timing(
                    &resolved.limits,
                    default_rate(&motions),
                    self.task.search.late_tolerance_s,
                )?
                .with_time_budget(self.task.search.time_budget);
        }
        let outcome = search::search_named(engine, &problem, options, observer, stop)?;
        Ok((motions, outcome))
    }
}

/// The timing stage's default output rate for `motions`: the library's,
/// rounded to 1 µHz ([`super::time_path`]).
#[must_use]
pub fn default_rate(motions: &Motions) -> f64 {
    (motions.rate * 1e6).round() / 1e6
}
