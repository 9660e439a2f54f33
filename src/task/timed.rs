//! A solution's path, timed on the reference's clock, and its features
//! measured again on the timed trajectory.
//!
//! The search's path is the plain concatenation of the chosen primitives
//! (the paper's output). [`time_solution`] re-executes it, times it with
//! [`crate::timing`] so that point k's configuration is reached at `t_k`,
//! and then runs the scene over the timed rows exactly as over any
//! trajectory. The features at each arrival are compared with those the
//! search measured (to 1e-6 in the features' units, and the feature states
//! such as the painted cells exactly), and the order in which the feature
//! states change along the whole trajectory is compared too: the timed
//! rows are other configurations of the same path than the plain samples,
//! so a cell grazed by one sample only could be missed. Any difference is
//! reported per point.

use std::sync::atomic::{AtomicBool, Ordering};

use super::{Solution, Task, TimingSummary};
use crate::error::{Error, Result};
use crate::execute::{Execution, Motions, execute};
use crate::primitives::Library;
use crate::robot::{JointKind, kinematics};
use crate::scene::{FeatureState, MAX_FEATURES, Scene};
use crate::series::TimeSeries;
use crate::timing::limits::{self, LimitSpec, Resolved};
use crate::timing::{self, Path, Timed, Waypoint};

/// Features agreeing within this, in their units, are the same.
pub const REMEASURE_TOLERANCE: f64 = 1e-6;

/// One point of a timed solution.
#[derive(Debug, Clone, PartialEq)]
pub struct PointTiming {
    /// Arrival on the robot's own clock (the plain path), seconds.
    pub search_time_s: f64,
    /// Arrival on the timed trajectory, seconds.
    pub arrival_s: f64,
    /// `arrival_s − t_k`.
    pub lateness_s: f64,
    /// The features at the arrival row.
    pub remeasured: Vec<f64>,
    /// Largest difference from the search's features.
    pub deviation: f64,
    /// Whether every feature's state (paint: the painted cells) is the
    /// search's.
    pub same_state: bool,
}

/// A solution timed.
#[derive(Debug, Clone)]
pub struct TimedSolution {
    /// The limits used, and their sources.
    pub resolved: Resolved,
    /// The timed trajectory.
    pub timed: Timed,
    /// It as a series: joints, `_vel`, `_acc` (SI units).
    pub joints: TimeSeries,
    /// The features measured on it, on the same clock.
    pub features: TimeSeries,
    /// The plain execution the path came from (`None` for an empty
    /// sequence: the arm stays at its initial configuration).
    pub plain: Option<Execution>,
    /// Per point.
    pub points: Vec<PointTiming>,
    /// Whether the feature states change in the same order as on the plain
    /// path.
    pub same_order: bool,
}

impl TimedSolution {
    /// The summary written to the solution file.
    #[must_use]
    pub fn summary(&self, scene: &Scene) -> TimingSummary {
        let limits = &self.resolved.limits;
        let (speed, accel) = self.timed.peaks();
        let ratio = |peaks: &[f64], limits: &[f64]| {
            peaks
                .iter()
                .zip(limits)
                .map(|(p, l)| p / l)
                .fold(0.0, f64::max)
        };
        let per_sample = 1.0 / self.timed.rate_hz();
        let late: Vec<f64> = self
            .points
            .iter()
            .map(|p| p.lateness_s)
            .filter(|l| *l > per_sample * (1.0 + 1e-9))
            .collect();
        let declared = |kind: JointKind| {
            if kind == JointKind::Prismatic {
                1e3
            } else {
                180.0 / std::f64::consts::PI
            }
        };
        let joints = scene.chain.joints();
        TimingSummary {
            rate_hz: self.timed.rate_hz(),
            duration_s: self.timed.duration_s(),
            velocity_limit_deg_s: joints
                .iter()
                .zip(limits.velocity())
                .map(|(j, v)| v.is_finite().then(|| v * declared(j.kind())))
                .collect(),
            acceleration_limit_deg_s2: joints
                .iter()
                .zip(limits.acceleration())
                .map(|(j, a)| a * declared(j.kind()))
                .collect(),
            acceleration_source: self
                .resolved
                .sources
                .iter()
                .map(ToString::to_string)
                .collect(),
            peak_velocity_ratio: ratio(&speed, limits.velocity()),
            peak_acceleration_ratio: ratio(&accel, limits.acceleration()),
            late_points: late.len(),
            max_lateness_s: late.iter().copied().fold(0.0, f64::max),
            remeasure_differences: self
                .points
                .iter()
                .filter(|p| !p.same_state || p.deviation > REMEASURE_TOLERANCE)
                .count(),
            same_order: self.same_order,
        }
    }

