//! Tasks: an experiment as data.
//!
//! A task is a TOML file that names a scene and holds everything a run of
//! the experiment needs: the search's ε, points, snapping and depth, the
//! default primitive library (τ and count), the synthetic demonstrations
//! and how they are generalized, and the guided-motion settings. The
//! reference experiments are the embedded tasks `teo-clean` and
//! `teo-paint` (`tasks/*.toml`); the demo, the tests, the benches and the
//! example read their numbers from these files.
//!
//! ```toml
//! format = 1
//! name = "my-task"
//! label = "mine"             # optional: a short name for tables and figure files
//! scene = "my-wall.toml"     # an embedded scene, or a path relative to this file
//!
//! [search]
//! epsilon = 0.1              # in the features' units (mm, %)
//! points = 16                # optional: one per second of the reference
//! snap = true                # round quantized targets to reachable values
//! depth = 3
//! # corridor_mm = 40.0     # optional: refuse paths farther than this from the reference
//! # timing = false         # optional: the paper's search, time ignored (default true)
//! # late_tolerance_s = 0.08 # optional: lateness tolerated (default one output sample)
//! # time_budget = true     # optional: the depth follows the time budget (default false)
//!
//! [primitives]
//! tau_s = 0.5
//! count = 15
//!
//! [generalize]
//! interval_s = 1.0
//! samples = 200
//! # ends = "hold"           # optional: "extrapolate" (the paper's, default) or "hold"
//!
//! [demonstrations]           # synthetic stand-ins for the recordings
//! kind = "paint"             # or "circle", with center (m), radius (m), noise_mm,
//!                            # normal (default [0, 0, 1]), duration_s (default [8, 12])
//! repetitions = 4
//! seed = 1
//!
//! [guide]                    # the simulated guided motion
//! duration_s = 47.0
//! rate_hz = 50.0
//! seed = 11
//! # joints = ["shoulder_pan_joint", …]      default: the preset's guided joints
//! # speed_fraction = 0.9                    of each joint's speed limit
//! # max_speed_deg_s = 90.0                  absolute cap (a person's hand)
//! # range_deg = 30.0                        ± about the centre (not TEO's default)
//! # center = "start"                        or "middle" (TEO's default)
//! # [guide.ranges_deg]                      default: the preset's
//! # shoulder_pan_joint = [-90.0, 90.0]
//!
//! [limits]                   # optional: timing limits, over the scene's
//! acceleration_deg_s2 = 60.0 # (see timing::limits)
//! ```
//!
//! [`Task::instance`] makes a task concrete: it loads the scene,
//! synthesizes and generalizes the demonstrations, and cuts the reference
//! into the search's target points. [`SceneProblem`] plugs the scene and a
//! bound library into the generic search, and [`Solution`] is what a
//! search writes.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::generalize::{self, Generalization};
use crate::guide::SimulateOptions;
use crate::scene::Scene;
use crate::search;
use crate::series::TimeSeries;
use crate::synthetic;
use crate::timing::limits::LimitSpec;

mod arrival;
mod bound;
mod clock;
mod corridor;
mod parameters;
mod problem;
mod run;
mod solution;
mod timed;

pub use arrival::Arrivals;
pub use clock::{CHECK_SHARE, Clock, MAX_TIMED_PRIMITIVES, OVER_BUDGET};
pub use corridor::{Corridor, corridor_errors};
pub use parameters::{Inputs, Parameters, Source, Switch, digest};
pub use problem::check_points;
pub use problem::{MAX_POINTS, Node, ScenePoints, SceneProblem, points_from_reference, replay};
pub use run::default_rate;
pub use solution::{PointResult, Solution, Stats, TimingSummary};
pub use timed::{
    PointPath, PointTiming, REMEASURE_TOLERANCE, TimedSolution, limit_specs, time_path,
    time_path_unless, time_solution,
};

/// Task file format version.
pub const FORMAT: u32 = 1;

/// The embedded tasks: (name, TOML).
pub const EMBEDDED: [(&str, &str); 2] = [
    ("teo-clean", include_str!("../../tasks/teo-clean.toml")),
    ("teo-paint", include_str!("../../tasks/teo-paint.toml")),
];

