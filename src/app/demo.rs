//! The main job: every embedded task end to end, on its own settings,
//! with a report a researcher would show.
//!
//! 1. For each task (`teo-clean`, `teo-paint`): synthesize its
//!    demonstrations, generalize them and cut the reference into points,
//!    all as the task file says.
//! 2. Simulate the tasks' guided motion (they share it: one robot, one
//!    recording).
//! 3. Extract primitives at each τ of the grid, each at the ξ giving each
//!    count of the grid.
//! 4. Run SICS on every task for each library and each depth of the grid,
//!    then each task's own setting (its τ, count and depth) where the grid
//!    lacks it: the clean task needs d = 4 with 20 primitives.
//! 5. Write figures, `results.csv`, `report.md` and a self-contained
//!    `report.html` ([`super::report`]).
//!
//! Everything is synthetic, because the recordings of the reference
//! experiments are not public: the demonstrations stand in for a Kinect
//! tracking a marker, the guided trajectory for a person moving TEO's arm.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use cgda::error::{Error, Result};
use cgda::execute::Execution;
use cgda::guide::{Guided, SimulateOptions, simulate};
use cgda::pipeline::{Input, Request, Setting};
use cgda::primitives::{self, Library, Segments};
use cgda::search::{Incremental, Silent, Strategy};
use cgda::task::{Instance, Task, TimedSolution};

/// The libraries and depths every task is searched with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    /// Segment lengths τ, seconds.
    pub taus: &'static [f64],
    /// Library sizes, each at the ξ that keeps exactly that many.
    pub counts: &'static [usize],
    /// Depths d.
    pub depths: &'static [usize],
}

/// The full grid: the paper's two τ and a range of library sizes.
pub(crate) const FULL: Grid = Grid {
    taus: &[0.5, 1.0],
    counts: &[5, 10, 15, 20],
    depths: &[1, 2, 3],
};

/// The reduced grid of `--quick`.
pub(crate) const QUICK: Grid = Grid {
    taus: &[0.5],
    counts: &[15, 20],
    depths: &[2, 3],
};

impl Grid {
    pub(crate) fn contains(&self, tau: f64, count: usize, depth: usize) -> bool {
        self.taus.iter().any(|t| same_tau(*t, tau))
            && self.counts.contains(&count)
            && self.depths.contains(&depth)
    }

    /// The deepest depth of the grid.
    pub(crate) fn deepest(&self) -> usize {
        self.depths.iter().copied().max().unwrap_or(1)
    }
}

/// One search.
#[derive(Debug, Clone)]
pub(crate) struct RunResult {
    /// Index of the task in [`Demo::tasks`].
    pub task: usize,
    /// τ of the library, seconds.
    pub tau: f64,
    /// ξ of the library, radians.
    pub xi: f64,
    /// Primitives in the library.
    pub primitives: usize,
    /// Depth d.
    pub depth: usize,
    /// Whether time was in the search (`cgda search`'s default); the
    /// grid runs the paper's search, time ignored.
    pub timing: bool,
    /// Points met (with time in the search: accepted on time).
    pub met: usize,
    /// Points in all.
    pub points: usize,
    /// Largest point cost.
    pub max_cost: f64,
    /// Mean point cost.
    pub mean_cost: f64,
    /// Nodes evaluated.
    pub nodes: u64,
    /// Wall time, seconds.
    pub seconds: f64,
    /// The executed sequence (none if empty).
    pub execution: Option<Execution>,
    /// Its path timed on the reference's clock within the joint limits.
    pub timed: TimedSolution,
    /// Per point: met, its cost, and its corridor error in mm (position
    /// features only; see `task::corridor_errors`).
    pub per_point: Vec<(bool, Option<f64>, Option<f64>)>,
}

/// Everything the demo computed, for the report.
#[derive(Debug)]
pub(crate) struct Demo {
    /// The grid that was run.
    pub grid: Grid,
    /// Whether this was the reduced grid.
    pub quick: bool,
    /// Every task, made concrete.
    pub tasks: Vec<Instance>,
    /// The guided-motion settings the tasks share.
    pub guide: SimulateOptions,
    /// The guided trajectory.
    pub guided: Guided,
    /// Segments at each τ.
    pub segments: Vec<Segments>,
    /// The libraries, τ then count.
    pub libraries: Vec<Library>,
    /// Every search.
    pub runs: Vec<RunResult>,
    /// Each engine's success rate over many guided seeds.
    pub robustness: super::robustness::Robustness,
    /// Total wall time, seconds.
    pub seconds: f64,
}

