//! The pilot method: at each point, look ahead before committing.
//!
//! ## Algorithm
//! SICS commits, at each point, the first acceptable sequence it meets,
//! however badly it leaves the arm for the points after it. The pilot
//! method (Duin & Voß 1999) tries several and commits the one whose
//! future looks best, where the future is judged by running the greedy
//! heuristic itself, the *pilot*, to the end. For point i, with P chosen so
//! far:
//! 1. **Candidates.** Walk the point's tree in SICS's order (depth 1..d,
//!    each depth in lexicographic order) and keep the first M sequences C
//!    with cost < ε that the problem accepts ([`Options::candidates`],
//!    [`Problem::is_acceptable`]). If none has, the point cannot
//!    be met: keep instead the M lowest-cost ones (ties: the earlier in that
//!    order), which SICS's fallback is the first of.
//! 2. **Rollouts.** For each candidate in turn, roll SICS out from the
//!    state after P + C over points i+1, i+2, … and count how many it meets
//!    in a row before the first it misses: the candidate's *reach*.
//! 3. **Commit** the candidate with the longest reach (ties: the earlier
//!    candidate). A rollout that meets every remaining point cannot be
//!    beaten, so the candidates after it are not rolled out.
//!
//! The last point has no future and commits SICS's choice.
//!
//! ## Reuse
//! The rollout of the committed candidate is kept in the search's
//! [`Memory`](super::Strategy::Memory). At the next point, the first
//! candidate is the one SICS picks (the first acceptable), which is that
//! rollout's own next step, so its rollout is the rest of the stored one and
//! is not run again. The candidates' enumeration and the rollouts use the
//! incremental engine's walk, its exact pruning and its kept short
//! prefixes included (a deeper depth takes the states of the prefixes of
//! one and two actions from the shallower one, instead of applying them
//! again); rollouts run their points one after another, each point
//! parallel inside.
//!
//! A rollout point's search is a function of the point and the state it
//! starts from, and different candidates often lead to equal states:
//! primitives act in joint space, so [a, b] and [b, a] end at the same
//! joints, and where nothing else differs (no paint, or the same cells
//! painted) the states are equal. Every rollout point searched is kept in
//! the search's memory, by point and start state ([`Problem::State`]'s
//! equality), with what it found; a rollout that reaches a point from a
//! state equal to a kept one takes the kept step instead of searching
//! again. Its nodes are counted as if it ran (the nodes are the pilot
//! method's, as without the reuse); the actions applied show the saving.
//! A search cut short by the time limit is not kept. On the clean task's
//! slowest failing runs about half the rollout points are such repeats.
//!
//! ## What it guarantees
//! - The first candidate's rollout is SICS from here, and a committed
//!   rollout's reach only grows from point to point (its tail is the next
//!   point's first candidate). So the pilot meets every point up to where
//!   SICS first misses, and at least one more wherever any candidate
//!   reaches further: where SICS meets every point, so does the pilot, with
//!   the same sequences. It does not promise to meet as many points in
//!   total, after its first miss, as SICS.
//! - Deterministic whatever the thread count: candidates are rolled out in
//!   order, and every walk inside is the incremental engine's.
//!
//! ## What it costs
//! Up to M rollouts per point, each up to the remaining points' SICS
//! searches: O(M·K) SICS searches per point in the worst case, O(M·K²) in
//! all. In practice a rollout ends at its first miss and the candidates
//! stop at the first full reach, so where SICS succeeds the pilot costs
//! SICS plus the candidates' enumeration. [`Options::max_nodes`] bounds
//! each tree searched (the point's and every rollout point's), not their
//! sum; [`Options::time_limit`] bounds the point with its rollouts: when it
//! runs out, the best candidate rolled out so far is committed and the
//! point is marked time-limited. The kept rollout searches take one state
//! and one step each, for the whole search (O(M·K²) of them at worst); a
//! rollout point looks among the kept searches of its own point, comparing
//! states.
//!
//! ## Our interpretations
//! - The reach counts the points met *in a row*: "the one that gets
//!   furthest", in the prototype study's words; a rollout stops at its
//!   first miss.
//! - A point's nodes ([`Step::nodes`]) are every node evaluated for it: the
//!   candidates' walk, up to the M-th acceptable node, and every rollout run
//!   for it (the committed rollout reused at the next point was counted
//!   where it was run; a rollout point taken from an equal state's search
//!   counts that search's nodes again).
//! - M = 10 by default, the prototype study's value (not tuned here).
//!
//! ## References
//! - C. Duin, S. Voß, "The pilot method: a strategy for heuristic
//!   repetition with application to the Steiner problem in graphs",
//!   Networks 34(3), 1999.