/// An experiment: a scene and the settings of every stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// The task's name.
    pub name: String,
    /// A short name for tables and figure files [default: the name].
    pub label: String,
    /// Where it came from (an embedded name or a file).
    pub source: String,
    /// The scene: an embedded name or a path (resolved against the task
    /// file's directory).
    pub scene: String,
    /// The search.
    pub search: SearchSettings,
    /// The default primitive library.
    pub primitives: PrimitiveSettings,
    /// How demonstrations are generalized.
    pub generalize: GeneralizeSettings,
    /// The synthetic demonstrations.
    pub demonstrations: Demonstrations,
    /// The simulated guided motion.
    pub guide: GuideSettings,
    /// Declared joint limits for timing, over the scene's.
    pub limits: LimitSpec,
}

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSettings {
    /// Acceptance threshold ε, in the features' units.
    pub epsilon: f64,
    /// Number of target points K; `None` for one per second.
    pub points: Option<usize>,
    /// Round quantized features' targets to values the scene can reach.
    #[serde(default)]
    pub snap: bool,
    /// Maximum primitives per point, d.
    pub depth: usize,
    /// Beyond the paper: the corridor, mm. A sequence whose hand goes
    /// farther than this from the reference between the previous point and
    /// its own is not accepted, only kept as a fallback
    /// ([`SceneProblem::with_corridor`]); `None` (the default) for none.
    #[serde(default)]
    pub corridor_mm: Option<f64>,
    /// Beyond the paper: time in the search. A sequence whose bound on
    /// the timing stage's arrival is later than its point's t_k plus
    /// [`late_tolerance_s`](Self::late_tolerance_s) is not accepted, only
    /// kept as a fallback ([`SceneProblem::with_timing`]). `false` is the
    /// paper's search: points only, time ignored. Default true.
    #[serde(default = "time_in_search")]
    pub timing: bool,
    /// The lateness tolerated at a point, seconds; `None` (the default)
    /// for one sample of the timing stage's output.
    #[serde(default)]
    pub late_tolerance_s: Option<f64>,
    /// Beyond the paper, with time in the search: the depth of a point's
    /// search follows its time budget ([`SceneProblem::with_time_budget`]):
    /// a point that cannot be met on time takes the lowest-cost sequence
    /// that can still arrive by t_k, not one under ε that arrives late.
    /// Default false (README, "On the reference's clock").
    #[serde(default)]
    pub time_budget: bool,
}

/// Time is in the search unless a task says otherwise.
fn time_in_search() -> bool {
    true
}

impl SearchSettings {
    /// What is wrong with the corridor, if anything.
    fn corridor_problem(&self) -> Option<String> {
        self.corridor_mm
            .filter(|c| !(c.is_finite() && *c > 0.0))
            .map(|c| {
                format!("must be a positive number of mm, got {c}; leave it out for no corridor")
            })
    }
}

/// The default primitive library.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimitiveSettings {
    /// Segment length τ, seconds.
    pub tau_s: f64,
    /// Primitives kept (ξ is chosen to keep exactly this many).
    pub count: usize,
    /// Beyond the paper: add a time-reversed copy of each primitive
    /// ([`Library::with_reversed`](crate::primitives::Library::with_reversed));
    /// off by default, as in the paper.
    #[serde(default)]
    pub reversible: bool,
    /// Beyond the paper: add a hold primitive
    /// ([`Library::with_hold`](crate::primitives::Library::with_hold)), for
    /// references with idle stretches; off by default, as in the paper.
    #[serde(default)]
    pub hold: bool,
}

impl PrimitiveSettings {
    /// `library` with the primitives these settings derive appended.
    #[must_use]
    pub fn derive(&self, mut library: crate::primitives::Library) -> crate::primitives::Library {
        if self.reversible {
            library = library.with_reversed();
        }
        if self.hold {
            library = library.with_hold();
        }
        library
    }
}

