//! What both SICS engines share: the depth loop 1..d over one point, the
//! pruning of infeasible prefixes, the best node so far, and the combining
//! of walks (see the parent module for the algorithm).
//!
//! An engine supplies one function, the walk of one depth's tree from the
//! point's start; [`point`] runs it for depth 1, 2, …, d, stops at the
//! first accepted node, and otherwise keeps the lowest-cost node seen.

use std::sync::OnceLock;

use super::{Found, MAX_DEPTH, Point, Problem, Step};
use crate::error::Result;

/// At most this many states of short prefixes are kept per point
/// ([`Shallow`]): two levels of up to 63 actions (63 + 63² = 4032). A
/// memory cap (a scene's state is a few hundred bytes: about a megabyte
/// per point searched), not a tuned figure.
pub(super) const SHALLOW_STATES: usize = 4096;

/// The states after the point's short prefixes (lengths 1..=`longest`),
/// kept from the depth that first applied them for the deeper depths,
/// which walk the same prefixes again: a deeper depth takes a prefix's
/// state from here instead of applying its actions again. [`Problem::apply`]
/// is a function of the state and the action, so the state taken is the
/// one the walk would have computed, bit for bit: only the actions applied
/// ([`Walk::applied`]) change, never a node, a cost or a bound. Only
/// feasible prefixes are kept (the infeasible ones are pruned by
/// [`Context::is_pruned`]). Filled by whichever thread applies a prefix
/// first: the states are the same whoever computes them.
pub(super) struct Shallow<S> {
    n: usize,
    /// The longest prefix kept.
    longest: usize,
    /// `cells[offset[l] + lexicographic index]` for prefixes of length l.
    offset: [usize; 3],
    cells: Vec<OnceLock<S>>,
}

impl<S> Shallow<S> {
    /// The store for a point of `n` actions searched to depth `depth`: the
    /// prefixes shorter than `depth`, of at most two actions, as long as
    /// they are at most [`SHALLOW_STATES`] in all.
    pub(super) fn new(n: usize, depth: usize) -> Self {
        let mut longest = 0;
        let mut total = 0usize;
        let mut offset = [0; 3];
        let mut level = 1usize;
        for (l, start) in offset.iter_mut().enumerate().take(depth.min(3)).skip(1) {
            level = level.saturating_mul(n);
            if total.saturating_add(level) > SHALLOW_STATES {
                break;
            }
            *start = total;
            total += level;
            longest = l;
        }
        Self {
            n,
            longest,
            offset,
            cells: (0..total).map(|_| OnceLock::new()).collect(),
        }
    }

    fn index(&self, prefix: &[usize]) -> Option<usize> {
        let l = prefix.len();
        if l == 0 || l > self.longest {
            return None;
        }
        Some(self.offset[l] + prefix.iter().fold(0, |i, &a| i * self.n + a))
    }

    /// The kept state after `prefix`, if one is.
    pub(super) fn get(&self, prefix: &[usize]) -> Option<&S> {
        self.cells.get(self.index(prefix)?)?.get()
    }

    /// Keeps `state`, the state after `prefix` (if prefixes that long are
    /// kept and none is yet).
    pub(super) fn keep(&self, prefix: &[usize], state: S) {
        if let Some(cell) = self.index(prefix).and_then(|i| self.cells.get(i)) {
            let _ = cell.set(state);
        }
    }
}

/// A node's actions without allocation. Ordered as the sequences are
/// (lexicographically, a prefix first): unused entries are 0, and a
/// shorter sequence padded with 0s sorts at or before each extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Seq {
    ids: [u32; MAX_DEPTH],
    len: usize,
}

impl Seq {
    pub(super) fn of(c: &[usize]) -> Self {
        let mut ids = [0; MAX_DEPTH];
        for (d, s) in ids.iter_mut().zip(c) {
            *d = *s as u32;
        }
        Self { ids, len: c.len() }
    }

    /// How this sequence compares with `c`, lexicographically.
    fn compare(&self, c: &[usize]) -> std::cmp::Ordering {
        self.ids[..self.len]
            .iter()
            .map(|&i| i as usize)
            .cmp(c.iter().copied())
    }

    pub(super) fn to_vec(self) -> Vec<usize> {
        self.ids[..self.len].iter().map(|&i| i as usize).collect()
    }
}

/// The best node so far. Nodes are met shallower first, then in
/// lexicographic order, so "strictly smaller rank replaces" gives the
/// required ties (shallower, then lexicographically smaller). The rank is
/// the cost unless the problem ranks a refused node under ε otherwise
/// ([`Problem::fallback_rank`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Best {
    pub(super) cost: f64,
    pub(super) rank: f64,
    pub(super) seq: Seq,
}

