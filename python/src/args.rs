//! The keyword arguments whose conversion can fail, each as a function
//! for `#[pyo3(from_py_with = …)]`: a value of the wrong type or range (a
//! negative depth, a dict for a library) raises `CgdaError` naming the
//! argument and what it expects, as the library's own errors do, rather
//! than pyo3's `TypeError` or `OverflowError`.

use pyo3::prelude::*;

use crate::convert::invalid;
use crate::pipeline::Library;

/// A short description of what was given, for messages.
fn given(value: &Bound<'_, PyAny>) -> String {
    let shown = value
        .repr()
        .map_or_else(|_| "?".to_owned(), |r| r.to_string());
    let shown = if shown.chars().count() > 40 {
        format!("{}…", shown.chars().take(40).collect::<String>())
    } else {
        shown
    };
    let kind = value
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    format!("{shown} ({kind})")
}

/// One converter per argument: `name: type = "what it expects";`.
macro_rules! arguments {
    ($($name:ident: $t:ty = $what:literal;)*) => {$(
        #[doc = concat!("The `", stringify!($name), "` argument: ", $what, ".")]
        pub(crate) fn $name(value: &Bound<'_, PyAny>) -> PyResult<$t> {
            value.extract().map_err(|_| {
                invalid(format!(
                    concat!(stringify!($name), ": expected ", $what, ", got {}"),
                    given(value)
                ))
            })
        }
    )*};
}

arguments! {
    epsilon: Option<f64> = "a number in the features' units, or None for the task's";
    depth: Option<usize> = "a whole number of primitives, or None for the task's";
    points: Option<usize> = "a whole number of points, or None for the task's";
    threads: Option<usize> = "a whole number of threads, or None for all cores";
    max_nodes: u64 = "a whole number of nodes";
    time_limit: Option<f64> = "a number of seconds, or None for no limit";
    candidates: usize = "a whole number of candidates";
    width: usize = "a whole number of partial solutions";
    corridor: Option<f64> = "a number of mm, or None for the task's";
    late_tolerance: Option<f64> = "a number of seconds, or None for the task's";
    rate: Option<f64> = "a number of rows per second, or None for the library's";
    acceleration: Option<f64> = "a number of degrees per second², or None";
    velocity: Option<f64> = "a number of degrees per second, or None";
    fps: f64 = "a number of frames per second";
    every: usize = "a whole number of rows (1 keeps every row)";
    goal_tolerance: f64 = "a number of degrees";
    goal_time_tolerance: f64 = "a number of seconds";
}

/// The `library` argument: a `cgda.Library`.
pub(crate) fn library<'py>(value: &Bound<'py, PyAny>) -> PyResult<PyRef<'py, Library>> {
    value.extract().map_err(|_| {
        invalid(format!(
            "library: expected a cgda.Library (Library.load(path) reads a library file), got {}",
            given(value)
        ))
    })
}
