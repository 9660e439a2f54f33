//! The demo's report: figures, a results table (CSV, Markdown, HTML) and a
//! self-contained `report.html` with the SVGs inline.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use cgda::error::Result;
use cgda::figures;
use cgda::output::Batch;
use cgda::plot::Figure;
use cgda::scene::Scene;
use cgda::task::Demonstrations;

use super::demo::{Demo, RunResult};
use super::figures as choose;

/// Columns of `results.csv`.
pub(crate) const COLUMNS: [&str; 20] = [
    "task",
    "tau_s",
    "xi_rad",
    "primitives",
    "depth",
    "points_met",
    "points",
    "max_cost",
    "mean_cost",
    "cost_unit",
    "nodes",
    "seconds",
    "timed_s",
    "late_points",
    "peak_velocity_ratio",
    "peak_acceleration_ratio",
    "remeasure_differences",
    "worst_corridor_mm",
    "points_met_on_time",
    "time_in_search",
];

/// Points of `r` met and, timed, no later than one output sample after
/// their time.
pub(crate) fn met_on_time(r: &RunResult) -> usize {
    let tolerance = (1.0 + 1e-9) / r.timed.timed.rate_hz();
    r.timed
        .points
        .iter()
        .zip(&r.per_point)
        .filter(|(p, (met, ..))| *met && p.lateness_s <= tolerance)
        .count()
}

/// The unit of a scene's costs: the one its feature columns share (`mm`,
/// `%`), or empty.
fn cost_unit(scene: &Scene) -> &'static str {
    let mut units = scene
        .columns()
        .iter()
        .map(|c| cgda::series::unit(c).map(|u| u.1));
    match units.next().flatten() {
        Some(u) if units.all(|v| v == Some(u)) => u,
        _ => "",
    }
}

/// The results as CSV.
pub(crate) fn results_csv(demo: &Demo) -> String {
    let runs = &demo.runs;
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for r in runs {
        let t = r.timed.summary(&demo.tasks[r.task].scene);
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            demo.tasks[r.task].task.label,
            r.tau,
            r.xi,
            r.primitives,
            r.depth,
            r.met,
            r.points,
            r.max_cost,
            r.mean_cost,
            cost_unit(&demo.tasks[r.task].scene),
            r.nodes,
            r.seconds,
            t.duration_s,
            t.late_points,
            t.peak_velocity_ratio,
            t.peak_acceleration_ratio,
            t.remeasure_differences,
            super::corridor::worst(r).map_or_else(String::new, |c| c.to_string()),
            met_on_time(r),
            r.timing
        );
    }
    out
}

/// The results as a Markdown (and plain-text) table.
pub(crate) fn results_table(demo: &Demo) -> String {
    let runs: &[RunResult] = &demo.runs;
    let mut out = String::from(
        "| task  | time    | τ (s) | ξ (rad) | primitives | d | on time | met     | max cost   | mean cost  | nodes     | seconds | timed (s) | late |\n\
         |-------|---------|-------|---------|------------|---|---------|---------|------------|------------|-----------|---------|-----------|------|\n",
    );
    for r in runs {
        let t = r.timed.summary(&demo.tasks[r.task].scene);
        let _ = writeln!(
            out,
            "| {:<5} | {:<7} | {:>5} | {:>7.3} | {:>10} | {} | {:>3}/{:<3} | {:>3}/{:<3} | {:>7.2} {:<2} | {:>7.2} {:<2} | {:>9} | {:>7.3} | {:>9.2} | {:>4} |",
            demo.tasks[r.task].task.label,
            if r.timing { "in" } else { "ignored" },
            r.tau,
            r.xi,
            r.primitives,
            r.depth,
            met_on_time(r),
            r.points,
            r.met,
            r.points,
            r.max_cost,
            cost_unit(&demo.tasks[r.task].scene),
            r.mean_cost,
            cost_unit(&demo.tasks[r.task].scene),
            r.nodes,
            r.seconds,
            t.duration_s,
            t.late_points,
        );
    }
    out
}

