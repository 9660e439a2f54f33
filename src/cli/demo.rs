//! `cgda demo`: the main job.

use std::path::PathBuf;

use clap::Args;

#[derive(Args)]
pub(crate) struct DemoArgs {
    /// Output directory for the report.
    #[arg(short, long, default_value = "cgda-demo")]
    pub(crate) output: PathBuf,
    /// Run a reduced grid (seconds instead of a minute).
    #[arg(long)]
    pub(crate) quick: bool,
}

pub(crate) fn demo(args: &DemoArgs) {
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
