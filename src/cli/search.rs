//! `cgda search`: SICS over a scene, a library and a reference.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::Args;
use clap::builder::{PossibleValue, PossibleValuesParser};
use indicatif::{ProgressBar, ProgressStyle};

use cgda::execute::{self, Motions};
use cgda::figures;
use cgda::format::VersionedFile;
use cgda::output::Batch;
use cgda::scene::Scene;
use cgda::search::{self, Observer, Step};
use cgda::series::{self, TimeSeries};
use cgda::task::{ScenePoints, SceneProblem, Solution, Stats, Task, TimedSolution};

use super::retime::{TimingArgs, search_limits, summary_line, time};
use super::scene::load_library;
use super::{check_outputs, scene_file, task_file};

/// The most worker threads `--threads` accepts. The search splits a level
/// into subtrees, one task each, so threads beyond the cores only add
/// overhead; a thousand covers any machine and refuses a typo like 100000
/// (which would spawn that many threads before searching).
const MAX_THREADS: u64 = 1024;

/// The registered engines, for `--engine`: names and summaries.
fn engines() -> PossibleValuesParser {
    PossibleValuesParser::new(
        search::ENGINES
            .iter()
            .map(|e| PossibleValue::new(e.name).help(e.summary)),
    )
}

/// `cgda search`'s arguments (the help text is on the subcommand).
// Command-line switches are booleans by nature.
#[allow(clippy::struct_excessive_bools)]
#[derive(Args)]
pub(crate) struct SearchArgs {
    /// A task (`teo-clean`, `teo-paint`, or a task TOML file) whose scene,
    /// ε, points, snapping and depth are the defaults; every flag overrides.
    #[arg(long)]
    task: Option<String>,
    /// `teo-clean`, `teo-paint`, or a scene TOML file [default: the task's].
    #[arg(long, required_unless_present = "task")]
    scene: Option<String>,
    /// The primitive library (from `cgda primitives`).
    #[arg(long)]
    library: PathBuf,
    /// The reference feature trajectory (CSV).
    #[arg(long)]
    reference: PathBuf,
    /// Convert the reference's columns on read to these units, by their
    /// name's suffix: `--units mm` reads `x_m` (metres) as `x_mm`, values
    /// × 1000 (lengths m, cm, mm; angles rad, deg; `--units mm,deg`).
    #[arg(long)]
    units: Option<String>,
    /// Number of points K [default: the task's, or one per second of the
    /// reference].
    #[arg(long)]
    points: Option<usize>,
    /// Round the targets of quantized features (a paint wall's percentage
    /// moves in steps of 100/cells) to the nearest value the scene can
    /// reach; otherwise a target between two steps can never be met
    /// [default: the task's, or off].
    #[arg(long, conflicts_with = "no_snap")]
    snap: bool,
    /// Do not snap, whatever the task says.
    #[arg(long)]
    no_snap: bool,
    /// Acceptance threshold ε, in the features' units (mm, %) [default:
    /// the task's].
    #[arg(long, required_unless_present = "task")]
    epsilon: Option<f64>,
    /// Maximum number of primitives per point, d [default: the task's].
    #[arg(long, required_unless_present = "task")]
    depth: Option<usize>,
    /// Search engine.
    #[arg(long, value_parser = engines(), default_value = search::DEFAULT_ENGINE)]
    engine: String,
    /// Worker threads, 1 to 1024 [default: all cores]; results do not
    /// depend on it (unless --time-limit cuts a point short).
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_THREADS))]
    threads: Option<usize>,
    /// Refuse a point whose tree has more nodes than this.
    #[arg(long, default_value_t = 50_000_000)]
    max_nodes: u64,
    /// Stop a point's search after this many seconds, keeping the best
    /// found so far. The one option whose results depend on timing: a
    /// point cut short depends on the machine, its load and --threads, and
    /// the solution records `"deterministic": false`.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Do not prune: walk every subtree, even those the scene's lower
    /// bounds show cannot change the result (the result is the same; only
    /// the nodes evaluated differ). The naive engine never prunes.
    #[arg(long)]
    no_prune: bool,
    /// Candidate sequences the look-ahead engines (`--engine pilot`) try
    /// per point, M, 1 to 1000: the first M acceptable ones (or, when none
    /// is, the M lowest-cost), each rolled out over the following points.
    /// Larger M searches more futures at up to M times the cost. Other
    /// engines ignore it.
    #[arg(long, default_value_t = search::Options::default().candidates,
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1000))]
    candidates: usize,
    /// Partial solutions the beam engine (`--engine beam`) keeps side by
    /// side, W, 1 to 1000: those that met most points so far, then cost
    /// least. Other engines ignore it.
    #[arg(long, default_value_t = search::Options::default().width,
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1000))]
    width: usize,
    /// Refuse to accept a sequence whose hand goes farther than MM
    /// millimetres from the reference curve between the previous point and
    /// its own (the corridor error, position features only); such a
    /// sequence stays a fallback when nothing else meets the point
    /// [default: the task's, or none].
    #[arg(long, value_name = "MM")]
    corridor: Option<f64>,
    /// Time in the search: `on` refuses to accept a sequence that cannot
    /// reach its point by t_k plus --late-tolerance under the timing
    /// limits (a lower bound on the timed arrival; such a sequence stays a
    /// fallback); `off` is the paper's search, points only [default: the
    /// task's, or on].
    #[arg(long = "timing", value_name = "on|off", value_parser = ["on", "off"])]
    time_in_search: Option<String>,
    /// The lateness a point tolerates with time in the search, seconds
    /// [default: the task's, or one sample of the timed output].
    #[arg(long, value_name = "S")]
    late_tolerance: Option<f64>,
    /// With time in the search, the depth of a point's search follows its
    /// time budget: `on` ranks a sequence whose earliest arrival is past
    /// t_k plus --late-tolerance after every one that is not, so a point
    /// that cannot be met on time takes the closest sequence still on time
    /// rather than one met late, and prunes those subtrees [default: the
    /// task's, or off].
    #[arg(long = "time-budget", value_name = "on|off", value_parser = ["on", "off"])]
    time_budget: Option<String>,
    /// Exit with status 1 unless every point is met.
    #[arg(long)]
    require_all: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// The solution (JSON).
    #[arg(short, long)]
    output: PathBuf,
    /// The timed joint trajectory (CSV), ready for a position-controlled
    /// arm: the found path on the reference's clock within the joints'
    /// speed and acceleration limits (see `cgda retime --help`). Columns
    /// `t` (s, rows at exactly k/rate), each joint (rad), `<joint>_vel`
    /// (rad/s), `<joint>_acc` (rad/s²).
    #[arg(long)]
    joints: Option<PathBuf>,
    /// The paper's plain concatenation of primitives (CSV): `t` (s) on the
    /// robot's own clock at the library's rate, each joint (rad).
    #[arg(long)]
    joints_raw: Option<PathBuf>,
    /// The features measured on the timed trajectory (CSV), on its clock.
    #[arg(long)]
    features: Option<PathBuf>,
    /// The features along the plain concatenation (CSV), on its clock.
    #[arg(long)]
    features_raw: Option<PathBuf>,
    /// Reference against achieved features on the reference's clock (SVG;
    /// the paper's Figs. 6–7).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Joint speeds and accelerations of the timed trajectory against their
    /// limits (SVG).
    #[arg(long)]
    plot_timing: Option<PathBuf>,
    #[command(flatten)]
    timing: TimingArgs,
}