    /// Writes the per-point timing and the summary into `solution`.
    pub fn record(&self, scene: &Scene, solution: &mut Solution) {
        for (p, t) in solution.points.iter_mut().zip(&self.points) {
            p.search_time_s = Some(t.search_time_s);
            p.arrival_s = Some(t.arrival_s);
            p.lateness_s = Some(t.lateness_s);
            p.remeasured = Some(t.remeasured.clone());
        }
        solution.timing = Some(self.summary(scene));
    }
}

/// The `[limits]` sections that apply to a run in `scene`, highest
/// precedence first and named for the summary: the task's, then the
/// scene's.
#[must_use]
pub fn limit_specs<'a>(task: Option<&'a Task>, scene: &'a Scene) -> Vec<(String, &'a LimitSpec)> {
    task.map(|t| (format!("task {}", t.name), &t.limits))
        .into_iter()
        .chain([(format!("scene {}", scene.name), &scene.limits)])
        .collect()
}

/// What timing needs of one point of a search.
#[derive(Debug, Clone, Copy)]
pub struct PointPath<'a> {
    /// The primitives appended for it.
    pub primitives: &'a [usize],
    /// Its time t_k, seconds.
    pub time_s: f64,
    /// The features the search measured after them.
    pub achieved: &'a [f64],
}

/// Times `solution`'s path: see [`time_path_unless`].
///
/// # Errors
/// As [`time_path_unless`].
pub fn time_solution(
    scene: &Scene,
    library: &Library,
    solution: &Solution,
    specs: &[(String, &LimitSpec)],
    rate_hz: Option<f64>,
    stop: &AtomicBool,
) -> Result<TimedSolution> {
    let points: Vec<PointPath<'_>> = solution
        .points
        .iter()
        .map(|p| PointPath {
            primitives: &p.primitives,
            time_s: p.time_s,
            achieved: &p.achieved,
        })
        .collect();
    time_path_unless(scene, library, &points, specs, rate_hz, stop)
}

