//! The report's robustness section: each engine's success rate over many
//! simulated guided recordings, computed with the sweep
//! ([`cgda::sweep::search_runs`]), so that the default seed is an example
//! and not the evidence.
//!
//! Each task runs at its own setting (its τ, primitive count and depth)
//! over `guide simulate` seeds [`SEEDS`] ([`QUICK_SEEDS`] with `--quick`),
//! with every registered engine but `naive`, which makes the same choices
//! as `incremental` by construction and only costs more. Five seeds: the
//! look-ahead engines cost up to tens of times SICS where points are hard
//! (clean's 20 primitives at d = 4 most of it), and the demo must stay
//! under 60 s; `sweeps/seeds-1-40.toml` and `sweeps/robust-engines.toml`
//! are the full tables.

use std::fmt::Write as _;
use std::ops::RangeInclusive;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use cgda::error::Result;
use cgda::search::{self, Naive, Strategy};
use cgda::sweep::{self, Grid, GridTask, LibraryOptions, Selection, Source, Summary};
use cgda::task::Task;

/// The seeds of the full demo.
pub(crate) const SEEDS: RangeInclusive<u64> = 1..=5;
/// The seeds of `--quick`.
pub(crate) const QUICK_SEEDS: RangeInclusive<u64> = 1..=2;

/// What the robustness sweep found.
#[derive(Debug, Clone)]
pub(crate) struct Robustness {
    /// The seeds searched.
    pub seeds: RangeInclusive<u64>,
    /// Per task and engine (each task at its own setting), in task order.
    pub summaries: Vec<Summary>,
    /// The tasks' labels, by their names.
    pub labels: Vec<(String, String)>,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// The engines compared: every registered one but `naive`.
fn engines() -> Vec<String> {
    search::ENGINES
        .iter()
        .filter(|e| e.name != Naive::NAME)
        .map(|e| e.name.to_owned())
        .collect()
}

/// Runs every embedded task at its own setting over the seeds.
///
/// # Errors
/// Only if an embedded default is broken.
pub(crate) fn run(quick: bool) -> Result<Robustness> {
    let started = Instant::now();
    let seeds = if quick { QUICK_SEEDS } else { SEEDS };
    let mut summaries = Vec::new();
    let mut labels = Vec::new();
    for task in Task::embedded() {
        let p = task.primitives;
        let grid = Grid {
            name: format!("the robustness sweep of {}", task.name),
            tasks: vec![GridTask::embedded(&task.name, &[task.search.depth])?],
            sources: seeds.clone().map(Source::Seed).collect(),
            taus: vec![p.tau_s],
            selections: vec![Selection::Count(p.count)],
            library: vec![LibraryOptions::default()],
            engines: engines(),
            max_nodes: search::Options::default().max_nodes,
            timing: None,
        };
        let found = sweep::search_runs(&grid, &grid.runs(), &AtomicBool::new(false), &|_| Ok(()))?;
        summaries.extend(sweep::summarize(&found.records));
        labels.push((task.name.clone(), task.label.clone()));
    }
    Ok(Robustness {
        seeds,
        summaries,
        labels,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The section's text.
pub(crate) fn section(demo: &super::demo::Demo) -> String {
    // What the default seed gave in this run, at each task's own setting:
    // measured here, never a claim carried over from another version.
    let own: Vec<String> = demo
        .tasks
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let run = demo.runs_of(i).find(|run| {
                !run.timing
                    && super::demo::same_tau(run.tau, t.task.primitives.tau_s)
                    && run.primitives == t.task.primitives.count
                    && run.depth == t.task.search.depth
            })?;
            Some(format!(
                "{} meets {} of {} points",
                t.task.label, run.met, run.points
            ))
        })
        .collect();
    text(&demo.robustness, &own)
}

/// The section's text, with `own`: what the default seed met at each
/// task's own setting in this run.
fn text(r: &Robustness, own: &[String]) -> String {
    let (first, last) = (r.seeds.start(), r.seeds.end());
    let n = last - first + 1;
    let measured = if own.is_empty() {
        String::new()
    } else {
        format!(
            " With it, at each task's own setting, {} (this run).",
            own.join(" and ")
        )
    };
    let mut text = format!(
        "The default guided seed, {}, is one documented example, not a typical recording.{measured} The evidence is the rate over many recordings: each task at its own setting (τ, primitive count, depth) with the libraries of guide simulate seeds {first}–{last}, by cgda sweep.",
        cgda::guide::DEFAULT_SEED
    );
    for s in &r.summaries {
        let label = r
            .labels
            .iter()
            .find(|(name, _)| *name == s.task)
            .map_or(s.task.as_str(), |(_, l)| l.as_str());
        let _ = write!(
            text,
            " {label} ({} primitives, d = {}), {}: every point met on time (time in the search) on {} of {n} seeds ({:.0} %), median {:.0} nodes and {:.3} s per run (at most {:.3} s).",
            s.count.unwrap_or_default(),
            s.depth,
            s.engine,
            s.all_met,
            100.0 * s.all_met as f64 / s.runs.max(1) as f64,
            s.median_nodes,
            s.median_seconds,
            s.max_seconds
        );
    }
    let _ = write!(
        text,
        " The naive engine is left out: it makes the same choices as incremental, only with more nodes. cgda sweep sweeps/seeds-1-40.toml gives the full table (seeds 1–40, 10 to 30 primitives). This section took {:.1} s.",
        r.seconds
    );
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_robustness_runs_every_task_and_engine_on_each_seed() {
        let r = run(true).unwrap();
        let tasks = Task::embedded().len();
        assert_eq!(r.summaries.len(), tasks * engines().len());
        let seeds = (QUICK_SEEDS.end() - QUICK_SEEDS.start() + 1) as usize;
        assert!(r.summaries.iter().all(|s| s.runs == seeds));
        let text = text(&r, &["paint meets 15 of 16 points".into()]);
        assert!(
            text.contains("seeds 1–2")
                && text.contains("is one documented example")
                && text.contains(
                    "With it, at each task's own setting, paint meets 15 of 16 points (this run)."
                ),
            "{text}"
        );
        assert!(!text.contains("because both tasks meet every point"));
    }
}
