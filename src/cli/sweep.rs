//! `cgda sweep` and `cgda sweep merge`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use cgda::sweep::{self, Grid, Record, Shard, results};

use super::check_outputs;
use super::interrupt_flag;

/// The most worker threads `--threads` accepts, as for `cgda search`.
const MAX_THREADS: u64 = 1024;

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The grid (TOML): guided sources, τ, library sizes, engines, tasks
    /// and depths (see the README's "Sweeps").
    #[arg(required = true)]
    grid: Option<PathBuf>,
    /// The results (CSV), one row per run. Rows already there are kept
    /// and their runs skipped: run the same command again to resume.
    #[arg(short, long, required = true)]
    output: Option<PathBuf>,
    /// Run part I of N (0 ≤ I < N): the runs whose id modulo N is I, e.g.
    /// `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`; join the
    /// parts with `cgda sweep merge`.
    #[arg(long, value_name = "I/N", value_parser = shard)]
    shard: Option<Shard>,
    /// Also draw the runs meeting every point against the primitive count,
    /// per task and engine (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Worker threads, 1 to 1024 [default: all cores]; results do not
    /// depend on it (but `applied` and `seconds` do), and with 1 the
    /// `seconds` column is one core's time.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_THREADS))]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Join the results of a sweep's shards into the file one run of the
    /// whole grid writes: the same header, every run once, in run order.
    ///
    /// Refuses parts of different grids, a run whose rows in two parts
    /// differ (apart from `applied` and `seconds`), and runs in no part
    /// (naming them).
    Merge(MergeArgs),
}

#[derive(Args)]
struct MergeArgs {
    /// The parts (CSV, from `cgda sweep --shard`).
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// The merged results (CSV).
    #[arg(short, long)]
    output: PathBuf,
    /// Also draw the runs meeting every point against the primitive count
    /// (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
}

fn shard(text: &str) -> std::result::Result<Shard, String> {
    Shard::parse(text).map_err(|e| e.to_string())
}

/// The success figure of `records`, as SVG.
fn plot(records: &[Record], name: &str) -> Result<Vec<u8>> {
    let title = format!("Runs meeting every point: {name}");
    let figure = cgda::figures::success_rate(&sweep::summarize(records), &title);
    Ok(figure.to_svg()?.into_bytes())
}

fn print_summary(records: &[Record]) {
    print!("{}", results::summary_table(&sweep::summarize(records)));
}

/// Runs `cgda sweep`; `Ok(true)` when Ctrl-C cut it short (exit status
/// 130, the rows done kept).
pub(crate) fn run(args: &SweepArgs) -> Result<bool> {
    if let Some(SweepCommand::Merge(m)) = &args.command {
        merge(m)?;
        return Ok(false);
    }
    let (Some(grid_path), Some(output)) = (&args.grid, &args.output) else {
        anyhow::bail!("give a grid and -o (clap requires them)");
    };
    check_outputs(
        &[("-o", Some(output)), ("--plot", args.plot.as_deref())],
        &[("the grid", Some(grid_path))],
    )?;
    let grid = Grid::load(grid_path)?;
    // Every file the grid reads, before any run: no output may be one.
    let read: Vec<(&str, Option<&Path>)> = grid
        .inputs()
        .into_iter()
        .map(|p| ("a file the grid reads", Some(p)))
        .collect();
    check_outputs(
        &[("-o", Some(output)), ("--plot", args.plot.as_deref())],
        &read,
    )?;
    for path in std::iter::once(output.as_path()).chain(args.plot.as_deref()) {
        check_folder(path)?;
    }
    let shard = args.shard.unwrap_or(Shard::ALL);
    let threads = args.threads.unwrap_or_else(rayon::current_num_threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;
    // The ids i < n with i mod count = index, counted without listing them.
    let in_shard = (grid.run_count() + shard.count - 1 - shard.index) / shard.count;
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(in_shard as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} run {pos}/{len}: {msg} [{elapsed}, {eta} left]")
            .expect("valid template"),
    );
    let stop = interrupt_flag();
    if stop.load(std::sync::atomic::Ordering::Relaxed) {
        // Ctrl-C while the grid was read: nothing was run or written.
        eprintln!(
            "interrupted before any run; {} was not changed",
            output.display()
        );
        return Ok(true);
    }
    let started = Instant::now();
    let met = std::sync::atomic::AtomicUsize::new(0);
    let done = pool.install(|| {
        sweep::run(&grid, output, shard, &stop, &|record, n, to_do| {
            let m = met.fetch_add(
                usize::from(record.all_met),
                std::sync::atomic::Ordering::Relaxed,
            ) + usize::from(record.all_met);
            bar.set_length(to_do as u64);
            bar.set_position(n as u64);
            bar.set_message(format!("{m} met every point"));
        })
    });
    bar.finish_and_clear();
    let done = done?;
    for note in &done.notes {
        eprintln!("note: {note}");
    }
    if done.interrupted {
        eprintln!(
            "interrupted: {} of the {} runs{} are in {}; run the same command again to resume",
            done.skipped + done.ran,
            done.shard_runs,
            shard_text(shard),
            output.display()
        );
        return Ok(true);
    }
    if let Some(path) = &args.plot {
        super::write_file(path, plot(&done.records, &grid_name(grid_path))?)?;
    }
    print_summary(&done.records);
    println!(
        "{} runs{} in {:.1} s with {threads} threads ({} already in the file, skipped) -> {}",
        done.ran,
        shard_text(shard),
        started.elapsed().as_secs_f64(),
        done.skipped,
        output.display()
    );
    Ok(false)
}

/// Refuses, before any run, an output whose folder does not exist (it
/// would fail only once the runs are done, or at the first row).
fn check_folder(path: &Path) -> Result<()> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if folder.is_dir() {
        return Ok(());
    }
    Err(cgda::Error::Io {
        path: path.to_owned(),
        source: std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!(
                "its folder {} does not exist; create it first",
                folder.display()
            ),
        ),
    }
    .into())
}

fn shard_text(shard: Shard) -> String {
    if shard == Shard::ALL {
        String::new()
    } else {
        format!(" of shard {}/{}", shard.index, shard.count)
    }
}

fn grid_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn merge(args: &MergeArgs) -> Result<()> {
    let inputs: Vec<(&str, Option<&Path>)> = args
        .parts
        .iter()
        .map(|p| ("a part", Some(p.as_path())))
        .collect();
    check_outputs(
        &[("-o", Some(&args.output)), ("--plot", args.plot.as_deref())],
        &inputs,
    )?;
    let records = results::merge(&args.parts)?;
    let mut outputs = cgda::output::Batch::new();
    outputs.file(&args.output, results::to_csv(&records));
    if let Some(path) = &args.plot {
        outputs.file(path, plot(&records, &grid_name(&args.output))?);
    }
    super::commit(outputs)?;
    print_summary(&records);
    println!(
        "{} runs from {} parts -> {}",
        records.len(),
        args.parts.len(),
        args.output.display()
    );
    Ok(())
}