/// Times the path of `points` (their primitives in order) in `scene` with
/// `library`'s primitives, under the limits of `specs` (named, highest
/// precedence first; see [`limits::resolve`]), at `rate_hz` rows per
/// second (default: the library's rate, rounded to 1 µHz).
///
/// # Errors
/// The execution's errors (primitives of another library, or a scene it
/// does not fit), the limits' and [`timing::retime`]'s.
pub fn time_path(
    scene: &Scene,
    library: &Library,
    points: &[PointPath<'_>],
    specs: &[(String, &LimitSpec)],
    rate_hz: Option<f64>,
) -> Result<TimedSolution> {
    time_path_unless(
        scene,
        library,
        points,
        specs,
        rate_hz,
        &AtomicBool::new(false),
    )
}

/// As [`time_path`], unless `stop` is set (Ctrl-C): the timing
/// ([`timing::retime_unless`]) and the features measured on its rows look
/// at it every [`timing::STOP_CHECK_ROWS`] rows.
///
/// # Errors
/// As [`time_path`]; [`Error::TimingInterrupted`] once `stop` is set.
pub fn time_path_unless(
    scene: &Scene,
    library: &Library,
    points: &[PointPath<'_>],
    specs: &[(String, &LimitSpec)],
    rate_hz: Option<f64>,
    stop: &AtomicBool,
) -> Result<TimedSolution> {
    let motions = Motions::bind(scene, library, library.source())?;
    let resolved = limits::resolve(&scene.chain, scene.preset, specs, library)?;
    let sequence: Vec<usize> = points.iter().flat_map(|p| p.primitives).copied().collect();
    let plain = if sequence.is_empty() {
        // Nothing to move: a path of the initial configuration alone.
        None
    } else {
        Some(execute(scene, &motions, &sequence)?)
    };
    let dof = scene.chain.dof();
    let samples = plain
        .as_ref()
        .map_or_else(|| scene.initial.clone(), |r| r.joints.values().to_vec());
    let path = Path::new(dof, samples)?;
    let mut done = 0;
    let waypoints: Vec<Waypoint> = points
        .iter()
        .map(|p| {
            done += p.primitives.len();
            Waypoint {
                sample: done * motions.steps,
                time_s: p.time_s,
            }
        })
        .collect();
    // The library's rate comes from a recording's timestamps (50 Hz may be
    // 50.000000000001); rounded to 1 µHz, the output clock reads k/50.
    let rate = rate_hz.unwrap_or((motions.rate * 1e6).round() / 1e6);
    let timed = timing::retime_unless(&path, &resolved.limits, &waypoints, rate, stop)?;
    let names: Vec<String> = scene.chain.joint_names().map(String::from).collect();
    let joints = timed.to_series(&names)?;

    // The scene over the timed rows, and over the plain samples.
    let stopped = || stop.load(Ordering::Relaxed);
    let mut tool_points: Vec<[f64; 3]> = Vec::with_capacity(timed.len());
    for r in 0..timed.len() {
        if r % timing::STOP_CHECK_ROWS == 0 && stopped() {
            return Err(Error::TimingInterrupted);
        }
        tool_points.push(kinematics::tool_point(&scene.chain, timed.position(r)));
    }
    let plain_points = plain
        .as_ref()
        .map_or_else(|| vec![tool_points[0]], |r| r.path.clone());
    let timed_q: Vec<&[f64]> = (0..timed.len()).map(|r| timed.position(r)).collect();
    let plain_q: Vec<&[f64]> = plain.as_ref().map_or_else(
        || vec![&scene.initial[..]],
        |r| r.joints.values().chunks(dof).collect(),
    );
    let (features, timed_states, timed_changes) =
        measure_along(scene, &tool_points, &timed_q, stop)?;
    let (_, plain_states, plain_changes) = measure_along(scene, &plain_points, &plain_q, stop)?;
    let width = scene.width();
    let points = points
        .iter()
        .zip(timed.arrivals())
        .zip(&waypoints)
        .map(|((p, arrival), w)| {
            let remeasured = features[arrival.row * width..(arrival.row + 1) * width].to_vec();
            let deviation = remeasured
                .iter()
                .zip(p.achieved)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            PointTiming {
                search_time_s: w.sample as f64 / motions.rate,
                arrival_s: arrival.time_s,
                lateness_s: arrival.lateness_s(),
                remeasured,
                deviation,
                same_state: timed_states[arrival.row] == plain_states[w.sample],
            }
        })
        .collect();
    let times = (0..timed.len()).map(|r| r as f64 / rate).collect();
    let features = TimeSeries::new("timed features", scene.columns().to_vec(), times, features)?;
    Ok(TimedSolution {
        resolved,
        timed,
        joints,
        features,
        plain,
        points,
        same_order: timed_changes == plain_changes,
    })
}

/// What [`measure_along`] returns: the values row by row, the feature
/// states at each point, and the states at each change.
type Measured = (
    Vec<f64>,
    Vec<[FeatureState; MAX_FEATURES]>,
    Vec<[FeatureState; MAX_FEATURES]>,
);

/// The scene's features along tool points (the first is the initial
/// configuration's) and the configurations they are the tool points of:
/// the values row by row, the feature states at each point, and the states
/// at each change.
fn measure_along(
    scene: &Scene,
    tool_points: &[[f64; 3]],
    configurations: &[&[f64]],
    stop: &AtomicBool,
) -> Result<Measured> {
    let width = scene.width();
    let mut state = scene.initial_state();
    let mut values = vec![0.0; tool_points.len() * width];
    let mut states = Vec::with_capacity(tool_points.len());
    let mut changes = vec![state.features];
    for (i, point) in tool_points.iter().enumerate() {
        if i % timing::STOP_CHECK_ROWS == 0 && stop.load(Ordering::Relaxed) {
            return Err(Error::TimingInterrupted);
        }
        if i > 0 {
            state.point = *point;
            scene.observe(*point, &mut state.features);
        }
        scene.measure_at(
            configurations[i],
            &state,
            &mut values[i * width..(i + 1) * width],
        );
        if changes.last() != Some(&state.features) {
            changes.push(state.features);
        }
        states.push(state.features);
    }
    Ok((values, states, changes))
}
