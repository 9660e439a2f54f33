//! `cgda guide simulate` and `cgda primitives`.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};

use cgda::format::VersionedFile;
use cgda::guide::{self, Guided};
use cgda::output::Batch;
use cgda::primitives::{self, Library};
use cgda::series::{self, Table};

use super::check_outputs;
use super::robot::{ChainArgs, Resolved};

#[derive(Subcommand)]
// Parsed once per process: the size of a variant does not matter.
#[allow(clippy::large_enum_variant)]
pub(crate) enum GuideCommand {
    /// Synthesize a guided joint trajectory: a stand-in for a person
    /// moving the arm at random while the encoders are recorded.
    ///
    /// Random via-points joined by minimum-jerk segments of irregular
    /// length, within the joint limits, each joint's peak speed under
    /// --speed-fraction (0.9) of its URDF speed limit and under
    /// --max-speed-deg (90 deg/s: a person guiding an arm by hand); TEO:
    /// 27 deg/s.
    ///
    /// With --scene or --task the robot, chain, tool and start pose are the
    /// scene's, and the task's `[guide]` table gives the defaults of every
    /// option below (same names: joints, ranges_deg, range_deg, center,
    /// speed_fraction, max_speed_deg_s, duration_s, rate_hz, seed).
    /// Via-points: for TEO (preset), from its box in front of the robot,
    /// started from the box's middle; for any other robot, within
    /// ±--range-deg (30°) of the scene's start pose (--center start), or
    /// without a scene of the middle of each joint's limits; always clipped
    /// to the joint limits.
    ///
    /// Writes a CSV with `t` (s) and one column per moved joint (rad).
    Simulate(SimulateArgs),
    /// Guide the arm to what a library cannot reach: a short guided
    /// motion through configurations that reach the targets `cgda library
    /// check` flags (see `cgda guide advise --help`).
    Advise(super::library::AdviseArgs),
}

#[derive(Args)]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    chain: ChainArgs,
    /// Joints to move, comma-separated [default: the task's, the preset's
    /// guided joints (TEO: the three shoulder joints and the elbow), or
    /// every joint].
    #[arg(long, value_delimiter = ',')]
    joints: Option<Vec<String>>,
    /// Via-points within ± this many degrees of the centre, every joint
    /// without a --joint-range; replaces the preset's ranges [default: the
    /// task's, TEO's box, or 30].
    #[arg(long, value_name = "DEG")]
    range_deg: Option<f64>,
    /// A joint's via-point range in degrees, `JOINT=LO:HI` (repeatable),
    /// over the task's and the preset's.
    #[arg(long, value_name = "JOINT=LO:HI", value_parser = parse_joint_range)]
    joint_range: Vec<(String, [f64; 2])>,
    /// Where the trajectory starts and the ranges are centred: `start`, the
    /// scene's start pose (needs --scene or --task), or `middle`, the
    /// middle of each joint's range [default: the task's; TEO: middle;
    /// other robots: start with a scene, middle without].
    #[arg(long, value_parser = ["start", "middle"])]
    center: Option<String>,
    /// Peak speed of each segment as a fraction of each joint's URDF speed
    /// limit, in (0, 1] [default: the task's, or 0.9].
    #[arg(long)]
    speed_fraction: Option<f64>,
    /// Absolute cap on each joint's peak speed, deg/s: a person guiding an
    /// arm by hand moves no joint faster [default: the task's, or 90].
    #[arg(long, value_name = "DEG_PER_S")]
    max_speed_deg: Option<f64>,
    /// Duration, seconds [default: the task's, or 47].
    #[arg(long)]
    duration: Option<f64>,
    /// Sampling rate, Hz [default: the task's, or 50].
    #[arg(long)]
    rate: Option<f64>,
    /// Seed: the same seed gives the same file [default: the task's, or
    /// 11].
    #[arg(long)]
    seed: Option<u64>,
    /// The guided trajectory (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// Also draw the joints against time (SVG; the paper's Fig. 2).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Beyond the paper: simulate a person who guides the arm through the
    /// task's region instead of at random: via-points near the IK
    /// configurations of the scene's targets (paint cells, `[[reach]]`
    /// points), within 3° per joint, visited in an order drawn from the
    /// seed, from the start pose; same speeds, limits and pace (needs
    /// --task or --scene; the ranges and --center do not apply, and are
    /// refused beside it).
    #[arg(long, conflicts_with_all = ["range_deg", "joint_range", "center"])]
    cover: bool,
}

