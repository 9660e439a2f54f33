//! `cgda retime`, and the timing flags `search` shares.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;

use cgda::figures;
use cgda::output::Batch;
use cgda::primitives::Library;
use cgda::scene::Scene;
use cgda::task::{Solution, Task, TimedSolution, limit_specs, time_solution};
use cgda::timing::limits::{self, LimitSpec, PerJoint};

use super::scene::{load_json, load_library};
use super::{check_outputs, scene_file, task_file};

/// How the found path is timed: the output clock and the limits.
#[derive(Args, Debug, Clone, Default)]
pub(crate) struct TimingArgs {
    /// Rows per second of the timed trajectory [default: the library's
    /// rate]; rows are at exactly k/rate seconds.
    #[arg(long, value_name = "HZ")]
    pub(crate) rate: Option<f64>,
    /// Acceleration limit of every joint, deg/s² (mm/s² for prismatic
    /// joints), over the task's, the scene's `[limits]` and the robot
    /// preset's [default: those, else the largest the guided recording
    /// reached].
    #[arg(long, value_name = "DEG_PER_S2")]
    pub(crate) acceleration: Option<f64>,
    /// Speed limit of every joint, deg/s (mm/s), when below the URDF's
    /// `<limit velocity>` (never above it).
    #[arg(long, value_name = "DEG_PER_S")]
    pub(crate) velocity: Option<f64>,
}

impl TimingArgs {
    /// The flags as a `[limits]` section.
    fn spec(&self) -> LimitSpec {
        LimitSpec {
            velocity_deg_s: self.velocity.map(PerJoint::All),
            acceleration_deg_s2: self.acceleration.map(PerJoint::All),
        }
    }
}

/// The limits [`time`] times a path under, for the same flags, task and
/// scene: what time in the search bounds its arrivals with.
pub(crate) fn search_limits(
    scene: &Scene,
    library: &Library,
    task: Option<&Task>,
    args: &TimingArgs,
) -> Result<cgda::timing::Limits> {
    let flags = args.spec();
    let specs = checked_specs(scene, task, args, &flags)?;
    Ok(limits::resolve(&scene.chain, scene.preset, &specs, library)?.limits)
}

/// The limit specifications in precedence order, the flags' (`flags`,
/// from `args`) first, once the flags and the task's `[limits]` are
/// checked: what [`time`] and [`search_limits`] both resolve.
fn checked_specs<'a>(
    scene: &'a Scene,
    task: Option<&'a Task>,
    args: &TimingArgs,
    flags: &'a LimitSpec,
) -> Result<Vec<(String, &'a LimitSpec)>> {
    check_flags(args)?;
    if let Some(t) = task {
        t.limits
            .check(&scene.chain, &format!("{}: [limits]", t.source))?;
    }
    let mut specs = vec![("the command line".to_owned(), flags)];
    specs.extend(limit_specs(task, scene));
    Ok(specs)
}

/// Refuses a speed or acceleration flag that is not a positive number.
fn check_flags(args: &TimingArgs) -> Result<()> {
    for (flag, value) in [
        ("--acceleration", args.acceleration),
        ("--velocity", args.velocity),
    ] {
        if let Some(v) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
            anyhow::bail!(
                "{flag}: {v} is not a limit; give a positive number of degrees per second"
            );
        }
    }
    Ok(())
}

/// Times `solution`'s path (see [`time_solution`]) under the flags, the
/// task's and the scene's limits, warning on stderr about library joints
/// faster than their speed limits.
pub(crate) fn time(
    scene: &Scene,
    library: &Library,
    library_name: &str,
    task: Option<&Task>,
    solution: &Solution,
    args: &TimingArgs,
) -> Result<TimedSolution> {
    let flags = args.spec();
    let specs = checked_specs(scene, task, args, &flags)?;
    let (speeds, _) = limits::library_peaks(library);
    for e in limits::speeding(&scene.chain, library.joints(), &speeds) {
        eprintln!(
            "warning: {library_name}: joint {} moves at {:.1} deg/s, above its limit of {:.1} deg/s; \
             the timed trajectory keeps to the limit",
            e.joint,
            e.speed.to_degrees(),
            e.limit.to_degrees()
        );
    }
    time_solution(scene, library, solution, &specs, args.rate).map_err(|e| match e {
        // The solution's ids, not a --sequence flag: say so.
        cgda::Error::InvalidParameter {
            field: cgda::error::Field::Sequence,
            message,
        } => anyhow::anyhow!(
            "the solution's sequence does not fit {library_name}: {message}; give the library it was searched with"
        ),
        cgda::Error::Infeasible { .. } => anyhow::Error::from(e).context(format!(
            "the solution's sequence in scene {} with {library_name} (the scene or library it was searched with?)",
            scene.name
        )),
        e => e.into(),
    })
}

/// One line on the timed trajectory, for the commands' summaries.
pub(crate) fn summary_line(scene: &Scene, timed: &TimedSolution) -> String {
    let s = timed.summary(scene);
    let remeasure = if s.remeasure_differences == 0 && s.same_order {
        "features re-measured on it agree at every point".to_owned()
    } else {
        format!(
            "features re-measured on it differ at {} points{}",
            s.remeasure_differences,
            if s.same_order {
                ""
            } else {
                ", and change in another order"
            }
        )
    };
    format!(
        "timed: {:.2} s at {} Hz; peak speed {:.0} % and acceleration {:.0} % of the limits \
         (acceleration: {}); {} late points{}; {remeasure}",
        s.duration_s,
        s.rate_hz,
        100.0 * s.peak_velocity_ratio,
        100.0 * s.peak_acceleration_ratio,
        s.acceleration_sources(),
        s.late_points,
        if s.late_points > 0 {
            format!(" (at most {:.3} s)", s.max_lateness_s)
        } else {
            String::new()
        }
    )
}

