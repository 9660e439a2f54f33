//! Ctrl-C during a long call: the work runs on a thread of its own while
//! the calling thread checks Python's signals between short naps.
//!
//! Python runs its signal handlers only on the main thread, when it holds
//! the GIL; a search that releases the GIL for minutes would otherwise
//! ignore SIGINT until it ends. Here the caller wakes every
//! [`CHECK_EVERY`], runs [`Python::check_signals`] and, when it raises
//! (`KeyboardInterrupt` from the default handler), sets the stop flag the
//! library's search polls, waits for the worker to stop and raises.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often the caller checks for signals: well under the second a
/// Ctrl-C should take to stop a search.
pub(crate) const CHECK_EVERY: Duration = Duration::from_millis(50);

/// Runs `work` with a stop flag that Ctrl-C (any signal whose Python
/// handler raises) sets; the handler's exception is raised once the work
/// has stopped.
///
/// # Panics
/// Resumes a panic of `work`.
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> PyResult<T> {
    let stop = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| work(&stop));
        loop {
            py.detach(|| {
                let until = Instant::now() + CHECK_EVERY;
                while !worker.is_finished() && Instant::now() < until {
                    std::thread::sleep(Duration::from_millis(2));
                }
            });
            if worker.is_finished() {
                break;
            }
            if let Err(raised) = py.check_signals() {
                stop.store(true, Ordering::Relaxed);
                // The search and the timing poll the flag; joining takes
                // at most one node's work or a few thousand rows' timing.
                let _ = py.detach(|| worker.join());
                return Err(raised);
            }
        }
        match worker.join() {
            Ok(value) => Ok(value),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}
