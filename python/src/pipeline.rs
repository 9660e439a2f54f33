//! The pipeline's stages before the search: demonstrations and their
//! generalization (`cgda::generalize`), guided trajectories and their
//! primitives (`cgda::guide`, `cgda::primitives`), the primitive library
//! (`cgda.Library`) and the execution of a sequence in a scene
//! (`cgda::execute`).

use std::path::{Path, PathBuf};

use numpy::{AllowTypeChange, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use cgda::execute::{Motions, execute as run_sequence};
use cgda::format::VersionedFile;
use cgda::guide::{self, Guided};
use cgda::primitives::{self as prims, Library as Lib};
use cgda::series::TimeSeries;
use cgda::task::Task;

use crate::convert::{
    error, from_json, invalid, matrix, matrix_of, rows, series_dict, series_of, to_json, vector,
};
use crate::robot::Robot;

/// Reads a text file, naming it in the error.
pub(crate) fn read_text(path: &Path, what: &str) -> PyResult<String> {
    std::fs::read_to_string(path)
        .map_err(|e| invalid(format!("reading {what} {}: {e}", path.display())))
}

/// A library of relative motor primitives (the `library.json` of `cgda
/// primitives`): each primitive is τ seconds of joint offsets, its first
/// row zero.
#[pyclass(frozen, module = "cgda")]
// `library.library`: the bindings' class around the library's type.
#[allow(clippy::struct_field_names)]
pub(crate) struct Library {
    pub(crate) library: Lib,
    /// How messages name it (a file name, or "library").
    pub(crate) name: String,
    /// Where it came from and its digest, as a solution records it.
    pub(crate) source: cgda::task::Source,
}

impl Library {
    /// `library`, called `name`, read from `path` as `text` (none: made in
    /// memory, its digest that of the file it would be).
    fn new(library: Lib, name: String, path: Option<&Path>, text: Option<&str>) -> Self {
        let made = text.is_none().then(|| library.to_json());
        let text = text.or(made.as_deref()).unwrap_or_default();
        let source = cgda::task::Source::of(&name, path, text.as_bytes());
        Self {
            library,
            name,
            source,
        }
    }

    /// The library as a run's input.
    pub(crate) fn input(&self) -> cgda::pipeline::Input<Lib> {
        cgda::pipeline::Input {
            value: self.library.clone(),
            source: self.source.clone(),
        }
    }
}

#[pymethods]
impl Library {
    /// Reads a library file (from `cgda primitives` or `Library.save`).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let text = read_text(&path, "the library")?;
        let name = path.display().to_string();
        let library = Lib::from_json(&text, &name).map_err(error)?;
        Ok(Self::new(library, name, Some(&path), Some(&text)))
    }

    /// A library from its JSON text, or from the dict `to_dict` returns.
    #[staticmethod]
    fn from_json(value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = match value.extract::<String>() {
            Ok(t) => t,
            Err(_) => to_json(value)?,
        };
        let library = Lib::from_json(&text, "library").map_err(error)?;
        Ok(Self::new(library, "library".into(), None, Some(&text)))
    }

    /// The library file's JSON text (what `cgda primitives -o` writes).
    fn to_json(&self) -> String {
        self.library.to_json()
    }

    /// The library file as a plain dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json(py, &self.library.to_json())
    }

    /// Writes the library file atomically (all or nothing).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        cgda::output::write_atomic(&path, self.library.to_json().as_bytes()).map_err(error)
    }

    /// Segment duration τ, seconds.
    #[getter]
    fn tau_s(&self) -> f64 {
        self.library.tau_s()
    }

    /// Sampling rate, Hz.
    #[getter]
    fn rate_hz(&self) -> f64 {
        self.library.rate_hz()
    }

    /// The joints the primitives move, in column order.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.library.joints().to_vec()
    }

    /// The discrepancy threshold ξ the primitives were kept with, radians.
    #[getter]
    fn xi_rad(&self) -> f64 {
        self.library.xi_rad()
    }

    /// Primitive `id`'s joint offsets, (samples × joints), radians.
    fn primitive<'py>(
        &self,
        py: Python<'py>,
        id: usize,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let p = self.library.primitives().get(id).ok_or_else(|| {
            invalid(format!(
                "primitive {id}: the library has ids 0 to {}",
                self.library.len().saturating_sub(1)
            ))
        })?;
        let values = p.samples.iter().flatten().copied().collect();
        Ok(matrix(py, values, self.library.joints().len()))
    }

    fn __len__(&self) -> usize {
        self.library.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Library({} primitives of {} s over {} joints, ξ = {:.4} rad)",
            self.library.len(),
            self.library.tau_s(),
            self.library.joints().len(),
            self.library.xi_rad()
        )
    }
}

