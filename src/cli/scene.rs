//! `cgda scene show|check` and `cgda execute`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, Subcommand};

use cgda::execute::{self, Motions};
use cgda::figures;
use cgda::format::VersionedFile;
use cgda::output::Batch;
use cgda::primitives::Library;
use cgda::scene::Scene;

use super::retime::load_solution;
use super::{check_outputs, scene_file};

#[derive(Subcommand)]
pub(crate) enum SceneCommand {
    /// Draw a scene: the arm at its initial configuration, the wall's cells
    /// or the targets to reach, in a front (y–z) and a side (x–z) view.
    /// With --library and --sequence, also the hand's path and the cells it
    /// painted (the paper's Fig. 8).
    Show(ShowArgs),
    /// Check that every target of the task is reachable within the joint
    /// limits (damped-least-squares IK from the initial configuration):
    /// each paint cell within its radius, each `[[reach]]` target within
    /// its tolerance.
    Check(CheckArgs),
}

#[derive(Args)]
pub(crate) struct ShowArgs {
    /// `teo-clean`, `teo-paint`, or a scene TOML file.
    scene: String,
    /// The figure (SVG).
    #[arg(short, long)]
    output: PathBuf,
    /// A primitive library, to draw a sequence's result.
    #[arg(long)]
    library: Option<PathBuf>,
    /// Primitive ids to execute, comma-separated.
    #[arg(long, requires = "library", conflicts_with = "solution")]
    sequence: Option<String>,
    /// A solution (from `cgda search`) whose sequence to execute.
    #[arg(long, requires = "library")]
    solution: Option<PathBuf>,
}

#[derive(Args)]
pub(crate) struct CheckArgs {
    /// `teo-clean`, `teo-paint`, or a scene TOML file.
    scene: String,
    /// Joints IK may move, comma-separated [default: every joint]. For TEO
    /// try the guided ones: FrontalRightShoulder,SagittalRightShoulder,
    /// AxialRightShoulder,FrontalRightElbow.
    #[arg(long, value_delimiter = ',')]
    joints: Option<Vec<String>>,
    /// Move only the robot preset's guided joints (TEO: the three shoulder
    /// joints and the elbow).
    #[arg(long, conflicts_with = "joints")]
    guided: bool,
}

/// Run a primitive sequence in a scene and measure its features.
///
/// The primitives' relative offsets are added, one after another, to the
/// configuration where the previous one ended, starting from the scene's
/// initial configuration; joints the library does not move stay put. The
/// sequence is refused if any sample leaves the joint limits.
#[derive(Args)]
pub(crate) struct ExecuteArgs {
    /// `teo-clean`, `teo-paint`, or a scene TOML file [default: the
    /// task's].
    #[arg(long, required_unless_present = "task")]
    scene: Option<String>,
    /// A task (`teo-clean`, `teo-paint`, or a task TOML file) whose scene
    /// to run in.
    #[arg(long)]
    task: Option<String>,
    /// The primitive library (from `cgda primitives`).
    #[arg(long)]
    library: PathBuf,
    /// Primitive ids, comma-separated, e.g. 3,1,4.
    #[arg(
        long,
        required_unless_present = "solution",
        conflicts_with = "solution"
    )]
    sequence: Option<String>,
    /// A solution (from `cgda search`): execute its sequence.
    #[arg(long)]
    solution: Option<PathBuf>,
    /// Feature trajectory: `t` (s) plus the scene's feature columns.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Joint trajectory: `t` (s) plus every chain joint (rad), at the
    /// library's rate.
    #[arg(long)]
    joints: Option<PathBuf>,
    /// Features against time (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// Reads a versioned JSON file (a library, a solution).
pub(crate) fn load_json<T: VersionedFile>(path: &Path) -> Result<T> {
    let text = cgda::input::read_text(path)?;
    Ok(T::from_json(&text, &path.display().to_string())?)
}

pub(crate) fn load_library(path: &Path) -> Result<Library> {
    load_json(path)
}

pub(crate) fn bind(scene: &Scene, path: &Path) -> Result<Motions> {
    Ok(Motions::bind(
        scene,
        &load_library(path)?,
        &path.display().to_string(),
    )?)
}

