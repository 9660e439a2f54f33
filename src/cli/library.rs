//! `cgda library check`: which of a task's targets a library can reach
//! within the search's budget, before searching.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, Subcommand};

use cgda::execute::{self, Motions};
use cgda::pipeline::{Input, Opened, Request};
use cgda::primitives::Library;
use cgda::reach::{self, Check, Kind, Stopped};
use cgda::scene::{FeatureState, Scene};
use cgda::series::TimeSeries;

use super::retime::load_solution;

#[derive(Subcommand)]
pub(crate) enum LibraryCommand {
    /// Say which of a task's targets (paint cells; reference points for
    /// features without a painted state) the library can reach within the
    /// search's budget, d primitives per point, from the start pose.
    ///
    /// A breadth-first walk of every feasible primitive from every
    /// configuration reached, merging configurations within --bin degrees
    /// on every joint. A target it reaches is reached by a real sequence;
    /// one it does not is flagged, with how near the walk came and a
    /// configuration that reaches it (IK). A flag may be a false alarm (a
    /// merge dropped the way to it): see the README's "What a library can
    /// reach". Exit status 0, whatever it finds; 2 for bad input.
    Check(CheckArgs),
}

#[derive(Args)]
pub(crate) struct CheckArgs {
    /// A task (`teo-clean`, `teo-paint`, or a task TOML file).
    #[arg(long)]
    task: String,
    /// The primitive library (from `cgda primitives`).
    #[arg(long)]
    library: PathBuf,
    /// The reference feature trajectory (CSV) [default: the task's
    /// demonstrations, generalized as the task says].
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Primitives per point, d [default: the task's].
    #[arg(long)]
    depth: Option<usize>,
    /// Merge configurations within this many degrees on every joint.
    #[arg(long, default_value_t = reach::DEFAULT_BIN_DEG)]
    bin: f64,
    /// Stop the walk once it holds this many configurations.
    #[arg(long, default_value_t = reach::DEFAULT_MAX_CONFIGURATIONS)]
    max_configurations: usize,
    /// A solution (from `cgda search` with this library): also say which
    /// targets it missed (cells its path left unpainted, points it did
    /// not meet).
    #[arg(long)]
    solution: Option<PathBuf>,
    /// Print the check as JSON instead of the table.
    #[arg(long)]
    json: bool,
}

/// The reference a check cuts into points: the file's, else the task's.
fn reference(args: &CheckArgs, opened: &Opened) -> Result<TimeSeries> {
    if let Some(path) = &args.reference {
        return Ok(Input::<TimeSeries>::read(path, None)?.value);
    }
    let task = opened.task.as_ref().context("a check needs a task")?;
    Ok(task.instance()?.reference)
}

/// Which targets `solution`'s path missed: per target of `check`, in
/// order.
fn missed(
    scene: &Scene,
    library: &Library,
    check: &Check,
    solution: &cgda::Solution,
) -> Result<Vec<bool>> {
    let motions = Motions::bind(scene, library, "--library")?;
    let state = if solution.sequence.is_empty() {
        scene.initial_state()
    } else {
        execute::execute(scene, &motions, &solution.sequence)?.state
    };
    check
        .targets
        .iter()
        .map(|t| match t.kind {
            Kind::Cell { feature, cell } => match &state.features[feature] {
                FeatureState::Paint(cells) => Ok(!cells.contains(cell)),
                _ => anyhow::bail!("feature {feature} of the scene is not a paint wall"),
            },
            Kind::Point { index } => solution
                .points
                .get(index)
                .map(|p| !p.met)
                .with_context(|| format!("the solution has no point {}", index + 1)),
        })
        .collect()
}

/// A check and what it was made of.
struct Checked {
    opened: Opened,
    library: Input<Library>,
    check: Check,
    /// Per target, whether the solution missed it (with --solution).
    missed: Option<Vec<bool>>,
}

/// The check `args` ask for, and the targets their solution missed.
fn checked(args: &CheckArgs) -> Result<Checked> {
    let opened = Opened::open(Some(&args.task), None)?;
    let library = Input::<Library>::read(&args.library)?;
    let reference = reference(args, &opened)?;
    let request = Request {
        depth: args.depth,
        ..Request::default()
    };
    let resolved = request.resolve(opened.setting())?;
    let options = reach::Options {
        bin_deg: args.bin,
        max_configurations: args.max_configurations,
    };
    let check = resolved.reach(&library.value, &library.source.name, &reference, &options)?;
    let missed = match &args.solution {
        Some(path) => Some(missed(
            &opened.scene,
            &library.value,
            &check,
            &load_solution(path)?,
        )?),
        None => None,
    };
    drop(resolved);
    Ok(Checked {
        opened,
        library,
        check,
        missed,
    })
}

pub(crate) fn check(args: &CheckArgs) -> Result<()> {
    let Checked {
        library,
        check,
        missed,
        ..
    } = checked(args)?;
    if args.json {
        let mut value = serde_json::to_value(&check)?;
        if let Some(missed) = &missed {
            for (t, m) in value["targets"]
                .as_array_mut()
                .into_iter()
                .flatten()
                .zip(missed)
            {
                t["missed"] = (*m).into();
            }
        }
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    print!("{}", table(&check, &library.source.name, missed.as_deref()));
    Ok(())
}

/// Why the walk stopped, in words.
pub(crate) fn stopped(check: &Check) -> &'static str {
    match check.stopped {
        Stopped::AllReached => "every target reached",
        Stopped::Exhausted => "no configuration left to walk from (complete at this bin)",
        Stopped::Budget => "the budget's depth",
        Stopped::Cap => "the configuration cap (--max-configurations)",
    }
}

/// One line per unreachable target: where it is, how near the walk came,
/// and the configuration IK gives.
pub(crate) fn unreachable_lines(check: &Check) -> Vec<String> {
    check
        .unreachable()
        .map(|t| {
            let at = t.position_m.map_or(String::new(), |p| {
                format!(" at ({:.3}, {:.3}, {:.3}) m", p[0], p[1], p[2])
            });
            let ik = match (&t.ik_q_deg, t.ik_error_mm, t.ik_clear) {
                (Some(q), Some(e), Some(clear)) => {
                    let q: Vec<String> = q.iter().map(|v| format!("{v:.1}")).collect();
                    format!(
                        "; IK reaches it within {e:.1} mm at q = [{}]° ({})",
                        q.join(", "),
                        if clear { "clear" } else { "in collision" }
                    )
                }
                _ => String::new(),
            };
            format!(
                "{}{at}: not within {} primitives; the walk came within {:.1} {}{ik}",
                t.name, t.budget, t.distance, t.unit
            )
        })
        .collect()
}

/// The check as a short table.
fn table(check: &Check, library: &str, missed: Option<&[bool]>) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{library}: {} primitives, d = {}; walked {} levels, {} configurations (bins of {}°); stopped at {}",
        check.primitives,
        check.depth,
        check.levels,
        check.configurations,
        check.bin_deg,
        stopped(check)
    );
    let _ = writeln!(
        out,
        "{:<22} {:>6} {:>8} {:>12}{}",
        "target",
        "budget",
        "reached",
        "closest",
        if missed.is_some() { "  solution" } else { "" }
    );
    for (i, t) in check.targets.iter().enumerate() {
        let solution = missed.map_or(String::new(), |m| {
            format!("  {}", if m[i] { "missed" } else { "met" })
        });
        let _ = writeln!(
            out,
            "{:<22} {:>6} {:>8} {:>9.1} {:<2}{solution}",
            t.name,
            t.budget,
            t.level.map_or("no".into(), |l| l.to_string()),
            t.distance,
            t.unit
        );
    }
    let lines = unreachable_lines(check);
    let _ = writeln!(
        out,
        "{} of {} targets not reachable within the budget{}",
        lines.len(),
        check.targets.len(),
        if lines.is_empty() { "" } else { ":" }
    );
    for line in lines {
        let _ = writeln!(out, "  {line}");
    }
    out
}

