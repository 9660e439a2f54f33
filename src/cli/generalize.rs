//! `cgda generalize` and `cgda demos`.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Subcommand};

use cgda::format::VersionedFile;
use cgda::generalize::Ends;
use cgda::output::Batch;
use cgda::series::{self, ReadOptions, Stillness, TimeSeries, Units};
use cgda::task::{Demonstrations, Task};

use super::check_outputs;

#[derive(Args)]
pub(crate) struct GeneralizeArgs {
    /// One file per repetition.
    #[arg(required = true)]
    pub(crate) demos: Vec<PathBuf>,
    /// Feature columns to use, by name or 0-based index (0 = first column
    /// after time), comma-separated. Names are matched after `--units`
    /// converts them: `--units mm --columns x_mm` picks a file's `x_m`.
    /// Default: all.
    #[arg(long)]
    pub(crate) columns: Option<String>,
    /// Names for the value columns of YARP logs, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub(crate) names: Option<Vec<String>>,
    /// Convert columns on read to these units, by their name's suffix:
    /// `--units mm` reads `x_m` (metres) as `x_mm`, values × 1000, and
    /// `x_cm` × 10; lengths m, cm, mm and angles rad, deg (`--units
    /// mm,deg`). Other columns are left as they are.
    #[arg(long)]
    pub(crate) units: Option<String>,
    /// Drop each repetition's leading and trailing stillness before time
    /// rescaling: the samples before the first (after the last) whose
    /// features differ from the first (last) sample's by more than this
    /// threshold, the Euclidean norm over the feature columns, given with
    /// their unit (`2mm`, `0.5pct`). Prints the seconds dropped per file.
    /// A step-shaped feature (a paint wall's percentage) is still between
    /// its steps, so trimming drops the first and the last step whatever
    /// the threshold, and the reference never asks for the whole wall:
    /// trim such recordings by time instead (cut the files).
    #[arg(long, value_name = "THRESHOLD")]
    pub(crate) trim_idle: Option<String>,
    /// Temporal interval length, seconds of the mean duration.
    #[arg(long, default_value_t = 1.0)]
    pub(crate) interval: f64,
    /// Samples of the generalized trajectory over [0, D], ends included.
    #[arg(long, default_value_t = 200)]
    pub(crate) samples: usize,
    /// Outside the first and last interval nodes (the first and last half
    /// interval): `extrapolate`, the linear RBF's own continuation (the
    /// paper's, SciPy's), or `hold`, the end nodes' values.
    #[arg(long, value_enum, default_value_t = EndsArg::Extrapolate)]
    pub(crate) ends: EndsArg,
    /// Warn when a sample of the result lies farther than this, in the
    /// features' units (the Euclidean norm over them), from every point
    /// of every repetition: a target no demonstration came near. Give the task's ε (`20` for clean's mm, `0.1` for
    /// paint's %).
    #[arg(long, value_name = "DISTANCE")]
    pub(crate) warn_distance: Option<f64>,
    /// The generalized trajectory (CSV).
    #[arg(short, long)]
    pub(crate) output: PathBuf,
    /// Also draw the repetitions, interval averages and result (SVG).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
}

/// `--ends`.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum EndsArg {
    /// The linear RBF's linear extrapolation (the paper's, SciPy's).
    Extrapolate,
    /// The end nodes' values held to 0 and D.
    Hold,
}

impl From<EndsArg> for Ends {
    fn from(e: EndsArg) -> Self {
        match e {
            EndsArg::Extrapolate => Self::Extrapolate,
            EndsArg::Hold => Self::Hold,
        }
    }
}

#[derive(Subcommand)]
pub(crate) enum DemosCommand {
    /// The 'clean' action of the `teo-clean` task: once round a 30 cm
    /// horizontal circle centred at (0.5, -0.35, 0.35) m, 8-12 s per
    /// repetition at 30 Hz, or the circle --center, --radius, --normal and
    /// --duration-s give. Files `clean_<i>.csv` with `t,x_mm,y_mm,z_mm`.
    Clean(DemosArgs),
    /// The 'paint' action of the `teo-paint` task: the percentage of a
    /// 16-cell wall painted, in steps of 6.25 %, 14-18 s at 30 Hz. Files
    /// `paint_<i>.csv` with `t,painted_pct`. For another wall, `demos task`
    /// with a task whose scene has it (the cell count is the scene's rows
    /// × columns).
    Paint(DemosArgs),
    /// The demonstrations a task file describes (`[demonstrations]`).
    Task {
        /// `teo-clean`, `teo-paint`, or a task TOML file.
        task: String,
        #[command(flatten)]
        args: DemosArgs,
    },
}

