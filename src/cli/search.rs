//! `cgda search`: the flags as a [`Request`], the run through the
//! library's pipeline ([`cgda::pipeline`]), and its files and summary.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use clap::builder::{PossibleValue, PossibleValuesParser};

use cgda::pipeline::{Input, MAX_THREADS, Opened, Request};
use cgda::search;
use cgda::series::TimeSeries;

use super::retime::{TimingArgs, speeding_warnings, summary_line};
use super::search_view::{Progress, print_summary, write_outputs};
use super::{check_outputs, scene_file, task_file};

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
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_THREADS as u64))]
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
    /// No progress bar, and no reach check before searching (without it,
    /// the search first warns of targets the library cannot reach within
    /// the budget: `cgda library check` with 10° bins).
    #[arg(long, short)]
    quiet: bool,
    /// The solution (JSON).
    #[arg(short, long)]
    pub(crate) output: PathBuf,
    /// The timed joint trajectory (CSV), ready for a position-controlled
    /// arm: the found path on the reference's clock within the joints'
    /// speed and acceleration limits (see `cgda retime --help`). Columns
    /// `t` (s, rows at exactly k/rate), each joint (rad), `<joint>_vel`
    /// (rad/s), `<joint>_acc` (rad/s²).
    #[arg(long)]
    pub(crate) joints: Option<PathBuf>,
    /// The paper's plain concatenation of primitives (CSV): `t` (s) on the
    /// robot's own clock at the library's rate, each joint (rad).
    #[arg(long)]
    pub(crate) joints_raw: Option<PathBuf>,
    /// The features measured on the timed trajectory (CSV), on its clock.
    #[arg(long)]
    pub(crate) features: Option<PathBuf>,
    /// The features along the plain concatenation (CSV), on its clock.
    #[arg(long)]
    pub(crate) features_raw: Option<PathBuf>,
    /// Reference against achieved features on the reference's clock (SVG;
    /// the paper's Figs. 6–7).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
    /// Joint speeds and accelerations of the timed trajectory against their
    /// limits (SVG).
    #[arg(long)]
    pub(crate) plot_timing: Option<PathBuf>,
    #[command(flatten)]
    timing: TimingArgs,
}

impl SearchArgs {
    /// The flags as overrides of the task's settings.
    fn request(&self) -> Request {
        Request {
            epsilon: self.epsilon,
            depth: self.depth,
            points: self.points,
            snap: (self.snap || self.no_snap).then_some(self.snap),
            corridor_mm: self.corridor,
            timing: self.time_in_search.as_deref().map(|t| t == "on"),
            late_tolerance_s: self.late_tolerance,
            time_budget: self.time_budget.as_deref().map(|t| t == "on"),
            engine: Some(self.engine.clone()),
            options: search::Options {
                max_nodes: self.max_nodes,
                prune: !self.no_prune,
                candidates: self.candidates,
                width: self.width,
                ..search::Options::default()
            },
            time_limit_s: self.time_limit,
            // All cores by default, in a pool of their own.
            threads: Some(self.threads.unwrap_or_else(rayon::current_num_threads)),
            timing_limits: self.timing.request(),
        }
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

/// Runs the search and writes its outputs; `Ok(true)` when `--require-all`
/// was given and a point is unmet (exit status 1).
pub(crate) fn run(args: &SearchArgs) -> Result<bool> {
    let opened = Opened::open(args.task.as_deref(), args.scene.as_deref())?;
    let scene_role = if args.scene.is_some() {
        "--scene"
    } else {
        "the task's scene"
    };
    check_outputs(
        &outputs(args),
        &[
            ("--task", args.task.as_deref().and_then(task_file)),
            (scene_role, scene_file(&opened.scene_spec)),
            ("--library", Some(&args.library)),
            ("--reference", Some(&args.reference)),
        ],
    )?;
    super::check_read_through(&outputs(args), opened.task.as_ref(), &opened.scene)?;
    let library = Input::<cgda::primitives::Library>::read(&args.library)?;
    let reference = Input::<TimeSeries>::read(&args.reference, args.units.as_deref())?;
    let resolved = args.request().resolve(opened.setting())?;
    speeding_warnings(&opened.scene, &library.value, &library.source.name);
    if !args.quiet {
        reach_warnings(&resolved, &library, &reference.value)?;
    }
    let progress = Progress::new(args.quiet);
    let outcome = resolved.run(&library, &reference, &progress, &super::interrupt_flag());
    progress.bar.finish_and_clear();
    let run = outcome?;
    write_outputs(args, &opened.scene, &reference.value, &run)?;
    let solution = &run.solution;
    print_summary(solution);
    println!("{}", summary_line(&opened.scene, &run.timed));
    if run.cut_short > 0 {
        println!(
            "--time-limit cut {} of {} points short: this result depends on timing (machine, load, --threads)",
            run.cut_short,
            solution.points.len()
        );
    }
    Ok(args.require_all && solution.met < solution.points.len())
}

/// Warns (stderr) of the targets the library cannot reach within the
/// search's budget (`cgda library check`), before searching.
fn reach_warnings(
    resolved: &cgda::Resolved<'_>,
    library: &Input<cgda::primitives::Library>,
    reference: &TimeSeries,
) -> Result<()> {
    let check = resolved.reach(
        &library.value,
        &library.source.name,
        reference,
        &cgda::reach::QUICK,
    )?;
    let lines = super::library::unreachable_lines(&check);
    if !lines.is_empty() {
        eprintln!(
            "warning: {} of {} targets are out of this library's reach within the search's budget (a walk of {} configurations, bins of {}°, stopped at {}; `cgda library check`):",
            lines.len(),
            check.targets.len(),
            check.configurations,
            check.bin_deg,
            super::library::stopped(&check)
        );
        for line in lines {
            eprintln!("  {line}");
        }
    }
    Ok(())
}
