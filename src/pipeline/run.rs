//! A resolved run's steps: points, problem, engine ([`Resolved::search`]),
//! then the replay, the solution, its timing and the judgement on time
//! ([`Resolved::finish`]).

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use super::{Input, Resolved, Setting, TimingRequest};
use crate::error::{Error, Field, Result};
use crate::execute::{Execution, Motions};
use crate::primitives::Library;
use crate::search::{self, Observer, Outcome};
use crate::series::TimeSeries;
use crate::task::{
    self, Clock, Inputs, Parameters, ScenePoints, SceneProblem, Solution, Stats, Switch,
    TimedSolution,
};
use crate::timing::limits;

/// What the search stage found, before the replay and the timing.
#[derive(Debug)]
pub struct Searched {
    /// The library bound to the scene.
    pub motions: Motions,
    /// The target points.
    pub points: ScenePoints,
    /// The engine's outcome.
    pub outcome: Outcome,
    /// Wall time of the search, seconds.
    pub seconds: f64,
    /// Worker threads it ran on.
    pub threads: usize,
    /// The late tolerance points are judged by, seconds.
    pub tolerance_s: f64,
    /// With time in the search: its bound on each point's arrival.
    pub earliest: Option<Vec<f64>>,
}

/// A run's results.
#[derive(Debug)]
pub struct Run {
    /// The solution, as `solution.json` holds it.
    pub solution: Solution,
    /// The timed trajectory, and the features measured on it.
    pub timed: TimedSolution,
    /// The plain concatenation of primitives, executed (`None` for an
    /// empty sequence).
    pub plain: Option<Execution>,
    /// The target points.
    pub points: ScenePoints,
    /// Points a time limit cut short.
    pub cut_short: usize,
    /// The engine's outcome the solution was made of.
    pub outcome: Outcome,
}

