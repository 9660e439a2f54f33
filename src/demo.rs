//! The main job: both reference experiments end to end, on embedded
//! defaults, with a report a researcher would show.
//!
//! 1. Synthesize 7 'clean' and 4 'paint' demonstrations and generalize
//!    each set (1 s intervals, 200 samples).
//! 2. Simulate 47 s of guided movement at 50 Hz.
//! 3. Extract primitives at τ = 0.5 s (94 segments) and τ = 1 s (47), each
//!    at the ξ giving 5, 10, 15 and 20 primitives.
//! 4. Run SICS on clean (ε = 20 mm, one point per second) and paint
//!    (ε = 0.1 %, 16 points, targets snapped to whole cells) for each
//!    library and each d in {1, 2, 3}; and clean at d = 4 with the
//!    20-primitive τ = 0.5 s library, which d ≤ 3 does not meet.
//! 5. Write figures, `results.csv`, `report.md` and a self-contained
//!    `report.html` ([`crate::report`]).
//!
//! Everything is synthetic, because the recordings of the reference
//! experiments are not public: the demonstrations stand in for a Kinect
//! tracking a marker, the guided trajectory for a person moving TEO's arm.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use crate::demos;
use crate::error::Result;
use crate::execute::{Execution, Motions};
use crate::figures::{self, Run};
use crate::generalize::{self, Generalization};
use crate::guide::{Guided, SimulateOptions, simulate};
use crate::plot::Figure;
use crate::primitives::{self, Library, Segments};
use crate::scene::Scene;
use crate::search::{self, Options, ScenePoints, SceneProblem, Silent};
use crate::series::TimeSeries;

/// The short segment length of the grid, seconds.
pub const SHORT_TAU: f64 = 0.5;

/// Whether `tau` is [`SHORT_TAU`] (as set by the grid, not computed).
#[must_use]
pub fn is_short(tau: f64) -> bool {
    (tau - SHORT_TAU).abs() < 1e-12
}

/// The two tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// Once round a 30 cm circle, hand position in mm, ε = 20 mm.
    Clean,
    /// A 4×4 wall, percentage painted, 16 points, ε = 0.1.
    Paint,
}

impl Task {
    /// The task's name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Clean => "clean",
            Self::Paint => "paint",
        }
    }
    fn epsilon(self) -> f64 {
        match self {
            Self::Clean => 20.0,
            Self::Paint => 0.1,
        }
    }
}

/// One search of the grid.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The task.
    pub task: Task,
    /// τ of the library, seconds.
    pub tau: f64,
    /// ξ of the library, radians.
    pub xi: f64,
    /// Primitives in the library.
    pub primitives: usize,
    /// Depth d.
    pub depth: usize,
    /// Points met.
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
    /// The primitive sequence found.
    pub sequence: Vec<usize>,
    /// The features after each point.
    pub achieved: Vec<Vec<f64>>,
    /// The executed sequence (none if empty).
    pub execution: Option<Execution>,
}

/// A task's inputs.
#[derive(Debug)]
pub struct TaskData {
    /// The scene.
    pub scene: Scene,
    /// The demonstrations.
    pub repetitions: Vec<TimeSeries>,
    /// Their generalization.
    pub generalization: Generalization,
    /// The generalized trajectory, sampled.
    pub reference: TimeSeries,
    /// The search points.
    pub points: ScenePoints,
}

/// Everything the demo computed, for the report.
#[derive(Debug)]
pub struct Demo {
    /// Whether this was the reduced grid.
    pub quick: bool,
    /// Clean and paint inputs.
    pub tasks: Vec<(Task, TaskData)>,
    /// The guided trajectory.
    pub guided: Guided,
    /// Segments at each τ.
    pub segments: Vec<Segments>,
    /// The libraries, τ then count.
    pub libraries: Vec<Library>,
    /// Every search.
    pub runs: Vec<RunResult>,
    /// Total wall time, seconds.
    pub seconds: f64,
}

