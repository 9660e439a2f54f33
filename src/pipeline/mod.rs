//! One search run, from a request to a timed solution: the steps every
//! front end shares.
//!
//! A run is a [`Request`] (typed overrides of a task's settings: ε, depth,
//! points, snapping, the corridor, time in the search, the engine and its
//! options, the timing's rate and limits), [resolved](Request::resolve)
//! once against its [`Setting`] (the task and the scene, loaded by
//! [`Opened::open`]). Resolving is the only place where the overrides meet
//! the task and where every value is checked; its errors name the field
//! ([`Field`]), never a command-line flag. The
//! [`Resolved`] run then searches a library ([`Input`]) against a
//! reference with an observer and a stop flag ([`Resolved::run`]): it cuts
//! the reference into points, binds the library to the scene, builds the
//! scene problem (with the corridor and time when asked), runs the engine
//! by name, replays the outcome, assembles the [`Solution`] with its
//! corridor errors, times the path and judges each point on time.
//!
//! `cgda search`, `retime`, `export` and `replay`, the Python bindings,
//! `sweep` and `demo` all run through here; they only translate arguments
//! and write files. A solution records the resolved request and its
//! inputs' digests ([`Parameters`]), so [`reopen`] opens exactly what was
//! searched, or says that a file changed.

use std::path::Path;
use std::time::Duration;

use crate::error::{Error, Field, Result};
use crate::primitives::Library;
use crate::scene::Scene;
use crate::search;
use crate::series::{self, TimeSeries};
use crate::task::{Instance, MAX_POINTS, Task};
use crate::timing::limits::{LimitSpec, PerJoint};

mod instance;
mod reach;
mod reopen;
mod run;
#[cfg(test)]
mod tests;

pub use crate::task::{Inputs, Parameters, Solution, Source, Switch, TimedSolution};
pub use reopen::{reopen, reopen_library};
pub use run::{Run, Searched, time, time_unless};

/// The most worker threads a run accepts: a search splits a level into
/// subtrees, so threads beyond the cores only add overhead; a thousand
/// covers any machine and refuses a typo like 100000 (which would spawn
/// that many threads before searching).
pub const MAX_THREADS: usize = 1024;

/// The most candidates (M) and beam width (W) a run accepts: each
/// multiplies a point's cost, and a thousand is far past where the
/// prototype studies saw any gain.
pub const MAX_CANDIDATES: usize = 1000;

/// How the found path is timed: the output rate and limits that override
/// the task's, the scene's and the robot preset's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimingRequest {
    /// Who gives these limits, for the timing summary's sources (`the
    /// command line`, `the call's arguments`) [default: `the request`].
    pub given_by: &'static str,
    /// Rows per second [default: the library's rate, to 1 µHz].
    pub rate_hz: Option<f64>,
    /// Every joint's acceleration limit, deg/s² (mm/s²).
    pub acceleration_deg_s2: Option<f64>,
    /// Every joint's speed limit, deg/s (mm/s), below the URDF's.
    pub velocity_deg_s: Option<f64>,
}

impl Default for TimingRequest {
    fn default() -> Self {
        Self {
            given_by: "the request",
            rate_hz: None,
            acceleration_deg_s2: None,
            velocity_deg_s: None,
        }
    }
}

impl TimingRequest {
    /// The limits as a `[limits]` section.
    #[must_use]
    pub fn spec(&self) -> LimitSpec {
        LimitSpec {
            velocity_deg_s: self.velocity_deg_s.map(PerJoint::All),
            acceleration_deg_s2: self.acceleration_deg_s2.map(PerJoint::All),
        }
    }

    /// Refuses a rate or a limit that is not a positive number.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming [`Field::Rate`],
    /// [`Field::Acceleration`] or [`Field::Velocity`].
    pub fn check(&self) -> Result<()> {
        for (field, value, what) in [
            (
                Field::Rate,
                self.rate_hz,
                "a sample rate; give a positive number of rows per second",
            ),
            (
                Field::Acceleration,
                self.acceleration_deg_s2,
                "a limit; give a positive number of degrees per second²",
            ),
            (
                Field::Velocity,
                self.velocity_deg_s,
                "a limit; give a positive number of degrees per second",
            ),
        ] {
            if let Some(v) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(Error::InvalidParameter {
                    field,
                    message: format!("{v} is not {what}"),
                });
            }
        }
        Ok(())
    }
}