impl Resolved<'_> {
    /// The timed path's rate: the request's, else the library's (to 1
    /// µHz, as the timing stage's default).
    fn rate_hz(&self, motions: &Motions) -> f64 {
        self.timing_limits
            .rate_hz
            .unwrap_or_else(|| task::default_rate(motions))
    }

    /// The reference cut into the run's points (snapped when resolved
    /// so), checked against the scene.
    ///
    /// # Errors
    /// [`task::points_from_reference`]'s and [`task::check_points`]'.
    pub fn points_of(&self, reference: &TimeSeries) -> Result<ScenePoints> {
        let scene = self.setting.scene;
        let quanta = scene.quanta();
        let points = task::points_from_reference(
            reference,
            scene.columns(),
            self.points,
            self.snap.then_some(quanta.as_slice()),
        )
        .map_err(|e| match e {
            // A reference, not a repetition: say what names its columns.
            Error::ColumnMismatch {
                source_name,
                found,
                expected,
                ..
            } => Error::ReferenceColumns {
                source_name,
                found,
                expected,
            },
            e => e,
        })?;
        task::check_points(scene, &points, reference.source())?;
        Ok(points)
    }

    /// Cuts `reference` into points, binds `library` (named
    /// `library_name` in messages) to the scene and runs the engine over
    /// the scene problem, with the corridor and time when resolved so, on
    /// a pool of the resolved threads.
    ///
    /// # Errors
    /// The points' ([`task::points_from_reference`],
    /// [`task::check_points`]), the binding's, the corridor's, the limits'
    /// and the engine's errors; [`Error::Interrupted`] once `stop` is set.
    pub fn search(
        &self,
        library: &Library,
        library_name: &str,
        reference: &TimeSeries,
        observer: &dyn Observer,
        stop: &AtomicBool,
    ) -> Result<Searched> {
        let scene = self.setting.scene;
        let points = self.points_of(reference)?;
        let motions = Motions::bind(scene, library, library_name)?;
        let rate = self.rate_hz(&motions);
        let mut problem = SceneProblem::new(scene, &motions, &points);
        if let Some(limit) = self.corridor_mm {
            problem = problem.with_corridor(reference, limit)?;
        }
        if self.timing {
            let limits = search_limits(self.setting, library, &self.timing_limits)?;
            problem = problem
                .with_timing(&limits, rate, self.late_tolerance_s)?
                .with_time_budget(self.time_budget);
        }
        let tolerance_s = problem.clock().map_or_else(
            || self.late_tolerance_s.unwrap_or(1.0 / rate),
            Clock::tolerance_s,
        );
        let started = Instant::now();
        let engine = || search::search_named(&self.engine, &problem, &self.options, observer, stop);
        let (outcome, threads) = match self.threads {
            None => (engine(), rayon::current_num_threads()),
            Some(n) => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| Error::InvalidParameter {
                        field: Field::Threads,
                        message: format!("could not start {n} worker threads: {e}"),
                    })?;
                (pool.install(engine), n)
            }
        };
        let outcome = outcome?;
        let seconds = started.elapsed().as_secs_f64();
        let earliest = problem.clock().map(|clock| {
            let lengths: Vec<usize> = outcome.steps.iter().map(|s| s.actions.len()).collect();
            clock.earliest(&lengths, &points.times, &outcome.sequence)
        });
        drop(problem);
        Ok(Searched {
            motions,
            points,
            outcome,
            seconds,
            threads,
            tolerance_s,
            earliest,
        })
    }

    /// What the solution records of this run.
    fn parameters(
        &self,
        library: &Input<Library>,
        reference: &Input<TimeSeries>,
        searched: &Searched,
        cut_short: usize,
    ) -> Parameters {
        let s = self.setting;
        let inputs = s.scene_source.map(|scene| Inputs {
            task: s.task_source.cloned(),
            scene: scene.clone(),
            library: library.source.clone(),
            reference: reference.source.clone(),
            scene_files: s.scene_files.to_vec(),
        });
        let o = &self.options;
        Parameters {
            task: s.task_spec.map(str::to_owned),
            scene: s.scene_spec.to_owned(),
            library: library.source.name.clone(),
            reference: reference.source.name.clone(),
            epsilon: o.epsilon,
            depth: o.depth,
            points: searched.points.times.len(),
            snap: self.snap,
            engine: self.engine.clone(),
            threads: searched.threads,
            max_nodes: o.max_nodes,
            time_limit_s: o.time_limit.map(|d| d.as_secs_f64()),
            prune: o.prune,
            candidates: o.candidates,
            width: o.width,
            // Only a time limit that cut a point short makes the result
            // depend on timing (the machine, its load, the thread count).
            deterministic: cut_short == 0,
            timing: self.timing.into(),
            late_tolerance_s: searched.tolerance_s,
            time_budget: (self.timing && self.time_budget).then_some(Switch::On),
            corridor_mm: self.corridor_mm,
            rate_hz: self.timing_limits.rate_hz,
            acceleration_deg_s2: self.timing_limits.acceleration_deg_s2,
            velocity_deg_s: self.timing_limits.velocity_deg_s,
            inputs,
        }
    }

    /// Replays `searched`, assembles its solution with each point's
    /// corridor error, times the path under the request's limits over the
    /// task's and the scene's, records the timing and the search's arrival
    /// bounds, and judges each point on time.
    ///
    /// # Errors
    /// The replay's and the timing's errors.
    pub fn finish(
        &self,
        library: &Input<Library>,
        reference: &Input<TimeSeries>,
        searched: Searched,
    ) -> Result<Run> {
        self.finish_unless(library, reference, searched, &AtomicBool::new(false))
    }

    /// As [`finish`](Self::finish), its timing stopped by `stop`
    /// ([`time_unless`]).
    pub(super) fn finish_unless(
        &self,
        library: &Input<Library>,
        reference: &Input<TimeSeries>,
        searched: Searched,
        stop: &AtomicBool,
    ) -> Result<Run> {
        let scene = self.setting.scene;
        let outcome = &searched.outcome;
        let (plain, achieved) = task::replay(scene, &searched.motions, outcome)?;
        let cut_short = outcome.steps.iter().filter(|s| s.time_limited).count();
        let stats = Stats::of(&outcome.work, searched.seconds, searched.threads);
        let parameters = self.parameters(library, reference, &searched, cut_short);
        let duration = plain
            .as_ref()
            .map_or(0.0, |r| r.joints.times()[r.joints.len() - 1]);
        let mut solution = Solution::new(
            parameters,
            &searched.points,
            outcome,
            achieved,
            duration,
            stats,
        );
        let corridor = task::corridor_errors(
            scene,
            &reference.value,
            &searched.points,
            plain.as_ref(),
            outcome,
            searched.motions.steps,
        );
        for (p, c) in solution.points.iter_mut().zip(corridor) {
            p.corridor_mm = c;
        }
        let timed = time_unless(
            self.setting,
            &library.value,
            &solution,
            &self.timing_limits,
            stop,
        )?;
        timed.record(scene, &mut solution);
        if let Some(earliest) = &searched.earliest {
            solution.record_earliest(earliest);
        }
        solution.judge_on_time(searched.tolerance_s);
        Ok(Run {
            solution,
            timed,
            plain,
            points: searched.points,
            cut_short,
            outcome: searched.outcome,
        })
    }

    /// [`search`](Self::search) then [`finish`](Self::finish).
    ///
    /// # Errors
    /// As those.
    pub fn run(
        &self,
        library: &Input<Library>,
        reference: &Input<TimeSeries>,
        observer: &dyn Observer,
        stop: &AtomicBool,
    ) -> Result<Run> {
        let searched = self.search(
            &library.value,
            &library.source.name,
            &reference.value,
            observer,
            stop,
        )?;
        self.finish_unless(library, reference, searched, stop)
    }
}