#[derive(Args)]
pub(crate) struct DemosArgs {
    /// Number of repetitions [default: the task's; 7 for clean, 4 for paint].
    #[arg(long)]
    pub(crate) repetitions: Option<usize>,
    /// Seed: the same seed gives the same files [default: the task's, 1].
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Tracking noise per axis, millimetres (circle only) [default: the
    /// task's, 5].
    #[arg(long)]
    pub(crate) noise_mm: Option<f64>,
    /// The circle's centre, metres, world frame, `x,y,z` (circle only)
    /// [default: the task's; (0.5, -0.35, 0.35) for clean].
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub(crate) center: Option<Vec<f64>>,
    /// The circle's radius, metres (circle only) [default: the task's;
    /// 0.15 for clean].
    #[arg(long)]
    pub(crate) radius: Option<f64>,
    /// The normal of the circle's plane, `x,y,z` (circle only) [default:
    /// the task's; 0,0,1, a horizontal circle].
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub(crate) normal: Option<Vec<f64>>,
    /// Shortest and longest repetition, seconds, `lo,hi` (circle only)
    /// [default: the task's; 8,12].
    #[arg(long, value_delimiter = ',', num_args = 1)]
    pub(crate) duration_s: Option<Vec<f64>>,
    /// Output directory (created if missing).
    #[arg(short, long)]
    pub(crate) output: PathBuf,
}

/// `values` as `N` numbers, or an error naming `flag`.
fn exactly<const N: usize>(values: Option<&Vec<f64>>, flag: &str) -> Result<Option<[f64; N]>> {
    values
        .map(|v| {
            <[f64; N]>::try_from(v.as_slice()).map_err(|_| {
                anyhow::anyhow!("{flag}: needs {N} comma-separated numbers, got {}", v.len())
            })
        })
        .transpose()
}

/// Synthesizes `task`'s demonstrations, with the options given, into the
/// output directory.
pub(crate) fn demos(task: &str, args: &DemosArgs) -> Result<()> {
    let mut task = Task::load(task)?;
    match &mut task.demonstrations {
        Demonstrations::Circle {
            repetitions,
            seed,
            noise_mm,
            center,
            radius,
            normal,
            duration_s,
        } => {
            *repetitions = args.repetitions.unwrap_or(*repetitions);
            *seed = args.seed.unwrap_or(*seed);
            *noise_mm = args.noise_mm.unwrap_or(*noise_mm);
            *center = exactly(args.center.as_ref(), "--center")?.unwrap_or(*center);
            *radius = args.radius.unwrap_or(*radius);
            *normal = exactly(args.normal.as_ref(), "--normal")?.unwrap_or(*normal);
            *duration_s = exactly(args.duration_s.as_ref(), "--duration-s")?.unwrap_or(*duration_s);
        }
        Demonstrations::Paint { .. }
            if args.center.is_some()
                || args.radius.is_some()
                || args.normal.is_some()
                || args.duration_s.is_some() =>
        {
            anyhow::bail!(
                "--center, --radius, --normal and --duration-s set a circle; this task's demonstrations paint a wall (its size comes from the scene)"
            );
        }
        Demonstrations::Paint { repetitions, seed } => {
            *repetitions = args.repetitions.unwrap_or(*repetitions);
            *seed = args.seed.unwrap_or(*seed);
        }
    }
    let scene = task.load_scene()?;
    write_demos(&task.synthesize(&scene)?, &args.output, &task, &scene)
}

/// Writes the repetitions into `dir` (created if missing), all or nothing.
fn write_demos(
    reps: &[TimeSeries],
    dir: &Path,
    task: &Task,
    scene: &cgda::scene::Scene,
) -> Result<()> {
    let paths: Vec<PathBuf> = reps.iter().map(|rep| dir.join(rep.source())).collect();
    // The names are the task's; none may be the task, its scene or the
    // scene's URDF.
    super::check_read_through(
        &paths
            .iter()
            .map(|p| ("a demonstration written to -o", Some(p.as_path())))
            .collect::<Vec<_>>(),
        Some(task),
        scene,
    )?;
    let mut outputs = Batch::new();
    outputs.dir(dir);
    for (rep, path) in reps.iter().zip(&paths) {
        outputs.file(path, rep.to_csv());
    }
    super::commit(outputs)?;
    println!(
        "{} repetitions written to {} ({} samples each on average)",
        reps.len(),
        dir.display(),
        reps.iter().map(TimeSeries::len).sum::<usize>() / reps.len().max(1)
    );
    Ok(())
}

/// `--warn-distance`: warns when the result strays farther from every
/// repetition.
fn warn_far(
    args: &GeneralizeArgs,
    g: &cgda::generalize::Generalization,
    reps: &[TimeSeries],
) -> Result<()> {
    let Some(limit) = args.warn_distance else {
        return Ok(());
    };
    let far = g.farthest(reps, args.samples)?;
    if far.distance > limit {
        eprintln!(
            "warning: at t = {:.3} s the result lies {:.4} from every repetition, more than --warn-distance {limit}{}",
            far.time_s,
            far.distance,
            if args.ends == EndsArg::Extrapolate {
                "; --ends hold keeps the end nodes' values instead of extrapolating past them"
            } else {
                ""
            }
        );
    }
    Ok(())
}

pub(crate) fn generalize(args: &GeneralizeArgs) -> Result<()> {
    let sidecar = args.output.with_extension("json");
    check_outputs(
        &[
            ("-o", Some(&args.output)),
            ("the sidecar of -o", Some(&sidecar)),
            ("--plot", args.plot.as_deref()),
        ],
        &args
            .demos
            .iter()
            .map(|d| ("a demonstration", Some(d.as_path())))
            .collect::<Vec<_>>(),
    )?;
    let options = ReadOptions {
        names: args.names.clone(),
    };
    let columns = args.columns.as_deref().map(series::Column::parse_list);
    let units = args.units.as_deref().map(Units::parse).transpose()?;
    let still = args
        .trim_idle
        .as_deref()
        .map(Stillness::parse)
        .transpose()?;
    let mut reps = args
        .demos
        .iter()
        .map(|path| {
            let mut s = series::read(path, &options)?;
            if let Some(units) = &units {
                s = units.convert(&s)?;
            }
            Ok(match &columns {
                Some(c) => s.select(c)?,
                None => s,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    // Copies and gaps are looked for in the files as read; durations in
    // what is generalized (after trimming).
    let mut warnings = series::identical(&reps);
    warnings.extend(reps.iter().flat_map(series::time_jumps));
    warnings.extend(series::clocks(&reps));
    warnings.extend(reps.iter().flat_map(series::rotation_flips));
    if let Some(still) = &still {
        let trimmed = reps
            .iter()
            .map(|rep| series::trim_idle(rep, still))
            .collect::<cgda::Result<Vec<_>>>()?;
        for t in &trimmed {
            println!(
                "{}: idle trimmed (changes under {still}): {:.2} s at the start, {:.2} s at the end, {:.2} s kept",
                t.series.source(),
                t.lead_s,
                t.tail_s,
                t.series.times()[t.series.len() - 1] - t.series.times()[0]
            );
        }
        reps = trimmed.into_iter().map(|t| t.series).collect();
    }
    warnings.extend(series::durations(&reps));
    for warning in warnings {
        eprintln!("warning: {warning}");
    }
    if let Some(d) = args.warn_distance
        && !(d.is_finite() && d > 0.0)
    {
        anyhow::bail!("--warn-distance: must be a positive distance, got {d}");
    }
    let g = cgda::generalize::generalize(&reps, args.interval)?.with_ends(args.ends.into());
    let sampled = g.sample(args.samples)?;
    warn_far(args, &g, &reps)?;
    // Everything is computed: now write, all or nothing.
    let mut outputs = Batch::new();
    outputs.file(&args.output, sampled.to_csv());
    outputs.file(&sidecar, g.to_json());
    if let Some(path) = &args.plot {
        let figure = cgda::figures::generalization(&reps, &g, args.samples)?;
        outputs.file(path, figure.to_svg()?);
    }
    super::commit(outputs)?;
    println!(
        "{} repetitions, D = {:.3} s, N = {} intervals of {:.3} s; {} features ({}) at {} samples, ends {} -> {} (+ {})",
        reps.len(),
        g.duration_s(),
        g.intervals(),
        g.duration_s() / g.intervals() as f64,
        g.width(),
        g.features().join(","),
        args.samples,
        g.ends().name(),
        args.output.display(),
        sidecar.display()
    );
    Ok(())
}