fn task_data(task: Task) -> Result<TaskData> {
    let (scene, reps, k, snap) = match task {
        Task::Clean => {
            let o = demos::Options {
                repetitions: 7,
                seed: 1,
                noise_mm: 5.0,
            };
            (Scene::load("teo-clean")?, demos::clean(&o)?, None, false)
        }
        Task::Paint => {
            let o = demos::Options {
                repetitions: 4,
                seed: 1,
                noise_mm: 5.0,
            };
            (Scene::load("teo-paint")?, demos::paint(&o)?, Some(16), true)
        }
    };
    let g = generalize::generalize(&reps, 1.0)?;
    let reference = g.sample(200)?;
    let quanta = scene.quanta();
    let points = search::points_from_reference(
        &reference,
        scene.columns(),
        k,
        snap.then_some(quanta.as_slice()),
    )?;
    Ok(TaskData {
        scene,
        repetitions: reps,
        generalization: g,
        reference,
        points,
    })
}

fn search_run(task: Task, data: &TaskData, library: &Library, depth: usize) -> Result<RunResult> {
    let motions = Motions::bind(&data.scene, library, "demo library")?;
    let problem = SceneProblem::new(&data.scene, &motions, &data.points);
    let options = Options {
        epsilon: task.epsilon(),
        depth,
        ..Options::default()
    };
    let started = Instant::now();
    let outcome = search::search(&problem, &options, &Silent, &AtomicBool::new(false))?;
    let seconds = started.elapsed().as_secs_f64();
    let (execution, achieved) = search::replay(&data.scene, &motions, &outcome)?;
    let costs: Vec<f64> = outcome
        .steps
        .iter()
        .map(|s| s.cost.unwrap_or(f64::NAN))
        .collect();
    Ok(RunResult {
        task,
        tau: library.tau_s(),
        xi: library.xi_rad(),
        primitives: library.len(),
        depth,
        met: outcome.steps.iter().filter(|s| s.met).count(),
        points: outcome.steps.len(),
        max_cost: costs.iter().copied().fold(f64::NAN, f64::max),
        mean_cost: costs.iter().sum::<f64>() / costs.len() as f64,
        nodes: outcome.steps.iter().map(|s| s.nodes).sum(),
        seconds,
        sequence: outcome.sequence,
        achieved,
        execution,
    })
}

/// Runs the demo (see the module docs); `progress` hears what it does.
///
/// # Errors
/// Only if an embedded default is broken: every input is generated here.
pub fn run(quick: bool, progress: &mut dyn FnMut(&str)) -> Result<Demo> {
    let started = Instant::now();
    progress("1/4 demonstrations: 7 clean and 4 paint repetitions, generalized (1 s intervals)");
    let tasks = vec![
        (Task::Clean, task_data(Task::Clean)?),
        (Task::Paint, task_data(Task::Paint)?),
    ];
    progress("2/4 guided trajectory: 47 s at 50 Hz of TEO's shoulder and elbow");
    let guided = simulate(&tasks[0].1.scene.chain, &SimulateOptions::default())?;
    let (taus, counts): (&[f64], &[usize]) = if quick {
        (&[0.5], &[15, 20])
    } else {
        (&[0.5, 1.0], &[5, 10, 15, 20])
    };
    progress(&format!(
        "3/4 primitives: τ = {taus:?} s, {counts:?} primitives each"
    ));
    let mut segments = Vec::new();
    let mut libraries = Vec::new();
    for &tau in taus {
        let s = primitives::segment(&guided, tau)?;
        for &n in counts {
            let choice = primitives::xi_for_count(&s, n)?;
            libraries.push(primitives::library(
                &s,
                choice.xi,
                "simulated guided trajectory",
            )?);
        }
        segments.push(s);
    }
    let depths: &[usize] = if quick { &[2, 3] } else { &[1, 2, 3] };
    let mut runs = Vec::new();
    for (task, data) in &tasks {
        for library in &libraries {
            for &d in depths {
                let r = search_run(*task, data, library, d)?;
                progress(&format!(
                    "4/4 search {}: τ = {} s, {} primitives, d = {d}: {} of {} points met in {:.3} s",
                    task.name(),
                    r.tau,
                    r.primitives,
                    r.met,
                    r.points,
                    r.seconds
                ));
                runs.push(r);
            }
        }
    }
    // Clean needs depth 4 with these primitives (see the module docs).
    if let Some(library) = libraries
        .iter()
        .find(|l| is_short(l.tau_s()) && l.len() == 20)
    {
        let r = search_run(Task::Clean, &tasks[0].1, library, 4)?;
        progress(&format!(
            "4/4 search clean: τ = 0.5 s, 20 primitives, d = 4: {} of {} points met in {:.3} s",
            r.met, r.points, r.seconds
        ));
        runs.push(r);
    }
    Ok(Demo {
        quick,
        tasks,
        guided,
        segments,
        libraries,
        runs,
        seconds: started.elapsed().as_secs_f64(),
    })
}