/// The sequence of `--sequence` or of `--solution`'s file, and how to
/// name it in titles.
fn sequence_of(
    sequence: Option<&str>,
    solution: Option<&Path>,
) -> Result<Option<(Vec<usize>, String)>> {
    match (sequence, solution) {
        (Some(text), _) => Ok(Some((
            execute::parse_sequence(text)?,
            format!("sequence {text}"),
        ))),
        (None, Some(path)) => {
            let solution = load_solution(path)?;
            if solution.sequence.is_empty() {
                anyhow::bail!(
                    "{}: the solution's sequence is empty: nothing to execute",
                    path.display()
                );
            }
            Ok(Some((
                solution.sequence,
                format!("the solution {}", path.display()),
            )))
        }
        (None, None) => Ok(None),
    }
}

pub(crate) fn show(args: &ShowArgs) -> Result<()> {
    check_outputs(
        &[("-o", Some(&args.output))],
        &[
            ("the scene", scene_file(&args.scene)),
            ("--library", args.library.as_deref()),
            ("--solution", args.solution.as_deref()),
        ],
    )?;
    let scene = Scene::load(&args.scene)?;
    super::check_read_through(&[("-o", Some(&args.output))], None, &scene)?;
    let sequence = sequence_of(args.sequence.as_deref(), args.solution.as_deref())?;
    let svg = match (&args.library, sequence) {
        (Some(lib), Some((sequence, what))) => {
            let motions = bind(&scene, lib)?;
            let run = execute::execute(&scene, &motions, &sequence)?;
            let title = format!("{} after {what}", scene.name);
            figures::scene(&scene, &run.state, Some(&run.path), &title).to_svg()?
        }
        (Some(_), None) => {
            anyhow::bail!("--library: give --sequence or --solution to draw a result")
        }
        _ => figures::scene(&scene, &scene.initial_state(), None, &scene.name).to_svg()?,
    };
    super::write_file(&args.output, svg)?;
    println!("{} -> {}", scene.name, args.output.display());
    Ok(())
}

pub(crate) fn check(args: &CheckArgs) -> Result<()> {
    let scene = Scene::load(&args.scene)?;
    let names: Option<Vec<String>> = if args.guided {
        let preset = scene.preset.context(
            "--guided: the scene's robot is a URDF, not a preset with guided joints; name the joints with --joints",
        )?;
        Some(preset.guided.iter().map(|j| (*j).to_owned()).collect())
    } else {
        args.joints.clone()
    };
    let free = match &names {
        Some(names) => {
            let mut free = vec![false; scene.chain.dof()];
            for n in names {
                free[scene.chain.joint_index(n, "--joints")?] = true;
            }
            Some(free)
        }
        None => None,
    };
    let reach = scene.check(free.as_deref());
    println!(
        "{}: {} targets, IK moving {}",
        scene.name,
        reach.len(),
        names.map_or_else(|| "every joint".into(), |n| n.join(","))
    );
    println!(
        "{:<28} {:>26} {:>13} {:>13}  reachable",
        "target", "point (m)", "closest (mm)", "within (mm)"
    );
    for r in &reach {
        let p = r.target.point;
        println!(
            "{:<28} {:>26} {:>13.2} {:>13.1}  {}",
            r.target.name,
            format!("({:.3}, {:.3}, {:.3})", p[0], p[1], p[2]),
            r.error * 1000.0,
            r.target.tolerance * 1000.0,
            if r.reachable { "yes" } else { "NO" }
        );
    }
    let missed = reach.iter().filter(|r| !r.reachable).count();
    println!(
        "{} of {} targets reachable",
        reach.len() - missed,
        reach.len()
    );
    print_start(&scene);
    let start = scene.start();
    if let Some((part, obstacle, c)) = start.penetrating().next() {
        anyhow::bail!(
            "{}: the start pose puts the {part} {:.1} mm into `{obstacle}` (margin {:.1} mm): no sequence from it is feasible; move the scene's initial configuration",
            scene.name,
            -c * 1000.0,
            start.margin * 1000.0
        );
    }
    Ok(())
}