fn search_run(
    index: usize,
    data: &Instance,
    library: &Library,
    depth: usize,
    timing: bool,
) -> Result<RunResult> {
    // The grid runs the paper's search, time ignored, as the demo has
    // always run it (its run time and results); the "on time" column says
    // what timing made of each run's points. Each task's own setting runs
    // again with time in the search, `cgda search`'s default.
    let request = Request {
        depth: Some(depth),
        engine: Some(Incremental::NAME.to_owned()),
        timing: Some(timing),
        ..Request::default()
    };
    let run = request.resolve(Setting::of_instance(data))?.run(
        &Input::of_library(library.clone(), "demo library"),
        &Input::of_series(data.reference.clone(), "the task's reference"),
        &Silent,
        &AtomicBool::new(false),
    )?;
    let s = &run.solution;
    let per_point = s
        .points
        .iter()
        .map(|p| (p.met, p.cost, p.corridor_mm))
        .collect();
    Ok(RunResult {
        task: index,
        tau: library.tau_s(),
        xi: library.xi_rad(),
        primitives: library.len(),
        depth,
        timing,
        met: s.met,
        points: s.points.len(),
        // Over the points where something was feasible, as `Solution`
        // does: an obstacle can leave a point with none.
        max_cost: s.max_cost.unwrap_or(f64::NAN),
        mean_cost: s.mean_cost.unwrap_or(f64::NAN),
        nodes: s.points.iter().map(|p| p.nodes).sum(),
        seconds: s.stats.seconds,
        execution: run.plain,
        timed: run.timed,
        per_point,
    })
}

