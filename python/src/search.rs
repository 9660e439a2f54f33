//! `cgda.search` and `cgda.retime`: the arguments as the library's run
//! request ([`cgda::pipeline`]), run with the GIL released and Ctrl-C
//! watched ([`interruptible`]). The solution comes back as the dict
//! `solution.json` holds.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use cgda::format::VersionedFile;
use cgda::pipeline::{self, Input, Opened, Request, TimingRequest};
use cgda::search::{self as engines, Silent};
use cgda::series::TimeSeries;
use cgda::task::Solution;

use crate::args;
use crate::convert::{error, from_json, matrix, series_dict, series_of, to_json, vector};
use crate::interrupt::interruptible;
use crate::pipeline::Library;

/// The timing arguments: `rate` (rows per second), `acceleration` (deg/s²),
/// `velocity` (deg/s).
pub(crate) fn timing(
    rate: Option<f64>,
    acceleration: Option<f64>,
    velocity: Option<f64>,
) -> TimingRequest {
    TimingRequest {
        given_by: "the call's arguments",
        rate_hz: rate,
        acceleration_deg_s2: acceleration,
        velocity_deg_s: velocity,
    }
}

/// A reference argument: a path (read as `cgda search --reference` reads
/// it), a series dict or an array with `names`.
fn reference_of(
    value: &Bound<'_, PyAny>,
    names: Option<Vec<String>>,
) -> PyResult<Input<TimeSeries>> {
    if let Ok(path) = value.extract::<std::path::PathBuf>() {
        return Input::<TimeSeries>::read(&path, None).map_err(error);
    }
    Ok(Input::of_series(
        series_of(value, names, "reference")?,
        "reference",
    ))
}

/// Searches sequences of `library`'s primitives that follow `reference`
/// (`cgda search`) and times the found path: returns the solution as the
/// dict `cgda search -o solution.json` writes.
///
/// `reference` is a CSV path, a series dict (what `generalize` returns) or
/// an (n × (1 + w)) array with `names`. Every setting left `None` is the
/// task's (an embedded name such as `teo-paint` or a task TOML path), its
/// corridor and time in the search included; without a task, `scene`,
/// `epsilon` and `depth` are needed. `engine` is one of `cgda.ENGINES`;
/// `timing` puts time in the search (`late_tolerance` seconds;
/// `time_budget` makes a point's depth follow its time budget, as `cgda
/// search --time-budget` does); `rate`,
/// `acceleration` (deg/s²) and `velocity` (deg/s) time the path as `cgda
/// search --joints` does; `output` writes the solution file there, byte
/// for byte what `cgda search -o` writes. The GIL is released; Ctrl-C
/// raises `KeyboardInterrupt` within a second.
#[pyfunction]
#[pyo3(
    signature = (library, reference, task=None, scene=None, engine=engines::DEFAULT_ENGINE, epsilon=None, depth=None, points=None, snap=None, names=None, threads=None, max_nodes=engines::Options::default().max_nodes, time_limit=None, prune=true, candidates=engines::Options::default().candidates, width=engines::Options::default().width, corridor=None, timing=None, late_tolerance=None, time_budget=None, rate=None, acceleration=None, velocity=None, output=None),
    text_signature = "(library, reference, task=None, scene=None, engine='incremental', epsilon=None, depth=None, points=None, snap=None, names=None, threads=None, max_nodes=50000000, time_limit=None, prune=True, candidates=10, width=8, corridor=None, timing=None, late_tolerance=None, time_budget=None, rate=None, acceleration=None, velocity=None, output=None)"
)]
// The command's options, one keyword each.
#[allow(clippy::too_many_arguments, clippy::fn_params_excessive_bools)]
pub(crate) fn search<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = args::library)] library: PyRef<'py, Library>,
    reference: &Bound<'py, PyAny>,
    task: Option<&str>,
    scene: Option<&str>,
    engine: &str,
    #[pyo3(from_py_with = args::epsilon)] epsilon: Option<f64>,
    #[pyo3(from_py_with = args::depth)] depth: Option<usize>,
    #[pyo3(from_py_with = args::points)] points: Option<usize>,
    snap: Option<bool>,
    names: Option<Vec<String>>,
    #[pyo3(from_py_with = args::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = args::max_nodes)] max_nodes: u64,
    #[pyo3(from_py_with = args::time_limit)] time_limit: Option<f64>,
    prune: bool,
    #[pyo3(from_py_with = args::candidates)] candidates: usize,
    #[pyo3(from_py_with = args::width)] width: usize,
    #[pyo3(from_py_with = args::corridor)] corridor: Option<f64>,
    timing: Option<bool>,
    #[pyo3(from_py_with = args::late_tolerance)] late_tolerance: Option<f64>,
    time_budget: Option<bool>,
    #[pyo3(from_py_with = args::rate)] rate: Option<f64>,
    #[pyo3(from_py_with = args::acceleration)] acceleration: Option<f64>,
    #[pyo3(from_py_with = args::velocity)] velocity: Option<f64>,
    output: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let request = Request {
        epsilon,
        depth,
        points,
        snap,
        corridor_mm: corridor,
        timing,
        late_tolerance_s: late_tolerance,
        time_budget,
        engine: Some(engine.to_owned()),
        options: engines::Options {
            max_nodes,
            prune,
            candidates,
            width,
            ..engines::Options::default()
        },
        time_limit_s: time_limit,
        threads,
        timing_limits: self::timing(rate, acceleration, velocity),
    };
    let opened = Opened::open(task, scene).map_err(error)?;
    let resolved = request.resolve(opened.setting()).map_err(error)?;
    let reference = reference_of(reference, names)?;
    let library = library.input();
    let run = interruptible(py, |stop| resolved.run(&library, &reference, &Silent, stop))?;
    let text = run.map_err(error)?.solution.to_json();
    if let Some(path) = output {
        cgda::output::write_atomic(&path, text.as_bytes()).map_err(error)?;
    }
    from_json(py, &text)
}

