//! A task instance searched with a library, through the pipeline: what
//! `cgda sweep` and the tests that search a task's own reference call.

use std::sync::atomic::AtomicBool;

use super::{Request, Setting};
use crate::error::Result;
use crate::execute::Motions;
use crate::primitives::Library;
use crate::search::{self, Observer, Outcome};
use crate::task::Instance;

impl Instance {
    /// Binds `library` (called `library_name` in messages) to the
    /// instance's scene and runs the registered engine `engine` over its
    /// reference with `options` (their ε and depth too), the task's
    /// corridor and, as the task says, time in the search
    /// ([`Resolved::search`](super::Resolved::search)); returns the bound
    /// motions (for replaying the outcome) and the outcome.
    ///
    /// # Errors
    /// As [`Request::resolve`] and [`Resolved::search`](super::Resolved::search).
    pub fn search(
        &self,
        library: &Library,
        library_name: &str,
        engine: &str,
        options: &search::Options,
        observer: &dyn Observer,
        stop: &AtomicBool,
    ) -> Result<(Motions, Outcome)> {
        let timing = self.task.search.timing;
        self.search_timed(
            library,
            library_name,
            engine,
            options,
            timing,
            observer,
            stop,
        )
    }

    /// As [`search`](Self::search), with time in the search when `timing`
    /// whatever the task says.
    ///
    /// # Errors
    /// As [`search`](Self::search).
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
        let request = Request {
            epsilon: Some(options.epsilon),
            depth: Some(options.depth),
            timing: Some(timing),
            engine: Some(engine.to_owned()),
            options: *options,
            ..Request::default()
        };
        let searched = request.resolve(Setting::of_instance(self))?.search(
            library,
            library_name,
            &self.reference,
            observer,
            stop,
        )?;
        Ok((searched.motions, searched.outcome))
    }
}
