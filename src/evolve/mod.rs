//! Evolutionary execution: the CGDA framework's engines that GMP + SICS
//! set out to beat, beside them.
//!
//! ## Engines
//! - `fte`, Full Trajectory Evolution ([`fte`]): CMA-ES over the whole
//!   trajectory, K via-points, scored by the sum of SICS's point costs;
//! - `fte-dtw`: the same, scored by DTW to the K target points, as the
//!   lab's `cgdaExecution`;
//! - `iet`, Incrementally Evolved Trajectories ([`iet`]): CMA-ES point by
//!   point over one via-point, scored by SICS's cost at that point,
//!   keeping what was found.
//!
//! The via-points are joint configurations of the library's joints, and
//! segment k, from via-point k−1 to k, has the library's primitive length
//! ([`trajectory`]): the engines run through the same scene, kernel, joint
//! limits, obstacles and features as SICS, and the trajectory found is
//! written as a library of its segments run in order, which the timing
//! stage times as it times a searched sequence. The library the sweep
//! builds gives them its joints, its rate and its segment length only.
//!
//! ## Budget, counts and seeds
//! The budget is in simulated executions (evaluations), as SICS's is in
//! nodes. An FTE evaluation simulates a whole trajectory (K segments); an
//! IET evaluation simulates one segment, as a SICS node costs one
//! primitive from its parent. By default ([`default_budget`]) each engine
//! may simulate as many segments as SICS's whole trees at the run's depth
//! d with the library's n primitives: FTE Σ_{i≤d} nⁱ evaluations, IET as
//! many per point. Each stops earlier once it meets every point (FTE) or
//! the point (IET). The evaluations counted ([`crate::search::Step::nodes`])
//! are those up to the accepted candidate in sampling order, as SICS
//! counts its nodes up to the accepted one; FTE counts all of them on its
//! first point. [`crate::search::Work::applied`] counts the segments
//! simulated.
//!
//! The engines draw from one seeded generator ([`Settings::seed`]): a
//! result is a function of the scene, the points, the library's shape and
//! the seed. A generation's candidates are scored in parallel and taken
//! in their sampling order, so it does not depend on the thread count.
//! The sweep seeds them with the run's guided seed (a file source: the
//! file's FNV-1a digest).
//!
//! ## What they do not do
//! Time is not in their search: the timing stage judges their points on
//! time after the fact, as it judges SICS's with time out of the search.
//! They do not keep to a task's corridor.
//!
//! ## References
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "Action Effect
//!   Generalization, Recognition and Execution through Continuous
//!   Goal-Directed Actions", ICRA 2014 (execution by evolution, DTW fitness).
//! - R. Fernandez-Fernandez et al., 2018 (FTE, IET and OET), as the lab's
//!   `xgnitive` programs `cgdaExecution` and `cgdaExecutionIET` implement
//!   them (a steady-state GA over 3 joints × 9 points with DTW fitness;
//!   we evolve with CMA-ES).
//! - N. Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772.

pub mod cmaes;
pub mod fte;
pub mod iet;
pub mod trajectory;

use std::sync::atomic::AtomicBool;

use crate::error::{Error, Result};
use crate::primitives::Library;
use crate::scene::Scene;
use crate::search::{EngineInfo, Outcome, Step, Work, tree_size};
use crate::task::ScenePoints;
use fte::Counts;
use trajectory::{Space, run_segments};

/// How an infeasible segment ranks: this much per segment not run, past
/// any cost.
pub(crate) const INFEASIBLE: f64 = 1e12;

/// FTE's fitness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fitness {
    /// Σ_k of SICS's cost at point k.
    Points,
    /// DTW (Euclidean) of the features after each segment to the points.
    Dtw,
}

impl Fitness {
    fn name(self) -> &'static str {
        match self {
            Self::Points => "the sum of the point costs",
            Self::Dtw => "DTW to the points",
        }
    }

    fn engine(self) -> &'static str {
        match self {
            Self::Points => "fte",
            Self::Dtw => "fte-dtw",
        }
    }
}

/// The evolutionary engines, by name.
pub const ENGINES: &[EngineInfo] = &[
    EngineInfo {
        name: "fte",
        summary: "Full Trajectory Evolution: CMA-ES over K via-points, fitness the sum of the point costs",
    },
    EngineInfo {
        name: "fte-dtw",
        summary: "Full Trajectory Evolution with the lab's fitness, DTW to the points",
    },
    EngineInfo {
        name: "iet",
        summary: "Incrementally Evolved Trajectories: CMA-ES point by point, keeping what was found",
    },
];

/// Whether `name` is an evolutionary engine ([`ENGINES`]).
#[must_use]
pub fn is_engine(name: &str) -> bool {
    ENGINES.iter().any(|e| e.name == name)
}

/// An evolutionary run's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The generator's seed.
    pub seed: u64,
    /// Evaluations: FTE's in all, IET's per point.
    pub budget: u64,
    /// The initial step size, in unit coordinates (each joint's range is
    /// 1). By default ¼: Hansen's advice that the optimum lie within
    /// m ± 2σ₀, the box's width.
    pub sigma0: f64,
    /// λ; by default CMA-ES's 4 + ⌊3 ln n⌋.
    pub population: Option<usize>,
    /// Acceptance threshold ε, the task's.
    pub epsilon: f64,
}