/// A progress bar on stderr, hidden when that is not a terminal.
struct Progress {
    bar: ProgressBar,
    started: Instant,
    state: Mutex<(usize, usize, usize, u64)>, // point, depth, met, nodes
}

impl Progress {
    fn new(points: usize, quiet: bool) -> Self {
        let bar = if quiet || !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(points as u64)
        };
        bar.set_style(
            ProgressStyle::with_template("{bar:30} point {pos}/{len}: {msg} [{elapsed}]")
                .expect("valid template"),
        );
        Self {
            bar,
            started: Instant::now(),
            state: Mutex::new((0, 0, 0, 0)),
        }
    }

    fn show(&self) {
        let (point, depth, met, nodes) = *self.state.lock().expect("not poisoned");
        let rate = nodes as f64 / self.started.elapsed().as_secs_f64().max(1e-9);
        self.bar.set_position(point as u64);
        self.bar
            .set_message(format!("depth {depth}, {met} met, {rate:.0} nodes/s"));
    }
}

impl Observer for Progress {
    fn point_started(&self, index: usize, _count: usize) {
        self.state.lock().expect("not poisoned").0 = index;
        self.show();
    }
    fn depth_started(&self, depth: usize) {
        self.state.lock().expect("not poisoned").1 = depth;
        self.show();
    }
    fn nodes_evaluated(&self, nodes: u64) {
        self.state.lock().expect("not poisoned").3 += nodes;
        self.show();
    }
    fn point_done(&self, index: usize, step: &Step) {
        {
            let mut s = self.state.lock().expect("not poisoned");
            s.0 = index + 1;
            s.2 += usize::from(step.met);
        }
        self.show();
    }
}

