//! The `cgda` command line: a thin layer of clap and anyhow over the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};

use cgda::robot::{self, Chain, JointKind, RobotSource, kinematics};
use cgda::series::{self, ReadOptions, Table, TimeSeries};

/// Continuous Goal-Directed Actions: teach a robot a task by what a
/// person's actions do to objects, then find its own motions (guided motor
/// primitives searched with SICS) that reproduce those effects.
///
/// Units: metres and radians inside and in robot files; features in the
/// task's units (mm, %), stated in column names. Time series are CSV with
/// a header `t,...` (t in seconds) or YARP dataDumper logs.
#[derive(Parser)]
#[command(name = "cgda", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the main job on embedded defaults (both reference experiments).
    Demo(DemoArgs),
    /// Inspect a robot model and compute forward kinematics.
    #[command(subcommand)]
    Robot(RobotCommand),
    /// Generalize demonstrations into one feature trajectory.
    ///
    /// Each DEMO is one repetition of the action: a CSV with `t` (seconds)
    /// and feature columns (units in their names, e.g. `x_mm`), or a YARP
    /// dataDumper log. Times are rescaled to [0, 1] per repetition, samples
    /// pooled into temporal intervals (1 s of the mean duration D by
    /// default), averaged, and joined by a linear radial basis function
    /// (SciPy's Rbf(function='linear')).
    ///
    /// Writes OUTPUT (`t` plus the features, sampled over [0, D]) and a
    /// sidecar `<OUTPUT stem>.json` with the interval averages, node times,
    /// weights, N and D, from which the trajectory can be re-evaluated.
    Generalize(GeneralizeArgs),
    /// Synthesize demonstrations of the reference experiments.
    #[command(subcommand)]
    Demos(DemosCommand),
}

#[derive(Args)]
struct GeneralizeArgs {
    /// One file per repetition.
    #[arg(required = true)]
    demos: Vec<PathBuf>,
    /// Feature columns to use, by name or 0-based index (0 = first column
    /// after time), comma-separated. Default: all.
    #[arg(long)]
    columns: Option<String>,
    /// Names for the value columns of YARP logs, comma-separated.
    #[arg(long, value_delimiter = ',')]
    names: Option<Vec<String>>,
    /// Temporal interval length, seconds of the mean duration.
    #[arg(long, default_value_t = 1.0)]
    interval: f64,
    /// Samples of the generalized trajectory over [0, D], ends included.
    #[arg(long, default_value_t = 200)]
    samples: usize,
    /// The generalized trajectory (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// Also draw the repetitions, interval averages and result (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Subcommand)]
enum DemosCommand {
    /// The 'clean' action: once round a 30 cm horizontal circle centred at
    /// (0.5, -0.35, 0.35) m, 8-12 s per repetition at 30 Hz. Files
    /// `clean_<i>.csv` with `t,x_mm,y_mm,z_mm`.
    Clean(DemosArgs),
    /// The 'paint' action: the percentage of a 16-cell wall painted, in
    /// steps of 6.25 %, 14-18 s at 30 Hz. Files `paint_<i>.csv` with
    /// `t,painted_pct`.
    Paint(DemosArgs),
}

#[derive(Args)]
struct DemosArgs {
    /// Number of repetitions [default: 7 for clean, 4 for paint].
    #[arg(long)]
    repetitions: Option<usize>,
    /// Seed: the same seed gives the same files.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Tracking noise per axis, millimetres (clean only).
    #[arg(long, default_value_t = 5.0)]
    noise_mm: f64,
    /// Output directory (created if missing).
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Args)]
struct DemoArgs {
    /// Output directory for the report.
    #[arg(short, long, default_value = "cgda-demo")]
    output: PathBuf,
    /// Run a reduced grid (seconds instead of a minute).
    #[arg(long)]
    quick: bool,
}

#[derive(Subcommand)]
enum RobotCommand {
    /// Print the chain: joint names, types, axes, limits (degrees and
    /// radians) and speed limits.
    Info(RobotArgs),
    /// Forward kinematics of configurations read from a file.
    ///
    /// INPUT is a CSV with a header: an optional `t` column (seconds) and
    /// columns named after the chain's joints, in radians (metres for
    /// prismatic joints). Joints without a column are held at 0. A YARP
    /// log works too, with `--names` naming its value columns.
    ///
    /// OUTPUT gets `t` (when the input has it), the tool point `x,y,z` in
    /// metres in the base (world) frame, and the tip orientation as a unit
    /// quaternion `qx,qy,qz,qw` (qw ≥ 0).
    Fk(FkArgs),
}