use super::sics::{self, Seq, Shallow};
use super::{Found, MAX_DEPTH, Observer, Point, Problem, Step, Strategy, incremental};
use crate::error::Result;

/// SICS with look-ahead by SICS rollouts over the following points.
#[derive(Debug, Clone, Copy, Default)]
pub struct Pilot;

/// Steps found ahead of the point being searched, for the points after:
/// the pilot's committed rollout, the beam's best partial.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    /// The point the steps start at.
    target: usize,
    /// The sequence (P) they start after.
    after: Vec<usize>,
    /// The steps, from `target` on.
    steps: Vec<Step>,
}

impl Plan {
    /// The plan of `steps` from point `target`, after `after`.
    pub(super) fn of(target: usize, after: Vec<usize>, steps: Vec<Step>) -> Self {
        Self {
            target,
            after,
            steps,
        }
    }

    /// The planned step for point `target` after `prefix`, if the plan
    /// holds one there; the plan then moves on to the next point.
    pub(super) fn next(&mut self, target: usize, prefix: &[usize]) -> Option<Step> {
        if self.target != target || self.after != prefix || self.steps.is_empty() {
            return None;
        }
        let step = self.steps.remove(0);
        self.after.extend_from_slice(&step.actions);
        self.target += 1;
        Some(step)
    }
}

/// A rollout point's search, kept for a later rollout that reaches an
/// equal state at the same point.
#[derive(Debug, Clone)]
struct Searched<S> {
    /// The state it started from ([`Problem::begin`]'s).
    start: S,
    /// What it found.
    step: Step,
    /// The state after its actions, where it met the point.
    end: Option<S>,
}

/// What the pilot carries from point to point: the committed rollout, and
/// every rollout point searched, by point and start (see the module docs).
#[derive(Debug, Clone)]
pub struct Foresight<S> {
    /// The committed rollout.
    plan: Plan,
    /// `searched[t]`: the rollout searches of point t, in the order run.
    searched: Vec<Vec<Searched<S>>>,
}

impl<S> Default for Foresight<S> {
    fn default() -> Self {
        Self {
            plan: Plan::default(),
            searched: Vec::new(),
        }
    }
}

impl<S: PartialEq> Foresight<S> {
    /// The search of point `target` from a state equal to `start`, if one
    /// was run.
    fn recall(&self, target: usize, start: &S) -> Option<&Searched<S>> {
        self.searched.get(target)?.iter().find(|s| s.start == *start)
    }

    /// Keeps a search of point `target`.
    fn keep(&mut self, target: usize, searched: Searched<S>) {
        if self.searched.len() <= target {
            self.searched.resize_with(target + 1, Vec::new);
        }
        self.searched[target].push(searched);
    }
}

impl Strategy for Pilot {
    const NAME: &'static str = "pilot";
    const SUMMARY: &'static str =
        "Pilot method: try M acceptable sequences per point, commit the one whose SICS rollout meets most points in a row";

    type Memory<P: Problem> = Foresight<P::State>;