fn better(candidate: Option<&Best>, current: Option<&Best>) -> bool {
    match (candidate, current) {
        (Some(c), Some(b)) => c.rank < b.rank,
        (Some(_), None) => true,
        _ => false,
    }
}

/// Result of walking one subtree (or one level).
#[derive(Debug, Clone, Default)]
pub(super) struct Walk {
    /// First accepted node in lexicographic order, if any.
    pub(super) accepted: Option<Best>,
    /// Lowest-cost node seen before the accepted one (or in all).
    pub(super) best: Option<Best>,
    /// Nodes up to and including the accepted one.
    pub(super) nodes: u64,
    /// How many of those were infeasible (for [`super::estimate`]).
    pub(super) infeasible_nodes: u64,
    /// Calls of [`Problem::apply`], all of them (also past the accepted).
    pub(super) applied: u64,
    /// Prefixes found infeasible (each pruning its extensions), where a
    /// deeper depth follows ([`Context::records`]).
    pub(super) infeasible: Vec<Seq>,
    /// The time limit ran out inside.
    pub(super) timed_out: bool,
}

impl Walk {
    /// Whether the walk holds nothing but actions applied: no node, no
    /// infeasible prefix, no time-out. [`combine`] takes only its
    /// `applied` from such a walk, wherever it comes in the order, so a
    /// level need not keep it (most of the units of a point that is not
    /// met are empty: every leaf is bounded away).
    pub(super) fn is_empty(&self) -> bool {
        self.nodes == 0
            && self.accepted.is_none()
            && self.best.is_none()
            && self.infeasible.is_empty()
            && !self.timed_out
    }
}

/// One depth of one point: the point and the prefixes pruned so far.
pub(super) struct Context<'a, 'p, P: Problem> {
    pub(super) point: &'a Point<'p, P>,
    /// Infeasible prefixes (relative to P) found at shallower depths.
    pruned: &'a [Seq],
    /// The lowest rank seen at shallower depths, if any.
    earlier: Option<f64>,
    /// The point's short prefixes' states, kept across its depths (none:
    /// every prefix is applied).
    shallow: Option<&'a Shallow<P::State>>,
}

impl<'a, 'p, P: Problem> Context<'a, 'p, P> {
    /// One depth of `point`, with the infeasible prefixes found at
    /// shallower depths (sorted) and the lowest rank seen there.
    pub(super) fn new(point: &'a Point<'p, P>, pruned: &'a [Seq], earlier: Option<f64>) -> Self {
        Self {
            point,
            pruned,
            earlier,
            shallow: None,
        }
    }

    /// The same, taking and keeping the short prefixes' states in
    /// `shallow` (see [`Shallow`]).
    pub(super) fn with_shallow(mut self, shallow: &'a Shallow<P::State>) -> Self {
        self.shallow = Some(shallow);
        self
    }

    /// The state after `prefix` (relative to P) from `before`, the state
    /// after all of it but its last action: the kept one if there is one,
    /// else [`Problem::apply`]'s, kept for the deeper depths and counted in
    /// `applied`.
    pub(super) fn apply(
        &self,
        before: &P::State,
        prefix: &[usize],
        scratch: &mut P::Scratch,
        applied: &mut u64,
    ) -> Option<P::State> {
        if let Some(kept) = self.shallow.and_then(|s| s.get(prefix)) {
            return Some(*kept);
        }
        *applied += 1;
        let action = *prefix.last().expect("a prefix has an action");
        let state = self.point.problem.apply(before, action, scratch)?;
        if let Some(shallow) = self.shallow {
            shallow.keep(prefix, state);
        }
        Some(state)
    }

    /// Whether `prefix` was found infeasible at a shallower depth. Only
    /// exact matches matter: the walk never reaches an extension of a
    /// pruned prefix without passing the prefix itself.
    pub(super) fn is_pruned(&self, prefix: &[usize]) -> bool {
        self.pruned.binary_search_by(|p| p.compare(prefix)).is_ok()
    }

    /// Whether the infeasible prefixes found at `depth` are needed: only a
    /// deeper depth prunes with them, so the last depth's are not kept
    /// (nor sorted). Shorter ones than `depth` are never pruned at it: the
    /// walk checks only inner prefixes.
    pub(super) fn records(&self, depth: usize) -> bool {
        depth < self.point.options.depth
    }

    /// Whether a subtree can be skipped without changing the outcome: when
    /// pruning is on and `bound`, the problem's lower bound on its nodes'
    /// costs (given the problem and the target), shows that none of them
    /// can be accepted (cost < ε) nor cost less than the best seen so far,
    /// at shallower depths or earlier in this walk (`best`). Every node
    /// skipped then comes after a node of lower or equal cost, and would
    /// lose the tie.
    pub(super) fn skip(&self, best: Option<&Best>, bound: impl FnOnce(&P, usize) -> f64) -> bool {
        self.seen(best)
            .is_some_and(|seen| bound(self.point.problem, self.point.target) >= seen)
    }

