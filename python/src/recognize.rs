//! Recognition by DTW (`cgda::recognize`): a query among generalized
//! actions, and leave-one-out over demonstration sets.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use cgda::recognize::{Action, DemonstrationSet, Options, Recognition, Recognizer, Scale, Scaling};
use cgda::series::TimeSeries;

use crate::convert::{error, invalid, series_of};

fn options(samples: usize, window: Option<f64>, scaling: &str) -> PyResult<Options> {
    let scaling = Scaling::ALL
        .iter()
        .find(|(n, _)| *n == scaling)
        .map(|(_, s)| *s)
        .ok_or_else(|| {
            invalid(format!(
                "scaling: no scaling `{scaling}`; available: {}",
                Scaling::ALL
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
    Ok(Options {
        samples,
        window,
        scaling,
    })
}

/// `{name: series}` as named series, in the dict's order.
fn named<'py>(dict: &Bound<'py, PyDict>, what: &str) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    dict.iter()
        .map(|(k, v)| {
            let name: String = k
                .extract()
                .map_err(|_| invalid(format!("{what}: every key must be an action's name")))?;
            Ok((name, v))
        })
        .collect()
}

/// A series argument: `names` name an array's columns; a series dict
/// keeps its own.
fn series_arg(
    value: &Bound<'_, PyAny>,
    names: Option<&Vec<String>>,
    what: &str,
) -> PyResult<TimeSeries> {
    let names = if value.cast::<PyDict>().is_ok() {
        None
    } else {
        names.cloned()
    };
    series_of(value, names, what)
}

fn scales_list<'py>(py: Python<'py>, scales: &[Scale]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for s in scales {
        let d = PyDict::new(py);
        d.set_item("feature", &s.feature)?;
        d.set_item("scale", s.scale)?;
        d.set_item("group", &s.group)?;
        d.set_item("constant", s.constant)?;
        list.append(d)?;
    }
    Ok(list)
}

fn recognition_dict<'py>(
    py: Python<'py>,
    r: &Recognition,
    scales: &[Scale],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("best", &r.best().action)?;
    let scores = PyList::empty(py);
    for s in &r.scores {
        let e = PyDict::new(py);
        e.set_item("action", &s.action)?;
        e.set_item("features", s.features.clone())?;
        e.set_item("distance", s.distance)?;
        e.set_item("score", s.score)?;
        scores.append(e)?;
    }
    d.set_item("scores", scores)?;
    let skipped = PyList::empty(py);
    for s in &r.skipped {
        let e = PyDict::new(py);
        e.set_item("action", &s.action)?;
        e.set_item("missing", s.missing.clone())?;
        skipped.append(e)?;
    }
    d.set_item("skipped", skipped)?;
    d.set_item("scales", scales_list(py, scales)?)?;
    Ok(d)
}

/// Recognizes `query` among generalized `actions` by DTW
/// (`cgda::recognize`, as `cgda recognize`).
///
/// `actions` is a dict `{name: series}`, each a generalized trajectory
/// (what `generalize` returns, any series dict, or an (n × (1 + w)) array
/// whose first column is t, its value columns named by `names`); `query`
/// is a series likewise (a series dict keeps its own names).
/// The query is compared with every action whose feature columns it has:
/// both rescaled to [0, 1] in time and resampled at `samples` points, each
/// feature divided by its scale (`scaling`: `"unit"`, one scale per unit
/// suffix, the spread over every action's trajectory; `"feature"`, one per
/// column; `"raw"`, none), then DTW with a Euclidean per-sample cost,
/// within a Sakoe–Chiba band of `window` (a fraction of the duration) if
/// given. Returns `{"best", "scores": [{"action", "features", "distance",
/// "score"}], "skipped": [{"action", "missing"}], "scales": [...]}`; the
/// score is distance / (samples · √features), lowest best.
#[pyfunction]
#[pyo3(signature = (query, actions, names=None, samples=cgda::recognize::DEFAULT_SAMPLES, window=None, scaling="unit"))]
pub(crate) fn recognize<'py>(
    py: Python<'py>,
    query: &Bound<'py, PyAny>,
    actions: &Bound<'py, PyDict>,
    names: Option<Vec<String>>,
    samples: usize,
    window: Option<f64>,
    scaling: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let options = options(samples, window, scaling)?;
    let query = series_arg(query, names.as_ref(), "query")?;
    let actions = named(actions, "actions")?
        .into_iter()
        .map(|(name, v)| {
            let trajectory = series_arg(&v, names.as_ref(), &format!("action `{name}`"))?;
            Ok(Action { name, trajectory })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let (recognition, recognizer) = py
        .detach(|| {
            let recognizer = Recognizer::new(&actions, &options)?;
            Ok::<_, cgda::Error>((recognizer.recognize(&query)?, recognizer))
        })
        .map_err(error)?;
    recognition_dict(py, &recognition, recognizer.scales())
}

/// Leave-one-out recognition over demonstration sets
/// (`cgda::recognize::leave_one_out`, as `cgda recognize
/// --leave-one-out`).
///
/// `sets` is a dict `{name: [series, …]}`, each list the repetitions of
/// one action (at least 2). Each repetition in turn is left out, its action
/// generalized without it (temporal intervals of `interval` seconds), the
/// other actions with all theirs, and it is recognized among them (the
/// other arguments as `recognize`). Returns `{"actions", "confusion"
/// (counts[true][recognized]), "correct", "total", "trials": [{"action",
/// "repetition", "recognized", "scores"}]}`.
#[pyfunction]
#[pyo3(signature = (sets, interval=1.0, names=None, samples=cgda::recognize::DEFAULT_SAMPLES, window=None, scaling="unit"))]
pub(crate) fn leave_one_out<'py>(
    py: Python<'py>,
    sets: &Bound<'py, PyDict>,
    interval: f64,
    names: Option<Vec<String>>,
    samples: usize,
    window: Option<f64>,
    scaling: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let options = options(samples, window, scaling)?;
    let sets = named(sets, "sets")?
        .into_iter()
        .map(|(name, v)| {
            let list = v.cast::<PyList>().map_err(|_| {
                invalid(format!(
                    "sets: `{name}` must be a list of repetitions (series)"
                ))
            })?;
            let repetitions = list
                .iter()
                .enumerate()
                .map(|(i, rep)| {
                    series_arg(
                        &rep,
                        names.as_ref(),
                        &format!("`{name}` repetition {}", i + 1),
                    )
                })
                .collect::<PyResult<Vec<TimeSeries>>>()?;
            Ok(DemonstrationSet { name, repetitions })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let c = py
        .detach(|| cgda::recognize::leave_one_out(&sets, interval, &options))
        .map_err(error)?;
    let d = PyDict::new(py);
    d.set_item("actions", c.actions.clone())?;
    d.set_item("confusion", c.counts.clone())?;
    d.set_item("correct", c.correct())?;
    d.set_item("total", c.total())?;
    let trials = PyList::empty(py);
    for t in &c.trials {
        let e = PyDict::new(py);
        e.set_item("action", &c.actions[t.action])?;
        e.set_item("repetition", &t.repetition)?;
        e.set_item("recognized", &c.actions[t.predicted])?;
        e.set_item("scores", t.scores.clone())?;
        trials.append(e)?;
    }
    d.set_item("trials", trials)?;
    Ok(d)
}
