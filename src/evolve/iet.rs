//! Incrementally Evolved Trajectories (IET): point by point, keeping what
//! was found.
//!
//! For point k in order, CMA-ES evolves one via-point (the library's
//! joints, in the unit box), starting from the configuration the kept
//! segments end at, with σ₀ ([`super::Settings::sigma0`]). An evaluation
//! simulates one segment, from the kept state to the candidate (repaired
//! into the box, penalized by the squared distance repaired), and scores
//! it by SICS's cost at point k, the distance of the features after it
//! to X_k; an infeasible segment (an obstacle) ranks last (10¹²). The
//! first candidate, in sampling order, whose cost is below ε is accepted
//! and kept, as SICS accepts its first node under ε; otherwise, once the
//! point's budget of evaluations is spent, the lowest-cost feasible
//! segment is kept (none, if none was feasible: the arm holds). A
//! stalled CMA-ES restarts from the kept configuration with σ₀. The
//! next point starts where the kept segment ends.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::cmaes::Cmaes;
use super::fte::Counts;
use super::trajectory::{Space, run_segments};
use super::{Evolved, INFEASIBLE, Settings, interrupted, outcome};
use crate::error::Result;
use crate::rng::Rng;
use crate::scene::State;
use crate::task::ScenePoints;

/// One candidate segment: its cost (`None` if infeasible), the penalty,
/// its samples and the state after it.
struct Scored {
    cost: Option<f64>,
    penalty: f64,
    samples: Vec<Vec<f64>>,
    after: State,
}

fn score(space: &Space<'_>, from: &State, x: &[f64], target: &[f64]) -> Result<Scored> {
    let scene = space.scene();
    let mut q = Vec::with_capacity(x.len());
    let penalty = space.repair(x, &mut q);
    let samples = space.segment(&space.joints_of(from), &q);
    let library = space.library(vec![samples.clone()], "IET candidate")?;
    let mut after = *from;
    let ran = run_segments(space, &library, from, |_, state| after = *state)?;
    let cost = (ran == 1).then(|| {
        let mut measured = vec![0.0; scene.width()];
        scene.measure(&after, &mut measured);
        scene.distance(&measured, target)
    });
    Ok(Scored {
        cost,
        penalty,
        samples,
        after,
    })
}

/// Runs IET (see the module docs).
///
/// # Errors
/// As [`Cmaes::new`] and the segments' binding; [`crate::Error::Interrupted`]
/// once `stop` is set.
pub fn evolve(
    space: &Space<'_>,
    points: &ScenePoints,
    settings: &Settings,
    stop: &AtomicBool,
) -> Result<Evolved> {
    let scene = space.scene();
    let k = points.values.len();
    let mut rng = Rng::new(settings.seed);
    let mut state = scene.initial_state();
    let mut kept: Vec<Vec<Vec<f64>>> = Vec::new();
    let mut per_point = Vec::with_capacity(k);
    let mut restarts = 0;
    let mut xs = Vec::new();
    let mut met = 0;
    for (target, value) in points.values.iter().enumerate() {
        let mean0 = space.unit(&state.q[..scene.chain.dof()]);
        let mut es = Cmaes::new(&mean0, settings.sigma0, settings.population)?;
        let mut evaluations: u64 = 0;
        let mut best: Option<(f64, Scored)> = None;
        let mut accepted = false;
        while evaluations < settings.budget && !accepted {
            if stop.load(Ordering::Relaxed) {
                return Err(interrupted(target, k, met));
            }
            es.ask(&mut rng, &mut xs);
            let count = xs.len().min((settings.budget - evaluations) as usize);
            let scored: Vec<Result<Scored>> = xs[..count]
                .par_iter()
                .map(|x| score(space, &state, x, value))
                .collect();
            let scored: Vec<Scored> = scored.into_iter().collect::<Result<_>>()?;
            let values: Vec<f64> = scored
                .iter()
                .map(|s| s.cost.map_or(INFEASIBLE, |c| c + s.penalty))
                .collect();
            for s in scored {
                evaluations += 1;
                let Some(cost) = s.cost else { continue };
                let first = cost < settings.epsilon;
                if first || best.as_ref().is_none_or(|(c, _)| cost < *c) {
                    best = Some((cost, s));
                }
                if first {
                    accepted = true;
                    break;
                }
            }
            if accepted || count < xs.len() {
                break;
            }
            es.tell(&xs, &values);
            if es.stalled().is_some() {
                restarts += 1;
                es = Cmaes::new(&mean0, settings.sigma0, settings.population)?;
            }
        }
        per_point.push(evaluations);
        if accepted {
            met += 1;
        }
        if let Some((_, s)) = best {
            kept.push(s.samples);
            state = s.after;
        } else {
            // Nothing feasible: the arm holds (an empty step).
            kept.push(Vec::new());
        }
    }
    // Points with no segment keep an empty entry above, for the steps.
    let evaluations = per_point.iter().sum();
    let held: Vec<bool> = kept.iter().map(Vec::is_empty).collect();
    let m = space.segment(&[0.0], &[0.0]).len();
    let segments: Vec<Vec<Vec<f64>>> = kept.into_iter().filter(|s| !s.is_empty()).collect();
    let segments = if segments.is_empty() {
        // A library has at least one primitive: one that holds, unused.
        vec![vec![vec![0.0; space.width()]; m]]
    } else {
        segments
    };
    let library = space.library(
        segments,
        &format!(
            "IET, CMA-ES seed {}: the evolved trajectory's segments, run in order",
            settings.seed
        ),
    )?;
    outcome(
        space,
        points,
        library,
        settings.epsilon,
        Some(&held),
        &Counts {
            engine: "iet",
            per_point: Some(per_point),
            evaluations,
            restarts,
        },
    )
}
