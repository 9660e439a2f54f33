//! The report's corridor: how far the hand strays from the reference
//! between points, for the tasks with a position feature.
//!
//! SICS scores the K target points only; a point's corridor error is the
//! hand's largest distance, over that point's primitives, from the
//! reference curve between the previous point's time and its own
//! (`task::corridor_errors`). The report gives it per point for each such
//! task's best run, and each run's worst in `results.csv`.

use std::fmt::Write as _;

use super::demo::{Demo, RunResult};

/// A run's worst corridor error over its points, mm; `None` where its
/// task has no position feature.
pub(crate) fn worst(run: &RunResult) -> Option<f64> {
    run.per_point.iter().filter_map(|p| p.2).reduce(f64::max)
}

/// The section, as Markdown and as HTML: per point of each position task's
/// best run, met, cost and corridor error. Empty when no task has one.
pub(crate) fn section(demo: &Demo) -> (String, String) {
    let (mut md, mut html) = (String::new(), String::new());
    let intro = "Between points the search scores nothing: a point's corridor error is the hand's largest distance, over that point's primitives, from the reference curve between the previous point's time and its own (position features only). Per point of the best run; results.csv gives each run's worst. cgda search --corridor MM refuses to accept a point met outside a corridor of MM millimetres (it stays a fallback); the demo runs without one, as the paper does.";
    let mut any = false;
    for (i, data) in demo.tasks.iter().enumerate() {
        let Some(best) = demo.best(i) else { continue };
        if worst(best).is_none() {
            continue;
        }
        if !any {
            let _ = write!(md, "## Between points\n\n{intro}\n\n");
            let _ = writeln!(html, "<h2>Between points</h2>\n<p>{intro}</p>");
            any = true;
        }
        let caption = format!(
            "{}: best run ({} primitives, d = {}, {}/{} met), ε = {} mm",
            data.task.label,
            best.primitives,
            best.depth,
            best.met,
            best.points,
            data.task.search.epsilon
        );
        let _ = write!(
            md,
            "{caption}\n\n| point | t (s) | met | cost (mm) | corridor (mm) |\n|-------|-------|-----|-----------|---------------|\n"
        );
        let _ = write!(
            html,
            "<p>{caption}</p>\n<table><tr><th>point</th><th>t (s)</th><th>met</th><th>cost (mm)</th><th>corridor (mm)</th></tr>\n"
        );
        for (k, ((met, cost, corridor), t)) in
            best.per_point.iter().zip(&data.points.times).enumerate()
        {
            let cost = cost.map_or_else(|| "-".to_owned(), |c| format!("{c:.1}"));
            let corridor = corridor.map_or_else(|| "-".to_owned(), |c| format!("{c:.1}"));
            let met = if *met { "yes" } else { "no" };
            let _ = writeln!(
                md,
                "| {:>5} | {t:>5.2} | {met:>3} | {cost:>9} | {corridor:>13} |",
                k + 1
            );
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td>{t:.2}</td><td>{met}</td><td>{cost}</td><td>{corridor}</td></tr>",
                k + 1
            );
        }
        md.push('\n');
        html.push_str("</table>\n");
    }
    (md, html)
}