#[derive(Args)]
struct RobotArgs {
    /// `teo` for the embedded TEO right arm, or the path of a URDF file.
    #[arg(long, default_value = "teo")]
    robot: String,
    /// Base link; its frame is the world. Default: TEO's `world`, or the
    /// URDF's root link.
    #[arg(long)]
    base: Option<String>,
    /// Tip link. Default: TEO's last wrist link, or the URDF's only leaf.
    #[arg(long)]
    tip: Option<String>,
    /// Tool point in the tip frame, metres, as `x,y,z`. Default: TEO's
    /// hand-held object (0,0.00892,-0.2672), or the tip origin for a URDF.
    #[arg(long, value_parser = parse_xyz, allow_hyphen_values = true)]
    tool: Option<[f64; 3]>,
}

#[derive(Args)]
struct FkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Configurations, one per row (see above).
    input: PathBuf,
    /// Where to write the poses (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// Joint names for a YARP log's value columns, comma-separated.
    #[arg(long, value_delimiter = ',')]
    names: Option<Vec<String>>,
}

fn parse_xyz(text: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{v}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    match values.as_slice() {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
        _ => Err(format!(
            "expected three finite numbers `x,y,z` in metres, got `{text}`"
        )),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            // Every library error is bad input (exit 2, like clap's usage
            // errors); the library has no other kind.
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Demo(args) => {
            demo(&args);
            Ok(())
        }
        Command::Robot(RobotCommand::Info(args)) => robot_info(&args),
        Command::Robot(RobotCommand::Fk(args)) => robot_fk(&args),
        Command::Generalize(args) => generalize(&args),
        Command::Demos(DemosCommand::Clean(args)) => {
            let options = demos_options(&args, 7);
            write_demos(&cgda::demos::clean(&options)?, &args.output)
        }
        Command::Demos(DemosCommand::Paint(args)) => {
            let options = demos_options(&args, 4);
            write_demos(&cgda::demos::paint(&options)?, &args.output)
        }
    }
}

fn demos_options(args: &DemosArgs, repetitions: usize) -> cgda::demos::Options {
    cgda::demos::Options {
        repetitions: args.repetitions.unwrap_or(repetitions),
        seed: args.seed,
        noise_mm: args.noise_mm,
    }
}

fn write_demos(reps: &[TimeSeries], dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for rep in reps {
        rep.write_csv(&dir.join(rep.source()))?;
    }
    println!(
        "{} repetitions written to {} ({} samples each on average)",
        reps.len(),
        dir.display(),
        reps.iter().map(TimeSeries::len).sum::<usize>() / reps.len().max(1)
    );
    Ok(())
}

