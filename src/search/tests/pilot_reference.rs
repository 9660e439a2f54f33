//! The pilot method written literally, as the reference the engine's
//! pilot is checked against: no kept rollout, no kept searches of equal
//! states, and every look-ahead search run by the naive engine (which
//! re-executes P + C from the start for every node and keeps no state
//! between depths). Only the candidates' walk is shared with the engine.

use super::super::pilot::candidates;
use super::super::{Found, Naive, Point, Problem, Step, Strategy};
use crate::error::Result;

/// The reference pilot (see the module docs).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ReferencePilot;

impl Strategy for ReferencePilot {
    const NAME: &'static str = "reference-pilot";
    const SUMMARY: &'static str = "The pilot method, literally (test only)";

    type Memory<P: Problem> = ();

    fn point<P: Problem>(&self, point: &Point<'_, P>, (): &mut ()) -> Result<Found> {
        let found = candidates(point, point.options.candidates.max(1))?;
        let remaining = point.problem.targets() - point.target - 1;
        let mut chosen: Option<(usize, usize)> = None;
        for (k, candidate) in found.list.iter().enumerate() {
            if remaining == 0 || found.list.len() == 1 {
                chosen = Some((k, 0));
                break;
            }
            let mut after = point.prefix.to_vec();
            after.extend(candidate.seq.to_vec());
            let reach = reach(point, candidate.state, after)?;
            if chosen.is_none_or(|(_, best)| reach > best) {
                chosen = Some((k, reach));
            }
            if reach == remaining {
                break;
            }
        }
        let step = match chosen {
            None => Step {
                actions: Vec::new(),
                cost: None,
                met: false,
                nodes: 0,
                time_limited: false,
            },
            Some((k, _)) => Step {
                actions: found.list[k].seq.to_vec(),
                cost: Some(found.list[k].cost),
                met: found.met,
                nodes: 0,
                time_limited: false,
            },
        };
        Ok(Found { step, applied: 0 })
    }
}

/// How many points after `point` SICS (the naive engine) meets in a row
/// from `state`, the state after `after`.
fn reach<P: Problem>(
    point: &Point<'_, P>,
    mut state: P::State,
    mut after: Vec<usize>,
) -> Result<usize> {
    let problem = point.problem;
    let mut scratch = problem.scratch();
    let mut met = 0;
    for target in point.target + 1..problem.targets() {
        let start = problem.begin(&state, target);
        let ahead = Point {
            problem,
            options: point.options,
            target,
            start,
            prefix: &after,
            observer: point.observer,
            stop: point.stop,
            deadline: None,
            met: point.met,
            fallback: false,
        };
        let found = Naive.point(&ahead, &mut ())?;
        if !found.step.met {
            break;
        }
        for &a in &found.step.actions {
            state = problem
                .apply(&state, a, &mut scratch)
                .expect("a met step is feasible");
        }
        after.extend_from_slice(&found.step.actions);
        met += 1;
    }
    Ok(met)
}
