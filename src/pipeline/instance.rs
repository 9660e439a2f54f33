//! A task instance searched with a library, through the pipeline: what
//! `cgda sweep` and the tests that search a task's own reference call.

use std::sync::atomic::AtomicBool;

use super::{Input, Request, Run, Setting};
use crate::error::Result;
use crate::execute::Motions;
use crate::format::VersionedFile as _;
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

    /// The request a sweep's run makes: the engine and its options, with
    /// time in the search or not.
    fn request(engine: &str, options: &search::Options, timing: bool) -> Request {
        Request {
            epsilon: Some(options.epsilon),
            depth: Some(options.depth),
            timing: Some(timing),
            engine: Some(engine.to_owned()),
            options: *options,
            ..Request::default()
        }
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
        let searched = Self::request(engine, options, timing)
            .resolve(Setting::of_instance(self))?
            .search(library, library_name, &self.reference, observer, stop)?;
        Ok((searched.motions, searched.outcome))
    }

    /// As [`search_timed`](Self::search_timed), then the run finished as
    /// `cgda search` finishes it ([`Resolved::finish`](super::Resolved::finish)):
    /// the replay, the solution, its path timed under the task's and the
    /// scene's limits at the library's rate, and each point judged on
    /// time. The one chain a sweep's row and a search's file come from.
    ///
    /// # Errors
    /// As [`search_timed`](Self::search_timed) and
    /// [`Resolved::finish`](super::Resolved::finish).
    // The search's arguments, and the one switch.
    #[allow(clippy::too_many_arguments)]
    pub fn search_finished(
        &self,
        library: &Library,
        library_name: &str,
        engine: &str,
        options: &search::Options,
        timing: bool,
        observer: &dyn Observer,
        stop: &AtomicBool,
    ) -> Result<Run> {
        let resolved =
            Self::request(engine, options, timing).resolve(Setting::of_instance(self))?;
        let searched = resolved.search(library, library_name, &self.reference, observer, stop)?;
        // What the solution records of them: no file is written.
        let library = Input::given(library.clone(), library_name, library.to_json().as_bytes());
        let reference = Input::of_series(self.reference.clone(), "reference");
        resolved.finish_unless(&library, &reference, searched, stop)
    }
}
