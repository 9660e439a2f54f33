//! Conversions at the boundary: library errors to `CgdaError`, numpy
//! arrays to row-major vectors and back, series to and from dicts, JSON
//! text to and from plain Python objects.

use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use cgda::error::Field;
use cgda::series::TimeSeries;

use crate::CgdaError;

/// A library error as a `CgdaError` with its message; a parameter out of
/// range is named by its keyword argument, as the command line names it by
/// its flag.
pub(crate) fn error(e: cgda::Error) -> PyErr {
    match &e {
        cgda::Error::InvalidParameter { field, message } => match keyword(*field) {
            Some(k) => CgdaError::new_err(format!("{k}: {message}")),
            None => CgdaError::new_err(e.to_string()),
        },
        _ => CgdaError::new_err(e.to_string()),
    }
}

/// The keyword argument that sets `field` in `cgda.search` and
/// `cgda.retime`, if one does.
fn keyword(field: Field) -> Option<&'static str> {
    Some(match field {
        Field::Epsilon => "epsilon",
        Field::Depth => "depth",
        Field::Points => "points",
        Field::MaxNodes => "max_nodes",
        Field::TimeLimit => "time_limit",
        Field::Threads => "threads",
        Field::Engine => "engine",
        Field::Actions => "library",
        Field::Rate => "rate",
        Field::Acceleration => "acceleration",
        Field::Velocity => "velocity",
        Field::Corridor => "corridor",
        Field::LateTolerance => "late_tolerance",
        Field::Candidates => "candidates",
        Field::Width => "width",
        Field::Scene => "scene",
        Field::Every => "every",
        Field::GoalTolerance => "goal_tolerance",
        Field::GoalTimeTolerance => "goal_time_tolerance",
        _ => return None,
    })
}

/// A `CgdaError` with `message` (bad input caught at the boundary).
pub(crate) fn invalid(message: impl Into<String>) -> PyErr {
    CgdaError::new_err(message.into())
}

/// A 2-D array-like (numpy array, nested lists) as `(rows, columns,
/// row-major values)`.
pub(crate) fn matrix_of(
    array: &PyArrayLike2<'_, f64, AllowTypeChange>,
) -> (usize, usize, Vec<f64>) {
    let view = array.as_array();
    let (rows, columns) = view.dim();
    (rows, columns, view.iter().copied().collect())
}

/// Row-major `values` of `columns` columns as an (n × columns) array.
pub(crate) fn matrix(py: Python<'_>, values: Vec<f64>, columns: usize) -> Bound<'_, PyArray2<f64>> {
    let rows = values.len().checked_div(columns).unwrap_or(0);
    Array2::from_shape_vec((rows, columns), values)
        .expect("rows × columns values")
        .into_pyarray(py)
}

/// Rows of fixed width as an (n × width) array.
pub(crate) fn rows<'py, const W: usize>(
    py: Python<'py>,
    rows: &[[f64; W]],
) -> Bound<'py, PyArray2<f64>> {
    matrix(py, rows.iter().flatten().copied().collect(), W)
}

/// A vector as a 1-D array.
pub(crate) fn vector<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// A series as `{"names": [...], "t": (n,), "values": (n, w)}`.
pub(crate) fn series_dict<'py>(
    py: Python<'py>,
    series: &TimeSeries,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("names", series.names().to_vec())?;
    d.set_item("t", vector(py, series.times()))?;
    d.set_item(
        "values",
        matrix(py, series.values().to_vec(), series.width()),
    )?;
    Ok(d)
}

/// A series from Python: a dict with `t`, `values` and `names` (what
/// [`series_dict`] returns), or an (n × (1 + w)) array whose first column
/// is `t`, with `names` naming the other columns. `what` names the
/// argument in messages.
pub(crate) fn series_of(
    value: &Bound<'_, PyAny>,
    names: Option<Vec<String>>,
    what: &str,
) -> PyResult<TimeSeries> {
    if let Ok(d) = value.cast::<PyDict>() {
        let item = |key: &str| {
            d.get_item(key)?.ok_or_else(|| {
                invalid(format!(
                    "{what}: the dict has no `{key}`; give a series {{\"names\", \"t\", \"values\"}} or an array whose first column is t"
                ))
            })
        };
        let names = match names {
            Some(n) => n,
            None => item("names")?
                .extract()
                .map_err(|_| invalid(format!("{what}: `names` must be a list of column names")))?,
        };
        let times: PyArrayLike1<'_, f64, AllowTypeChange> = item("t")?
            .extract()
            .map_err(|_| invalid(format!("{what}: `t` must be a 1-D array of seconds")))?;
        let times: Vec<f64> = times.as_array().iter().copied().collect();
        let values: PyArrayLike2<'_, f64, AllowTypeChange> =
            item("values")?.extract().map_err(|_| {
                invalid(format!(
                    "{what}: `values` must be a 2-D array, one row per sample"
                ))
            })?;
        let (rows, columns, values) = matrix_of(&values);
        check_shape(what, rows, times.len(), columns, names.len())?;
        return TimeSeries::new(what, names, times, values).map_err(error);
    }
    let array: PyArrayLike2<'_, f64, AllowTypeChange> = value.extract().map_err(|_| {
        invalid(format!(
            "{what}: expected a 2-D array (first column t, seconds) or a series dict {{\"names\", \"t\", \"values\"}}"
        ))
    })?;
    let (rows, columns, values) = matrix_of(&array);
    if columns < 2 {
        return Err(invalid(format!(
            "{what}: {columns} columns; expected t (seconds) and at least one value column"
        )));
    }
    let names = names.ok_or_else(|| {
        invalid(format!(
            "{what}: an array needs `names` for its {} value columns",
            columns - 1
        ))
    })?;
    check_shape(what, rows, rows, columns - 1, names.len())?;
    let mut times = Vec::with_capacity(rows);
    let mut rest = Vec::with_capacity(rows * (columns - 1));
    for row in values.chunks(columns) {
        times.push(row[0]);
        rest.extend_from_slice(&row[1..]);
    }
    TimeSeries::new(what, names, times, rest).map_err(error)
}

fn check_shape(
    what: &str,
    rows: usize,
    times: usize,
    columns: usize,
    names: usize,
) -> PyResult<()> {
    if rows != times {
        return Err(invalid(format!(
            "{what}: {times} times but {rows} rows of values; give one row per time"
        )));
    }
    if columns != names {
        return Err(invalid(format!(
            "{what}: {names} names for {columns} value columns; name every column"
        )));
    }
    Ok(())
}

/// JSON text as plain Python objects (`json.loads`).
pub(crate) fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// A plain Python object as JSON text (`json.dumps`).
pub(crate) fn to_json(value: &Bound<'_, PyAny>) -> PyResult<String> {
    value
        .py()
        .import("json")?
        .call_method1("dumps", (value,))?
        .extract()
}
