//! `cgda retime`, and the timing flags `search` shares.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;

use cgda::figures;
use cgda::output::Batch;
use cgda::pipeline::{self, Input, Setting, TimingRequest};
use cgda::primitives::Library;
use cgda::scene::Scene;
use cgda::task::{Solution, TimedSolution};
use cgda::timing::limits;

use super::scene::load_json;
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
    /// The flags as the run's timing request.
    pub(crate) fn request(&self) -> TimingRequest {
        TimingRequest {
            given_by: "the command line",
            rate_hz: self.rate,
            acceleration_deg_s2: self.acceleration,
            velocity_deg_s: self.velocity,
        }
    }
}

/// Warns on stderr about library joints faster than their speed limits
/// (the timed trajectory keeps to the limits).
pub(crate) fn speeding_warnings(scene: &Scene, library: &Library, library_name: &str) {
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
}

/// Times `solution`'s path (see [`pipeline::time`]) under the flags, the
/// task's and the scene's limits, warning on stderr about library joints
/// faster than their speed limits.
fn time(
    setting: Setting<'_>,
    library: &Input<Library>,
    solution: &Solution,
    args: &TimingArgs,
) -> Result<TimedSolution> {
    let (scene, name) = (setting.scene, &library.source.name);
    speeding_warnings(scene, &library.value, name);
    let stop = super::interrupt_flag();
    let timed = pipeline::time_unless(setting, &library.value, solution, &args.request(), &stop);
    timed.map_err(|e| match e {
        // The solution's ids, not a --sequence flag: say so.
        cgda::Error::InvalidParameter {
            field: cgda::error::Field::Sequence,
            message,
        } => anyhow::anyhow!(
            "the solution's sequence does not fit {name}: {message}; give the library it was searched with"
        ),
        cgda::Error::Infeasible { .. } => anyhow::Error::from(e).context(format!(
            "the solution's sequence in scene {} with {name} (the scene or library it was searched with?)",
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
    /// The primitive library the solution was searched with [default:
    /// the file it records, refused if it changed since].
    #[arg(long)]
    pub(crate) library: Option<PathBuf>,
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

impl SolutionArgs {
    /// Loads the solution, re-opens its task, scene and library (the
    /// flags', else the ones it records, refused if they changed),
    /// refusing first any of `outputs` that is one of them, and times the
    /// solution.
    pub(crate) fn load(&self, outputs: &[(&str, Option<&Path>)]) -> Result<Loaded> {
        let solution = load_solution(&self.solution)?;
        let opened = pipeline::reopen(&solution, self.task.as_deref(), self.scene.as_deref())
            .context("re-opening the task and scene the solution was searched in (--task or --scene name others)")?;
        let library = pipeline::reopen_library(&solution, self.library.as_deref())?;
        let library_path = library
            .source
            .path
            .clone()
            .unwrap_or_else(|| self.library.clone().unwrap_or_default());
        check_outputs(
            outputs,
            &[
                ("--solution", Some(&self.solution)),
                ("--task", self.task.as_deref().and_then(task_file)),
                ("the scene", scene_file(&opened.scene_spec)),
                ("--library", Some(&library_path)),
            ],
        )?;
        // The task the solution records, its scene and the scene's URDF.
        super::check_read_through(outputs, opened.task.as_ref(), &opened.scene)?;
        let timed = time(opened.setting(), &library, &solution, &self.timing)?;
        Ok(Loaded {
            scene: opened.scene,
            solution,
            timed,
            tau_s: library.value.tau_s(),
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
