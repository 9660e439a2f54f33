//! `cgda.search` and `cgda.retime`: the steps of `cgda search` (points from
//! the reference, an engine by name over the scene problem, the replay,
//! the solution with its corridor errors, the timing of the found path)
//! and of `cgda retime`, run through the library with the GIL released.
//! The solution comes back as the dict `solution.json` holds.

use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use cgda::execute::Motions;
use cgda::format::VersionedFile;
use cgda::primitives::Library as Lib;
use cgda::scene::Scene;
use cgda::search::{self as engines, Silent};
use cgda::task::{self, SceneProblem, Solution, Stats, Task, TimedSolution};
use cgda::timing::limits::{LimitSpec, PerJoint};

use crate::convert::{error, from_json, invalid, matrix, series_dict, series_of, to_json, vector};
use crate::pipeline::{Library, load_scene};

/// The timing arguments, checked.
#[derive(Clone, Copy)]
struct TimingArgs {
    rate: Option<f64>,
    acceleration: Option<f64>,
    velocity: Option<f64>,
}

impl TimingArgs {
    fn check(&self) -> PyResult<LimitSpec> {
        for (name, value) in [
            ("acceleration", self.acceleration),
            ("velocity", self.velocity),
        ] {
            if let Some(v) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(invalid(format!(
                    "{name}: {v} is not a limit; give a positive number of degrees per second"
                )));
            }
        }
        Ok(LimitSpec {
            velocity_deg_s: self.velocity.map(PerJoint::All),
            acceleration_deg_s2: self.acceleration.map(PerJoint::All),
        })
    }
}

/// Times `solution`'s path as `cgda search --joints` and `cgda retime` do:
/// the arguments' limits over the task's, the scene's and the preset's.
fn time(
    scene: &Scene,
    library: &Lib,
    task: Option<&Task>,
    solution: &Solution,
    args: TimingArgs,
) -> PyResult<TimedSolution> {
    let given = args.check()?;
    if let Some(t) = task {
        t.limits
            .check(&scene.chain, &format!("{}: [limits]", t.source))
            .map_err(error)?;
    }
    let mut specs = vec![("the call's arguments".to_owned(), &given)];
    specs.extend(task::limit_specs(task, scene));
    task::time_solution(scene, library, solution, &specs, args.rate).map_err(error)
}

/// Runs `f` on a rayon pool of `threads` workers (the global pool for
/// `None`).
fn on_pool<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> PyResult<(T, usize)> {
    match threads {
        None => Ok((f(), rayon::current_num_threads())),
        Some(n) if (1..=1024).contains(&n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| invalid(format!("starting {n} worker threads: {e}")))?;
            Ok((pool.install(f), n))
        }
        Some(n) => Err(invalid(format!(
            "threads: {n}; give 1 to 1024 (results do not depend on it)"
        ))),
    }
}