/// Turn the targets a library cannot reach (and, with --solution, the
/// ones a search missed) into a short guided motion a person can perform.
///
/// The motion starts at the task's start pose, goes to a configuration
/// that reaches each target, nearest first, and comes back: for a target
/// the walk reaches (one a search missed), where the walk's sequence
/// reaches it (a cell: the first sample in its paint zone); for one it
/// does not, IK's (moving the library's joints, 64 starts). One
/// rest-to-rest minimum-jerk leg per via-point, every joint under `guide simulate`'s speed caps (TEO: 27
/// deg/s), within the joint limits. It is written as a recording (CSV,
/// `t` and the library's joints in rad, at the task's guiding rate) that
/// `cgda primitives` cuts like any other, and as a figure (SVG) of its
/// joints over time. Obstacles are not avoided: the samples inside one are
/// counted, for the person to go round.
///
/// Exit status 0, also when no target needs guidance (nothing is written
/// then); 2 for bad input.
#[derive(Args)]
pub(crate) struct AdviseArgs {
    #[command(flatten)]
    check: CheckArgs,
    /// The advised recording (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// The figure (SVG) [default: the output with the extension `svg`].
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub(crate) fn advise(args: &AdviseArgs) -> Result<()> {
    let plot = args
        .plot
        .clone()
        .unwrap_or_else(|| args.output.with_extension("svg"));
    super::check_outputs(
        &[("-o", Some(&args.output)), ("--plot", Some(&plot))],
        &[
            ("--library", Some(&args.check.library)),
            ("--reference", args.check.reference.as_deref()),
            ("--solution", args.check.solution.as_deref()),
            ("--task", super::task_file(&args.check.task)),
        ],
    )?;
    let Checked {
        opened,
        library,
        check,
        missed,
    } = checked(&args.check)?;
    let scene = &opened.scene;
    // Files named inside the task (its scene, the scene's URDF and meshes).
    super::check_read_through(
        &[("-o", Some(&args.output)), ("--plot", Some(&plot))],
        opened.task.as_ref(),
        scene,
    )?;
    let motions = Motions::bind(scene, &library.value, "--library")?;
    let targets = guidance_targets(scene, &motions, &check, missed.as_deref())?;
    if targets.is_empty() {
        println!(
            "every target is within {}'s reach and none was missed: nothing to guide",
            library.source.name
        );
        return Ok(());
    }
    let options = match &opened.task {
        Some(task) => task.guide_options(scene),
        None => cgda::guide::SimulateOptions::for_robot(scene.preset, Some(&scene.initial)),
    };
    let advice = cgda::guide::advise(scene, &motions.joints, &targets, &options)?;
    let mut outputs = cgda::output::Batch::new();
    outputs.file(&args.output, advice.guided.to_series()?.to_csv());
    outputs.file(&plot, cgda::figures::guided(&advice.guided).to_svg()?);
    super::commit(outputs)?;
    for v in &advice.via {
        let q: Vec<String> = motions
            .joints
            .iter()
            .map(|&j| format!("{:.1}", v.q[j].to_degrees()))
            .collect();
        println!(
            "{:>6.2} s  {:<36} q = [{}]°",
            v.time_s,
            v.name,
            q.join(", ")
        );
    }
    if advice.collisions > 0 {
        println!(
            "{} of {} samples have the arm inside an obstacle: guide it round",
            advice.collisions,
            advice.guided.len()
        );
    }
    println!(
        "{:.1} s at {} Hz of {} joints ({}) -> {}, {}",
        advice.guided.duration(),
        advice.guided.rate,
        advice.guided.joints.len(),
        advice.guided.joints.join(","),
        args.output.display(),
        plot.display()
    );
    Ok(())
}

/// The targets to guide the arm to, each with its configuration: those
/// the walk did not reach (IK's) and those a solution missed (where the
/// walk reaches them).
fn guidance_targets(
    scene: &Scene,
    motions: &Motions,
    check: &Check,
    missed: Option<&[bool]>,
) -> Result<Vec<(String, Vec<f64>)>> {
    let mut targets = Vec::new();
    for (i, t) in check.targets.iter().enumerate() {
        let miss = missed.is_some_and(|m| m[i]);
        if t.reachable() && !miss {
            continue;
        }
        // Where the walk reached it, else where IK does.
        if let Some(q) = reach::witness_configuration(scene, motions, t)? {
            targets.push((format!("{} (missed; where the walk reaches it)", t.name), q));
            continue;
        }
        let Some(p) = t.position_m else {
            eprintln!("warning: {}: no place to guide the arm to", t.name);
            continue;
        };
        let (q, error, clear) = reach::configuration(scene, &motions.joints, p);
        if !clear {
            eprintln!(
                "warning: {}: the configuration IK gives is in collision; guide the arm near it",
                t.name
            );
        }
        if error > 0.01 {
            eprintln!(
                "warning: {}: IK comes only within {:.1} mm of it",
                t.name,
                error * 1000.0
            );
        }
        let why = if t.reachable() {
            "missed"
        } else {
            "unreachable"
        };
        targets.push((format!("{} ({why})", t.name), q));
    }
    Ok(targets)
}
