//! The report's figures: which runs, libraries and segments it draws. The
//! drawing itself is the library's `figures` module.

use cgda::error::Result;
use cgda::figures::{self, Run};
use cgda::plot::Figure;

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
    let chosen: Vec<&RunResult> = demo
        .runs_of(index)
        .filter(|r| same_tau(r.tau, tau) && (r.depth == depth || r.timing) && r.execution.is_some())
        .collect();
    let labels: Vec<String> = chosen
        .iter()
        .map(|r| {
            format!(
                "{} primitives, d = {}{}: {}/{} met on time",
                r.primitives,
                r.depth,
                if r.timing { ", time in" } else { "" },
                super::report::met_on_time(r),
                r.points
            )
        })
        .collect();
    let at: Vec<(Vec<Vec<f64>>, Vec<f64>)> = chosen
        .iter()
        .map(|r| {
            let points = &r.timed.points;
            (
                points.iter().map(|p| p.remeasured.clone()).collect(),
                points.iter().map(|p| p.arrival_s).collect(),
            )
        })
        .collect();
    let runs: Vec<Run<'_>> = chosen
        .iter()
        .zip(&labels)
        .zip(&at)
        .map(|((r, label), (values, arrivals))| Run {
            label,
            features: &r.timed.features,
            at_points: Some(values.as_slice()),
            arrivals: Some(arrivals.as_slice()),
        })
        .collect();
    let title = format!(
        "SICS on {}: reference and achieved, timed (τ = {tau} s libraries)",
        data.task.label
    );
    figures::features(
        &data.scene,
        Some((&data.reference, &data.points)),
        &runs,
        &title,
    )
}

/// The joint speeds and accelerations of a task's best run, against the
/// limits; `None` when the task has no run with motion.
pub(crate) fn timing_of_best(demo: &Demo, index: usize) -> Option<Figure> {
    let best = demo.best(index)?;
    best.execution.as_ref()?;
    let title = format!(
        "{}: joint speeds and accelerations of the best run (τ = {} s, {} primitives, d = {}), timed",
        demo.tasks[index].task.label, best.tau, best.primitives, best.depth
    );
    Some(figures::timing(
        &demo.tasks[index].scene.chain,
        &best.timed.timed,
        &best.timed.resolved.limits,
        &title,
    ))
}

/// Fig. 8: a task's scene after its best run, with the hand path; `None`
/// when the task has no run with motion.
pub(crate) fn scene_after_best(demo: &Demo, index: usize) -> Option<Figure> {
    let best = demo.best(index)?;
    let e = best.execution.as_ref()?;
    let title = format!(
        "Paint wall after the best run (τ = {} s, {} primitives, d = {}, {}/{} points met)",
        best.tau, best.primitives, best.depth, best.met, best.points
    );
    Some(figures::scene(
        &demo.tasks[index].scene,
        &e.state,
        Some(&e.path),
        &title,
    ))
}

/// The ξ-versus-count sweep of every τ, at 60 values of ξ.
pub(crate) fn sweep(demo: &Demo) -> cgda::Result<Figure> {
    figures::sweep(&demo.segments, 60)
}

/// Fig. 3: the first two primitives of the first library, compared.
pub(crate) fn comparison(demo: &Demo) -> Figure {
    // Two kept primitives of the first library: distinct by construction.
    let kept: Vec<usize> = demo.libraries[0]
        .primitives()
        .iter()
        .map(|p| p.segment)
        .collect();
    let (a, b) = (kept[0], kept.get(1).copied().unwrap_or(kept[0]));
    figures::comparison(&demo.segments[0], a, b)
}