/// Generalizes demonstrations into one feature trajectory
/// (`cgda::generalize`): each repetition's time rescaled to [0, 1], the
/// samples pooled into intervals of `interval` seconds of the mean
/// duration, averaged, and joined by a linear RBF.
///
/// `demos` is a list of (n × (1 + w)) arrays whose first column is t
/// (seconds), or of series dicts; `names` names the w feature columns
/// (default: a series' own names, else `f1`, `f2`, …). Returns a dict: the
/// trajectory sampled at `samples` times (`names`, `t`, `values`, as `cgda
/// generalize -o`), its nodes (`node_times`, `averages` (nodes × w),
/// `node_samples`), the RBF `weights` (nodes × w), `duration_s`, `intervals`, and `file`, the sidecar
/// JSON as a dict.
#[pyfunction]
#[pyo3(signature = (demos, interval, names=None, samples=200))]
pub(crate) fn generalize<'py>(
    py: Python<'py>,
    demos: &Bound<'py, PyList>,
    interval: f64,
    names: Option<Vec<String>>,
    samples: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let mut reps = Vec::with_capacity(demos.len());
    for (i, demo) in demos.iter().enumerate() {
        let what = format!("demonstration {}", i + 1);
        let names = match (&names, demo.cast::<PyDict>().is_ok()) {
            (Some(n), _) => Some(n.clone()),
            (None, true) => None,
            (None, false) => {
                let array: PyArrayLike2<'_, f64, AllowTypeChange> =
                    demo.extract().map_err(|_| {
                        invalid(format!(
                            "{what}: expected a 2-D array whose first column is t"
                        ))
                    })?;
                let (_, columns, _) = matrix_of(&array);
                Some((1..columns).map(|c| format!("f{c}")).collect())
            }
        };
        reps.push(series_of(&demo, names, &what)?);
    }
    let (g, sampled) = py
        .detach(|| {
            let g = cgda::generalize::generalize(&reps, interval)?;
            let sampled = g.sample(samples)?;
            Ok::<_, cgda::Error>((g, sampled))
        })
        .map_err(error)?;
    let d = series_dict(py, &sampled)?;
    d.set_item("node_times", vector(py, g.node_times_s()))?;
    let width = g.width();
    d.set_item(
        "averages",
        matrix(py, g.averages().iter().flatten().copied().collect(), width),
    )?;
    d.set_item("node_samples", g.samples().to_vec())?;
    // The sidecar holds one weight list per feature; as the averages, one
    // row per node here.
    let nodes = g.node_times_s().len();
    let weights = (0..nodes)
        .flat_map(|k| g.weights().iter().map(move |w| w[k]))
        .collect();
    d.set_item("weights", matrix(py, weights, width))?;
    d.set_item("duration_s", g.duration_s())?;
    d.set_item("interval_s", g.interval_s())?;
    d.set_item("intervals", g.intervals())?;
    d.set_item("file", from_json(py, &g.to_json())?)?;
    Ok(d)
}

/// A task's synthetic demonstrations (`cgda demos`): `{"names": [...],
/// "repetitions": [(n × (1 + w)) arrays, first column t]}`; `seed` and
/// `repetitions` over the task's.
#[pyfunction]
#[pyo3(signature = (task, seed=None, repetitions=None))]
pub(crate) fn demonstrations<'py>(
    py: Python<'py>,
    task: &str,
    seed: Option<u64>,
    repetitions: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    use cgda::task::Demonstrations;
    let mut task = Task::load(task).map_err(error)?;
    match &mut task.demonstrations {
        Demonstrations::Circle {
            repetitions: r,
            seed: s,
            ..
        }
        | Demonstrations::Paint {
            repetitions: r,
            seed: s,
        } => {
            *r = repetitions.unwrap_or(*r);
            *s = seed.unwrap_or(*s);
        }
    }
    let scene = task.load_scene().map_err(error)?;
    let reps = task.synthesize(&scene).map_err(error)?;
    let d = PyDict::new(py);
    d.set_item(
        "names",
        reps.first().map(|r| r.names().to_vec()).unwrap_or_default(),
    )?;
    let arrays = PyList::empty(py);
    for r in &reps {
        arrays.append(with_times(py, r))?;
    }
    d.set_item("repetitions", arrays)?;
    Ok(d)
}

