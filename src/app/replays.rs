//! The demo's replays: one animated page per task, of its best run's
//! timed trajectory (`cgda replay` for a solution file).

use std::fmt::Write as _;

use cgda::export::{PointTarget, replay};

use super::demo::Demo;

/// Frames per second of the demo's replays.
const FPS: f64 = 25.0;

/// `(file name, page)` per task with a best run: `replay_<label>.html`.
pub(crate) fn pages(demo: &Demo) -> Vec<(String, String)> {
    demo.tasks
        .iter()
        .enumerate()
        .filter_map(|(i, data)| {
            let best = demo.best(i)?;
            let targets: Vec<PointTarget> = data
                .points
                .times
                .iter()
                .zip(&data.points.values)
                .map(|(&time_s, values)| PointTarget {
                    time_s,
                    values: values.clone(),
                })
                .collect();
            let options = replay::Options {
                title: format!(
                    "{}: the best run replayed (τ = {} s, {} primitives, d = {}, {}/{} points met)",
                    data.task.label, best.tau, best.primitives, best.depth, best.met, best.points
                ),
                fps: FPS,
            };
            let page = replay::to_html(&data.scene, &best.timed, &targets, &options);
            Some((format!("replay_{}.html", data.task.label), page))
        })
        .collect()
}

/// The report's paragraph on them, and the links (Markdown, HTML).
pub(crate) fn section(pages: &[(String, String)]) -> (String, String) {
    let text = "Each task's best run, replayed on the reference's clock: the arm moving in front and side views, the wall's cells turning red as they are painted, the hand's trail and the targets, with a time slider and play/pause (self-contained pages, no network).";
    let md = pages
        .iter()
        .map(|(name, page)| format!("- [{name}]({name}) ({} kB)", page.len() / 1000))
        .collect::<Vec<_>>()
        .join("\n");
    let mut html = String::new();
    for (name, page) in pages {
        let _ = write!(
            html,
            "<li><a href=\"{name}\">{name}</a> ({} kB)</li>",
            page.len() / 1000
        );
    }
    (
        format!("## Replay\n\n{text}\n\n{md}\n\n"),
        format!("<h2>Replay</h2>\n<p>{text}</p>\n<ul>{html}</ul>\n"),
    )
}