    fn point<P: Problem>(
        &self,
        point: &Point<'_, P>,
        foresight: &mut Foresight<P::State>,
    ) -> Result<Found> {
        let found = candidates(point, point.options.candidates.max(1))?;
        let mut nodes = found.nodes;
        let mut applied = found.applied;
        let mut time_limited = found.timed_out;
        let remaining = point.problem.targets() - point.target - 1;
        let mut chosen: Option<(usize, Vec<Step>)> = None;
        for (k, candidate) in found.list.iter().enumerate() {
            // Nothing to compare: no future, or no other candidate.
            if remaining == 0 || found.list.len() == 1 {
                chosen = Some((k, Vec::new()));
                break;
            }
            if k > 0 && point.expired() {
                time_limited = true;
                break;
            }
            let mut after = point.prefix.to_vec();
            after.extend(candidate.seq.to_vec());
            let steps = if let Some(steps) = reuse(&foresight.plan, point.target, &after) {
                steps
            } else {
                let r = rollout(point, candidate.state, &mut after, foresight)?;
                nodes += r.nodes;
                applied += r.applied;
                time_limited |= r.timed_out;
                r.steps
            };
            let reach = steps.len();
            if chosen.as_ref().is_none_or(|(_, best)| reach > best.len()) {
                chosen = Some((k, steps));
            }
            if reach == remaining || time_limited {
                break;
            }
        }
        let Some((k, steps)) = chosen else {
            foresight.plan = Plan::default();
            return Ok(Found {
                step: Step {
                    actions: Vec::new(),
                    cost: None,
                    met: false,
                    nodes,
                    time_limited,
                },
                applied,
            });
        };
        let candidate = &found.list[k];
        let actions = candidate.seq.to_vec();
        let mut after = point.prefix.to_vec();
        after.extend_from_slice(&actions);
        foresight.plan = Plan::of(point.target + 1, after, steps);
        Ok(Found {
            step: Step {
                actions,
                cost: Some(candidate.cost),
                met: found.met,
                nodes,
                time_limited,
            },
            applied,
        })
    }
}

/// The stored rollout's rest, if it starts where the candidate leaves the
/// search: the plan's first step is the candidate.
fn reuse(plan: &Plan, target: usize, after: &[usize]) -> Option<Vec<Step>> {
    let (first, rest) = plan.steps.split_first()?;
    let n = plan.after.len();
    (plan.target == target
        && after.len() == n + first.actions.len()
        && after[..n] == plan.after[..]
        && after[n..] == first.actions[..])
        .then(|| rest.to_vec())
}

/// A candidate for one point: its actions, its cost and the state after.
#[derive(Debug, Clone, Copy)]
pub(super) struct Candidate<S> {
    pub(super) seq: Seq,
    pub(super) cost: f64,
    /// Its rank as a fallback ([`Problem::fallback_rank`]; the cost at or
    /// above ε).
    pub(super) rank: f64,
    pub(super) state: S,
}

/// A point's candidates in SICS's order.
#[derive(Debug, Clone)]
pub(super) struct Candidates<S> {
    /// The first M acceptable ones; if none is, the M lowest-cost ones.
    pub(super) list: Vec<Candidate<S>>,
    /// Whether they are acceptable.
    pub(super) met: bool,
    /// Nodes evaluated, up to the M-th acceptable one.
    pub(super) nodes: u64,
    /// Calls of [`Problem::apply`].
    pub(super) applied: u64,
    /// The time limit ran out during the walk.
    pub(super) timed_out: bool,
}

/// The walk of one point's tree that collects its candidates.
struct Collect<'a, 'p, P: Problem> {
    point: &'a Point<'p, P>,
    m: usize,
    accepted: Vec<Candidate<P::State>>,
    /// The lowest-cost nodes, sorted by cost, at most `m`, ties in order.
    lowest: Vec<Candidate<P::State>>,
    nodes: u64,
    applied: u64,
    timed_out: bool,
    iterations: u32,
    scratch: P::Scratch,
    c: [usize; MAX_DEPTH],
    /// Each level's action bounds, computed for all actions at once.
    bounds: Vec<f64>,
    /// The short prefixes' states, kept from the depth that applied them
    /// for the deeper ones (as the SICS walks keep them).
    shallow: Shallow<P::State>,
}

