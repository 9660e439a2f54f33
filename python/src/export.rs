//! `cgda.export` and `cgda.replay`: a solution's path timed again, in the
//! task and scene it records, then formatted by one of the library's
//! registered export formats (`cgda::export::FORMATS`, the ones `cgda
//! export --to` takes) or as the replay page.

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use cgda::format::VersionedFile;
use cgda::pipeline::{self, Input, Opened};
use cgda::primitives::Library as Lib;
use cgda::task::{Solution, TimedSolution};

use crate::args;
use crate::convert::{error, invalid, to_json};
use crate::interrupt::interruptible;
use crate::search::timing;

/// A solution argument (a dict or its JSON text) timed in the task and
/// scene it records (or `task`'s, `scene`'s) with the library it records
/// (or `library`), as `cgda retime` times it; Ctrl-C raises
/// `KeyboardInterrupt`.
fn timed_solution(
    py: Python<'_>,
    solution: &Bound<'_, PyAny>,
    library: Option<&Bound<'_, PyAny>>,
    task: Option<&str>,
    scene: Option<&str>,
    request: &pipeline::TimingRequest,
) -> PyResult<(Opened, Solution, Input<Lib>, TimedSolution)> {
    let text = match solution.extract::<String>() {
        Ok(t) => t,
        Err(_) => to_json(solution)?,
    };
    let solution = Solution::from_json(&text, "solution").map_err(error)?;
    let opened = pipeline::reopen(&solution, task, scene).map_err(error)?;
    let library = match library {
        Some(l) => args::library(l)?.input(),
        None => pipeline::reopen_library(&solution, None).map_err(error)?,
    };
    let timed = interruptible(py, |stop| {
        pipeline::time_unless(opened.setting(), &library.value, &solution, request, stop)
    })?
    .map_err(error)?;
    Ok((opened, solution, library, timed))
}

/// Exports a solution's timed trajectory (`cgda export`): its path timed
/// under `rate`, `acceleration` and `velocity` as `retime` times it, in
/// the task and scene it records (or `task`'s, `scene`'s), with the
/// library it records (or `library`), written as the registered format
/// `to` (one of `cgda.EXPORT_FORMATS`). `message` (`"goal"` or
/// `"trajectory"`), `every`, `frame_id` (default: the chain's base),
/// `goal_tolerance` (degrees) and `goal_time_tolerance` (seconds) shape
/// the ROS 2 messages; `port` names YARP's port. Returns the file's bytes,
/// or for a folder format (`yarp`) a dict of each file's name and bytes;
/// `output` writes it there too, byte for byte what `cgda export -o`
/// writes, all or nothing.
#[pyfunction]
#[pyo3(
    signature = (solution, library=None, to="csv", output=None, task=None, scene=None, rate=None, acceleration=None, velocity=None, message="goal", every=cgda::export::Options::default().every, frame_id=None, goal_tolerance=cgda::export::Options::default().goal_tolerance_deg, goal_time_tolerance=cgda::export::Options::default().goal_time_tolerance_s, port=cgda::export::Options::default().port),
    text_signature = "(solution, library=None, to='csv', output=None, task=None, scene=None, rate=None, acceleration=None, velocity=None, message='goal', every=1, frame_id=None, goal_tolerance=1.0, goal_time_tolerance=0.5, port='/teo/rightArm/state:o')"
)]
// The command's options, one keyword each.
#[allow(clippy::too_many_arguments)]
pub(crate) fn export<'py>(
    py: Python<'py>,
    solution: &Bound<'py, PyAny>,
    library: Option<&Bound<'py, PyAny>>,
    to: &str,
    output: Option<std::path::PathBuf>,
    task: Option<&str>,
    scene: Option<&str>,
    #[pyo3(from_py_with = args::rate)] rate: Option<f64>,
    #[pyo3(from_py_with = args::acceleration)] acceleration: Option<f64>,
    #[pyo3(from_py_with = args::velocity)] velocity: Option<f64>,
    message: &str,
    #[pyo3(from_py_with = args::every)] every: usize,
    frame_id: Option<String>,
    #[pyo3(from_py_with = args::goal_tolerance)] goal_tolerance: f64,
    #[pyo3(from_py_with = args::goal_time_tolerance)] goal_time_tolerance: f64,
    port: String,
) -> PyResult<Bound<'py, PyAny>> {
    use cgda::export::{self, Trajectory, Written, ros2};
    let format = export::format(to).map_err(error)?;
    let options = export::Options {
        message: match message {
            "goal" => ros2::Message::Goal,
            "trajectory" => ros2::Message::Trajectory,
            other => {
                return Err(invalid(format!(
                    "message: `{other}` is not a message; give \"goal\" (a FollowJointTrajectory goal) or \"trajectory\" (the JointTrajectory alone)"
                )));
            }
        },
        every,
        frame_id,
        goal_tolerance_deg: goal_tolerance,
        goal_time_tolerance_s: goal_time_tolerance,
        port,
    };
    options.check().map_err(error)?;
    let request = timing(rate, acceleration, velocity);
    let (opened, solution, _, timed) =
        timed_solution(py, solution, library, task, scene, &request)?;
    let trajectory = Trajectory {
        scene: &opened.scene,
        solution: &solution,
        timed: &timed,
    };
    let written = format.export(&trajectory, &options).map_err(error)?;
    if let Some(path) = output {
        written.clone().batch(&path).commit().map_err(error)?;
    }
    Ok(match written {
        Written::File(bytes) => PyBytes::new(py, &bytes).into_any(),
        Written::Folder(files) => {
            let d = PyDict::new(py);
            for (name, bytes) in files {
                d.set_item(name, PyBytes::new(py, &bytes))?;
            }
            d.into_any()
        }
    })
}