/// Times a solution's path again (`cgda retime`): under `rate` (rows per
/// second, default the library's), `acceleration` (deg/s²) and `velocity`
/// (deg/s) over the task's, the scene's and the preset's limits. The
/// scene is `scene`'s, else `task`'s, else the one the solution records
/// (and its task's limits). Returns `{"names": joints, "t": (n,),
/// "positions", "velocities", "accelerations": (n × joints) in rad, rad/s,
/// rad/s², "joints": the series `cgda retime -o` writes, "features": the
/// features measured on it, "summary": the timing summary, "arrivals":
/// each point's arrival, seconds}`. Ctrl-C raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (solution, library, task=None, scene=None, rate=None, acceleration=None, velocity=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn retime<'py>(
    py: Python<'py>,
    solution: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = args::library)] library: PyRef<'py, Library>,
    task: Option<&str>,
    scene: Option<&str>,
    #[pyo3(from_py_with = args::rate)] rate: Option<f64>,
    #[pyo3(from_py_with = args::acceleration)] acceleration: Option<f64>,
    #[pyo3(from_py_with = args::velocity)] velocity: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let text = match solution.extract::<String>() {
        Ok(t) => t,
        Err(_) => to_json(solution)?,
    };
    let solution = Solution::from_json(&text, "solution").map_err(error)?;
    let opened = pipeline::reopen(&solution, task, scene).map_err(error)?;
    let request = self::timing(rate, acceleration, velocity);
    let lib = &library.library;
    let timed = interruptible(py, |stop| {
        pipeline::time_unless(opened.setting(), lib, &solution, &request, stop)
    })?
    .map_err(error)?;
    let (scene, t) = (&opened.scene, &timed.timed);
    let dof = scene.chain.dof();
    let (mut p, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..t.len() {
        p.extend_from_slice(t.position(r));
        v.extend_from_slice(t.velocity(r));
        a.extend_from_slice(t.acceleration(r));
    }
    let d = PyDict::new(py);
    d.set_item("names", timed.joints.names()[..dof].to_vec())?;
    d.set_item("t", vector(py, timed.joints.times()))?;
    d.set_item("positions", matrix(py, p, dof))?;
    d.set_item("velocities", matrix(py, v, dof))?;
    d.set_item("accelerations", matrix(py, a, dof))?;
    d.set_item("joints", series_dict(py, &timed.joints)?)?;
    d.set_item("features", series_dict(py, &timed.features)?)?;
    let summary = serde_json::to_string(&timed.summary(scene)).expect("a summary serializes");
    d.set_item("summary", from_json(py, &summary)?)?;
    let arrivals: Vec<f64> = timed.points.iter().map(|p| p.arrival_s).collect();
    d.set_item("arrivals", vector(py, &arrivals))?;
    Ok(d)
}