impl Settings {
    /// Seed `seed`, budget `budget`, threshold `epsilon` and the defaults.
    #[must_use]
    pub fn new(seed: u64, budget: u64, epsilon: f64) -> Self {
        Self {
            seed,
            budget,
            sigma0: 0.25,
            population: None,
            epsilon,
        }
    }
}

/// The default budget (see the module docs): Σ_{i≤d} nⁱ, SICS's tree of
/// one point with `primitives` n at depth d, FTE's evaluations in all and
/// IET's per point; capped at `max_nodes`.
#[must_use]
pub fn default_budget(primitives: usize, depth: usize, max_nodes: u64) -> u64 {
    tree_size(primitives, depth).min(max_nodes)
}

/// What an evolutionary engine found.
#[derive(Debug, Clone)]
pub struct Evolved {
    /// The trajectory's segments, a library run in order.
    pub library: Library,
    /// Its steps (point k: the segment that ends at it, or none where the
    /// arm holds) and what it cost.
    pub outcome: Outcome,
    /// Times a stalled CMA-ES was restarted.
    pub restarts: usize,
}

/// Runs evolutionary engine `engine` in `scene` towards `points`, with
/// `library`'s joints, rate and segment length.
///
/// # Errors
/// [`Error::UnknownEngine`] for a name not in [`ENGINES`];
/// [`Error::InvalidParameter`] for ε ≤ 0, no budget or a bad σ₀;
/// [`Error::Interrupted`] once `stop` is set; as [`Space::new`].
pub fn run(
    scene: &Scene,
    points: &ScenePoints,
    library: &Library,
    engine: &str,
    settings: &Settings,
    stop: &AtomicBool,
) -> Result<Evolved> {
    if !(settings.epsilon.is_finite() && settings.epsilon > 0.0) {
        return Err(Error::InvalidParameter {
            field: crate::error::Field::Epsilon,
            message: format!("must be positive, got {}", settings.epsilon),
        });
    }
    if settings.budget == 0 {
        return Err(Error::InvalidParameter {
            field: crate::error::Field::MaxNodes,
            message: "an evolutionary engine needs at least one evaluation".into(),
        });
    }
    let space = Space::new(scene, library)?;
    match engine {
        "fte" => fte::evolve(&space, points, settings, Fitness::Points, stop),
        "fte-dtw" => fte::evolve(&space, points, settings, Fitness::Dtw, stop),
        "iet" => iet::evolve(&space, points, settings, stop),
        _ => Err(Error::UnknownEngine {
            name: engine.to_owned(),
            available: ENGINES
                .iter()
                .map(|e| e.name)
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

fn interrupted(point: usize, points: usize, met: usize) -> Error {
    Error::Interrupted {
        point: point + 1,
        points,
        depth: 0,
        met,
    }
}

/// The outcome of `library`'s segments run in order from the scene's
/// start: point k gets the next segment unless `held[k]` (IET: nothing
/// was feasible there), and, once a segment is infeasible (FTE), no more.
fn outcome(
    space: &Space<'_>,
    points: &ScenePoints,
    library: Library,
    epsilon: f64,
    held: Option<&[bool]>,
    counts: &Counts,
) -> Result<Evolved> {
    let scene = space.scene();
    let initial = scene.initial_state();
    let mut states = Vec::new();
    run_segments(space, &library, &initial, |_, s| states.push(*s))?;
    let mut measured = vec![0.0; scene.width()];
    let mut next = 0;
    let mut state = initial;
    let mut steps = Vec::with_capacity(points.values.len());
    let mut sequence = Vec::new();
    for (k, target) in points.values.iter().enumerate() {
        let moves = !held.is_some_and(|h| h[k]) && next < states.len();
        let actions = if moves {
            state = states[next];
            sequence.push(next);
            next += 1;
            vec![next - 1]
        } else {
            Vec::new()
        };
        scene.measure(&state, &mut measured);
        let cost = scene.distance(&measured, target);
        steps.push(Step {
            actions,
            cost: Some(cost),
            met: cost < epsilon,
            nodes: match &counts.per_point {
                Some(per) => per[k],
                None if k == 0 => counts.evaluations,
                None => 0,
            },
            time_limited: false,
        });
    }
    // FTE simulates K segments per evaluation (fewer when one is
    // infeasible: counted as K, an upper bound); IET one.
    let segments_run = match &counts.per_point {
        Some(_) => counts.evaluations,
        None => counts
            .evaluations
            .saturating_mul(points.values.len() as u64),
    };
    let applied = segments_run + sequence.len() as u64;
    let steps_per = (library.samples() - 1) as u64;
    Ok(Evolved {
        outcome: Outcome {
            steps,
            sequence,
            work: Work {
                engine: counts.engine,
                nodes: counts.evaluations,
                applied,
                samples: applied.saturating_mul(steps_per),
            },
        },
        library,
        restarts: counts.restarts,
    })
}

#[cfg(test)]
mod tests;