fn generalize(args: &GeneralizeArgs) -> Result<()> {
    let options = ReadOptions {
        names: args.names.clone(),
    };
    let columns = args.columns.as_deref().map(series::Column::parse_list);
    let reps = args
        .demos
        .iter()
        .map(|path| {
            let s = series::read(path, &options)?;
            Ok(match &columns {
                Some(c) => s.select(c)?,
                None => s,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let g = cgda::generalize::generalize(&reps, args.interval)?;
    let sampled = g.sample(args.samples)?;
    let svg = match &args.plot {
        Some(_) => Some(cgda::generalize::figure(&reps, &g, args.samples)?.to_svg()?),
        None => None,
    };
    // Everything is computed: now write, so bad input leaves no file.
    let sidecar = args.output.with_extension("json");
    sampled.write_csv(&args.output)?;
    cgda::output::write_atomic(&sidecar, g.to_json().as_bytes())?;
    if let (Some(path), Some(svg)) = (&args.plot, svg) {
        cgda::output::write_atomic(path, svg.as_bytes())?;
    }
    println!(
        "{} repetitions, D = {:.3} s, N = {} intervals of {:.3} s; {} features ({}) at {} samples -> {} (+ {})",
        reps.len(),
        g.duration_s,
        g.intervals,
        g.duration_s / g.intervals as f64,
        g.width(),
        g.features.join(","),
        args.samples,
        args.output.display(),
        sidecar.display()
    );
    Ok(())
}

fn demo(args: &DemoArgs) {
    println!(
        "cgda demo: not implemented yet.\n\
         When the pipeline stages land, this will synthesize 'clean' and 'paint' demonstrations,\n\
         generalize them, simulate a guided trajectory on TEO's right arm, extract primitives,\n\
         run SICS on both tasks and write a report to {}{}.\n\
         Available now: `cgda robot info` and `cgda robot fk` (see `cgda --help`).",
        args.output.display(),
        if args.quick { " (reduced grid)" } else { "" }
    );
}

fn load_chain(args: &RobotArgs) -> Result<Chain> {
    Ok(robot::load(
        &RobotSource::parse(&args.robot),
        args.base.as_deref(),
        args.tip.as_deref(),
        args.tool,
    )?)
}

fn robot_info(args: &RobotArgs) -> Result<()> {
    let chain = load_chain(args)?;
    println!(
        "robot `{}`: chain `{}` → `{}`, {} moving joints; tool point ({}, {}, {}) m in the tip frame",
        chain.robot,
        chain.base,
        chain.tip,
        chain.dof(),
        chain.tool[0],
        chain.tool[1],
        chain.tool[2]
    );
    println!(
        "{:<3} {:<24} {:<10} {:<22} {:>22} {:>22} {:>12}",
        "#", "joint", "type", "axis", "limits (deg or m)", "limits (rad or m)", "max speed"
    );
    for (i, j) in chain.joints.iter().enumerate() {
        let a = j.axis.vector();
        let (kind, scale, unit) = match j.kind {
            JointKind::Revolute => ("revolute", 1f64.to_degrees(), "deg/s"),
            JointKind::Continuous => ("continuous", 1f64.to_degrees(), "deg/s"),
            JointKind::Prismatic => ("prismatic", 1.0, "m/s"),
        };
        let limits = |s: f64| {
            if j.lower.is_finite() {
                format!("[{:.4}, {:.4}]", j.lower * s, j.upper * s)
            } else {
                "unlimited".into()
            }
        };
        println!(
            "{:<3} {:<24} {:<10} {:<22} {:>22} {:>22} {:>12}",
            i,
            j.name,
            kind,
            format!("({:.3}, {:.3}, {:.3})", a[0], a[1], a[2]),
            limits(scale),
            limits(1.0),
            if j.velocity.is_finite() {
                format!("{:.1} {unit}", j.velocity * scale)
            } else {
                "-".into()
            }
        );
    }
    Ok(())
}

fn robot_fk(args: &FkArgs) -> Result<()> {
    let chain = load_chain(&args.robot)?;
    let (times, configs) = read_configurations(&chain, &args.input, args.names.clone())?;
    let names: Vec<String> = ["x", "y", "z", "qx", "qy", "qz", "qw"]
        .map(String::from)
        .to_vec();
    let mut values = Vec::with_capacity(configs.len() * names.len());
    for q in &configs {
        let pose = kinematics::pose(&chain, q);
        values.extend(pose.position);
        values.extend(pose.quaternion());
    }
    let text = match times {
        Some(t) => TimeSeries::new(args.input.display().to_string(), names, t, values)?.to_csv(),
        None => Table::new(args.input.display().to_string(), names, values)?.to_csv(),
    };
    cgda::output::write_atomic(&args.output, text.as_bytes())?;
    println!(
        "{} poses written to {}",
        configs.len(),
        args.output.display()
    );
    Ok(())
}

type Configurations = (Option<Vec<f64>>, Vec<Vec<f64>>);

/// Reads configurations (rows named after joints) with optional times.
fn read_configurations(
    chain: &Chain,
    path: &Path,
    names: Option<Vec<String>>,
) -> Result<Configurations> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let source = path.display().to_string();
    let first_is_header = series::has_header(&text);
    let (times, columns, rows): (Option<Vec<f64>>, Vec<String>, Vec<Vec<f64>>) = if first_is_header
    {
        let table = series::parse_table(&text, &source)?;
        let times = match table.position("t") {
            Some(0) => Some(TimeSeries::from_table(table.clone())?.times().to_vec()),
            Some(_) => bail!("{source}: the `t` column must come first"),
            None => None,
        };
        let rows = (0..table.len()).map(|i| table.row(i).to_vec()).collect();
        (times, table.names().to_vec(), rows)
    } else {
        let s = series::parse(&text, &source, &ReadOptions { names })?;
        let rows = (0..s.len()).map(|i| s.row(i).to_vec()).collect();
        (Some(s.times().to_vec()), s.names().to_vec(), rows)
    };
    let mut map = Vec::new();
    for (c, name) in columns.iter().enumerate() {
        if name == "t" && first_is_header {
            continue;
        }
        map.push((c, chain.joint_index(name, &source)?));
    }
    if map.is_empty() {
        bail!(
            "{source}: no column is named after a joint of the chain ({})",
            chain.joint_names().collect::<Vec<_>>().join(", ")
        );
    }
    let configs = rows
        .iter()
        .map(|row| {
            let mut q = vec![0.0; chain.dof()];
            for &(c, j) in &map {
                q[j] = row[c];
            }
            q
        })
        .collect();
    Ok((times, configs))
}
