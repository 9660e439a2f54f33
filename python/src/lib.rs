//! Python bindings of cgda: the extension module `cgda._cgda`, which the
//! pure-Python package `cgda` re-exports.
//!
//! Every function wraps the library's API (`cgda::robot`, `generalize`,
//! `primitives`, `execute`, `search`, `task`, `timing`, `recognize`, `export`); nothing here
//! re-implements an algorithm. The conventions at the boundary:
//!
//! - arrays are numpy `float64`, one row per sample; a *series* (a CSV file
//!   of the CLI) is a dict `{"names": [...], "t": (n,), "values": (n, w)}`;
//! - files the CLI writes as JSON (a solution, a generalization, a
//!   library) come back as the same plain dicts (`json.loads` of the text
//!   the CLI writes);
//! - every library error is raised as `cgda.CgdaError` carrying the
//!   library's message, and so are wrong shapes at the boundary;
//! - searches and retiming run with the GIL released (`Python::detach`),
//!   on rayon's pool (`threads` makes a pool of that size).

mod args;
mod convert;
mod export;
mod interrupt;
mod pipeline;
mod recognize;
mod robot;
mod search;

use pyo3::prelude::*;

pyo3::create_exception!(
    cgda,
    CgdaError,
    pyo3::exceptions::PyException,
    "An error of the cgda library: bad input (which file, field or value, what was expected) or a failed computation. `str(e)` is the library's message."
);

/// The extension module: the classes and functions that `cgda` re-exports.
#[pymodule]
fn _cgda(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CgdaError", py.get_type::<CgdaError>())?;
    m.add(
        "ENGINES",
        cgda::search::ENGINES
            .iter()
            .map(|e| e.name)
            .collect::<Vec<_>>(),
    )?;
    m.add("DEFAULT_ENGINE", cgda::search::DEFAULT_ENGINE)?;
    m.add(
        "EXPORT_FORMATS",
        cgda::export::FORMATS
            .iter()
            .map(|f| f.name)
            .collect::<Vec<_>>(),
    )?;
    let defaults = cgda::search::Options::default();
    let search_defaults = pyo3::types::PyDict::new(py);
    search_defaults.set_item("max_nodes", defaults.max_nodes)?;
    search_defaults.set_item("prune", defaults.prune)?;
    search_defaults.set_item("candidates", defaults.candidates)?;
    search_defaults.set_item("width", defaults.width)?;
    m.add("SEARCH_DEFAULTS", search_defaults)?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<pipeline::Library>()?;
    m.add_function(wrap_pyfunction!(pipeline::generalize, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::demonstrations, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::simulate_guided, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::primitives, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::execute, m)?)?;
    m.add_function(wrap_pyfunction!(search::search, m)?)?;
    m.add_function(wrap_pyfunction!(search::retime, m)?)?;
    m.add_function(wrap_pyfunction!(export::replay, m)?)?;
    m.add_function(wrap_pyfunction!(export::export, m)?)?;
    m.add_function(wrap_pyfunction!(recognize::recognize, m)?)?;
    m.add_function(wrap_pyfunction!(recognize::leave_one_out, m)?)?;
    Ok(())
}
