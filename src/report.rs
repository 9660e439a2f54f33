//! The demo's report: figures, a results table (CSV, Markdown, HTML) and a
//! self-contained `report.html` with the SVGs inline.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::demo::{Demo, RunResult, Task};
use crate::error::{Error, Result};
use crate::figures;
use crate::output::write_atomic;
use crate::plot::Figure;

/// Columns of `results.csv`.
pub const COLUMNS: [&str; 12] = [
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
];

fn unit(task: Task) -> &'static str {
    match task {
        Task::Clean => "mm",
        Task::Paint => "%",
    }
}

/// The results as CSV.
#[must_use]
pub fn results_csv(runs: &[RunResult]) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for r in runs {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r.task.name(),
            r.tau,
            r.xi,
            r.primitives,
            r.depth,
            r.met,
            r.points,
            r.max_cost,
            r.mean_cost,
            unit(r.task),
            r.nodes,
            r.seconds
        );
    }
    out
}

/// The results as a Markdown (and plain-text) table.
#[must_use]
pub fn results_table(runs: &[RunResult]) -> String {
    let mut out = String::from(
        "| task  | τ (s) | ξ (rad) | primitives | d | met     | max cost   | mean cost  | nodes     | seconds |\n\
         |-------|-------|---------|------------|---|---------|------------|------------|-----------|---------|\n",
    );
    for r in runs {
        let _ = writeln!(
            out,
            "| {:<5} | {:>5} | {:>7.3} | {:>10} | {} | {:>3}/{:<3} | {:>7.2} {:<2} | {:>7.2} {:<2} | {:>9} | {:>7.3} |",
            r.task.name(),
            r.tau,
            r.xi,
            r.primitives,
            r.depth,
            r.met,
            r.points,
            r.max_cost,
            unit(r.task),
            r.mean_cost,
            unit(r.task),
            r.nodes,
            r.seconds
        );
    }
    out
}

