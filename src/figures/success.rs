//! The sweep's figure: how often each engine meets every point, against
//! the library's size.

use std::fmt::Write as _;

use crate::plot::{Figure, Panel, Series, Style};
use crate::sweep::Summary;

/// The success rate (runs meeting every point, %) against the primitive
/// count asked, one panel per task and τ, one line per engine (and depth
/// and library options, where the sweep has several). Sizes asked as ξ
/// have no count and are left out.
#[must_use]
pub fn success_rate(summaries: &[Summary], title: &str) -> Figure {
    let mut panels: Vec<(String, Panel)> = Vec::new();
    // One colour per line label, the same in every panel.
    let mut labels: Vec<String> = Vec::new();
    // A depth in the legend only where a task has several (tasks differ).
    let several_depths = summaries.iter().any(|s| {
        summaries
            .iter()
            .any(|o| o.task == s.task && o.depth != s.depth)
    });
    let several_options = summaries.iter().any(|s| s.library != summaries[0].library);
    for s in summaries {
        let Some(count) = s.count else { continue };
        let panel_key = format!("{} {}", s.task, s.tau_s);
        let at = panels
            .iter()
            .position(|(k, _)| *k == panel_key)
            .unwrap_or_else(|| {
                panels.push((
                    panel_key,
                    Panel {
                        title: format!("{}, τ = {} s", s.task, s.tau_s),
                        x_label: "primitives in the library".into(),
                        y_label: "runs meeting every point (%)".into(),
                        y_range: Some((0.0, 100.0)),
                        ..Panel::default()
                    },
                ));
                panels.len() - 1
            });
        let panel = &mut panels[at].1;
        let mut label = s.engine.clone();
        if several_depths {
            let _ = write!(label, ", d = {}", s.depth);
        }
        if several_options {
            let _ = write!(label, ", {}", s.library.cells().join(" "));
        }
        let color = labels.iter().position(|l| *l == label).unwrap_or_else(|| {
            labels.push(label.clone());
            labels.len() - 1
        });
        let point = (
            count as f64,
            100.0 * s.all_met as f64 / s.runs.max(1) as f64,
        );
        if let Some(i) = panel
            .series
            .iter()
            .position(|x| x.label.as_deref() == Some(label.as_str()))
        {
            // The line, then its dots.
            panel.series[i].points.push(point);
            panel.series[i + 1].points.push(point);
        } else {
            panel.series.push(Series {
                label: Some(label),
                points: vec![point],
                style: Style::Thick,
                color,
            });
            panel.series.push(Series {
                label: None,
                points: vec![point],
                style: Style::Dots,
                color,
            });
        }
    }
    let panels: Vec<Panel> = panels
        .into_iter()
        .map(|(_, mut p)| {
            for s in &mut p.series {
                s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            p
        })
        .collect();
    let columns = panels.len().clamp(1, 2);
    Figure::new(title, panels, columns)
}