/// The search's settings: the flags, then the task's.
struct Settings {
    task: Option<Task>,
    scene: String,
    epsilon: f64,
    depth: usize,
    points: Option<usize>,
    snap: bool,
    corridor: Option<f64>,
    timing: bool,
    late_tolerance: Option<f64>,
    time_budget: bool,
}

impl Settings {
    fn of(args: &SearchArgs) -> Result<Self> {
        let task = args.task.as_deref().map(Task::load).transpose()?;
        let from_task =
            |what: &str| anyhow::anyhow!("give --{what} or a --task whose settings have it");
        let search = task.as_ref().map(|t| t.search);
        Ok(Self {
            task: task.clone(),
            scene: match (&args.scene, &task) {
                (Some(s), _) => s.clone(),
                (None, Some(t)) => t.scene.clone(),
                (None, None) => return Err(from_task("scene")),
            },
            epsilon: args
                .epsilon
                .or(search.map(|s| s.epsilon))
                .ok_or_else(|| from_task("epsilon"))?,
            depth: args
                .depth
                .or(search.map(|s| s.depth))
                .ok_or_else(|| from_task("depth"))?,
            points: args.points.or(search.and_then(|s| s.points)),
            snap: !args.no_snap && (args.snap || search.is_some_and(|s| s.snap)),
            corridor: args.corridor.or(search.and_then(|s| s.corridor_mm)),
            timing: args
                .time_in_search
                .as_deref()
                .map_or(search.is_none_or(|s| s.timing), |t| t == "on"),
            late_tolerance: args
                .late_tolerance
                .or(search.and_then(|s| s.late_tolerance_s)),
            time_budget: args
                .time_budget
                .as_deref()
                .map_or(search.is_some_and(|s| s.time_budget), |t| t == "on"),
        })
    }
}