impl Demo {
    /// The data of a task.
    ///
    /// # Panics
    /// Never: both tasks are always run.
    #[must_use]
    pub fn task(&self, task: Task) -> &TaskData {
        &self
            .tasks
            .iter()
            .find(|(t, _)| *t == task)
            .expect("both tasks run")
            .1
    }

    /// The best run of a task: most points met, then lowest mean cost, then
    /// fewest nodes.
    #[must_use]
    pub fn best(&self, task: Task) -> Option<&RunResult> {
        self.runs.iter().filter(|r| r.task == task).max_by(|a, b| {
            a.met
                .cmp(&b.met)
                .then(b.mean_cost.total_cmp(&a.mean_cost))
                .then(b.nodes.cmp(&a.nodes))
        })
    }

    /// Figs. 6–7: the reference and the achieved trajectories of the
    /// deepest run of each τ = 0.5 s library.
    ///
    /// # Errors
    /// Never for finite data.
    ///
    /// # Panics
    /// Never: only runs with an execution are drawn.
    pub fn task_figure(&self, task: Task) -> Result<Figure> {
        let data = self.task(task);
        let depth = self
            .runs
            .iter()
            .filter(|r| r.task == task)
            .map(|r| r.depth)
            .max()
            .unwrap_or(1);
        let chosen: Vec<&RunResult> = self
            .runs
            .iter()
            .filter(|r| {
                r.task == task
                    && is_short(r.tau)
                    && r.depth == depth.min(3)
                    && r.execution.is_some()
            })
            .collect();
        let labels: Vec<String> = chosen
            .iter()
            .map(|r| {
                format!(
                    "{} primitives, d = {}: {}/{} met",
                    r.primitives, r.depth, r.met, r.points
                )
            })
            .collect();
        let runs: Vec<Run<'_>> = chosen
            .iter()
            .zip(&labels)
            .map(|(r, label)| Run {
                label,
                features: &r.execution.as_ref().expect("filtered").features,
                at_points: Some(r.achieved.as_slice()),
            })
            .collect();
        let title = format!(
            "SICS on {}: reference and achieved (τ = 0.5 s libraries)",
            task.name()
        );
        figures::features(
            &data.scene,
            Some((&data.reference, &data.points)),
            &runs,
            &title,
        )
    }

    /// Fig. 8: the paint wall after the best paint run, with the hand path.
    #[must_use]
    pub fn wall_figure(&self) -> Option<Figure> {
        let best = self.best(Task::Paint)?;
        let e = best.execution.as_ref()?;
        let title = format!(
            "Paint wall after the best run ({} primitives, d = {}, {}/{} points met)",
            best.primitives, best.depth, best.met, best.points
        );
        Some(figures::scene(
            &self.task(Task::Paint).scene,
            &e.state,
            Some(&e.path),
            &title,
        ))
    }

    /// The ξ-versus-count sweep of every τ.
    #[must_use]
    pub fn sweep_figure(&self) -> Figure {
        figures::sweep(&self.segments, 60)
    }

    /// Fig. 3: two segments (the first two primitives of the first
    /// library) in the plane of the first two joints, with the distances
    /// between time-aligned samples whose sum is J.
    #[must_use]
    pub fn comparison_figure(&self) -> Figure {
        // Two kept primitives of the first library: distinct by construction.
        let kept: Vec<usize> = self.libraries[0]
            .primitives()
            .iter()
            .map(|p| p.segment)
            .collect();
        let (a, b) = (kept[0], kept.get(1).copied().unwrap_or(kept[0]));
        figures::comparison(&self.segments[0], a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_demo_meets_both_tasks() {
        let demo = run(true, &mut |_| {}).unwrap();
        let clean = demo.best(Task::Clean).unwrap();
        let paint = demo.best(Task::Paint).unwrap();
        assert_eq!(clean.met, clean.points);
        assert_eq!((paint.met, paint.points), (16, 16));
        assert!(demo.wall_figure().is_some());
        for f in [
            demo.task_figure(Task::Clean).unwrap(),
            demo.sweep_figure(),
            demo.comparison_figure(),
        ] {
            assert!(f.to_svg().unwrap().contains("<svg"));
        }
    }
}
