//! `cgda replay`: the timed trajectory as an animated HTML page.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use cgda::export::{PointTarget, Track, replay};
use cgda::output::Batch;

use super::retime::{Loaded, SolutionArgs};

/// `cgda replay`'s arguments (the help text is on the subcommand).
#[derive(Args)]
pub(crate) struct ReplayArgs {
    #[command(flatten)]
    input: SolutionArgs,
    /// The page (HTML).
    #[arg(short, long)]
    output: PathBuf,
    /// Frames per second the trajectory is decimated to.
    #[arg(long, default_value_t = 25.0)]
    fps: f64,
    /// Also print, as one JSON line, what the page shows at this time
    /// (seconds): its frame, the frame's time and the painted cells, as
    /// the page's `#state` element says when opened at `#t=SECONDS`.
    #[arg(long, value_name = "SECONDS")]
    state_at: Option<f64>,
}

pub(crate) fn run(args: &ReplayArgs) -> Result<()> {
    if !(args.fps.is_finite() && args.fps > 0.0) {
        anyhow::bail!(
            "--fps: {} is not a frame rate; give a positive number",
            args.fps
        );
    }
    if let Some(t) = args.state_at.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        anyhow::bail!("--state-at: {t} is not a time; give seconds, 0 or more");
    }
    let Loaded {
        scene,
        solution,
        timed,
        tau_s,
    } = args.input.load(&[("-o", Some(&args.output))])?;
    let options = replay::Options {
        title: format!(
            "{}: {} replayed (τ = {tau_s} s)",
            scene.name,
            args.input.solution.display()
        ),
        fps: args.fps,
    };
    let html = replay::to_html(
        &scene,
        &timed,
        &PointTarget::from_solution(&solution),
        &options,
    );
    let size = html.len();
    let mut outputs = Batch::new();
    outputs.file(&args.output, html);
    super::commit(outputs)?;
    let track = Track::new(&scene, &timed);
    let frames = replay::step(track.rate_hz, args.fps);
    println!(
        "{}: {size} bytes, {:.2} s at {} Hz shown every {frames} rows",
        args.output.display(),
        timed.timed.duration_s(),
        track.rate_hz
    );
    if let Some(t) = args.state_at {
        let (frame, time, painted) = replay::state_at(&track, args.fps, t);
        println!(
            "{}",
            serde_json::json!({"frame": frame, "time": time, "painted": painted})
        );
    }
    Ok(())
}