impl<P: Problem> Collect<'_, '_, P> {
    /// The lower bound on a subtree's costs that shows it holds nothing to
    /// collect: none acceptable (≥ ε) and, while none is, none among the
    /// lowest-cost kept (≥ the worst kept: a tie loses, it comes later in
    /// the order). `None` when pruning is off or nothing can be skipped.
    fn needed(&self) -> Option<f64> {
        let options = self.point.options;
        if !options.prune {
            return None;
        }
        if !self.accepted.is_empty() {
            return Some(options.epsilon);
        }
        (self.lowest.len() == self.m)
            .then(|| self.lowest.last().map(|w| w.rank.max(options.epsilon)))
            .flatten()
    }

    /// Visits a node of the walked depth; true once M are accepted.
    fn visit(&mut self, state: P::State, len: usize) -> bool {
        let point = self.point;
        self.nodes += 1;
        let cost = point.problem.cost(&state, point.target, &mut self.scratch);
        let mut candidate = Candidate {
            seq: Seq::of(&self.c[..len]),
            cost,
            rank: cost,
            state,
        };
        let under = cost < point.options.epsilon;
        if under && point.problem.is_acceptable(&state, point.target) {
            self.accepted.push(candidate);
            return self.accepted.len() >= self.m;
        }
        if self.accepted.is_empty() {
            candidate.rank =
                point
                    .problem
                    .fallback_rank(&state, point.target, cost, point.options.epsilon);
            let rank = candidate.rank;
            let at = self.lowest.partition_point(|w| w.rank <= rank);
            if at < self.m {
                self.lowest.insert(at, candidate);
                self.lowest.truncate(self.m);
            }
        }
        false
    }

    /// Depth-first over the sequences of length `depth` below `state`, the
    /// state after the first `len` actions of `c`; true when done.
    fn walk(&mut self, state: &P::State, len: usize, depth: usize) -> bool {
        let point = self.point;
        let problem = point.problem;
        let n = problem.actions();
        let mut bounded = false;
        for a in 0..n {
            self.iterations = self.iterations.wrapping_add(1);
            if self.iterations.is_multiple_of(1024) && point.expired() {
                self.timed_out = true;
                return true;
            }
            self.c[len] = a;
            let below = depth - len - 1;
            if let Some(needed) = self.needed() {
                let row = &mut self.bounds[len * n..(len + 1) * n];
                if !bounded {
                    problem.action_lower_bounds(state, point.target, below, row, &mut self.scratch);
                    bounded = true;
                }
                if row[a] >= needed {
                    continue;
                }
            }
            let prefix = &self.c[..=len];
            let next = if let Some(kept) = self.shallow.get(prefix) {
                Some(*kept)
            } else {
                self.applied += 1;
                let next = problem.apply(state, a, &mut self.scratch);
                if let Some(next) = next {
                    self.shallow.keep(prefix, next);
                }
                next
            };
            let Some(next) = next else {
                // An infeasible leaf is a node; an infeasible inner prefix
                // is not (it was a node of a shallower depth).
                self.nodes += u64::from(below == 0);
                continue;
            };
            let done = if below == 0 {
                self.visit(next, len + 1)
            } else {
                let skip = self.needed().is_some_and(|needed| {
                    problem.lower_bound(&next, point.target, below, &mut self.scratch) >= needed
                });
                !skip && self.walk(&next, len + 1, depth)
            };
            if done {
                return true;
            }
        }
        false
    }
}