/// The animated replay page of a solution (`cgda replay`): its path timed
/// under `rate`, `acceleration` and `velocity` as `retime` times it, in
/// the task and scene it records (or `task`'s, `scene`'s), with the
/// library it records (or `library`), at `fps` frames per second. Returns
/// the page's HTML; `output` writes it there too.
#[pyfunction]
#[pyo3(signature = (solution, library=None, task=None, scene=None, fps=25.0, title=None, rate=None, acceleration=None, velocity=None, output=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn replay(
    py: Python<'_>,
    solution: &Bound<'_, PyAny>,
    library: Option<&Bound<'_, PyAny>>,
    task: Option<&str>,
    scene: Option<&str>,
    #[pyo3(from_py_with = args::fps)] fps: f64,
    title: Option<String>,
    #[pyo3(from_py_with = args::rate)] rate: Option<f64>,
    #[pyo3(from_py_with = args::acceleration)] acceleration: Option<f64>,
    #[pyo3(from_py_with = args::velocity)] velocity: Option<f64>,
    output: Option<std::path::PathBuf>,
) -> PyResult<String> {
    use cgda::export::{PointTarget, replay};
    if !(fps.is_finite() && fps > 0.0) {
        return Err(invalid(format!(
            "fps: {fps} is not a frame rate; give a positive number"
        )));
    }
    let request = timing(rate, acceleration, velocity);
    let (opened, solution, library, timed) =
        timed_solution(py, solution, library, task, scene, &request)?;
    let options = replay::Options {
        title: title.unwrap_or_else(|| {
            format!(
                "{}: solution replayed (τ = {} s)",
                opened.scene.name,
                library.value.tau_s()
            )
        }),
        fps,
    };
    let targets = PointTarget::from_solution(&solution);
    let html = replay::to_html(&opened.scene, &timed, &targets, &options);
    if let Some(path) = output {
        cgda::output::write_atomic(&path, html.as_bytes()).map_err(error)?;
    }
    Ok(html)
}