/// Searches sequences of `library`'s primitives that follow `reference`
/// (`cgda search`) and times the found path: returns the solution as the
/// dict `cgda search -o solution.json` writes (parameters, each point's
/// target, achieved features, primitives, cost, nodes, arrival, the
/// statistics and the timing summary).
///
/// `reference` is a series dict (what `generalize` returns) or an (n × (1
/// + w)) array with `names`, its columns named after the scene's features.
/// The settings default to `task`'s (an embedded name such as `teo-paint`
/// or a task TOML path); without a task, `scene`, `epsilon` and `depth` are
/// needed. `engine` is one of `cgda.ENGINES`. `rate`, `acceleration`
/// (deg/s²) and `velocity` (deg/s) set the timing as `cgda search
/// --joints` does. The GIL is released while searching.
#[pyfunction]
#[pyo3(signature = (library, reference, task=None, scene=None, engine=engines::DEFAULT_ENGINE, epsilon=None, depth=None, points=None, snap=None, names=None, threads=None, max_nodes=50_000_000, time_limit=None, prune=true, candidates=engines::Options::default().candidates, width=engines::Options::default().width, rate=None, acceleration=None, velocity=None))]
// The command's options, one keyword each; its steps in order.
#[allow(
    clippy::too_many_arguments,
    clippy::too_many_lines,
    clippy::fn_params_excessive_bools
)]
pub(crate) fn search<'py>(
    py: Python<'py>,
    library: PyRef<'py, Library>,
    reference: &Bound<'py, PyAny>,
    task: Option<&str>,
    scene: Option<&str>,
    engine: &str,
    epsilon: Option<f64>,
    depth: Option<usize>,
    points: Option<usize>,
    snap: Option<bool>,
    names: Option<Vec<String>>,
    threads: Option<usize>,
    max_nodes: u64,
    time_limit: Option<f64>,
    prune: bool,
    candidates: usize,
    width: usize,
    rate: Option<f64>,
    acceleration: Option<f64>,
    velocity: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let task_spec = task;
    let task = task.map(Task::load).transpose().map_err(error)?;
    let settings = task.as_ref().map(|t| t.search);
    let needed = |what: &str| invalid(format!("give `{what}` or a `task` whose settings have it"));
    let epsilon = epsilon
        .or(settings.map(|s| s.epsilon))
        .ok_or_else(|| needed("epsilon"))?;
    let depth = depth
        .or(settings.map(|s| s.depth))
        .ok_or_else(|| needed("depth"))?;
    let points = points.or(settings.and_then(|s| s.points));
    let snap = snap.unwrap_or(settings.is_some_and(|s| s.snap));
    let scene_spec = match (scene, &task) {
        (Some(s), _) => s.to_owned(),
        (None, Some(t)) => t.scene.clone(),
        (None, None) => return Err(needed("scene")),
    };
    let scene = load_scene(scene, task.as_ref())?;
    if !(1..=1000).contains(&candidates) || !(1..=1000).contains(&width) {
        return Err(invalid(format!(
            "candidates and width: {candidates} and {width}; give 1 to 1000 each"
        )));
    }
    let time_limit = match time_limit {
        Some(s) if s.is_finite() && s > 0.0 => {
            Some(Duration::try_from_secs_f64(s).map_err(|_| {
                invalid(format!(
                    "time_limit: {s:e} s is longer than any clock can count; give None for no limit"
                ))
            })?)
        }
        Some(s) => {
            return Err(invalid(format!(
                "time_limit: must be a positive number of seconds, got {s}"
            )));
        }
        None => None,
    };
    let options = engines::Options {
        epsilon,
        depth,
        max_nodes,
        time_limit,
        prune,
        candidates,
        width,
    };
    let timing = TimingArgs {
        rate,
        acceleration,
        velocity,
    };
    timing.check()?;
    let reference = series_of(reference, names, "reference")?;
    let (lib, library_name) = (&library.library, library.name.as_str());
    let task_ref = task.as_ref();
    let scene_ref = &scene;
    let run = move || -> Result<_, cgda::Error> {
        let motions = Motions::bind(scene_ref, lib, library_name)?;
        let quanta = scene_ref.quanta();
        let points = task::points_from_reference(
            &reference,
            scene_ref.columns(),
            points,
            snap.then_some(quanta.as_slice()),
        )?;
        let problem = SceneProblem::new(scene_ref, &motions, &points);
        let started = Instant::now();
        let outcome =
            engines::search_named(engine, &problem, &options, &Silent, &AtomicBool::new(false))?;
        let seconds = started.elapsed().as_secs_f64();
        let (run, achieved) = task::replay(scene_ref, &motions, &outcome)?;
        let default_rate = task::default_rate(&motions);
        let corridor = task::corridor_errors(
            scene_ref,
            &reference,
            &points,
            run.as_ref(),
            &outcome,
            motions.steps,
        );
        Ok((
            points,
            outcome,
            seconds,
            run,
            achieved,
            corridor,
            default_rate,
        ))
    };
    let (result, threads) = py.detach(|| on_pool(threads, run))?;
    let (points, outcome, seconds, run, achieved, corridor, default_rate) =
        result.map_err(error)?;
    // The paper's search: time in the search is not in the bindings yet
    // (`cgda search --timing off`); points are judged on time after timing
    // within one output sample, as the command line judges them.
    let late_tolerance = 1.0 / rate.unwrap_or(default_rate);
    let cut_short = outcome.steps.iter().filter(|s| s.time_limited).count();
    let stats = Stats::of(&outcome.work, seconds, threads);
    let parameters = serde_json::json!({
        "task": task_spec,
        "scene": scene_spec,
        "library": library_name,
        "reference": "reference",
        "epsilon": epsilon,
        "depth": depth,
        "points": points.times.len(),
        "snap": snap,
        "engine": stats.engine,
        "threads": threads,
        "max_nodes": max_nodes,
        "time_limit_s": time_limit.map(|d| d.as_secs_f64()),
        "prune": options.prune,
        "candidates": options.candidates,
        "width": options.width,
        "deterministic": cut_short == 0,
        "timing": "off",
        "late_tolerance_s": late_tolerance,
    });
    let duration = run
        .as_ref()
        .map_or(0.0, |r| r.joints.times()[r.joints.len() - 1]);
    let mut solution = Solution::new(parameters, &points, &outcome, achieved, duration, stats);
    for (p, c) in solution.points.iter_mut().zip(corridor) {
        p.corridor_mm = c;
    }
    let timed = py.detach(|| time(&scene, lib, task_ref, &solution, timing))?;
    timed.record(&scene, &mut solution);
    solution.judge_on_time(late_tolerance);
    from_json(py, &solution.to_json())
}