/// Whether two τ are the same setting. They are copied from the grid and
/// the task files, never computed, so they compare exactly.
pub(crate) fn same_tau(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// The library of `count` primitives at `tau`, if built.
fn find_library(libraries: &[Library], tau: f64, count: usize) -> Option<&Library> {
    libraries
        .iter()
        .find(|l| same_tau(l.tau_s(), tau) && l.len() == count)
}

/// "7 clean and 4 paint".
fn repetitions_summary(tasks: &[Instance]) -> String {
    tasks
        .iter()
        .map(|t| format!("{} {}", t.repetitions.len(), t.task.label))
        .collect::<Vec<_>>()
        .join(" and ")
}

/// Runs the demo on the embedded tasks (see the module docs); `progress`
/// hears what it does.
///
/// # Errors
/// Only if an embedded default is broken: every input is generated here.
/// Warns of a task whose reference lies farther than its ε from every
/// demonstration.
fn warn_far_references(tasks: &[Instance], progress: &mut dyn FnMut(&str)) -> Result<()> {
    for t in tasks {
        let far = t.farthest_from_demonstrations()?;
        if far.distance > t.task.search.epsilon {
            progress(&format!(
                "warning: {}'s reference lies {:.3} from every demonstration at t = {:.2} s, more than ε = {} (ends: {})",
                t.task.name,
                far.distance,
                far.time_s,
                t.task.search.epsilon,
                t.task.generalize.ends.name()
            ));
        }
    }
    Ok(())
}

/// A task's own library (its τ, count and derived primitives), and
/// whether the grid already searched it at the task's depth.
fn own_library(
    data: &Instance,
    grid: Grid,
    libraries: &[Library],
    guided: &Guided,
) -> Result<(Library, bool)> {
    let p = data.task.primitives;
    // The grid's libraries are the paper's: no derived primitives.
    let in_grid =
        !(p.reversible || p.hold) && grid.contains(p.tau_s, p.count, data.task.search.depth);
    let library = if let Some(l) = find_library(libraries, p.tau_s, p.count) {
        l.clone()
    } else {
        let s = primitives::segment(guided, p.tau_s)?;
        let xi = primitives::xi_for_count(&s, p.count)?.xi;
        primitives::library(&s, xi, "simulated guided trajectory")?
    };
    Ok((p.derive(library), in_grid))
}

pub(crate) fn run(quick: bool, progress: &mut dyn FnMut(&str)) -> Result<Demo> {
    let started = Instant::now();
    let grid = if quick { QUICK } else { FULL };
    let tasks = Task::embedded()
        .iter()
        .map(Task::instance)
        .collect::<Result<Vec<_>>>()?;
    progress(&format!(
        "1/4 demonstrations: {} repetitions, generalized",
        repetitions_summary(&tasks)
    ));
    warn_far_references(&tasks, progress)?;
    let first = &tasks[0];
    let guide = first.task.guide_options(&first.scene);
    if let Some(other) = tasks
        .iter()
        .find(|t| t.task.guide_options(&t.scene) != guide || t.scene.chain != first.scene.chain)
    {
        return Err(Error::InvalidValue {
            name: other.task.source.clone(),
            message: format!(
                "the demo's tasks share one guided recording, but this task's robot or [guide] differs from {}'s",
                first.task.name
            ),
        });
    }
    let guided = simulate(&first.scene.chain, &guide)?;
    progress(&format!(
        "2/4 guided trajectory: {} s at {} Hz of {}",
        guide.duration,
        guide.rate,
        guided.joints.join(", ")
    ));
    progress(&format!(
        "3/4 primitives: τ = {:?} s, {:?} primitives each",
        grid.taus, grid.counts
    ));
    let mut segments = Vec::new();
    let mut libraries = Vec::new();
    for &tau in grid.taus {
        let s = primitives::segment(&guided, tau)?;
        for &n in grid.counts {
            let choice = primitives::xi_for_count(&s, n)?;
            libraries.push(primitives::library(
                &s,
                choice.xi,
                "simulated guided trajectory",
            )?);
        }
        segments.push(s);
    }
    let mut runs = Vec::new();
    let mut report = |r: RunResult, runs: &mut Vec<RunResult>| {
        progress(&format!(
            "4/4 search {}: τ = {} s, {} primitives, d = {}{}: {} of {} points met{} in {:.3} s",
            tasks[r.task].task.label,
            r.tau,
            r.primitives,
            r.depth,
            if r.timing { ", time in the search" } else { "" },
            r.met,
            r.points,
            if r.timing { " on time" } else { "" },
            r.seconds
        ));
        runs.push(r);
    };
    for (i, data) in tasks.iter().enumerate() {
        for library in &libraries {
            for &d in grid.depths {
                report(search_run(i, data, library, d, false)?, &mut runs);
            }
        }
    }
    // Each task's own setting, where the grid lacks it, and then with
    // time in the search (`cgda search`'s default).
    for (i, data) in tasks.iter().enumerate() {
        let (library, in_grid) = own_library(data, grid, &libraries, &guided)?;
        let depth = data.task.search.depth;
        if !in_grid {
            report(search_run(i, data, &library, depth, false)?, &mut runs);
        }
        report(search_run(i, data, &library, depth, true)?, &mut runs);
    }
    let robustness = super::robustness::run(quick)?;
    progress(&format!(
        "robustness: every task over guide seeds {}–{} in {:.1} s",
        robustness.seeds.start(),
        robustness.seeds.end(),
        robustness.seconds
    ));
    Ok(Demo {
        grid,
        quick,
        tasks,
        guide,
        guided,
        segments,
        libraries,
        runs,
        robustness,
        seconds: started.elapsed().as_secs_f64(),
    })
}

impl Demo {
    /// The runs of task `task`.
    pub(crate) fn runs_of(&self, task: usize) -> impl Iterator<Item = &RunResult> {
        self.runs.iter().filter(move |r| r.task == task)
    }

    /// The best run of a task's paper's search (time ignored): most
    /// points met, then lowest mean cost, then fewest nodes.
    pub(crate) fn best(&self, task: usize) -> Option<&RunResult> {
        self.runs_of(task).filter(|r| !r.timing).max_by(|a, b| {
            a.met
                .cmp(&b.met)
                .then(b.mean_cost.total_cmp(&a.mean_cost))
                .then(b.nodes.cmp(&a.nodes))
        })
    }

    /// A task's run at its own setting with time in the search.
    pub(crate) fn timed_run(&self, task: usize) -> Option<&RunResult> {
        self.runs_of(task).find(|r| r.timing)
    }

    /// A task's run at its own setting, time ignored.
    pub(crate) fn own_setting(&self, task: usize) -> Option<&RunResult> {
        let timed = self.timed_run(task)?;
        self.runs_of(task).find(|r| {
            !r.timing
                && same_tau(r.tau, timed.tau)
                && r.primitives == timed.primitives
                && r.depth == timed.depth
        })
    }

    /// The library drawn in the report: the tasks' smallest default one
    /// that the grid built (few primitives draw legibly), else the first.
    pub(crate) fn figure_library(&self) -> Option<&Library> {
        self.tasks
            .iter()
            .map(|t| t.task.primitives)
            .filter_map(|p| find_library(&self.libraries, p.tau_s, p.count))
            .min_by_key(|l| l.len())
            .or(self.libraries.first())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regression test on the embedded tasks' seeds. With obstacles,
    /// contact painting and TEO's real body the best paint run meets 14 of
    /// 16 points (15 with the radii model's capsules, 16 with the paper's
    /// distance-only rule and no solid wall).
    #[test]
    fn quick_demo_meets_clean_and_14_of_16_paint_points() {
        let demo = run(true, &mut |_| {}).unwrap();
        assert_eq!(demo.tasks.len(), 2);
        let clean = demo.tasks.iter().position(|t| t.task.name == "teo-clean");
        let best = demo.best(clean.unwrap()).unwrap();
        assert_eq!(best.met, best.points);
        let paint = demo.tasks.iter().position(|t| t.task.name == "teo-paint");
        let best = demo.best(paint.unwrap()).unwrap();
        assert_eq!((best.met, best.points), (14, 16));
        assert_eq!(demo.figure_library().unwrap().len(), 15);
    }
}
