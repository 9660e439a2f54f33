//! What `cgda search` shows and writes: its progress bar, its table of
//! points, its figures and its files.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Result;

use super::search::SearchArgs;
use indicatif::{ProgressBar, ProgressStyle};

use cgda::figures;
use cgda::format::VersionedFile;
use cgda::output::Batch;
use cgda::pipeline::Run;
use cgda::scene::Scene;
use cgda::search::{Observer, Step};
use cgda::series::TimeSeries;
use cgda::task::{ScenePoints, Solution, Switch, TimedSolution};

/// A progress bar on stderr, hidden when that is not a terminal.
pub(crate) struct Progress {
    pub(crate) bar: ProgressBar,
    started: Instant,
    state: Mutex<(usize, usize, usize, u64)>, // point, depth, met, nodes
}

impl Progress {
    /// A bar whose length is set when the first point starts.
    pub(crate) fn new(quiet: bool) -> Self {
        let bar = if quiet || !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(0)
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
    fn point_started(&self, index: usize, count: usize) {
        self.bar.set_length(count as u64);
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

/// The result figure: the reference against the timed features.
pub(crate) fn result_figure(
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

pub(crate) fn print_summary(s: &Solution) {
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
            if s.parameters.timing == Switch::On {
                "on"
            } else {
                "off"
            }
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

/// Writes every output, all or nothing.
pub(crate) fn write_outputs(
    args: &SearchArgs,
    scene: &Scene,
    reference: &TimeSeries,
    run: &Run,
) -> Result<()> {
    let (timed, solution) = (&run.timed, &run.solution);
    let mut outputs = Batch::new();
    outputs.file(&args.output, solution.to_json());
    if let Some(path) = &args.joints {
        outputs.file(path, timed.joints.to_csv());
    }
    if let Some(path) = &args.features {
        outputs.file(path, timed.features.to_csv());
    }
    if let Some(r) = run.plain.as_ref() {
        if let Some(path) = &args.joints_raw {
            outputs.file(path, r.joints.to_csv());
        }
        if let Some(path) = &args.features_raw {
            outputs.file(path, r.features.to_csv());
        }
    }
    if let Some(path) = &args.plot {
        let figure = result_figure(scene, reference, &run.points, timed, solution)?;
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