/// The point's candidates: the first `m` acceptable sequences in SICS's
/// order or, if none is, the `m` lowest-cost ones.
///
/// # Errors
/// [`crate::Error::Interrupted`] when a stop is requested.
pub(super) fn candidates<P: Problem>(
    point: &Point<'_, P>,
    m: usize,
) -> Result<Candidates<P::State>> {
    let mut collect = Collect {
        point,
        m,
        accepted: Vec::with_capacity(m),
        lowest: Vec::with_capacity(m + 1),
        nodes: 0,
        applied: 0,
        timed_out: false,
        iterations: 0,
        scratch: point.problem.scratch(),
        c: [0; MAX_DEPTH],
        bounds: vec![0.0; MAX_DEPTH * point.problem.actions()],
        shallow: Shallow::new(point.problem.actions(), point.options.depth),
    };
    for depth in 1..=point.options.depth {
        point.observer().depth_started(depth);
        let before = collect.nodes;
        let done = collect.walk(&point.start, 0, depth);
        point.observer().nodes_evaluated(collect.nodes - before);
        if point.stopped() {
            return Err(point.interrupted(depth));
        }
        if done {
            break;
        }
    }
    let met = !collect.accepted.is_empty();
    Ok(Candidates {
        list: if met {
            collect.accepted
        } else {
            collect.lowest
        },
        met,
        nodes: collect.nodes,
        applied: collect.applied,
        timed_out: collect.timed_out,
    })
}

/// What a rollout found.
#[derive(Debug, Clone, Default)]
pub(super) struct Rollout {
    /// The steps met in a row, from the point after the candidate's.
    pub(super) steps: Vec<Step>,
    pub(super) nodes: u64,
    pub(super) applied: u64,
    pub(super) timed_out: bool,
}

/// Passes a rollout's node counts to the search's observer, and nothing
/// else: the progress shown stays the committed point's.
pub(super) struct Lookahead<'a>(pub(super) &'a dyn Observer);

impl Observer for Lookahead<'_> {
    fn nodes_evaluated(&self, nodes: u64) {
        self.0.nodes_evaluated(nodes);
    }
}

/// SICS (the incremental engine) from `state`, the state after `after`
/// (P + a candidate for `point`), over the points after `point`, until
/// the first it misses. `after` is extended with the met steps' actions.
/// A point whose start equals one searched before in this search (in
/// `foresight`) is not searched again: its step, nodes and end state are
/// the kept ones.
///
/// # Errors
/// [`crate::Error::Interrupted`] when a stop is requested.
fn rollout<P: Problem>(
    point: &Point<'_, P>,
    mut state: P::State,
    after: &mut Vec<usize>,
    foresight: &mut Foresight<P::State>,
) -> Result<Rollout> {
    let problem = point.problem;
    let observer = Lookahead(point.observer);
    let mut scratch = problem.scratch();
    let mut out = Rollout::default();
    for target in point.target + 1..problem.targets() {
        let start = problem.begin(&state, target);
        let (step, end) = if let Some(kept) = foresight.recall(target, &start) {
            // The same search, counted as if run again: the nodes are the
            // pilot method's, the saving shows in the actions applied.
            observer.nodes_evaluated(kept.step.nodes);
            (kept.step.clone(), kept.end)
        } else {
            let ahead = Point {
                problem,
                options: point.options,
                target,
                start,
                prefix: after,
                observer: &observer,
                stop: point.stop,
                deadline: point.deadline,
                met: point.met,
                fallback: false,
            };
            let found = sics::point(&ahead, incremental::level)?;
            out.applied += found.applied;
            let mut end = None;
            if found.step.met && !found.step.time_limited {
                let mut s = start;
                for &a in &found.step.actions {
                    s = problem
                        .apply(&s, a, &mut scratch)
                        .expect("a met step is feasible");
                    out.applied += 1;
                }
                end = Some(s);
            }
            // A search cut short by the time limit depends on timing: it
            // is not kept.
            if !found.step.time_limited {
                foresight.keep(
                    target,
                    Searched {
                        start,
                        step: found.step.clone(),
                        end,
                    },
                );
            }
            (found.step, end)
        };
        out.nodes += step.nodes;
        out.timed_out |= step.time_limited;
        let Some(end) = end.filter(|_| step.met && !step.time_limited) else {
            break;
        };
        state = end;
        after.extend_from_slice(&step.actions);
        out.steps.push(step);
    }
    Ok(out)
}
