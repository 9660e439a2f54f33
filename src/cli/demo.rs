//! `cgda demo`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;

/// Reproduce both reference experiments end to end on the embedded tasks
/// (`teo-clean`, `teo-paint`) and write a report.
///
/// For each task, synthesizes its demonstrations (clean: a 30 cm circle;
/// paint: a 4×4 wall) and generalizes them; simulates the tasks' guided
/// motion of TEO's right arm; extracts primitive libraries at τ = 0.5 s
/// and 1 s; runs SICS on every task for each library and depth, and at
/// each task's own setting; and writes DIR/report.html (figures inline),
/// DIR/report.md, DIR/results.csv and the figures as SVG.
#[derive(Args)]
pub(crate) struct DemoArgs {
    /// Output directory for the report.
    #[arg(short, long, default_value = "cgda-demo")]
    output: PathBuf,
    /// Run a reduced grid (a few seconds instead of about a minute).
    #[arg(long)]
    quick: bool,
}

pub(crate) fn demo(args: &DemoArgs) -> Result<()> {
    let started = Instant::now();
    let demo = crate::app::demo::run(args.quick, &mut |line| {
        println!("[{:>6.2} s] {line}", started.elapsed().as_secs_f64());
    })?;
    let written = crate::app::report::write(&demo, &args.output)?;
    println!();
    print!("{}", crate::app::report::results_table(&demo));
    println!();
    println!(
        "{} files written to {} in {:.1} s; open {} in a browser.",
        written.len(),
        args.output.display(),
        started.elapsed().as_secs_f64(),
        args.output.join("report.html").display()
    );
    Ok(())
}