/// The start pose against the obstacles and the features.
fn print_start(scene: &Scene) {
    let start = scene.start();
    let p = scene.initial_state().point;
    println!(
        "start: tool point at ({:.3}, {:.3}, {:.3}) m",
        p[0], p[1], p[2]
    );
    if scene.body.source.starts_with("warning") {
        eprintln!("{}", scene.body.source);
    }
    println!("start: the body is {}", scene.body.source);
    println!("start: joint limits: {}", scene.limit_set);
    match start.clearances.first() {
        None => println!("start: the scene has no obstacles"),
        Some((part, obstacle, c)) => println!(
            "start: closest to an obstacle: the {part}, {:.1} mm from `{obstacle}`",
            c * 1000.0
        ),
    }
    if let Some((part, obstacle, c)) = start.clearances.iter().find(|c| {
        scene
            .body
            .obstacles
            .iter()
            .any(|o| o.name == c.1 && cgda::scene::obstacles::self_collision::is_fixed_body(o))
    }) {
        println!(
            "start: self clearance: the {part}, {:.1} mm from `{obstacle}` (pairs touching at the zero pose are not checked)",
            c * 1000.0
        );
    }
    // Every part's nearest obstacle (the clearances come closest first).
    for part in &scene.body.parts {
        if let Some((_, obstacle, c)) = start.clearances.iter().find(|c| c.0 == part.name) {
            println!(
                "start:   {:<40} {:>8.1} mm from `{obstacle}` (radius {:.1} mm)",
                part.name,
                c * 1000.0,
                part.radius * 1000.0
            );
        }
    }
    let mut bad = false;
    for (part, obstacle, c) in start.penetrating() {
        bad = true;
        println!(
            "start: PENETRATES: the {part} is {:.1} mm into `{obstacle}` (margin {:.1} mm): every sequence from it is infeasible; move the start pose",
            -c * 1000.0,
            start.margin * 1000.0
        );
    }
    for (column, before, after) in &start.changed {
        bad = true;
        println!(
            "start: CHANGES A FEATURE: {column} is {after} before any motion (it would be {before}): the start already paints; move the start pose"
        );
    }
    if !bad {
        println!("start: no penetration, no feature changed");
    }
}

pub(crate) fn run(args: &ExecuteArgs) -> Result<()> {
    check_outputs(
        &[
            ("-o", args.output.as_deref()),
            ("--joints", args.joints.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[
            ("--scene", args.scene.as_deref().and_then(scene_file)),
            ("--task", args.task.as_deref().and_then(super::task_file)),
            ("--library", Some(&args.library)),
            ("--solution", args.solution.as_deref()),
        ],
    )?;
    let scene = match (&args.scene, &args.task) {
        (Some(spec), _) => Scene::load(spec)?,
        (None, Some(task)) => cgda::task::Task::load(task)?.load_scene()?,
        (None, None) => anyhow::bail!("give --scene or --task"),
    };
    super::check_read_through(
        &[
            ("-o", args.output.as_deref()),
            ("--joints", args.joints.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        None,
        &scene,
    )?;
    let motions = bind(&scene, &args.library)?;
    let (sequence, _) = sequence_of(args.sequence.as_deref(), args.solution.as_deref())?
        .context("give --sequence or --solution")?;
    let run = execute::execute(&scene, &motions, &sequence)?;
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    if let Some(path) = &args.output {
        outputs.file(path, run.features.to_csv());
    }
    if let Some(path) = &args.joints {
        outputs.file(path, run.joints.to_csv());
    }
    if let Some(path) = &args.plot {
        let figure = super::search_view::features_figure(&scene, &run.features)?;
        outputs.file(path, figure.to_svg()?);
    }
    super::commit(outputs)?;
    let last = run.features.row(run.features.len() - 1);
    let described: Vec<String> = scene
        .columns()
        .iter()
        .zip(last)
        .map(|(n, v)| format!("{n} = {v:.3}"))
        .collect();
    println!(
        "{} primitives, {} samples, {:.2} s; final features: {}",
        sequence.len(),
        run.features.len(),
        run.features.times()[run.features.len() - 1],
        described.join(", ")
    );
    Ok(())
}