/// The limit specifications in precedence order: `request`'s (called
/// `name` in the summary), the task's, the scene's.
fn specs<'a>(
    setting: Setting<'a>,
    given: &'a crate::timing::limits::LimitSpec,
    name: &str,
) -> Vec<(String, &'a crate::timing::limits::LimitSpec)> {
    let mut specs = vec![(name.to_owned(), given)];
    specs.extend(task::limit_specs(setting.task, setting.scene));
    specs
}

/// The limits a run's time in the search bounds arrivals with: the ones
/// [`time`] times the path under.
fn search_limits(
    setting: Setting<'_>,
    library: &Library,
    request: &TimingRequest,
) -> Result<crate::timing::Limits> {
    let given = request.spec();
    let specs = specs(setting, &given, request.given_by);
    Ok(limits::resolve(&setting.scene.chain, setting.scene.preset, &specs, library)?.limits)
}

/// Times `solution`'s path in `setting` with `library` under `request`'s
/// rate and limits over the
/// task's and the scene's: what a run does after its search, and what
/// `retime` does again.
///
/// # Errors
/// [`TimingRequest::check`]'s, the task's limits', and
/// [`task::time_solution`]'s.
pub fn time(
    setting: Setting<'_>,
    library: &Library,
    solution: &Solution,
    request: &TimingRequest,
) -> Result<TimedSolution> {
    time_unless(setting, library, solution, request, &AtomicBool::new(false))
}

/// As [`time`], unless `stop` is set (Ctrl-C): the timing looks at it
/// every few thousand rows ([`task::time_path_unless`]).
///
/// # Errors
/// As [`time`]; [`Error::TimingInterrupted`] once `stop` is set.
pub fn time_unless(
    setting: Setting<'_>,
    library: &Library,
    solution: &Solution,
    request: &TimingRequest,
    stop: &AtomicBool,
) -> Result<TimedSolution> {
    request.check()?;
    if let Some(t) = setting.task {
        t.limits
            .check(&setting.scene.chain, &format!("{}: [limits]", t.source))?;
    }
    let given = request.spec();
    let specs = specs(setting, &given, request.given_by);
    task::time_solution(
        setting.scene,
        library,
        solution,
        &specs,
        request.rate_hz,
        stop,
    )
}