    /// The cost a skipped node must not undercut: the lowest seen so far
    /// (and at least ε), or `None` when pruning is off or nothing is seen.
    /// Where the fallback does not matter (a look-ahead's rollout), ε: only
    /// the first accepted node must be found.
    pub(super) fn seen(&self, best: Option<&Best>) -> Option<f64> {
        if !self.point.options.prune {
            return None;
        }
        if !self.point.fallback {
            return Some(self.point.options.epsilon);
        }
        let seen = match (self.earlier, best) {
            (Some(a), Some(b)) => a.min(b.rank),
            (Some(a), None) => a,
            (None, Some(b)) => b.rank,
            (None, None) => return None,
        };
        Some(seen.max(self.point.options.epsilon))
    }

    /// Evaluates the node's state: accepted (under ε, and acceptable to
    /// the problem), or a candidate for the best.
    pub(super) fn visit(
        &self,
        state: &P::State,
        c: &[usize],
        scratch: &mut P::Scratch,
        walk: &mut Walk,
    ) -> bool {
        walk.nodes += 1;
        let (problem, target, epsilon) = (
            self.point.problem,
            self.point.target,
            self.point.options.epsilon,
        );
        let cost = problem.cost(state, target, scratch);
        let under = cost < epsilon;
        if under && problem.is_acceptable(state, target) {
            let best = Best {
                cost,
                rank: cost,
                seq: Seq::of(c),
            };
            if walk.best.is_none_or(|b| cost < b.rank) {
                walk.best = Some(best);
            }
            walk.accepted = Some(best);
            return true;
        }
        let rank = problem.fallback_rank(state, target, cost, epsilon);
        if walk.best.is_none_or(|b| rank < b.rank) {
            walk.best = Some(Best {
                cost,
                rank,
                seq: Seq::of(c),
            });
        }
        false
    }
}

/// Combines subtree walks in lexicographic order: nodes up to the first
/// accepted, the best among those, applied actions and infeasible
/// prefixes from all.
pub(super) fn combine(walks: Vec<Walk>) -> Walk {
    let mut out = Walk::default();
    for w in walks {
        out.infeasible.extend(w.infeasible);
        out.applied += w.applied;
        if out.accepted.is_some() {
            continue;
        }
        out.nodes += w.nodes;
        out.infeasible_nodes += w.infeasible_nodes;
        if better(w.best.as_ref(), out.best.as_ref()) {
            out.best = w.best;
        }
        out.timed_out |= w.timed_out;
        if w.accepted.is_some() {
            out.accepted = w.accepted;
        }
    }
    out
}

/// SICS on one point: `level(ctx, depth)` walks all sequences of length
/// `depth` for depth = 1..d, until one is accepted or time runs out.
///
/// # Errors
/// [`crate::Error::Interrupted`] when a stop is requested.
pub(super) fn point<P: Problem>(
    point: &Point<'_, P>,
    level: impl Fn(&Context<'_, '_, P>, usize) -> Walk,
) -> Result<Found> {
    let mut pruned: Vec<Seq> = Vec::new();
    let mut best: Option<Best> = None;
    let mut nodes = 0;
    let mut applied = 0;
    let mut accepted = None;
    let mut time_limited = false;
    let shallow = Shallow::new(point.problem.actions(), point.options.depth);
    for depth in 1..=point.options.depth {
        point.observer().depth_started(depth);
        let ctx = Context::new(point, &pruned, best.map(|b| b.rank)).with_shallow(&shallow);
        let walk = level(&ctx, depth);
        if point.stopped() {
            return Err(point.interrupted(depth));
        }
        nodes += walk.nodes;
        applied += walk.applied;
        point.observer().nodes_evaluated(walk.nodes);
        if better(walk.best.as_ref(), best.as_ref()) {
            best = walk.best;
        }
        pruned.extend(walk.infeasible);
        pruned.sort();
        pruned.dedup();
        // A subtree cut short before an accepted one in lexicographic order
        // makes the acceptance depend on timing too: mark it either way.
        time_limited |= walk.timed_out;
        if walk.accepted.is_some() {
            accepted = walk.accepted;
            break;
        }
        if walk.timed_out {
            break;
        }
    }
    let met = accepted.is_some();
    let chosen = accepted.or(best);
    Ok(Found {
        step: Step {
            actions: chosen.map(|b| b.seq.to_vec()).unwrap_or_default(),
            cost: chosen.map(|b| b.cost),
            met,
            nodes,
            time_limited,
        },
        applied,
    })
}
