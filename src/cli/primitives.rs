//! `cgda guide simulate` and `cgda primitives`.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::{Args, Subcommand};

use cgda::format::VersionedFile;
use cgda::guide::{self, Guided};
use cgda::output::Batch;
use cgda::primitives::{self, Library};
use cgda::series::{self, Table};

use super::check_outputs;
use super::robot::{RobotArgs, load_chain};

#[derive(Subcommand)]
pub(crate) enum GuideCommand {
    /// Synthesize a guided joint trajectory: a stand-in for a person
    /// moving the arm at random while the encoders are recorded.
    ///
    /// Random via-points joined by minimum-jerk segments of irregular
    /// length, within the joint limits and under 90 % of each joint's speed
    /// limit (TEO: 30 deg/s). For a preset, the via-points come from its
    /// ranges (TEO: in front of the robot); for a URDF, from the central
    /// 80 % of each joint's range. Writes a CSV with `t` (s) and one column
    /// per moved joint (rad).
    Simulate(SimulateArgs),
}

#[derive(Args)]
pub(crate) struct SimulateArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joints to move, comma-separated [default: the preset's guided joints
    /// (TEO: the three shoulder joints and the elbow); for a URDF, every
    /// joint].
    #[arg(long, value_delimiter = ',')]
    joints: Option<Vec<String>>,
    /// Duration, seconds.
    #[arg(long, default_value_t = 47.0)]
    duration: f64,
    /// Sampling rate, Hz.
    #[arg(long, default_value_t = 50.0)]
    rate: f64,
    /// Seed: the same seed gives the same file.
    #[arg(long, default_value_t = guide::DEFAULT_SEED)]
    seed: u64,
    /// The guided trajectory (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// Also draw the joints against time (SVG; the paper's Fig. 2).
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub(crate) fn simulate(args: &SimulateArgs) -> Result<()> {
    check_outputs(
        &[("-o", Some(&args.output)), ("--plot", args.plot.as_deref())],
        &[("--robot", args.robot.robot.as_deref())],
    )?;
    let chain = load_chain(&args.robot)?;
    let defaults = args.robot.preset()?.map_or_else(
        guide::SimulateOptions::default,
        guide::SimulateOptions::for_preset,
    );
    let options = guide::SimulateOptions {
        joints: args.joints.clone().or(defaults.joints),
        duration: args.duration,
        rate: args.rate,
        seed: args.seed,
        ..defaults
    };
    let guided = guide::simulate(&chain, &options)?;
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    outputs.file(&args.output, guided.to_series()?.to_csv());
    if let Some(path) = &args.plot {
        outputs.file(path, cgda::figures::guided(&guided).to_svg()?);
    }
    outputs.commit()?;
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
#[derive(Args)]
pub(crate) struct PrimitivesArgs {
    /// The guided joint trajectory.
    guided: PathBuf,
    #[command(flatten)]
    robot: RobotArgs,
    /// Segment length τ, seconds.
    #[arg(long, default_value_t = 0.5)]
    tau: f64,
    /// Selection threshold ξ, radians.
    #[arg(long, conflicts_with_all = ["count", "sweep"], required_unless_present_any = ["count", "sweep"])]
    xi: Option<f64>,
    /// Find the largest ξ that keeps exactly N primitives (or the nearest
    /// count below, which is then reported).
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
    check_outputs(
        &[
            ("-o", args.output.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[
            ("the guided trajectory", Some(&args.guided)),
            ("--robot", args.robot.robot.as_deref()),
        ],
    )?;
    let chain = load_chain(&args.robot)?;
    let recorded = series::read(
        &args.guided,
        &series::ReadOptions {
            names: args.names.clone(),
        },
    )?;
    let options = guide::ReadOptions {
        degrees: args.degrees,
        rate: args.rate,
        allow_out_of_limits: args.allow_out_of_limits,
    };
    let (guided, warnings) = Guided::from_series(&recorded, &chain, options)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let dof = guided.joints.len();
    let (mut speed, mut accel) = (vec![0.0; dof], vec![0.0; dof]);
    cgda::timing::peaks(&guided.samples, dof, guided.rate, &mut speed, &mut accel);
    for e in cgda::timing::limits::speeding(&chain, &guided.joints, &speed) {
        eprintln!(
            "warning: {}: joint {} moves at {:.1} deg/s, above its limit of {:.1} deg/s; \
             `search` keeps its timed trajectory to the limit",
            args.guided.display(),
            e.joint,
            e.speed.to_degrees(),
            e.limit.to_degrees()
        );
    }
    let segments = primitives::segment(&guided, args.tau)?;
    if args.sweep {
        return sweep(args, &segments);
    }
    let (xi, note) = match (args.xi, args.count) {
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
        (None, None) => bail!("give --xi, --count or --sweep"),
    };
    let mut library = primitives::library(&segments, xi, &guided.source)?;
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
    outputs.commit()?;
    println!("{}{note} -> {}", summary(&library), output.display());
    Ok(())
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
    outputs.commit()?;
    if let Some(path) = &args.plot {
        println!("the sweep drawn -> {}", path.display());
    }
    Ok(())
}