/// A series as one (n × (1 + w)) array, t first.
fn with_times<'py>(py: Python<'py>, s: &TimeSeries) -> Bound<'py, numpy::PyArray2<f64>> {
    let mut values = Vec::with_capacity(s.len() * (s.width() + 1));
    for i in 0..s.len() {
        values.push(s.times()[i]);
        values.extend_from_slice(s.row(i));
    }
    matrix(py, values, s.width() + 1)
}

/// A simulated guided trajectory (`cgda guide simulate`): the task's
/// robot moved at random through via points, as a series dict of the
/// guided joints (radians); `seed` and `duration` (seconds) over the
/// task's.
#[pyfunction]
#[pyo3(signature = (task="teo-paint", seed=None, duration=None))]
pub(crate) fn simulate_guided<'py>(
    py: Python<'py>,
    task: &str,
    seed: Option<u64>,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let task = Task::load(task).map_err(error)?;
    let scene = task.load_scene().map_err(error)?;
    let mut options = task.guide_options(&scene);
    options.seed = seed.unwrap_or(options.seed);
    options.duration = duration.unwrap_or(options.duration);
    let guided = py
        .detach(|| guide::simulate(&scene.chain, &options)?.to_series())
        .map_err(error)?;
    series_dict(py, &guided)
}

/// Extracts guided motor primitives (`cgda primitives`): the guided
/// trajectory cut into `tau`-second segments, each relative to its first
/// sample, keeping a segment only if its discrepancy to every kept one is
/// at least ξ. Give `xi` (radians) or `count` (the largest ξ keeping that
/// many). `guided` is a series dict or an (n × (1 + joints)) array with
/// `names`, columns named after the robot's joints (radians; `degrees`
/// converts); irregular samples are resampled to the median rate (or
/// `rate`). `reversible` adds time-reversed copies, `hold` a primitive that
/// keeps still.
#[pyfunction]
#[pyo3(signature = (guided, tau, count=None, xi=None, robot=None, names=None, degrees=false, rate=None, allow_out_of_limits=false, reversible=false, hold=false))]
// The command's options, one keyword each.
#[allow(clippy::too_many_arguments, clippy::fn_params_excessive_bools)]
pub(crate) fn primitives(
    py: Python<'_>,
    guided: &Bound<'_, PyAny>,
    tau: f64,
    count: Option<usize>,
    xi: Option<f64>,
    robot: Option<PyRef<'_, Robot>>,
    names: Option<Vec<String>>,
    degrees: bool,
    rate: Option<f64>,
    allow_out_of_limits: bool,
    reversible: bool,
    hold: bool,
) -> PyResult<Library> {
    let recorded = series_of(guided, names, "guided")?;
    let chain = robot.map_or_else(cgda::robot::teo, |r| r.chain.clone());
    let options = guide::ReadOptions {
        degrees,
        rate,
        allow_out_of_limits,
    };
    let mut library = py
        .detach(|| {
            let (guided, _) = Guided::from_series(&recorded, &chain, options)?;
            let segments = prims::segment(&guided, tau)?;
            let xi = match (xi, count) {
                (Some(xi), _) => xi,
                (None, Some(n)) => prims::xi_for_count(&segments, n)?.xi,
                (None, None) => return Ok(None),
            };
            prims::library(&segments, xi, &guided.source).map(Some)
        })
        .map_err(error)?
        .ok_or_else(|| invalid("primitives: give `xi` (radians) or `count`"))?;
    if reversible {
        library = library.with_reversed();
    }
    if hold {
        library = library.with_hold();
    }
    Ok(Library::new(library, "library".into(), None, None))
}

/// Executes a sequence of primitive ids from the scene's initial
/// configuration (`cgda execute`): returns `{"joints": series, "features":
/// series, "path": (n × 3) tool points, metres}`, every sample included.
/// `scene` is an embedded name or a scene TOML path, or taken from `task`.
#[pyfunction]
#[pyo3(signature = (library, sequence, scene=None, task=None))]
pub(crate) fn execute<'py>(
    py: Python<'py>,
    library: PyRef<'py, Library>,
    sequence: Vec<usize>,
    scene: Option<&str>,
    task: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    // The task-to-scene route every run takes (`cgda::pipeline`).
    let scene = cgda::pipeline::Opened::open(task, scene)
        .map_err(error)?
        .scene;
    let (lib, name) = (&library.library, library.name.as_str());
    let run = py
        .detach(|| {
            let motions = Motions::bind(&scene, lib, name)?;
            run_sequence(&scene, &motions, &sequence)
        })
        .map_err(error)?;
    let d = PyDict::new(py);
    d.set_item("joints", series_dict(py, &run.joints)?)?;
    d.set_item("features", series_dict(py, &run.features)?)?;
    d.set_item("path", rows(py, &run.path))?;
    Ok(d)
}