/// How demonstrations are generalized.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralizeSettings {
    /// Temporal interval length, seconds of the mean duration.
    pub interval_s: f64,
    /// Samples of the generalized trajectory over [0, D].
    pub samples: usize,
    /// What the trajectory is outside its end nodes (`ends =
    /// "extrapolate"`, the paper's and the default, or `"hold"`).
    #[serde(default)]
    pub ends: generalize::Ends,
}

/// Synthetic demonstrations: which synthesizer, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Demonstrations {
    /// Once round a circle ([`synthetic::circle`]), horizontal unless
    /// `normal` says otherwise.
    Circle {
        /// Repetitions.
        repetitions: usize,
        /// Seed.
        seed: u64,
        /// Tracking noise per axis, mm.
        noise_mm: f64,
        /// Centre, metres, world frame.
        center: [f64; 3],
        /// Radius, metres.
        radius: f64,
        /// The normal of the circle's plane [default: world +z, a
        /// horizontal circle].
        #[serde(default = "horizontal")]
        normal: [f64; 3],
        /// Shortest and longest repetition, seconds [default: 8, 12].
        #[serde(default = "circle_duration_s")]
        duration_s: [f64; 2],
    },
    /// The percentage of the scene's wall painted ([`synthetic::paint`]).
    Paint {
        /// Repetitions.
        repetitions: usize,
        /// Seed.
        seed: u64,
    },
}

fn horizontal() -> [f64; 3] {
    synthetic::HORIZONTAL
}

fn circle_duration_s() -> [f64; 2] {
    synthetic::CIRCLE_DURATION_S
}

impl Demonstrations {
    /// The synthesizer's name: `circle` or `paint`.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Circle { .. } => "circle",
            Self::Paint { .. } => "paint",
        }
    }

    /// Number of repetitions.
    #[must_use]
    pub fn repetitions(&self) -> usize {
        match *self {
            Self::Circle { repetitions, .. } | Self::Paint { repetitions, .. } => repetitions,
        }
    }
}

/// The simulated guided motion; unset fields come from the robot preset.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuideSettings {
    /// Joints to move [default: the preset's guided joints, or all].
    pub joints: Option<Vec<String>>,
    /// Via-point ranges, degrees, per joint (override the preset's).
    #[serde(default)]
    pub ranges_deg: BTreeMap<String, [f64; 2]>,
    /// Peak speed as a fraction of each joint's limit [default: 0.9].
    pub speed_fraction: Option<f64>,
    /// Half-width of the via-point range about the centre, degrees, for
    /// every joint without a `ranges_deg` entry; it replaces a preset's
    /// ranges [default: the preset's ranges, or ±30°].
    pub range_deg: Option<f64>,
    /// Where the guide starts and centres its via-points: `"start"` (the
    /// scene's start pose) or `"middle"` [default: the preset's box
    /// middle for TEO, the start pose for other robots].
    pub center: Option<crate::guide::Center>,
    /// Absolute cap on each revolute joint's peak speed, deg/s [default:
    /// 90, a person guiding an arm by hand].
    pub max_speed_deg_s: Option<f64>,
    /// Duration, seconds.
    pub duration_s: f64,
    /// Sampling rate, Hz.
    pub rate_hz: f64,
    /// Seed.
    pub seed: u64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    format: u32,
    name: Option<String>,
    label: Option<String>,
    scene: String,
    search: SearchSettings,
    primitives: PrimitiveSettings,
    generalize: GeneralizeSettings,
    demonstrations: Demonstrations,
    guide: GuideSettings,
    #[serde(default)]
    limits: LimitSpec,
}

/// A task made concrete: its scene, demonstrations, their generalization,
/// the sampled reference and the search's target points.
#[derive(Debug)]
pub struct Instance {
    /// The task.
    pub task: Task,
    /// Its scene.
    pub scene: Scene,
    /// The synthesized demonstrations.
    pub repetitions: Vec<TimeSeries>,
    /// Their generalization.
    pub generalization: Generalization,
    /// The generalized trajectory, sampled.
    pub reference: TimeSeries,
    /// The search's target points.
    pub points: ScenePoints,
}