/// A solution and what timing it needs: the scene, the task, the library
/// and the timing flags (`retime`, `export` and `replay` share them).
#[derive(Args)]
pub(crate) struct SolutionArgs {
    /// The solution (from `cgda search`).
    #[arg(long)]
    pub(crate) solution: PathBuf,
    /// A task whose scene and `[limits]` apply [default: the solution's].
    #[arg(long)]
    pub(crate) task: Option<String>,
    /// `teo-clean`, `teo-paint`, or a scene TOML file [default: the task's,
    /// or the solution's].
    #[arg(long)]
    pub(crate) scene: Option<String>,
    /// The primitive library the solution was searched with.
    #[arg(long)]
    pub(crate) library: PathBuf,
    #[command(flatten)]
    pub(crate) timing: TimingArgs,
}

/// A solution timed: what [`SolutionArgs::load`] returns.
pub(crate) struct Loaded {
    pub(crate) scene: Scene,
    pub(crate) solution: Solution,
    pub(crate) timed: TimedSolution,
    /// The library's τ, seconds (for titles).
    pub(crate) tau_s: f64,
}

/// `cgda retime`'s arguments (the help text is on the subcommand).
#[derive(Args)]
pub(crate) struct RetimeArgs {
    #[command(flatten)]
    input: SolutionArgs,
    /// The timed joint trajectory (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// The features measured on it (CSV), on the same clock.
    #[arg(long)]
    features: Option<PathBuf>,
    /// Joint speeds and accelerations against their limits (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// Reads a solution file.
pub(crate) fn load_solution(path: &Path) -> Result<Solution> {
    load_json(path)
}

/// The scene of a solution: the flag's, the task's or the one it records.
fn solution_scene(given: Option<&str>, task: Option<&Task>, solution: &Solution) -> Result<String> {
    if let Some(s) = given {
        return Ok(s.to_owned());
    }
    if let Some(t) = task {
        return Ok(t.scene.clone());
    }
    solution
        .parameters
        .get("scene")
        .and_then(|s| s.as_str())
        .map(str::to_owned)
        .context("the solution does not record its scene; give --scene or --task")
}

impl SolutionArgs {
    /// Loads the solution, its task and scene and the library, refusing
    /// first any of `outputs` that is one of them, and times the solution.
    pub(crate) fn load(&self, outputs: &[(&str, Option<&Path>)]) -> Result<Loaded> {
        let solution = load_solution(&self.solution)?;
        let task = self.task.as_deref().map(Task::load).transpose()?;
        let recorded_task = solution
            .parameters
            .get("task")
            .and_then(|t| t.as_str())
            .filter(|_| self.task.is_none() && self.scene.is_none());
        let task = match (task, recorded_task) {
            (Some(t), _) => Some(t),
            (None, Some(name)) => Some(Task::load(name).with_context(|| {
                format!("loading the task the solution records, {name} (give --scene to skip it)")
            })?),
            (None, None) => None,
        };
        let scene_spec = solution_scene(self.scene.as_deref(), task.as_ref(), &solution)?;
        check_outputs(
            outputs,
            &[
                ("--solution", Some(&self.solution)),
                ("--task", self.task.as_deref().and_then(task_file)),
                ("the scene", scene_file(&scene_spec)),
                ("--library", Some(&self.library)),
            ],
        )?;
        let scene = match &task {
            Some(t) if self.scene.is_none() => t.load_scene()?,
            _ => Scene::load(&scene_spec)?,
        };
        // The task the solution records, its scene and the scene's URDF.
        super::check_read_through(outputs, task.as_ref(), &scene)?;
        let library = load_library(&self.library)?;
        let name = self.library.display().to_string();
        let timed = time(
            &scene,
            &library,
            &name,
            task.as_ref(),
            &solution,
            &self.timing,
        )?;
        Ok(Loaded {
            scene,
            solution,
            timed,
            tau_s: library.tau_s(),
        })
    }
}

pub(crate) fn run(args: &RetimeArgs) -> Result<()> {
    let Loaded { scene, timed, .. } = args.input.load(&[
        ("-o", Some(&args.output)),
        ("--features", args.features.as_deref()),
        ("--plot", args.plot.as_deref()),
    ])?;
    let mut outputs = Batch::new();
    outputs.file(&args.output, timed.joints.to_csv());
    if let Some(path) = &args.features {
        outputs.file(path, timed.features.to_csv());
    }
    if let Some(path) = &args.plot {
        let title = format!("{}: joint speeds and accelerations", scene.name);
        let figure = figures::timing(&scene.chain, &timed.timed, &timed.resolved.limits, &title);
        outputs.file(path, figure.to_svg()?);
    }
    super::commit(outputs)?;
    print_points(&timed);
    println!("{}", summary_line(&scene, &timed));
    Ok(())
}

/// Per point: when the plain path and the timed one reach it.
pub(crate) fn print_points(timed: &TimedSolution) {
    println!(
        "{:>5} {:>13} {:>11} {:>11}  features",
        "point", "plain t (s)", "arrival (s)", "late (s)"
    );
    for (i, p) in timed.points.iter().enumerate() {
        println!(
            "{:>5} {:>13.3} {:>11.3} {:>11.3}  {}",
            i + 1,
            p.search_time_s,
            p.arrival_s,
            p.lateness_s,
            if p.same_state && p.deviation <= cgda::task::REMEASURE_TOLERANCE {
                "as searched".to_owned()
            } else {
                format!("differ by {:.3e}", p.deviation)
            }
        );
    }
}