/// A run's overrides of its task's settings; `None` leaves the task's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Request {
    /// Acceptance threshold ε, in the features' units.
    pub epsilon: Option<f64>,
    /// Maximum primitives per point, d.
    pub depth: Option<usize>,
    /// Number of points K [default: the task's, or one per second].
    pub points: Option<usize>,
    /// Snap quantized targets to reachable values [default: the task's,
    /// or off].
    pub snap: Option<bool>,
    /// The corridor, mm [default: the task's, or none].
    pub corridor_mm: Option<f64>,
    /// Time in the search [default: the task's, or on].
    pub timing: Option<bool>,
    /// The lateness a point tolerates, seconds [default: the task's, or
    /// one output sample].
    pub late_tolerance_s: Option<f64>,
    /// With time in the search, the depth of a point's search follows its
    /// time budget ([`crate::task::SceneProblem::with_time_budget`])
    /// [default: the task's, or off].
    pub time_budget: Option<bool>,
    /// The engine's name [default: [`search::DEFAULT_ENGINE`]].
    pub engine: Option<String>,
    /// The engine's options. Their `epsilon` and `depth` are replaced
    /// when resolving (by the fields above), and `time_limit` when
    /// [`time_limit_s`](Self::time_limit_s) is given; the others are used
    /// as they are.
    pub options: search::Options,
    /// Stop a point's search after this many seconds (the one setting
    /// whose results depend on timing).
    pub time_limit_s: Option<f64>,
    /// Worker threads [default: the current rayon pool's].
    pub threads: Option<usize>,
    /// The timing of the found path.
    pub timing_limits: TimingRequest,
}

/// The task and scene of a run, and where they came from.
#[derive(Debug, Clone, Copy)]
pub struct Setting<'a> {
    /// The task, if any.
    pub task: Option<&'a Task>,
    /// The scene.
    pub scene: &'a Scene,
    /// The task as given (an embedded name or a path).
    pub task_spec: Option<&'a str>,
    /// The scene as given, or the task's.
    pub scene_spec: &'a str,
    /// What the task file held, when read by [`Opened::open`].
    pub task_source: Option<&'a Source>,
    /// What the scene file held, when read by [`Opened::open`].
    pub scene_source: Option<&'a Source>,
    /// What the files the scene reads beside it held (its URDF and
    /// meshes), when read by [`Opened::open`].
    pub scene_files: &'a [Source],
}

impl<'a> Setting<'a> {
    /// The setting of a task made concrete (its sources not recorded: a
    /// sweep or the demo writes no solution file).
    #[must_use]
    pub fn of_instance(instance: &'a Instance) -> Self {
        Self {
            task: Some(&instance.task),
            scene: &instance.scene,
            task_spec: Some(&instance.task.source),
            scene_spec: &instance.task.scene,
            task_source: None,
            scene_source: None,
            scene_files: &[],
        }
    }
}

/// A task and a scene, loaded with their sources.
#[derive(Debug)]
pub struct Opened {
    /// The task, if one was given.
    pub task: Option<Task>,
    /// The scene.
    pub scene: Scene,
    /// The task as given.
    pub task_spec: Option<String>,
    /// The scene as given, or the task's.
    pub scene_spec: String,
    /// What the task held.
    pub task_source: Option<Source>,
    /// What the scene held.
    pub scene_source: Source,
    /// What the files the scene reads beside it held: its URDF and meshes
    /// ([`Inputs::scene_files`]).
    pub scene_files: Vec<Source>,
}

/// Reads an embedded file by name or a file by path, with its source.
pub(crate) fn read_spec(
    spec: &str,
    embedded: &[(&'static str, &'static str)],
) -> Result<(String, Source)> {
    let (text, name, dir) = crate::format::embedded_or_file(spec, embedded)?;
    let path = dir.map(|_| Path::new(spec));
    let source = Source::of(name, path, text.as_bytes());
    Ok((text.into_owned(), source))
}

impl Opened {
    /// Loads `task` (an embedded name or a task file) and `scene` (an
    /// embedded name or a scene file; default the task's), recording what
    /// each held.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming [`Field::Scene`] when neither is
    /// given; the loaders' errors ([`Task::load`], [`Scene::load`],
    /// [`Task::load_scene`]).
    pub fn open(task: Option<&str>, scene: Option<&str>) -> Result<Self> {
        let (task, task_source) = match task {
            Some(spec) => {
                let (text, source) = read_spec(spec, &crate::task::EMBEDDED)?;
                let dir = source.path.as_ref().and(Path::new(spec).parent());
                (Some(Task::parse(&text, spec, dir)?), Some(source))
            }
            None => (None, None),
        };
        let scene_spec = match (scene, &task) {
            (Some(s), _) => s.to_owned(),
            (None, Some(t)) => t.scene.clone(),
            (None, None) => {
                return Err(Error::InvalidParameter {
                    field: Field::Scene,
                    message: "none given: name a scene (teo-clean, teo-paint or a scene TOML file) or a task".into(),
                });
            }
        };
        let (_, scene_source) = read_spec(&scene_spec, &crate::scene::EMBEDDED)?;
        let loaded = match &task {
            Some(t) if scene.is_none() => t.load_scene()?,
            _ => Scene::load(&scene_spec)?,
        };
        let scene_files = Inputs::scene_files(&loaded, scene_source.path.as_deref())?;
        Ok(Self {
            task,
            scene: loaded,
            task_spec: task_source.as_ref().map(|s| s.name.clone()),
            scene_spec,
            task_source,
            scene_source,
            scene_files,
        })
    }

