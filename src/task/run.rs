//! A task instance searched with a library: the steps `cgda demo` and
//! `cgda sweep` share (bind the library to the scene, plug both into the
//! generic search, run an engine by name).

use std::sync::atomic::AtomicBool;

use super::{Instance, SceneProblem};
use crate::error::Result;
use crate::execute::Motions;
use crate::primitives::Library;
use crate::search::{self, Observer, Outcome};

impl Instance {
    /// Binds `library` (called `library_name` in messages) to the
    /// instance's scene and runs the registered engine `engine` over its
    /// points with `options` (and the task's corridor, if it has one); returns the bound motions (for replaying the
    /// outcome) and the outcome.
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
        let motions = Motions::bind(&self.scene, library, library_name)?;
        let mut problem = SceneProblem::new(&self.scene, &motions, &self.points);
        if let Some(limit) = self.task.search.corridor_mm {
            problem = problem.with_corridor(&self.reference, limit)?;
        }
        let outcome = search::search_named(engine, &problem, options, observer, stop)?;
        Ok((motions, outcome))
    }
}