/// `JOINT=LO:HI` in degrees.
fn parse_joint_range(text: &str) -> Result<(String, [f64; 2]), String> {
    let bad = || {
        format!("expected `JOINT=LO:HI` in degrees, e.g. `shoulder_pan_joint=-45:45`, got `{text}`")
    };
    let (joint, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let parse = |v: &str| v.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    match (parse(lo), parse(hi)) {
        (Some(lo), Some(hi)) if lo < hi && !joint.trim().is_empty() => {
            Ok((joint.trim().to_owned(), [lo, hi]))
        }
        (Some(_), Some(_)) if !joint.trim().is_empty() => {
            Err(format!("`{text}`: the lower end must be below the upper"))
        }
        _ => Err(bad()),
    }
}

impl SimulateArgs {
    /// The flags given, as overrides.
    fn overrides(&self) -> guide::Overrides {
        guide::Overrides {
            joints: self.joints.clone(),
            ranges_deg: self.joint_range.clone(),
            range_deg: self.range_deg,
            center: self.center.as_deref().map(|c| match c {
                "start" => guide::Center::Start,
                _ => guide::Center::Middle,
            }),
            speed_fraction: self.speed_fraction,
            max_speed_deg_s: self.max_speed_deg,
            duration_s: self.duration,
            rate_hz: self.rate,
            seed: self.seed,
        }
    }
}

/// The simulator's options: the robot's defaults, the task's `[guide]`,
/// then the flags.
fn simulate_options(args: &SimulateArgs, resolved: &Resolved) -> Result<guide::SimulateOptions> {
    if args.center.as_deref() == Some("start") && resolved.scene.is_none() {
        bail!("--center start: the start pose is a scene's; give --scene or --task");
    }
    for (flag, v) in [
        ("--range-deg", args.range_deg),
        ("--max-speed-deg", args.max_speed_deg),
    ] {
        if let Some(v) = v.filter(|v| !(v.is_finite() && *v > 0.0)) {
            bail!("{flag}: must be a positive number of degrees, got {v}");
        }
    }
    if let Some(f) = args.speed_fraction.filter(|f| !(*f > 0.0 && *f <= 1.0)) {
        bail!("--speed-fraction: must be in (0, 1] of each joint's speed limit, got {f}");
    }
    let mut options = match (&resolved.task, &resolved.scene) {
        (Some(task), Some(scene)) => task.guide_options(scene),
        _ => guide::SimulateOptions::for_robot(resolved.preset, resolved.start()),
    };
    options.apply(&args.overrides(), resolved.start())?;
    Ok(options)
}

pub(crate) fn simulate(args: &SimulateArgs) -> Result<()> {
    let mut inputs = args.chain.inputs();
    inputs.retain(|(_, p)| p.is_some());
    check_outputs(
        &[("-o", Some(&args.output)), ("--plot", args.plot.as_deref())],
        &inputs,
    )?;
    let resolved = args.chain.resolve()?;
    if let Some(scene) = &resolved.scene {
        super::check_read_through(
            &[("-o", Some(&args.output)), ("--plot", args.plot.as_deref())],
            resolved.task.as_ref(),
            scene,
        )?;
    }
    let options = simulate_options(args, &resolved)?;
    let guided = if args.cover {
        let Some(scene) = &resolved.scene else {
            bail!("--cover: the targets are a scene's; give --task or --scene");
        };
        let points: Vec<[f64; 3]> = scene.targets().iter().map(|t| t.point).collect();
        guide::cover(&resolved.chain, &options, &scene.initial, &points)
    } else {
        guide::simulate(&resolved.chain, &options)
    }
    .with_context(|| format!("simulating on {}", resolved.origin))?;
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    outputs.file(&args.output, guided.to_series()?.to_csv());
    if let Some(path) = &args.plot {
        outputs.file(path, cgda::figures::guided(&guided).to_svg()?);
    }
    super::commit(outputs)?;
    println!(
        "{:.1} s at {} Hz of {} joints ({}) -> {}",
        guided.duration(),
        guided.rate,
        guided.joints.len(),
        guided.joints.join(","),
        args.output.display()
    );
    Ok(())
}

/// Extract guided motor primitives from a guided joint trajectory.
///
/// GUIDED is a CSV with `t` (s) and columns named after the chain's joints
/// (rad), or a YARP log whose columns `--names` names (`--degrees` for
/// logs in degrees). The joints in the file are the ones the primitives
/// move. Non-uniform sampling is resampled to the median rate (or
/// `--rate`). The trajectory is cut into τ-second segments, each made
/// relative to its first sample; a segment is kept when its discrepancy J
/// (sum over time-aligned samples of the joint-space distance, rad) to
/// every primitive kept so far is at least ξ.
///
/// Several GUIDED files (a first recording and one guided again where the
/// library fell short) make one library: each is read the same way, they
/// must move the same joints at the same rate, and the selection runs once
/// over all their segments, the files in the order given and each one's
/// segments in time order, with one ξ. The library names the files and
/// each primitive's (format 2).
#[derive(Args)]
pub(crate) struct PrimitivesArgs {
    /// The guided joint trajectory, or several.
    #[arg(required = true, num_args = 1..)]
    guided: Vec<PathBuf>,
    #[command(flatten)]
    chain: ChainArgs,
    /// Segment length τ, seconds [default: the task's `[primitives]
    /// tau_s`, or 0.5].
    #[arg(long)]
    tau: Option<f64>,
    /// Selection threshold ξ, radians.
    #[arg(long, conflicts_with_all = ["count", "sweep"])]
    xi: Option<f64>,
    /// Find the largest ξ that keeps exactly N primitives (or the nearest
    /// count below, which is then reported) [default: the task's
    /// `[primitives] count`; without a task, give --xi, --count or
    /// --sweep].
    #[arg(long, conflicts_with = "sweep")]
    count: Option<usize>,
    /// Print (and with -o, write as CSV) the number of primitives for a
    /// range of ξ, to choose ξ from.
    #[arg(long)]
    sweep: bool,
    /// Number of ξ values in the sweep.
    #[arg(long, default_value_t = 40, requires = "sweep")]
    steps: usize,
    /// Resample to this rate, Hz [default: the file's median rate].
    #[arg(long)]
    rate: Option<f64>,
    /// The file's joint values are in degrees.
    #[arg(long)]
    degrees: bool,
    /// Names for a YARP log's value columns (joint names), comma-separated.
    #[arg(long, value_delimiter = ',')]
    names: Option<Vec<String>>,
    /// The joint columns to use, by name or 0-based index (0 = first column
    /// after time), comma-separated: a log that records more than the
    /// guided joints [default: all].
    #[arg(long)]
    columns: Option<String>,
    /// Warn about values beyond the joint limits instead of refusing.
    #[arg(long)]
    allow_out_of_limits: bool,
    /// The library (JSON), or with --sweep the sweep (CSV).
    #[arg(short, long, required_unless_present = "sweep")]
    output: Option<PathBuf>,
    /// Also draw the primitives (SVG; the paper's Fig. 4), or with --sweep
    /// the number of primitives against ξ.
    #[arg(long)]
    plot: Option<PathBuf>,
    #[command(flatten)]
    derive: DeriveArgs,
}

/// Primitives derived from the extracted ones, beyond the paper.
#[derive(Args)]
pub(crate) struct DeriveArgs {
    /// Beyond the paper: append a time-reversed copy of every primitive
    /// kept (a guided motion played backwards is as valid a motion), marked
    /// in the library as derived from its source. Doubles the actions the
    /// search branches on; --count counts the extracted ones.
    #[arg(long, conflicts_with = "sweep")]
    reversible: bool,
    /// Beyond the paper: append a hold primitive (the arm still for τ), so
    /// the search can wait where the reference does not move instead of
    /// being forced to move; for recordings with idle stretches.
    #[arg(long, conflicts_with = "sweep")]
    hold: bool,
}

pub(crate) fn run(args: &PrimitivesArgs) -> Result<()> {
    let guided_inputs: Vec<(&str, Option<&std::path::Path>)> = args
        .guided
        .iter()
        .map(|p| ("the guided trajectory", Some(p.as_path())))
        .collect();
    check_outputs(
        &[
            ("-o", args.output.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[&guided_inputs[..], &args.chain.inputs()].concat(),
    )?;
    let resolved = args.chain.resolve()?;
    let recordings: Vec<Guided> = args
        .guided
        .iter()
        .map(|path| read_guided(args, &resolved, path))
        .collect::<Result<_>>()?;
    let from_task = resolved.task.as_ref().map(|t| t.primitives);
    let tau = args.tau.or(from_task.map(|p| p.tau_s)).unwrap_or(0.5);
    let segments = if let [guided] = &recordings[..] {
        segment(guided, tau, args.rate.is_none())?
    } else {
        primitives::segment_all(&recordings, tau).map_err(|e| match &e {
            cgda::Error::RecordingsDisagree { differs, .. } if differs.contains("sampled") => {
                anyhow::anyhow!(
                    "{} (`--rate HZ` resamples every file to that rate)",
                    super::describe(&e)
                )
            }
            _ => e.into(),
        })?
    };
    let source = recordings
        .iter()
        .map(|g| g.source.as_str())
        .collect::<Vec<_>>()
        .join(" + ");
    let named = args
        .guided
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ");
    if args.sweep {
        return sweep(args, &segments);
    }
    let count = args
        .count
        .or(from_task.map(|p| p.count))
        .filter(|_| args.xi.is_none());
    let (xi, note) = match (args.xi, count) {
        (Some(xi), _) => (xi, String::new()),
        (None, Some(n)) => {
            let choice = primitives::xi_for_count(&segments, n)?;
            let note = if choice.exact {
                format!(" (largest ξ giving {n})")
            } else {
                format!(" (no ξ gives {n}: nearest count below is {})", choice.count)
            };
            (choice.xi, note)
        }
        (None, None) => bail!("give --xi, --count, --sweep or a --task (its [primitives] count)"),
    };
    let mut library = primitives::library(&segments, xi, &source)?;
    if let Some(w) = hardly_moves(&library, &named) {
        eprintln!("warning: {w}");
    }
    if args.derive.reversible {
        library = library.with_reversed();
    }
    if args.derive.hold {
        library = library.with_hold();
    }
    let output = args
        .output
        .as_ref()
        .expect("clap requires -o without --sweep");
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    outputs.file(output, library.to_json());
    if let Some(path) = &args.plot {
        outputs.file(path, cgda::figures::library(&library).to_svg()?);
    }
    super::commit(outputs)?;
    println!("{}{note} -> {}", summary(&library), output.display());
    Ok(())
}

/// A guided trajectory as the flags say to read it, checked against the
/// chain, with its warnings (values beyond the limits when allowed, joints
/// faster than their limits) printed.
fn read_guided(
    args: &PrimitivesArgs,
    resolved: &Resolved,
    path: &std::path::Path,
) -> Result<Guided> {
    let chain = &resolved.chain;
    let mut recorded = series::read(
        path,
        &series::ReadOptions {
            names: args.names.clone(),
        },
    )?;
    if let Some(columns) = &args.columns {
        recorded = recorded.select(&series::Column::parse_list(columns))?;
    }
    let options = guide::ReadOptions {
        degrees: args.degrees,
        rate: args.rate,
        allow_out_of_limits: args.allow_out_of_limits,
    };
    let (guided, warnings) = Guided::from_series(&recorded, chain, options)
        .with_context(|| format!("reading {} against {}", path.display(), resolved.origin))?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let dof = guided.joints.len();
    let (mut speed, mut accel) = (vec![0.0; dof], vec![0.0; dof]);
    cgda::timing::peaks(&guided.samples, dof, guided.rate, &mut speed, &mut accel);
    for e in cgda::timing::limits::speeding(chain, &guided.joints, &speed) {
        eprintln!(
            "warning: {}: joint {} moves at {:.1} deg/s, above its limit of {:.1} deg/s; \
             `search` keeps its timed trajectory to the limit",
            path.display(),
            e.joint,
            e.speed.to_degrees(),
            e.limit.to_degrees()
        );
    }
    Ok(guided)
}

/// The guided trajectory cut at τ; a τ refused at a rate measured from
/// the file's times (`measured`: a jittery log) names the `--rate` that
/// makes it whole.
fn segment(guided: &Guided, tau: f64, measured: bool) -> Result<primitives::Segments> {
    primitives::segment(guided, tau).map_err(|e| match e {
        cgda::Error::InvalidParameter {
            field: cgda::error::Field::Tau,
            ..
        } if measured => {
            let whole = (tau * guided.rate).round().max(1.0) / tau;
            anyhow::anyhow!(
                "{} (`--rate {}` resamples it to a rate that does)",
                super::describe(&e),
                (whole * 1e6).round() / 1e6
            )
        }
        e => e.into(),
    })
}

/// The primitives' largest joint offset under a degree: a guided
/// trajectory that hardly moves (a log in degrees read as radians the other
/// way round, the wrong columns, or an arm that was not moved), said.
fn hardly_moves(library: &Library, path: &str) -> Option<String> {
    let largest = library
        .primitives()
        .iter()
        .flat_map(|p| p.samples.iter().flatten())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    (largest < 1f64.to_radians()).then(|| {
        format!(
            "{}: the primitives move at most {:.2}°: the guided trajectory hardly moves \
             (the wrong columns, --degrees given for a log in radians, or an arm held still?)",
            path,
            largest.to_degrees()
        )
    })
}

fn summary(library: &Library) -> String {
    let range = library
        .kept_j_range()
        .map_or_else(|| "-".into(), |(lo, hi)| format!("{lo:.4}–{hi:.4} rad"));
    let derived = library.len() - library.extracted();
    let derived = if derived == 0 {
        String::new()
    } else {
        format!(
            ", and {derived} derived (reversed, hold): {} in all",
            library.len()
        )
    };
    format!(
        "{} segments of {} s, {} primitives kept at ξ = {:.6} rad{derived}; J among kept: {range}",
        library.segments(),
        library.tau_s(),
        library.extracted(),
        library.xi_rad()
    )
}

fn sweep(args: &PrimitivesArgs, segments: &primitives::Segments) -> Result<()> {
    let rows = primitives::sweep(segments, args.steps)?;
    println!("{} segments of {} s", segments.len(), segments.tau);
    println!("{:>14} {:>11}", "xi (rad)", "primitives");
    for (xi, n) in &rows {
        println!("{xi:>14.6} {n:>11}");
    }
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    if let Some(path) = &args.output {
        let values = rows.iter().flat_map(|(xi, n)| [*xi, *n as f64]).collect();
        let table = Table::new("sweep", vec!["xi_rad".into(), "primitives".into()], values)?;
        outputs.file(path, table.to_csv());
    }
    if let Some(path) = &args.plot {
        let figure = cgda::figures::sweep(std::slice::from_ref(segments), args.steps)?;
        outputs.file(path, figure.to_svg()?);
    }
    super::commit(outputs)?;
    if let Some(path) = &args.plot {
        println!("the sweep drawn -> {}", path.display());
    }
    Ok(())
}