impl Instance {
    /// Where the sampled reference is farthest from every demonstration
    /// ([`Generalization::farthest`]), to compare with ε: a reference
    /// farther than ε from every repetition asks for something no
    /// demonstration did.
    ///
    /// # Errors
    /// Only for an inconsistent instance (never one [`Task::instance`]
    /// built).
    pub fn farthest_from_demonstrations(&self) -> Result<generalize::Farthest> {
        self.generalization
            .farthest(&self.repetitions, self.task.generalize.samples)
    }
}

impl Task {
    /// Loads an embedded task by name, or a task file.
    ///
    /// # Errors
    /// [`Error::NotFileNorEmbedded`], [`Error::Io`], or [`Error::InvalidValue`] naming the file and the
    /// field at fault (TOML errors with line and column).
    pub fn load(spec: &str) -> Result<Self> {
        let (text, name, dir) = crate::format::embedded_or_file(spec, &EMBEDDED)?;
        Self::parse(&text, name, dir)
    }

    /// Every embedded task, in order.
    ///
    /// # Panics
    /// Never: the embedded tasks are checked by the tests.
    #[must_use]
    pub fn embedded() -> Vec<Self> {
        EMBEDDED
            .iter()
            .map(|(name, text)| Self::parse(text, name, None).expect("embedded tasks are valid"))
            .collect()
    }