/// The files the search writes, by flag.
fn outputs(args: &SearchArgs) -> [(&'static str, Option<&std::path::Path>); 7] {
    [
        ("-o", Some(&args.output)),
        ("--joints", args.joints.as_deref()),
        ("--joints-raw", args.joints_raw.as_deref()),
        ("--features", args.features.as_deref()),
        ("--features-raw", args.features_raw.as_deref()),
        ("--plot", args.plot.as_deref()),
        ("--plot-timing", args.plot_timing.as_deref()),
    ]
}

/// Refuses an output that is an input or another output.
fn check_files(args: &SearchArgs, settings: &Settings) -> Result<()> {
    check_outputs(
        &outputs(args),
        &[
            ("--task", args.task.as_deref().and_then(task_file)),
            (
                if args.scene.is_some() {
                    "--scene"
                } else {
                    "the task's scene"
                },
                scene_file(&settings.scene),
            ),
            ("--library", Some(&args.library)),
            ("--reference", Some(&args.reference)),
        ],
    )
}

/// Runs the search and writes its outputs; `Ok(true)` when `--require-all`
/// was given and a point is unmet (exit status 1).
// One command's steps in order (load, search, replay, record, time, write):
// splitting it would only pass its dozen locals around.
#[allow(clippy::too_many_lines)]
pub(crate) fn run(args: &SearchArgs) -> Result<bool> {
    let settings = Settings::of(args)?;
    check_files(args, &settings)?;
    let scene = Scene::load(&settings.scene)?;
    super::check_read_through(&outputs(args), None, &scene)?;
    let library = load_library(&args.library)?;
    let library_name = args.library.display().to_string();
    let motions = Motions::bind(&scene, &library, &library_name)?;
    let mut reference = series::read(&args.reference, &series::ReadOptions::default())?;
    if let Some(units) = &args.units {
        reference = series::Units::parse(units)?.convert(&reference)?;
    }
    let quanta = scene.quanta();
    let points = cgda::task::points_from_reference(
        &reference,
        scene.columns(),
        settings.points,
        settings.snap.then_some(quanta.as_slice()),
    )?;
    cgda::task::check_points(&scene, &points, reference.source())?;
    let options = options(args, &settings)?;
    let threads = args.threads.unwrap_or_else(rayon::current_num_threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;
    let mut problem = SceneProblem::new(&scene, &motions, &points);
    if let Some(limit) = settings.corridor {
        problem = problem.with_corridor(&reference, limit)?;
    }
    let rate = args
        .timing
        .rate
        .unwrap_or_else(|| cgda::task::default_rate(&motions));
    if settings.timing {
        let limits = search_limits(&scene, &library, settings.task.as_ref(), &args.timing)?;
        problem = problem
            .with_timing(&limits, rate, settings.late_tolerance)?
            .with_time_budget(settings.time_budget);
    }
    let tolerance = problem.clock().map_or_else(
        || settings.late_tolerance.unwrap_or(1.0 / rate),
        cgda::task::Clock::tolerance_s,
    );
    let progress = Progress::new(points.times.len(), args.quiet);
    let stop = super::interrupt_flag();
    let started = Instant::now();
    let outcome =
        pool.install(|| search::search_named(&args.engine, &problem, &options, &progress, &stop));
    progress.bar.finish_and_clear();
    let outcome = outcome?;
    let seconds = started.elapsed().as_secs_f64();

    let (run, achieved) = cgda::task::replay(&scene, &motions, &outcome)?;
    let cut_short = outcome.steps.iter().filter(|s| s.time_limited).count();
    let stats = Stats::of(&outcome.work, seconds, threads);
    let mut parameters = serde_json::json!({
        "task": args.task,
        "scene": settings.scene,
        "library": args.library.display().to_string(),
        "reference": args.reference.display().to_string(),
        "epsilon": settings.epsilon,
        "depth": settings.depth,
        "points": points.times.len(),
        "snap": settings.snap,
        "engine": stats.engine,
        "threads": threads,
        "max_nodes": args.max_nodes,
        "time_limit_s": args.time_limit,
        "prune": options.prune,
        "candidates": options.candidates,
        "width": options.width,
        // Only a time limit that cut a point short makes the result depend
        // on timing (the machine, its load, the thread count).
        "deterministic": cut_short == 0,
        "timing": if settings.timing { "on" } else { "off" },
        "late_tolerance_s": tolerance,
        "time_budget": settings.timing && settings.time_budget,
    });
    // Only where one was asked for: the paper's runs have no corridor.
    if let Some(limit) = settings.corridor {
        parameters["corridor_mm"] = limit.into();
    }
    let duration = run
        .as_ref()
        .map_or(0.0, |r| r.joints.times()[r.joints.len() - 1]);
    let mut solution = Solution::new(parameters, &points, &outcome, achieved, duration, stats);
    record_corridor(
        &mut solution,
        &scene,
        &reference,
        &points,
        &outcome,
        &motions,
        run.as_ref(),
    );
    let timed = time(
        &scene,
        &library,
        &library_name,
        settings.task.as_ref(),
        &solution,
        &args.timing,
    )?;
    timed.record(&scene, &mut solution);
    if let Some(clock) = problem.clock() {
        let lengths: Vec<usize> = outcome.steps.iter().map(|s| s.actions.len()).collect();
        solution.record_earliest(&clock.earliest(&lengths, &points.times, &outcome.sequence));
    }
    solution.judge_on_time(tolerance);
    write_outputs(
        args,
        &scene,
        (&reference, &points),
        run.as_ref(),
        &timed,
        &solution,
    )?;
    print_summary(&solution);
    println!("{}", summary_line(&scene, &timed));
    if cut_short > 0 {
        println!(
            "--time-limit cut {cut_short} of {} points short: this result depends on timing (machine, load, --threads)",
            solution.points.len()
        );
    }
    Ok(args.require_all && solution.met < solution.points.len())
}

/// Writes every output, all or nothing.
fn write_outputs(
    args: &SearchArgs,
    scene: &Scene,
    (reference, points): (&TimeSeries, &ScenePoints),
    run: Option<&execute::Execution>,
    timed: &TimedSolution,
    solution: &Solution,
) -> Result<()> {
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    outputs.file(&args.output, solution.to_json());
    if let Some(path) = &args.joints {
        outputs.file(path, timed.joints.to_csv());
    }
    if let Some(path) = &args.features {
        outputs.file(path, timed.features.to_csv());
    }
    if let Some(r) = run {
        if let Some(path) = &args.joints_raw {
            outputs.file(path, r.joints.to_csv());
        }
        if let Some(path) = &args.features_raw {
            outputs.file(path, r.features.to_csv());
        }
    }
    if let Some(path) = &args.plot {
        let figure = result_figure(scene, reference, points, timed, solution)?;
        outputs.file(path, figure.to_svg()?);
    }
    if let Some(path) = &args.plot_timing {
        let title = format!("{}: joint speeds and accelerations", scene.name);
        let figure = figures::timing(&scene.chain, &timed.timed, &timed.resolved.limits, &title);
        outputs.file(path, figure.to_svg()?);
    }
    super::commit(outputs)?;
    Ok(())
}

fn result_figure(
    scene: &Scene,
    reference: &TimeSeries,
    points: &ScenePoints,
    timed: &TimedSolution,
    solution: &Solution,
) -> Result<cgda::plot::Figure> {
    let achieved: Vec<Vec<f64>> = timed.points.iter().map(|p| p.remeasured.clone()).collect();
    let arrivals: Vec<f64> = timed.points.iter().map(|p| p.arrival_s).collect();
    let label = format!(
        "achieved, timed ({} of {} met on time)",
        solution.met_on_time.unwrap_or(solution.met),
        solution.points.len()
    );
    let runs = [figures::Run {
        label: &label,
        features: &timed.features,
        at_points: Some(achieved.as_slice()),
        arrivals: Some(arrivals.as_slice()),
    }];
    let title = format!(
        "SICS on {}: {} primitives",
        scene.name,
        solution.sequence.len()
    );
    Ok(figures::features(
        scene,
        Some((reference, points)),
        &runs,
        &title,
    )?)
}

/// Features against time, for `cgda execute --plot`.
pub(crate) fn features_figure(scene: &Scene, features: &TimeSeries) -> Result<cgda::plot::Figure> {
    let runs = [figures::Run {
        label: "achieved",
        features,
        at_points: None,
        arrivals: None,
    }];
    Ok(figures::features(
        scene,
        None,
        &runs,
        &format!("Features in {}", scene.name),
    )?)
}

/// Each point's corridor error (see `task::corridor_errors`).
fn record_corridor(
    solution: &mut Solution,
    scene: &Scene,
    reference: &TimeSeries,
    points: &ScenePoints,
    outcome: &search::Outcome,
    motions: &Motions,
    run: Option<&execute::Execution>,
) {
    let errors = cgda::task::corridor_errors(scene, reference, points, run, outcome, motions.steps);
    for (p, c) in solution.points.iter_mut().zip(errors) {
        p.corridor_mm = c;
    }
}

fn print_summary(s: &Solution) {
    let corridor = s.points.iter().any(|p| p.corridor_mm.is_some());
    println!(
        "{:>5} {:>9} {:>24} {:>12} {:>5} {:>10} {:>9} {:>7}{}",
        "point",
        "t (s)",
        "primitives",
        "cost",
        "met",
        "nodes",
        "late (s)",
        "on time",
        if corridor { "  corridor (mm)" } else { "" }
    );
    for p in &s.points {
        let ids: Vec<String> = p.primitives.iter().map(ToString::to_string).collect();
        println!(
            "{:>5} {:>9.3} {:>24} {:>12} {:>5} {:>10} {:>9} {:>7}{}",
            p.index,
            p.time_s,
            ids.join(","),
            p.cost.map_or_else(|| "-".into(), |c| format!("{c:.4}")),
            if p.met { "yes" } else { "no" },
            p.nodes,
            p.lateness_s
                .map_or_else(|| "-".into(), |l| format!("{:.3}", l.max(0.0))),
            match p.met_on_time {
                Some(true) => "yes",
                Some(false) => "no",
                None => "-",
            },
            p.corridor_mm
                .map_or_else(String::new, |c| format!("  {c:>13.1}"))
        );
    }
    if let Some(on_time) = s.met_on_time {
        println!(
            "{on_time} of {} points met on time (within {:.3} s, time in the search {})",
            s.points.len(),
            s.late_tolerance_s.unwrap_or(0.0),
            s.parameters["timing"].as_str().unwrap_or("off")
        );
    }
    println!(
        "{} of {} points met; max cost {}, mean {}; {} primitives, {:.2} s of motion; {} nodes in {:.3} s ({:.0} nodes/s, {} threads, {})",
        s.met,
        s.points.len(),
        s.max_cost.map_or_else(|| "-".into(), |c| format!("{c:.4}")),
        s.mean_cost
            .map_or_else(|| "-".into(), |c| format!("{c:.4}")),
        s.sequence.len(),
        s.duration_s,
        s.stats.nodes,
        s.stats.seconds,
        s.stats.nodes_per_second,
        s.stats.threads,
        s.stats.engine
    );
}

/// The search options: the task's settings and the flags.
fn options(args: &SearchArgs, settings: &Settings) -> Result<search::Options> {
    Ok(search::Options {
        epsilon: settings.epsilon,
        depth: settings.depth,
        max_nodes: args.max_nodes,
        time_limit: match args.time_limit {
            Some(s) if s.is_finite() && s > 0.0 => Some(Duration::try_from_secs_f64(s).map_err(
                |_| anyhow::anyhow!("--time-limit: {s:e} s is longer than any clock can count; leave the option out for no limit"),
            )?),
            Some(s) => anyhow::bail!("--time-limit: must be a positive number of seconds, got {s}"),
            None => None,
        },
        prune: !args.no_prune,
        candidates: args.candidates,
        width: args.width,
    })
}