/// The figures of the report: (file name, caption, figure).
fn figures(demo: &Demo) -> Result<Vec<(String, String, Figure)>> {
    let mut out = Vec::new();
    for data in &demo.tasks {
        let caption = format!(
            "Generalization of the {} demonstrations: each repetition against rescaled time, the interval averages, and the linear-RBF trajectory.",
            data.task.label
        );
        out.push((
            format!("generalize_{}.svg", data.task.label),
            caption,
            figures::generalization(
                &data.repetitions,
                &data.generalization,
                data.task.generalize.samples,
            )?,
        ));
    }
    out.push((
        "guided.svg".into(),
        "Simulated guided trajectory (the paper's Fig. 2).".into(),
        figures::guided(&demo.guided),
    ));
    out.push((
        "sweep.svg".into(),
        "Primitives kept against ξ, per τ.".into(),
        choose::sweep(demo)?,
    ));
    out.push((
        "comparison.svg".into(),
        "Discrepancy J between two segments: the sum of the distances between time-aligned samples (the paper's Fig. 3).".into(),
        choose::comparison(demo),
    ));
    if let Some(lib) = demo.figure_library() {
        out.push((
            "primitives.svg".into(),
            format!(
                "The {} primitives at τ = {} s (the paper's Fig. 4).",
                lib.len(),
                lib.tau_s()
            ),
            figures::library(lib),
        ));
    }
    for (i, data) in demo.tasks.iter().enumerate() {
        let label = &data.task.label;
        let what = match data.task.demonstrations {
            Demonstrations::Circle { .. } => "the paper's Fig. 6",
            Demonstrations::Paint { .. } => "the paper's Fig. 7",
        };
        out.push((
            format!("{label}.svg"),
            format!(
                "{}: the reference and the trajectories achieved by several libraries ({what}), on the reference's clock: each run's path timed within the joint limits, its features measured on the timed trajectory; crosses at each point's arrival.",
                capitalized(label)
            ),
            choose::task(demo, i)?,
        ));
        if let Some(f) = choose::timing_of_best(demo, i) {
            out.push((
                format!("timing_{label}.svg"),
                format!(
                    "{}: joint speeds and accelerations of the best run's timed trajectory, with the limits (dotted).",
                    capitalized(label)
                ),
                f,
            ));
        }
    }
    let walls: Vec<usize> = (0..demo.tasks.len())
        .filter(|&i| has_wall(&demo.tasks[i].scene))
        .collect();
    for &i in &walls {
        if let Some(f) = choose::scene_after_best(demo, i) {
            let name = if walls.len() == 1 {
                "wall.svg".into()
            } else {
                format!("wall_{}.svg", demo.tasks[i].task.label)
            };
            out.push((
                name,
                "The wall after the best paint run, with the hand's path (the paper's Fig. 8)."
                    .into(),
                f,
            ));
        }
    }
    Ok(out)
}

/// Whether a scene has a quantized feature: a paint wall to draw.
fn has_wall(scene: &Scene) -> bool {
    scene.quanta().iter().any(Option::is_some)
}