    /// The setting it gives a request.
    #[must_use]
    pub fn setting(&self) -> Setting<'_> {
        Setting {
            task: self.task.as_ref(),
            scene: &self.scene,
            task_spec: self.task_spec.as_deref(),
            scene_spec: &self.scene_spec,
            task_source: self.task_source.as_ref(),
            scene_source: Some(&self.scene_source),
            scene_files: &self.scene_files,
        }
    }
}

/// A value read from a file or given in memory, with its source.
#[derive(Debug, Clone)]
pub struct Input<T> {
    /// The value.
    pub value: T,
    /// Where it came from.
    pub source: Source,
}

impl<T> Input<T> {
    /// A value given in memory called `name`, `text` being its file form
    /// (for the digest).
    pub fn given(value: T, name: &str, text: &[u8]) -> Self {
        Self {
            value,
            source: Source::of(name, None, text),
        }
    }
}

impl Input<Library> {
    /// Reads a primitive library file.
    ///
    /// # Errors
    /// [`Error::Io`], or the library file's errors.
    pub fn read(path: &Path) -> Result<Self> {
        use crate::format::VersionedFile;
        let name = path.display().to_string();
        let text = crate::input::read_text(path)?;
        Ok(Self {
            value: Library::from_json(&text, &name)?,
            source: Source::of(&name, Some(path), text.as_bytes()),
        })
    }

    /// A library given in memory, named `name`.
    #[must_use]
    pub fn of_library(library: Library, name: &str) -> Self {
        use crate::format::VersionedFile;
        let text = library.to_json();
        Self::given(library, name, text.as_bytes())
    }
}

impl Input<TimeSeries> {
    /// Reads a reference (CSV, or a YARP log with `names`), converting its
    /// columns to `units` (see [`series::Units`]) when given.
    ///
    /// # Errors
    /// The series' and the units' errors.
    pub fn read(path: &Path, units: Option<&str>) -> Result<Self> {
        let name = path.display().to_string();
        let text = crate::input::read_text(path)?;
        let mut value = series::parse(&text, &name, &series::ReadOptions::default())?;
        if let Some(units) = units {
            value = series::Units::parse(units)?.convert(&value)?;
        }
        Ok(Self {
            value,
            source: Source::of(&name, Some(path), text.as_bytes()),
        })
    }

    /// A reference given in memory, named `name` (digest of its CSV).
    #[must_use]
    pub fn of_series(series: TimeSeries, name: &str) -> Self {
        let text = series.to_csv();
        Self::given(series, name, text.as_bytes())
    }
}

/// A request resolved against its setting: every value the run uses,
/// checked.
#[derive(Debug, Clone)]
pub struct Resolved<'a> {
    /// The task and scene.
    pub setting: Setting<'a>,
    /// Number of points K (`None`: one per second of the reference).
    pub points: Option<usize>,
    /// Whether quantized targets are snapped.
    pub snap: bool,
    /// The corridor, mm.
    pub corridor_mm: Option<f64>,
    /// Whether time is in the search.
    pub timing: bool,
    /// The late tolerance, seconds (`None`: one output sample).
    pub late_tolerance_s: Option<f64>,
    /// Whether the depth of a point's search follows its time budget
    /// (only with time in the search).
    pub time_budget: bool,
    /// The engine's name (a registered one).
    pub engine: String,
    /// The engine's options, ε, depth and time limit included.
    pub options: search::Options,
    /// Worker threads (`None`: the current pool's).
    pub threads: Option<usize>,
    /// The timing of the found path.
    pub timing_limits: TimingRequest,
}

/// The error of a value out of range.
fn bad(field: Field, message: String) -> Error {
    Error::InvalidParameter { field, message }
}