    /// Parses task TOML; `dir` resolves a relative scene path.
    ///
    /// # Errors
    /// See [`Task::load`].
    pub fn parse(text: &str, source_name: &str, dir: Option<&Path>) -> Result<Self> {
        let bad = |field: &str, message: String| Error::InvalidValue {
            name: format!("{source_name}: {field}"),
            message,
        };
        let file: TaskFile = toml::from_str(text).map_err(|e| Error::InvalidValue {
            name: source_name.to_owned(),
            message: format!("not a valid task: {e}"),
        })?;
        if file.format != FORMAT {
            return Err(bad(
                "format",
                format!("{} is not the supported {FORMAT}", file.format),
            ));
        }
        check_search(&file.search, source_name)?;
        let p = &file.primitives;
        if !(p.tau_s.is_finite() && p.tau_s > 0.0) || p.count == 0 {
            return Err(bad(
                "[primitives]",
                format!(
                    "tau_s must be positive seconds and count at least 1, got {} and {}",
                    p.tau_s, p.count
                ),
            ));
        }
        let g = &file.generalize;
        if !(g.interval_s.is_finite() && g.interval_s > 0.0) || g.samples < 2 {
            return Err(bad(
                "[generalize]",
                format!(
                    "interval_s must be positive seconds and samples at least 2, got {} and {}",
                    g.interval_s, g.samples
                ),
            ));
        }
        if file.demonstrations.repetitions() == 0 {
            return Err(bad(
                "[demonstrations] repetitions",
                "must be at least 1".into(),
            ));
        }
        let guide = &file.guide;
        for (field, v) in [
            ("duration_s", guide.duration_s),
            ("rate_hz", guide.rate_hz),
            ("range_deg", guide.range_deg.unwrap_or(1.0)),
            ("max_speed_deg_s", guide.max_speed_deg_s.unwrap_or(1.0)),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    &format!("[guide] {field}"),
                    format!("must be positive, got {v}"),
                ));
            }
        }
        check_sizes_and_numbers(&file, source_name)?;
        let scene = match dir {
            Some(d) if !crate::scene::is_embedded(&file.scene) => {
                d.join(&file.scene).display().to_string()
            }
            _ => file.scene,
        };
        let name = file.name.unwrap_or_else(|| source_name.to_owned());
        Ok(Self {
            label: file.label.unwrap_or_else(|| name.clone()),
            name,
            source: source_name.to_owned(),
            scene,
            search: file.search,
            primitives: file.primitives,
            generalize: file.generalize,
            demonstrations: file.demonstrations,
            guide: file.guide,
            limits: file.limits,
        })
    }

    /// Loads the task's scene, and checks the task's `[limits]` against
    /// its robot.
    ///
    /// # Errors
    /// As [`Scene::load`], or [`Error::InvalidValue`] for limits that name
    /// no joint of the scene's robot or are not positive.
    pub fn load_scene(&self) -> Result<Scene> {
        let scene = Scene::load(&self.scene)?;
        self.limits
            .check(&scene.chain, &format!("{}: [limits]", self.source))?;
        Ok(scene)
    }

    /// Synthesizes the task's demonstrations in `scene`.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a paint task whose scene has no wall, or
    /// the synthesizer's errors.
    pub fn synthesize(&self, scene: &Scene) -> Result<Vec<TimeSeries>> {
        match self.demonstrations {
            Demonstrations::Circle {
                repetitions,
                seed,
                noise_mm,
                center,
                radius,
                normal,
                duration_s,
            } => synthetic::circle(
                &synthetic::Circle {
                    center,
                    radius,
                    normal,
                    duration_s,
                },
                &synthetic::Options {
                    repetitions,
                    seed,
                    noise_mm,
                },
            ),
            Demonstrations::Paint { repetitions, seed } => {
                // The wall's cell count, from its quantum of 100/cells %.
                let quantum = scene.quanta().into_iter().flatten().next().ok_or_else(|| {
                    Error::InvalidValue {
                        name: format!("{}: [demonstrations]", self.source),
                        message: format!(
                            "kind = \"paint\" needs a scene with a paint wall; `{}` has none",
                            scene.name
                        ),
                    }
                })?;
                let cells = (100.0 / quantum).round() as usize;
                synthetic::paint(
                    cells,
                    &synthetic::Options {
                        repetitions,
                        seed,
                        noise_mm: 0.0,
                    },
                )
            }
        }
    }

    /// The guided-motion options for `scene`'s robot: the robot's defaults
    /// ([`SimulateOptions::for_robot`], from the scene's start pose),
    /// overridden by the task's `[guide]`.
    ///
    /// # Panics
    /// Never: the start pose [`Center::Start`](crate::guide::Center) needs
    /// is the scene's.
    #[must_use]
    pub fn guide_options(&self, scene: &Scene) -> SimulateOptions {
        let mut options = SimulateOptions::for_robot(scene.preset, Some(&scene.initial));
        options
            .apply(&self.guide_overrides(), Some(&scene.initial))
            .expect("the scene's start pose is given");
        options
    }

    /// The task's `[guide]` as overrides of a robot's defaults.
    #[must_use]
    pub fn guide_overrides(&self) -> crate::guide::Overrides {
        let g = &self.guide;
        crate::guide::Overrides {
            joints: g.joints.clone(),
            ranges_deg: g.ranges_deg.iter().map(|(j, r)| (j.clone(), *r)).collect(),
            range_deg: g.range_deg,
            center: g.center,
            speed_fraction: g.speed_fraction,
            max_speed_deg_s: g.max_speed_deg_s,
            duration_s: Some(g.duration_s),
            rate_hz: Some(g.rate_hz),
            seed: Some(g.seed),
        }
    }

    /// The search's target points on `reference` in `scene`.
    ///
    /// # Errors
    /// As [`points_from_reference`] and [`check_points`].
    pub fn points(&self, scene: &Scene, reference: &TimeSeries) -> Result<ScenePoints> {
        let quanta = scene.quanta();
        let points = points_from_reference(
            reference,
            scene.columns(),
            self.search.points,
            self.search.snap.then_some(quanta.as_slice()),
        )?;
        check_points(scene, &points, reference.source())?;
        Ok(points)
    }

    /// The search options of the task at its own depth.
    #[must_use]
    pub fn search_options(&self) -> search::Options {
        search::Options {
            epsilon: self.search.epsilon,
            depth: self.search.depth,
            ..search::Options::default()
        }
    }

    /// Loads the scene, synthesizes and generalizes the demonstrations,
    /// and cuts the reference into points.
    ///
    /// # Errors
    /// Any stage's errors.
    pub fn instance(&self) -> Result<Instance> {
        let scene = self.load_scene()?;
        let repetitions = self.synthesize(&scene)?;
        let generalization = generalize::generalize(&repetitions, self.generalize.interval_s)?
            .with_ends(self.generalize.ends);
        let reference = generalization.sample(self.generalize.samples)?;
        let points = self.points(&scene, &reference)?;
        Ok(Instance {
            task: self.clone(),
            scene,
            repetitions,
            generalization,
            reference,
            points,
        })
    }
}

