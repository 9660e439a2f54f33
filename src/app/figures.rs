//! The report's figures: which runs, libraries and segments it draws.

use cgda::error::Result;
use cgda::plot::{Figure, Panel, Series, Style};
use cgda::primitives;
use cgda::search::{self, Run};

use super::demo::{Demo, RunResult, same_tau};

/// Figs. 6–7: the reference and the achieved trajectories of the task's
/// runs with libraries of its own τ at the grid's deepest depth.
///
/// # Errors
/// Never for finite data.
pub(crate) fn task(demo: &Demo, index: usize) -> Result<Figure> {
    let data = &demo.tasks[index];
    let tau = data.task.primitives.tau_s;
    let depth = demo.grid.deepest();
    let chosen: Vec<(&RunResult, &cgda::execute::Execution)> = demo
        .runs_of(index)
        .filter(|r| same_tau(r.tau, tau) && r.depth == depth)
        .filter_map(|r| r.execution.as_ref().map(|e| (r, e)))
        .collect();
    let labels: Vec<String> = chosen
        .iter()
        .map(|(r, _)| {
            format!(
                "{} primitives, d = {}: {}/{} met",
                r.primitives, r.depth, r.met, r.points
            )
        })
        .collect();
    let runs: Vec<Run<'_>> = chosen
        .iter()
        .zip(&labels)
        .map(|((r, e), label)| Run {
            label,
            features: &e.features,
            at_points: Some(r.achieved.as_slice()),
        })
        .collect();
    let title = format!(
        "SICS on {}: reference and achieved (τ = {tau} s libraries)",
        data.task.label
    );
    search::figure(
        &data.scene,
        Some((&data.reference, &data.points)),
        &runs,
        &title,
    )
}

/// Fig. 8: a task's scene after its best run, with the hand path; `None`
/// when the task has no run with motion.
pub(crate) fn scene_after_best(demo: &Demo, index: usize) -> Option<Figure> {
    let best = demo.best(index)?;
    let e = best.execution.as_ref()?;
    let title = format!(
        "Paint wall after the best run ({} primitives, d = {}, {}/{} points met)",
        best.primitives, best.depth, best.met, best.points
    );
    Some(
        demo.tasks[index]
            .scene
            .figure(&e.state, Some(&e.path), &title),
    )
}

/// The ξ-versus-count sweep of every τ.
pub(crate) fn sweep(demo: &Demo) -> Figure {
    let series = demo
        .segments
        .iter()
        .enumerate()
        .map(|(i, s)| Series {
            label: Some(format!("τ = {} s ({} segments)", s.tau, s.len())),
            points: primitives::sweep(s, 60)
                .into_iter()
                .map(|(xi, n)| (xi, n as f64))
                .collect(),
            style: Style::Thin,
            color: i,
        })
        .collect();
    let panel = Panel {
        title: "primitives kept against ξ".into(),
        x_label: "ξ (rad)".into(),
        y_label: "primitives".into(),
        series,
        ..Panel::default()
    };
    Figure::new("Choosing ξ", vec![panel], 1)
}

/// Fig. 3: two segments (the first two primitives of the first library) in
/// the plane of the first two joints, with the distances between
/// time-aligned samples whose sum is J.
pub(crate) fn comparison(demo: &Demo) -> Figure {
    let s = &demo.segments[0];
    let d = s.joints.len();
    // Two kept primitives of the first library: distinct by construction.
    let kept: Vec<usize> = demo.libraries[0]
        .primitives
        .iter()
        .map(|p| p.segment)
        .collect();
    let (a, b) = (kept[0], kept.get(1).copied().unwrap_or(kept[0]));
    let points = |i: usize| -> Vec<(f64, f64)> {
        s.get(i)
            .chunks_exact(d)
            .map(|q| (q[0].to_degrees(), q[1].to_degrees()))
            .collect()
    };
    let (pa, pb) = (points(a), points(b));
    let mut series = vec![
        Series {
            label: Some(format!("segment {a}")),
            points: pa.clone(),
            style: Style::Thick,
            color: 0,
        },
        Series {
            label: Some(format!("segment {b}")),
            points: pb.clone(),
            style: Style::Thick,
            color: 1,
        },
    ];
    for (k, (p, q)) in pa.iter().zip(&pb).enumerate() {
        series.push(Series {
            label: (k == 1).then(|| "time-aligned distances".into()),
            points: vec![*p, *q],
            style: Style::Thin,
            color: 7,
        });
    }
    let panel = Panel {
        title: format!(
            "J = {:.3} rad over {} samples (all {} joints)",
            s.discrepancy(a, b),
            s.samples,
            d
        ),
        x_label: format!("{} (deg, relative)", s.joints[0]),
        y_label: format!("{} (deg, relative)", s.joints[1]),
        series,
        equal_axes: true,
        y_range: None,
    };
    Figure::new("Discrepancy between two segments", vec![panel], 1)
}
