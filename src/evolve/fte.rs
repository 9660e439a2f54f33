//! Full Trajectory Evolution (FTE): one individual is the whole trajectory.
//!
//! The genotype is the K via-points (one per target point, K × the
//! library's joints, in the unit box), so individual i's segment k ends
//! where point k is judged. CMA-ES starts with every via-point at the
//! scene's initial configuration and σ₀ ([`super::Settings::sigma0`]);
//! each evaluation simulates the whole trajectory and scores it by its
//! [`Fitness`]:
//! - [`Fitness::Points`]: Σ_k of SICS's cost at point k, the distance of
//!   the features after segment k to X_k;
//! - [`Fitness::Dtw`]: the lab's, the DTW distance (Euclidean cost)
//!   between the features after each segment and the K target points.
//!
//! A candidate is repaired into the box before it is simulated and
//! penalized by the squared distance repaired (in unit coordinates). A
//! trajectory whose segment j is infeasible (an obstacle) holds the
//! state after segment j−1 for the later points, and ranks after every
//! trajectory that runs further (10¹² per segment not run). The search
//! stops at the first candidate, in sampling order, that meets every
//! point (each cost below ε), or when the budget of evaluations is
//! spent; a stalled CMA-ES restarts from the start with σ₀. The result is
//! the candidate accepted or, failing that, the one of lowest fitness.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::cmaes::Cmaes;
use super::trajectory::{Space, run_segments};
use super::{Evolved, Fitness, INFEASIBLE, Settings, interrupted, outcome};
use crate::error::Result;
use crate::recognize::dtw::{Cost, Dtw};
use crate::rng::Rng;
use crate::task::ScenePoints;

/// One candidate's evaluation.
struct Scored {
    fitness: f64,
    all_met: bool,
}

/// The via-points of unit coordinates `x`, repaired, as segments from the
/// scene's initial configuration; and the penalty.
fn segments(space: &Space<'_>, x: &[f64]) -> (Vec<Vec<Vec<f64>>>, f64) {
    let width = space.width();
    let mut q = Vec::with_capacity(x.len());
    let penalty = space.repair(x, &mut q);
    let start = space.scene().initial_state();
    let mut from = space.joints_of(&start);
    let segments = q
        .chunks(width)
        .map(|to| {
            let s = space.segment(&from, to);
            from.clear();
            from.extend_from_slice(to);
            s
        })
        .collect();
    (segments, penalty)
}

fn score(
    space: &Space<'_>,
    points: &ScenePoints,
    x: &[f64],
    fitness: Fitness,
    epsilon: f64,
) -> Result<Scored> {
    let scene = space.scene();
    let (segments, penalty) = segments(space, x);
    let k = segments.len();
    let library = space.library(segments, "FTE candidate")?;
    let width = scene.width();
    let mut features = vec![0.0; k * width];
    let initial = scene.initial_state();
    let mut last = initial;
    let ran = run_segments(space, &library, &initial, |i, state| {
        scene.measure(state, &mut features[i * width..(i + 1) * width]);
        last = *state;
    })?;
    // The points after an infeasible segment see the state held.
    for i in ran..k {
        scene.measure(&last, &mut features[i * width..(i + 1) * width]);
    }
    let costs: Vec<f64> = (0..k)
        .map(|i| scene.distance(&features[i * width..(i + 1) * width], &points.values[i]))
        .collect();
    let discrepancy = match fitness {
        Fitness::Points => costs.iter().sum(),
        Fitness::Dtw => {
            let targets: Vec<f64> = points.values.iter().flatten().copied().collect();
            Dtw::new(Cost::Euclidean, None).distance(&features, &targets, width)?
        }
    };
    Ok(Scored {
        fitness: discrepancy + penalty + INFEASIBLE * (k - ran) as f64,
        all_met: ran == k && costs.iter().all(|c| *c < epsilon),
    })
}

/// Runs FTE (see the module docs).
///
/// # Errors
/// As [`Cmaes::new`] and the segments' binding; [`crate::Error::Interrupted`]
/// once `stop` is set.
pub fn evolve(
    space: &Space<'_>,
    points: &ScenePoints,
    settings: &Settings,
    fitness: Fitness,
    stop: &AtomicBool,
) -> Result<Evolved> {
    let scene = space.scene();
    let k = points.values.len();
    let start = space.unit(&scene.initial);
    let mean0: Vec<f64> = (0..k).flat_map(|_| start.iter().copied()).collect();
    let mut rng = Rng::new(settings.seed);
    let mut es = Cmaes::new(&mean0, settings.sigma0, settings.population)?;
    let mut xs = Vec::new();
    let mut best: Option<(f64, Vec<f64>)> = None;
    let mut accepted: Option<Vec<f64>> = None;
    let mut evaluations: u64 = 0;
    let mut restarts = 0;
    while evaluations < settings.budget && accepted.is_none() {
        if stop.load(Ordering::Relaxed) {
            return Err(interrupted(0, k, 0));
        }
        es.ask(&mut rng, &mut xs);
        let count = xs.len().min((settings.budget - evaluations) as usize);
        let scored: Vec<Result<Scored>> = xs[..count]
            .par_iter()
            .map(|x| score(space, points, x, fitness, settings.epsilon))
            .collect();
        let scored: Vec<Scored> = scored.into_iter().collect::<Result<_>>()?;
        for (x, s) in xs.iter().zip(&scored) {
            evaluations += 1;
            if best.as_ref().is_none_or(|(f, _)| s.fitness < *f) {
                best = Some((s.fitness, x.clone()));
            }
            if s.all_met {
                accepted = Some(x.clone());
                break;
            }
        }
        if accepted.is_some() || count < xs.len() {
            break;
        }
        let values: Vec<f64> = scored.iter().map(|s| s.fitness).collect();
        es.tell(&xs, &values);
        if es.stalled().is_some() {
            restarts += 1;
            es = Cmaes::new(&mean0, settings.sigma0, settings.population)?;
        }
    }
    let x = accepted.or(best.map(|(_, x)| x)).unwrap_or(mean0);
    let (segments, _) = segments(space, &x);
    let library = space.library(
        segments,
        &format!(
            "FTE ({}), CMA-ES seed {}: the evolved trajectory's segments, run in order",
            fitness.name(),
            settings.seed
        ),
    )?;
    outcome(
        space,
        points,
        library,
        settings.epsilon,
        None,
        &Counts {
            engine: fitness.engine(),
            per_point: None,
            evaluations,
            restarts,
        },
    )
}

/// What an engine counted, for its [`crate::search::Outcome`].
pub(super) struct Counts {
    pub engine: &'static str,
    /// IET's evaluations per point; `None` for FTE (all on the first).
    pub per_point: Option<Vec<u64>>,
    pub evaluations: u64,
    pub restarts: usize,
}