/// The figures of the report: (file name, caption, figure).
fn figures(demo: &Demo) -> Result<Vec<(&'static str, String, Figure)>> {
    let mut out = Vec::new();
    for (task, data) in &demo.tasks {
        let name = match task {
            Task::Clean => "generalize_clean.svg",
            Task::Paint => "generalize_paint.svg",
        };
        let caption = format!(
            "Generalization of the {} demonstrations: each repetition against rescaled time, the interval averages, and the linear-RBF trajectory.",
            task.name()
        );
        out.push((
            name,
            caption,
            figures::generalization(&data.repetitions, &data.generalization, 200)?,
        ));
    }
    out.push((
        "guided.svg",
        "Simulated guided trajectory (the paper's Fig. 2).".into(),
        figures::guided(&demo.guided),
    ));
    out.push((
        "sweep.svg",
        "Primitives kept against ξ, per τ.".into(),
        demo.sweep_figure(),
    ));
    out.push((
        "comparison.svg",
        "Discrepancy J between two segments: the sum of the distances between time-aligned samples (the paper's Fig. 3).".into(),
        demo.comparison_figure(),
    ));
    if let Some(lib) = demo
        .libraries
        .iter()
        .find(|l| crate::demo::is_short(l.tau_s()) && l.len() == 15)
        .or(demo.libraries.first())
    {
        out.push((
            "primitives.svg",
            format!(
                "The {} primitives at τ = {} s (the paper's Fig. 4).",
                lib.len(),
                lib.tau_s()
            ),
            figures::library(lib),
        ));
    }
    out.push((
        "clean.svg",
        "Clean: the reference and the trajectories achieved by several libraries (the paper's Fig. 6).".into(),
        demo.task_figure(Task::Clean)?,
    ));
    out.push((
        "paint.svg",
        "Paint: the reference and the trajectories achieved by several libraries (the paper's Fig. 7).".into(),
        demo.task_figure(Task::Paint)?,
    ));
    if let Some(f) = demo.wall_figure() {
        out.push((
            "wall.svg",
            "The wall after the best paint run, with the hand's path (the paper's Fig. 8).".into(),
            f,
        ));
    }
    Ok(out)
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The text of each section: what was done, with which parameters.
fn sections(demo: &Demo) -> Vec<(&'static str, String, Vec<&'static str>)> {
    let clean = demo.task(Task::Clean);
    let paint = demo.task(Task::Paint);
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
    vec![
        (
            "Demonstrations",
            format!(
                "Synthetic demonstrations stand in for a Kinect tracking a coloured marker (the reference recordings are not public). Clean: {} repetitions of one revolution of a 30 cm circle centred at (0.5, −0.35, 0.35) m, 8–12 s at 30 Hz, 5 mm noise; generalized over D = {:.2} s in {} intervals. Paint: {} repetitions of the percentage of a 16-cell wall painted, rising in steps of 6.25 %; D = {:.2} s, {} intervals.",
                clean.repetitions.len(),
                clean.generalization.duration_s(),
                clean.generalization.intervals(),
                paint.repetitions.len(),
                paint.generalization.duration_s(),
                paint.generalization.intervals()
            ),
            vec!["generalize_clean.svg", "generalize_paint.svg"],
        ),
        (
            "Guided trajectory",
            format!(
                "A simulated person moves TEO's {} for {:.0} s at {} Hz: random via-points in front of the robot joined by minimum-jerk segments, within the joint limits and 30 deg/s.",
                demo.guided.joints.join(", "),
                demo.guided.duration(),
                demo.guided.rate
            ),
            vec!["guided.svg"],
        ),
        (
            "Primitives",
            format!(
                "The guided trajectory is cut into τ-second relative segments; a segment is kept when its discrepancy J to every kept primitive is at least ξ, with ξ chosen exactly for each count. Libraries: {}.",
                libs.join("; ")
            ),
            vec!["sweep.svg", "comparison.svg", "primitives.svg"],
        ),
        (
            "Search",
            format!(
                "SICS, incremental engine. Clean: ε = 20 mm, {} points (one per second). Paint: ε = 0.1 %, 16 points, targets snapped to whole cells (a target between two cell counts can never be met). Depths {}; clean also at d = 4 with the 20-primitive τ = 0.5 s library. Whole demo: {:.1} s{}.",
                clean.points.times.len(),
                if demo.quick { "2 and 3" } else { "1, 2 and 3" },
                demo.seconds,
                if demo.quick {
                    " (the --quick grid)"
                } else {
                    ""
                }
            ),
            vec!["clean.svg", "paint.svg", "wall.svg"],
        ),
    ]
}

/// Writes every figure, `results.csv`, `report.md` and `report.html` into
/// `dir` (created if missing); returns the files written.
///
/// # Errors
/// [`Error::Io`] if the directory cannot be written.
pub fn write(demo: &Demo, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let figures = figures(demo)?;
    let mut written = Vec::new();
    let mut svgs = Vec::new();
    for (name, caption, figure) in &figures {
        let svg = figure.to_svg()?;
        let path = dir.join(name);
        write_atomic(&path, svg.as_bytes())?;
        written.push(path);
        svgs.push((*name, caption.clone(), svg));
    }
    let path = dir.join("results.csv");
    write_atomic(&path, results_csv(&demo.runs).as_bytes())?;
    written.push(path);

    let table = results_table(&demo.runs);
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
    let _ = write!(
        md,
        "## Results\n\nCosts are in mm for clean and in % painted for paint.\n\n{table}"
    );
    html.push_str("<h2>Results</h2>\n<p>One row per search. Costs are in mm for clean and in % painted for paint; a point is met when its cost is below ε.</p>\n<table><tr>");
    for c in [
        "task",
        "τ (s)",
        "ξ (rad)",
        "primitives",
        "d",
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
            "<tr><td>{}</td><td>{}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2} {u}</td><td>{:.2} {u}</td><td>{}</td><td>{:.3}</td></tr>",
            r.task.name(),
            r.tau,
            r.xi,
            r.primitives,
            r.depth,
            r.met,
            r.points,
            r.max_cost,
            r.mean_cost,
            r.nodes,
            r.seconds,
            u = unit(r.task)
        );
    }
    html.push_str("</table>\n</body></html>\n");
    for (name, text) in [("report.md", md), ("report.html", html)] {
        let path = dir.join(name);
        write_atomic(&path, text.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}