/// Times a solution's path again (`cgda retime`): under `rate` (rows per
/// second, default the library's), `acceleration` (deg/s²) and `velocity`
/// (deg/s) over the task's, the scene's and the preset's limits. The
/// scene is `scene`'s, else `task`'s, else the one the solution records
/// (and its task's limits). Returns `{"names": joints, "t": (n,),
/// "positions", "velocities", "accelerations": (n × joints) in rad, rad/s,
/// rad/s², "joints": the series `cgda retime -o` writes, "features": the
/// features measured on it, "summary": the timing summary, "arrivals":
/// each point's arrival, seconds}`.
#[pyfunction]
#[pyo3(signature = (solution, library, task=None, scene=None, rate=None, acceleration=None, velocity=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn retime<'py>(
    py: Python<'py>,
    solution: &Bound<'py, PyAny>,
    library: PyRef<'py, Library>,
    task: Option<&str>,
    scene: Option<&str>,
    rate: Option<f64>,
    acceleration: Option<f64>,
    velocity: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let text = match solution.extract::<String>() {
        Ok(t) => t,
        Err(_) => to_json(solution)?,
    };
    let solution = Solution::from_json(&text, "solution").map_err(error)?;
    let recorded = solution
        .parameters
        .get("task")
        .and_then(|t| t.as_str())
        .filter(|_| task.is_none() && scene.is_none());
    let task = match (task, recorded) {
        (Some(t), _) | (None, Some(t)) => Some(Task::load(t).map_err(error)?),
        (None, None) => None,
    };
    let recorded_scene = solution.parameters.get("scene").and_then(|s| s.as_str());
    let scene = match (scene, &task) {
        (None, None) => load_scene(recorded_scene, None)?,
        _ => load_scene(scene, task.as_ref())?,
    };
    let timing = TimingArgs {
        rate,
        acceleration,
        velocity,
    };
    let lib = &library.library;
    let timed = py.detach(|| time(&scene, lib, task.as_ref(), &solution, timing))?;
    let t = &timed.timed;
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
    let summary = serde_json::to_string(&timed.summary(&scene)).expect("a summary serializes");
    d.set_item("summary", from_json(py, &summary)?)?;
    let arrivals: Vec<f64> = timed.points.iter().map(|p| p.arrival_s).collect();
    d.set_item("arrivals", vector(py, &arrivals))?;
    Ok(d)
}
