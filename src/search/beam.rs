//! Beam search over points: several partial solutions carried side by
//! side, so an early choice that leads nowhere can be dropped later.
//!
//! ## Algorithm
//! A partial solution is a sequence for the points so far, with how many
//! of them it met and the sum of its costs. The beam starts with the empty
//! one at the first point. For each point in order:
//! 1. **Expand.** From each partial's state, walk the point's tree in SICS's
//!    order and take its candidates, as the pilot does: the first M
//!    sequences with cost < ε ([`Options::candidates`]) or, if none has, the
//!    M lowest-cost ones. Each candidate extends its partial into a child.
//!    A partial with no feasible candidate carries on unchanged, the point
//!    unmet.
//! 2. **Keep** the W best children ([`Options::width`]): more points met
//!    first, then the lower sum of costs, then the earlier (parent, then
//!    candidate order), with at most ⌈W/2⌉ children of any one parent, so
//!    the beam does not fill with near-copies of one state.
//!
//! At the end the best partial is the search's sequence. It is found at
//! the first point and carried in the search's
//! [`Memory`](super::Strategy::Memory): the later points hand on its steps.
//!
//! ## What it guarantees
//! - With W = 1 and M = 1 it is SICS. With W ≥ 1 the first child of the
//!   first partial is SICS's choice, but the beam ranks by points met so
//!   far, so it may drop SICS's line for one that meets as many with a
//!   lower cost: it promises nothing against SICS point by point. It never
//!   ends with fewer points met than the best partial it ever kept.
//! - Deterministic whatever the thread count: partials are expanded in
//!   parallel and their children collected in order.
//!
//! ## What it costs
//! Up to W candidate walks per point, each one SICS tree walk that goes on
//! until M acceptable nodes: about W times SICS where points are met, W
//! full trees where one is not. No rollouts, so it is much cheaper than the
//! pilot where points are hard. [`Options::max_nodes`] bounds each tree;
//! [`Options::time_limit`] bounds each point's expansion (the beam keeps
//! what it has expanded when it runs out, and the point is marked
//! time-limited).
//!
//! ## Our interpretations
//! - A step's nodes ([`Step::nodes`]) are the nodes of all its partials'
//!   walks: the work the beam did for that point.
//! - W = 8 by default, the prototype study's width; M is shared with the
//!   pilot (10). Neither is tuned here.

use std::time::Instant;

use rayon::prelude::*;

use super::pilot::{Lookahead, Plan, candidates};
use super::{Found, Options, Point, Problem, Step, Strategy};
use crate::error::Result;

/// Beam search over points, W partial solutions wide.
#[derive(Debug, Clone, Copy, Default)]
pub struct Beam;

/// A partial solution: its state and its steps from the first point.
#[derive(Debug, Clone)]
struct Partial<S> {
    state: S,
    steps: Vec<Step>,
    met: usize,
    cost: f64,
}

impl Strategy for Beam {
    const NAME: &'static str = "beam";
    const SUMMARY: &'static str =
        "Beam over points: keep the W partial solutions that met most points, M candidates each";

    type Memory<P: Problem> = Plan;

    fn point<P: Problem>(&self, point: &Point<'_, P>, plan: &mut Plan) -> Result<Found> {
        if let Some(step) = plan.next(point.target, point.prefix) {
            return Ok(Found { step, applied: 0 });
        }
        let (steps, applied) = beam(point)?;
        *plan = Plan::of(point.target, point.prefix.to_vec(), steps);
        let step = plan
            .next(point.target, point.prefix)
            .expect("the beam has a step for every point");
        Ok(Found { step, applied })
    }
}

/// The whole beam from `point` to the last point: the best partial's
/// steps, and the calls of [`Problem::apply`].
fn beam<P: Problem>(point: &Point<'_, P>) -> Result<(Vec<Step>, u64)> {
    let problem = point.problem;
    let options: &Options = point.options;
    let (m, width) = (options.candidates.max(1), options.width.max(1));
    let per_parent = width.div_ceil(2);
    let mut beam = vec![Partial {
        state: point.start,
        steps: Vec::new(),
        met: 0,
        cost: 0.0,
    }];
    let mut applied = 0;
    let observer = Lookahead(point.observer);
    for target in point.target..problem.targets() {
        let deadline = if target == point.target {
            point.deadline
        } else {
            options.time_limit.and_then(|t| Instant::now().checked_add(t))
        };
        let expanded: Vec<_> = beam
            .par_iter()
            .map(|partial| {
                let mut prefix = point.prefix.to_vec();
                for s in &partial.steps {
                    prefix.extend_from_slice(&s.actions);
                }
                let here = Point {
                    problem,
                    options,
                    target,
                    start: problem.begin(&partial.state, target),
                    prefix: &prefix,
                    observer: &observer,
                    stop: point.stop,
                    deadline,
                    met: point.met,
                    fallback: true,
                };
                candidates(&here, m)
            })
            .collect::<Result<_>>()?;
        let nodes: u64 = expanded.iter().map(|c| c.nodes).sum();
        let time_limited = expanded.iter().any(|c| c.timed_out);
        applied += expanded.iter().map(|c| c.applied).sum::<u64>();
        // Children in (parent, candidate) order; ranked stably below.
        let mut children: Vec<(usize, Partial<P::State>)> = Vec::new();
        for (parent, (partial, found)) in beam.iter().zip(&expanded).enumerate() {
            if found.list.is_empty() {
                let mut child = partial.clone();
                child.steps.push(Step {
                    actions: Vec::new(),
                    cost: None,
                    met: false,
                    nodes: 0,
                    time_limited,
                });
                children.push((parent, child));
                continue;
            }
            for c in &found.list {
                let mut child = partial.clone();
                child.state = c.state;
                child.met += usize::from(found.met);
                child.cost += c.cost;
                child.steps.push(Step {
                    actions: c.seq.to_vec(),
                    cost: Some(c.cost),
                    met: found.met,
                    nodes: 0,
                    time_limited,
                });
                children.push((parent, child));
            }
        }
        children.sort_by(|(_, a), (_, b)| b.met.cmp(&a.met).then(a.cost.total_cmp(&b.cost)));
        let mut taken = vec![0usize; beam.len()];
        let mut next = Vec::with_capacity(width);
        for (parent, child) in children {
            if next.len() == width {
                break;
            }
            if taken[parent] < per_parent {
                taken[parent] += 1;
                next.push(child);
            }
        }
        // The step's nodes are the whole level's, on the partial that
        // carries on (every kept one, as they share the level).
        for partial in &mut next {
            if let Some(last) = partial.steps.last_mut() {
                last.nodes = nodes;
            }
        }
        beam = next;
        if point.stopped() {
            return Err(point.interrupted(options.depth));
        }
    }
    Ok((beam.swap_remove(0).steps, applied))
}