impl Request {
    /// The request's values over `setting`'s task, each checked: ε
    /// positive, depth 1 to [`search::MAX_DEPTH`], points 1 to
    /// [`MAX_POINTS`], the corridor positive, the late tolerance 0 or more,
    /// a registered engine, a positive node budget and time limit,
    /// candidates and width 1 to [`MAX_CANDIDATES`], threads 1 to
    /// [`MAX_THREADS`], the timing's rate and limits positive, and the
    /// task's `[limits]` against the scene's robot.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field (also for ε or the
    /// depth when neither the request nor a task gives them);
    /// [`Error::UnknownEngine`]; the task's limits' errors.
    pub fn resolve<'a>(&self, setting: Setting<'a>) -> Result<Resolved<'a>> {
        let task = setting.task.map(|t| &t.search);
        let missing = |field: Field| {
            bad(
                field,
                "not given, and there is no task to take it from".into(),
            )
        };
        let epsilon = self
            .epsilon
            .or(task.map(|s| s.epsilon))
            .ok_or_else(|| missing(Field::Epsilon))?;
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(bad(
                Field::Epsilon,
                format!("must be positive, got {epsilon}"),
            ));
        }
        let depth = self
            .depth
            .or(task.map(|s| s.depth))
            .ok_or_else(|| missing(Field::Depth))?;
        if depth == 0 || depth > search::MAX_DEPTH {
            return Err(bad(
                Field::Depth,
                format!("must be between 1 and {}, got {depth}", search::MAX_DEPTH),
            ));
        }
        let points = self.points.or(task.and_then(|s| s.points));
        match points {
            Some(0) => return Err(bad(Field::Points, "must be at least 1".into())),
            Some(k) if k > MAX_POINTS => {
                return Err(bad(
                    Field::Points,
                    format!("{k} points; at most {MAX_POINTS} are supported"),
                ));
            }
            _ => {}
        }
        let corridor_mm = self.corridor_mm.or(task.and_then(|s| s.corridor_mm));
        if let Some(c) = corridor_mm.filter(|c| !(c.is_finite() && *c > 0.0)) {
            return Err(bad(
                Field::Corridor,
                format!("must be a positive number of mm, got {c}; leave it out for no corridor"),
            ));
        }
        let late_tolerance_s = self
            .late_tolerance_s
            .or(task.and_then(|s| s.late_tolerance_s));
        if let Some(t) = late_tolerance_s.filter(|t| !(t.is_finite() && *t >= 0.0)) {
            return Err(bad(
                Field::LateTolerance,
                format!("must be a number of seconds, 0 or more, got {t}"),
            ));
        }
        let engine = self
            .engine
            .clone()
            .unwrap_or_else(|| search::DEFAULT_ENGINE.to_owned());
        if !search::ENGINES.iter().any(|e| e.name == engine) {
            return Err(Error::UnknownEngine {
                name: engine,
                available: search::ENGINES
                    .iter()
                    .map(|e| e.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let options = self.engine_options(epsilon, depth)?;
        if let Some(n) = self.threads.filter(|n| !(1..=MAX_THREADS).contains(n)) {
            return Err(bad(
                Field::Threads,
                format!("{n}; give 1 to {MAX_THREADS} (results do not depend on it)"),
            ));
        }
        self.timing_limits.check()?;
        if let Some(t) = setting.task {
            t.limits
                .check(&setting.scene.chain, &format!("{}: [limits]", t.source))?;
        }
        Ok(Resolved {
            setting,
            points,
            snap: self.snap.unwrap_or(task.is_some_and(|s| s.snap)),
            corridor_mm,
            timing: self.timing.unwrap_or(task.is_none_or(|s| s.timing)),
            late_tolerance_s,
            time_budget: self
                .time_budget
                .unwrap_or(task.is_some_and(|s| s.time_budget)),
            engine,
            options,
            threads: self.threads,
            timing_limits: self.timing_limits,
        })
    }

    /// The engine's options at `epsilon` and `depth`, checked.
    fn engine_options(&self, epsilon: f64, depth: usize) -> Result<search::Options> {
        let time_limit = match self.time_limit_s {
            Some(s) if s.is_finite() && s > 0.0 => {
                Some(Duration::try_from_secs_f64(s).map_err(|_| {
                    bad(
                        Field::TimeLimit,
                        format!(
                            "{s:e} s is longer than any clock can count; leave the option out for no limit"
                        ),
                    )
                })?)
            }
            Some(s) => {
                return Err(bad(
                    Field::TimeLimit,
                    format!("must be a positive number of seconds, got {s}"),
                ));
            }
            None => self.options.time_limit,
        };
        let o = &self.options;
        if o.max_nodes == 0 {
            return Err(bad(Field::MaxNodes, "must be at least 1".into()));
        }
        for (field, value) in [(Field::Candidates, o.candidates), (Field::Width, o.width)] {
            if !(1..=MAX_CANDIDATES).contains(&value) {
                return Err(bad(field, format!("{value}; give 1 to {MAX_CANDIDATES}")));
            }
        }
        Ok(search::Options {
            epsilon,
            depth,
            time_limit,
            ..self.options
        })
    }
}