/// The `[search]` table's values: ε, the depth, the points, the corridor.
fn check_search(s: &SearchSettings, source_name: &str) -> Result<()> {
    let bad = |field: &str, message: String| Error::InvalidValue {
        name: format!("{source_name}: {field}"),
        message,
    };
    if !(s.epsilon.is_finite() && s.epsilon > 0.0) {
        return Err(bad(
            "[search] epsilon",
            format!("must be positive, got {}", s.epsilon),
        ));
    }
    if s.depth == 0 || s.depth > search::MAX_DEPTH {
        return Err(bad(
            "[search] depth",
            format!(
                "must be between 1 and {}, got {}",
                search::MAX_DEPTH,
                s.depth
            ),
        ));
    }
    if s.points == Some(0) {
        return Err(bad("[search] points", "must be at least 1".into()));
    }
    if let Some(message) = s.corridor_problem() {
        return Err(bad("[search] corridor_mm", message));
    }
    if let Some(t) = s.late_tolerance_s.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(bad(
            "[search] late_tolerance_s",
            format!(
                "must be a number of seconds, 0 or more, got {t}; leave it out for one output sample"
            ),
        ));
    }
    if let Some(k) = s.points.filter(|k| *k > MAX_POINTS) {
        return Err(bad(
            "[search] points",
            format!("{k} is more than the {MAX_POINTS} supported"),
        ));
    }
    Ok(())
}

/// The sizes a task implies, against their caps, and its numbers that
/// no positivity check covers, for being finite: refused at load time,
/// naming the field, before anything is synthesized or allocated.
fn check_sizes_and_numbers(file: &TaskFile, source_name: &str) -> Result<()> {
    use crate::format::{check_finite, check_number};
    let bad = |field: &str, message: String| Error::InvalidValue {
        name: format!("{source_name}: {field}"),
        message,
    };
    let samples = file.generalize.samples;
    if samples > crate::series::MAX_SAMPLES {
        return Err(bad(
            "[generalize] samples",
            format!(
                "{samples} is more than the {} supported",
                crate::series::MAX_SAMPLES
            ),
        ));
    }
    let repetitions = file.demonstrations.repetitions();
    if repetitions > synthetic::MAX_REPETITIONS {
        return Err(bad(
            "[demonstrations] repetitions",
            format!(
                "{repetitions} is more than the {} supported",
                synthetic::MAX_REPETITIONS
            ),
        ));
    }
    if let Demonstrations::Circle {
        noise_mm,
        center,
        radius,
        duration_s,
        ..
    } = file.demonstrations
    {
        if let Err((size, message)) = synthetic::circle_size(repetitions, duration_s) {
            return Err(bad(
                match size {
                    synthetic::CircleSize::Duration => "[demonstrations] duration_s",
                    synthetic::CircleSize::Samples => "[demonstrations] repetitions × duration_s",
                },
                message,
            ));
        }
        check_finite(source_name, "[demonstrations] center", &center)?;
        for (field, v) in [("radius", radius), ("noise_mm", noise_mm)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    &format!("[demonstrations] {field}"),
                    format!("must be a finite, non-negative number, got {v}"),
                ));
            }
        }
    }
    let guide = &file.guide;
    for (joint, range) in &guide.ranges_deg {
        check_finite(source_name, &format!("[guide.ranges_deg] {joint}"), range)?;
    }
    if let Some(f) = guide.speed_fraction {
        check_number(source_name, "[guide] speed_fraction", f)?;
    }
    crate::series::sample_count(
        guide.duration_s,
        guide.rate_hz,
        crate::error::Field::Duration,
    )
    .map_err(|e| match e {
        Error::InvalidParameter { message, .. } => bad("[guide] duration_s × rate_hz", message),
        other => other,
    })?;
    Ok(())
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod time_tests;