fn capitalized(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A number as prose writes it: a true minus sign.
fn number(v: f64) -> String {
    v.to_string().replace('-', "−")
}

/// What a task's demonstrations are, in a sentence.
fn demonstrations_text(data: &cgda::task::Instance) -> String {
    let g = &data.generalization;
    let label = capitalized(&data.task.label);
    match data.task.demonstrations {
        Demonstrations::Circle {
            repetitions,
            noise_mm,
            center,
            radius,
            ..
        } => format!(
            "{label}: {repetitions} repetitions of one revolution of a {:.0} cm circle centred at ({}, {}, {}) m, 8–12 s at {} Hz, {} mm noise; generalized over D = {:.2} s in {} intervals.",
            200.0 * radius,
            number(center[0]),
            number(center[1]),
            number(center[2]),
            cgda::synthetic::TRACKER_RATE,
            number(noise_mm),
            g.duration_s(),
            g.intervals()
        ),
        Demonstrations::Paint { repetitions, .. } => {
            let quantum = data
                .scene
                .quanta()
                .into_iter()
                .flatten()
                .next()
                .unwrap_or(100.0);
            format!(
                "{label}: {repetitions} repetitions of the percentage of a {:.0}-cell wall painted, rising in steps of {quantum} %; D = {:.2} s, {} intervals.",
                100.0 / quantum,
                g.duration_s(),
                g.intervals()
            )
        }
    }
}

/// What a task's search was, in a sentence.
fn search_text(data: &cgda::task::Instance) -> String {
    let s = data.task.search;
    let unit = cost_unit(&data.scene);
    let points = data.points.times.len();
    let mut text = format!(
        "{}: ε = {} {unit}, {points} points",
        capitalized(&data.task.label),
        s.epsilon
    );
    if s.points.is_none() {
        text.push_str(" (one per second)");
    }
    if s.snap {
        text.push_str(
            ", targets snapped to whole cells (a target between two cell counts can never be met)",
        );
    }
    text.push('.');
    text
}

fn list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// The search section's text: every task's settings, the grid, the extra
/// runs and the total time.
fn search_section(demo: &Demo) -> String {
    let depths: Vec<String> = demo.grid.depths.iter().map(ToString::to_string).collect();
    let extra: Vec<String> = demo
        .tasks
        .iter()
        .filter(|t| {
            let p = t.task.primitives;
            !demo.grid.contains(p.tau_s, p.count, t.task.search.depth)
        })
        .map(|t| {
            format!(
                "{} also at d = {} with the {}-primitive τ = {} s library",
                t.task.label, t.task.search.depth, t.task.primitives.count, t.task.primitives.tau_s
            )
        })
        .collect();
    let mut search = format!(
        "SICS, incremental engine. {} Depths {}",
        demo.tasks
            .iter()
            .map(search_text)
            .collect::<Vec<_>>()
            .join(" "),
        list(&depths)
    );
    if !extra.is_empty() {
        let _ = write!(search, "; {}", extra.join("; "));
    }
    let _ = write!(
        search,
        ". Whole demo: {:.1} s{}.",
        demo.seconds,
        if demo.quick {
            " (the --quick grid)"
        } else {
            ""
        }
    );
    search
}

/// The text of each section: what was done, with which parameters.
fn sections(demo: &Demo) -> Vec<(&'static str, String, Vec<String>)> {
    let labels: Vec<&str> = demo.tasks.iter().map(|t| t.task.label.as_str()).collect();
    let libs: Vec<String> = demo
        .libraries
        .iter()
        .map(|l| {
            format!(
                "{} at τ = {} s (ξ = {:.3} rad)",
                l.len(),
                l.tau_s(),
                l.xi_rad()
            )
        })
        .collect();
    let robot = demo.tasks[0].scene.preset.map_or_else(
        || demo.tasks[0].scene.chain.robot().to_owned(),
        |p| p.description.to_owned(),
    );
    let search = search_section(demo);
    vec![
        (
            "Demonstrations",
            format!(
                "Synthetic demonstrations stand in for a Kinect tracking a coloured marker (the reference recordings are not public). {}",
                demo.tasks
                    .iter()
                    .map(demonstrations_text)
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
            labels
                .iter()
                .map(|l| format!("generalize_{l}.svg"))
                .collect(),
        ),
        (
            "Guided trajectory",
            format!(
                "A simulated person moves {} of {robot} for {:.0} s at {} Hz: random via-points in front of the robot joined by minimum-jerk segments, within the joint limits and under {:.0} % of each joint's speed limit.",
                demo.guided.joints.join(", "),
                demo.guided.duration(),
                demo.guided.rate,
                100.0 * demo.guide.speed_fraction
            ),
            vec!["guided.svg".into()],
        ),
        (
            "Primitives",
            format!(
                "The guided trajectory is cut into τ-second relative segments; a segment is kept when its discrepancy J to every kept primitive is at least ξ, with ξ chosen exactly for each count. Libraries: {}.",
                libs.join("; ")
            ),
            vec![
                "sweep.svg".into(),
                "comparison.svg".into(),
                "primitives.svg".into(),
            ],
        ),
        (
            "Search",
            search,
            labels
                .iter()
                .map(|l| format!("{l}.svg"))
                .chain(["wall.svg".into()])
                .chain(labels.iter().map(|l| format!("wall_{l}.svg")))
                .collect(),
        ),
        (
            "Timing",
            timing_section(demo),
            labels.iter().map(|l| format!("timing_{l}.svg")).collect(),
        ),
        ("Robustness", super::robustness::section(demo), Vec::new()),
    ]
}

/// What timing did to each task's best run.
fn timing_section(demo: &Demo) -> String {
    let mut text = String::from(
        "Each run's path (the plain concatenation of its primitives, on the robot's own clock) is re-timed on the reference's clock: a monotone cubic through every sample, time-scaled under the joints' speed and acceleration limits so that each point's configuration is reached at its time, or as soon as the limits allow (then it is late). The features are measured again on the timed trajectory.",
    );
    for (i, data) in demo.tasks.iter().enumerate() {
        let Some(best) = demo.best(i) else { continue };
        let t = best.timed.summary(&data.scene);
        let _ = write!(
            text,
            " {}: the best run (τ = {} s, {} primitives, d = {}, {}/{} met) lasts {:.2} s on its own clock and {:.2} s timed at {} Hz, for a {:.2} s reference; peak speed {:.1} % and acceleration {:.1} % of the limits (acceleration: {}); {} of {} points late{}; the re-measured features {}.",
            capitalized(&data.task.label),
            best.tau,
            best.primitives,
            best.depth,
            best.met,
            best.points,
            best.execution
                .as_ref()
                .map_or(0.0, |e| e.joints.times()[e.joints.len() - 1]),
            t.duration_s,
            t.rate_hz,
            data.points.times.last().copied().unwrap_or(0.0),
            100.0 * t.peak_velocity_ratio,
            100.0 * t.peak_acceleration_ratio,
            t.acceleration_sources(),
            t.late_points,
            best.points,
            if t.late_points > 0 {
                format!(", the latest by {:.2} s", t.max_lateness_s)
            } else {
                String::new()
            },
            if t.remeasure_differences == 0 && t.same_order {
                "agree with the search's at every point".to_owned()
            } else {
                format!("differ at {} points", t.remeasure_differences)
            }
        );
    }
    for (i, data) in demo.tasks.iter().enumerate() {
        let (Some(on), Some(off)) = (demo.timed_run(i), demo.own_setting(i)) else {
            continue;
        };
        let _ = write!(
            text,
            " {} at its own setting ({} primitives, d = {}): {}/{} points met on time with time in the search (`cgda search`'s default), against {}/{} with time ignored (the paper's search, {}/{} met late or not){}.",
            capitalized(&data.task.label),
            on.primitives,
            on.depth,
            met_on_time(on),
            on.points,
            met_on_time(off),
            off.points,
            off.met,
            off.points,
            if met_on_time(on) == on.points {
                ""
            } else {
                "; README, \"On the reference's clock\", measures what bounds it"
            }
        );
    }
    text
}

/// Writes every figure, `results.csv`, `report.md` and `report.html` into
/// `dir` (created if missing), all or nothing; returns the files written.
///
/// # Errors
/// [`cgda::Error::Io`] if the directory or a file cannot be written;
/// then no file of the report is created or changed.
pub(crate) fn write(demo: &Demo, dir: &Path) -> Result<Vec<PathBuf>> {
    let figures = figures(demo)?;
    let mut outputs = Batch::new();
    outputs.dir(dir);
    let mut svgs = Vec::new();
    for (name, caption, figure) in &figures {
        let svg = figure.to_svg()?;
        outputs.file(dir.join(name), svg.as_bytes());
        svgs.push((name.clone(), caption.clone(), svg));
    }
    outputs.file(dir.join("results.csv"), results_csv(demo));

    let table = results_table(demo);
    let mut md = String::from("# cgda demo: both reference experiments\n\n");
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cgda demo</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}figure{margin:1.5em 0}figcaption{font-size:.9em;color:#555}svg{max-width:100%;height:auto}table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}td:first-child{text-align:left}</style></head><body>\n<h1>cgda demo: both reference experiments</h1>\n",
    );
    for (title, text, files) in sections(demo) {
        let _ = write!(md, "## {title}\n\n{text}\n\n");
        let _ = writeln!(html, "<h2>{title}</h2>\n<p>{}</p>", escape(&text));
        for (name, caption, svg) in svgs.iter().filter(|(n, _, _)| files.contains(n)) {
            let _ = write!(md, "![{caption}]({name})\n\n");
            let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
            let _ = writeln!(
                html,
                "<figure>{body}<figcaption>{}</figcaption></figure>",
                escape(caption)
            );
        }
    }
    let (corridor_md, corridor_html) = super::corridor::section(demo);
    md.push_str(&corridor_md);
    html.push_str(&corridor_html);
    let replays = super::replays::pages(demo);
    let (replay_md, replay_html) = super::replays::section(&replays);
    md.push_str(&replay_md);
    html.push_str(&replay_html);
    for (name, page) in replays {
        outputs.file(dir.join(name), page);
    }
    let units: Vec<String> = demo
        .tasks
        .iter()
        .map(|t| format!("in {} for {}", cost_unit(&t.scene), t.task.label))
        .collect();
    let units = list(&units);
    let _ = write!(md, "## Results\n\nCosts are {units}.\n\n{table}");
    let _ = write!(
        html,
        "<h2>Results</h2>\n<p>One row per search. Costs are {}; a point is met when its cost is below ε.</p>\n<table><tr>",
        escape(&units)
    );
    for c in [
        "task",
        "time",
        "τ (s)",
        "ξ (rad)",
        "primitives",
        "d",
        "on time",
        "met",
        "points",
        "max cost",
        "mean cost",
        "nodes",
        "seconds",
    ] {
        let _ = write!(html, "<th>{c}</th>");
    }
    html.push_str("</tr>\n");
    for r in &demo.runs {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2} {u}</td><td>{:.2} {u}</td><td>{}</td><td>{:.3}</td></tr>",
            demo.tasks[r.task].task.label,
            if r.timing { "in" } else { "ignored" },
            r.tau,
            r.xi,
            r.primitives,
            r.depth,
            met_on_time(r),
            r.met,
            r.points,
            r.max_cost,
            r.mean_cost,
            r.nodes,
            r.seconds,
            u = cost_unit(&demo.tasks[r.task].scene)
        );
    }
    html.push_str("</table>\n</body></html>\n");
    outputs.file(dir.join("report.md"), md);
    outputs.file(dir.join("report.html"), html);
    let written = outputs.paths().map(Path::to_owned).collect();
    crate::cli::commit(outputs)?;
    Ok(written)
}
