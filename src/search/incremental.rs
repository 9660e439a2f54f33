//! SICS, incremental: the same nodes in the same order as the naive
//! engine, without re-executing P.
//!
//! Each point starts from the stored state after P. A depth's tree with
//! more than [`GRAIN`] nodes is cut into units: the subtrees below every
//! prefix of one length k, the shortest whose subtrees have at most
//! [`GRAIN`] nodes (at most d − 1). Each unit is walked depth-first with a
//! stack of states, so a node costs one action. The pool's threads take
//! the units one at a time, in lexicographic order, from one shared
//! counter (touched once per unit, never inside a walk): a thread that
//! finishes early takes the next unit, so the threads end a level at most
//! one small unit apart, with no barrier inside it, whatever the tree's
//! shape (infeasible or pruned subtrees are simply short units). Each
//! thread has its own scratch and stacks, and keeps the states along its
//! last unit's prefix: the next unit it takes mostly differs in the last
//! action only, which is all it applies again. Once a unit holds an
//! accepted node, no later unit is started. The walks are combined in
//! lexicographic order and only those up to the first accepted node count,
//! so the outcome does not depend on the thread count or timing; only the
//! work done past the accepted node (the actions applied) does.
//!
//! A point's depths walk the same short prefixes again (depth 3's units
//! start from the prefixes that were depth 2's leaves): the states after
//! the prefixes of one and two actions are kept from the depth that first
//! applied them (`sics::Shallow`, at most `sics::SHALLOW_STATES` per
//! point) and taken from there
//! by the deeper depths. [`Problem::apply`] is a function of its state and
//! action, so this changes the actions applied only, never a node, a cost
//! or a bound.
//!
//! With [`Options::prune`](super::Options::prune), each inner node's state
//! is offered to [`Problem::lower_bound`] before its subtree is walked (see
//! the parent module). The best cost it is compared with is the best of
//! the shallower depths and of the nodes walked before it in the same
//! unit: the units depend only on the number of actions and the depth, so
//! the pruning, and so the node counts, do not depend on the thread count
//! either.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use super::sics::{self, Context, Seq, Walk, combine};
use super::{Found, MAX_DEPTH, Point, Problem, Strategy};
use crate::error::Result;

/// A level's units have at most this many nodes at the walked depth
/// (unless a single action's children are more): small enough that the
/// threads end a level close together, large enough that taking a unit
/// (one atomic increment, and re-applying what changed of its prefix) is
/// a small share of walking it.
pub const GRAIN: u64 = 64;

/// One parallel task's own buffers: the problem's scratch, the walk's
/// stack of states, and each level's action bounds (allocated once per
/// task, not per subtree).
pub(super) type Local<P> = (
    <P as Problem>::Scratch,
    Vec<<P as Problem>::State>,
    Vec<f64>,
);

/// Fresh buffers for one task.
pub(super) fn buffers<P: Problem>(problem: &P) -> Local<P> {
    (
        problem.scratch(),
        Vec::with_capacity(MAX_DEPTH + 1),
        vec![0.0; MAX_DEPTH * problem.actions()],
    )
}

/// Stored state after P, depth-first stacks, parallel subtrees.
#[derive(Debug, Clone, Copy, Default)]
pub struct Incremental;

impl Strategy for Incremental {
    const NAME: &'static str = "incremental";
    const SUMMARY: &'static str =
        "Stored state after P, depth-first stacks, parallel subtrees, exact pruning";

    type Memory<P: Problem> = ();

    fn point<P: Problem>(&self, point: &Point<'_, P>, (): &mut ()) -> Result<Found> {
        sics::point(point, level)
    }
}

/// Depth-first over all sequences of length `depth` that start with
/// `head`, from `state` (the state after P + head), in lex order.
pub(super) fn walk<P: Problem>(
    ctx: &Context<'_, '_, P>,
    head: &[usize],
    state: P::State,
    depth: usize,
    (scratch, stack, bounds): &mut Local<P>,
) -> Walk {
    let point = ctx.point;
    let problem = point.problem;
    let n = problem.actions();
    let mut walk = Walk::default();
    let base = head.len();
    let mut c = [0usize; MAX_DEPTH];
    c[..base].copy_from_slice(head);
    // stack[j] = state after P + c[..base + j]
    stack.clear();
    stack.push(state);
    let mut level = 0; // free positions filled so far
    // Whether `bounds[level * n..]` holds the action bounds from
    // `stack[level]`: computed for all actions at once, when first needed.
    let mut bounded = [false; MAX_DEPTH];
    let mut iterations = 0u32;
    let record = ctx.records(depth);
    loop {
        iterations = iterations.wrapping_add(1);
        if iterations.is_multiple_of(1024) && point.expired() {
            walk.timed_out = true;
            return walk;
        }
        let pos = base + level;
        let leaf = pos + 1 == depth;
        // The leaves bounded away are skipped in one scan of their row of
        // bounds, against the cost they must undercut, which changes only
        // when a node is visited: the same skips as one `skip` each (most
        // leaves of a point that is not met), without a call per leaf.
        if leaf && let Some(needed) = ctx.seen(walk.best.as_ref()) {
            let row = &mut bounds[level * n..(level + 1) * n];
            if !bounded[level] {
                problem.action_lower_bounds(
                    &stack[level],
                    point.target,
                    depth - pos - 1,
                    row,
                    scratch,
                );
                bounded[level] = true;
            }
            match row[c[pos]..].iter().position(|&bound| bound < needed) {
                Some(ahead) => c[pos] += ahead,
                None => c[pos] = n - 1,
            }
        }
        let prefix = &c[..=pos];
        // Only an inner prefix can have been found infeasible before: a
        // leaf is a node of this depth, never of a shallower one.
        if (leaf || !ctx.is_pruned(prefix))
            && !ctx.skip(walk.best.as_ref(), |p, target| {
                let row = &mut bounds[level * n..(level + 1) * n];
                if !bounded[level] {
                    p.action_lower_bounds(&stack[level], target, depth - pos - 1, row, scratch);
                    bounded[level] = true;
                }
                row[c[pos]]
            })
        {
            match ctx.apply(&stack[level], &c[..=pos], scratch, &mut walk.applied) {
                Some(s) if leaf => {
                    if ctx.visit(&s, &c[..depth], scratch, &mut walk) {
                        return walk;
                    }
                }
                Some(s) => {
                    let below = depth - pos - 1;
                    if !ctx.skip(walk.best.as_ref(), |p, target| {
                        p.lower_bound(&s, target, below, scratch)
                    }) {
                        stack.truncate(level + 1);
                        stack.push(s);
                        level += 1;
                        bounded[level] = false;
                        continue;
                    }
                }
                None => {
                    // Without pruning, shallower prefixes were nodes of
                    // shallower depths and are pruned before this; with
                    // it, an inner one may be met here first. Only a leaf
                    // is a node of this depth.
                    if leaf {
                        walk.nodes += 1;
                        walk.infeasible_nodes += 1;
                    }
                    if record {
                        walk.infeasible.push(Seq::of(prefix));
                    }
                }
            }
        }
        // Advance the odometer at `level`, backing up when exhausted.
        loop {
            let pos = base + level;
            c[pos] += 1;
            if c[pos] < n {
                break;
            }
            c[pos] = 0;
            if level == 0 {
                return walk;
            }
            level -= 1;
        }
    }
}

/// `n^k`, saturating.
fn leaves(n: usize, k: usize) -> u64 {
    let mut total: u64 = 1;
    for _ in 0..k {
        total = total.saturating_mul(n as u64);
    }
    total
}

/// The length k of the prefixes that a level of depth `depth` over `n`
/// actions is cut into: the shortest whose subtrees have at most [`GRAIN`]
/// nodes at `depth`, and at most `depth − 1`, so that every unit walks at
/// least its last action's n children. It depends on `n` and `depth` only,
/// so the sequential walks, and with them the pruning, do not depend on
/// the thread count.
fn unit_length(n: usize, depth: usize) -> usize {
    (1..depth)
        .find(|&k| leaves(n, depth - k) <= GRAIN)
        .unwrap_or(depth - 1)
}

/// One worker's states along its last unit's prefix, kept for the next
/// unit it takes, which in lexicographic order mostly shares all of the
/// prefix but its last action: only what changed is applied again.
struct Prefix<S> {
    /// The last unit's prefix.
    actions: [usize; MAX_DEPTH],
    /// `states[j]`: the state after P + `actions[..j]`, for j ≤ `valid`.
    states: Vec<S>,
    /// `actions[..=j]` cannot lead to a node of this level (infeasible,
    /// pruned or bounded away): every unit it starts is empty.
    dead: Option<usize>,
}

impl<S: Copy> Prefix<S> {
    fn new(start: S) -> Self {
        let mut states = Vec::with_capacity(MAX_DEPTH + 1);
        states.push(start);
        Self {
            actions: [0; MAX_DEPTH],
            states,
            dead: None,
        }
    }
}

/// The unit of the sequences that start with `head` (of length k): its
/// prefix from the worker's `prefix` states (what the recursive split
/// into subtrees checks, position by position: the infeasible prefixes
/// of shallower depths, the bounds before and after each action), then
/// the sequential walk of its subtree.
fn unit<P: Problem>(
    ctx: &Context<'_, '_, P>,
    head: &[usize],
    depth: usize,
    prefix: &mut Prefix<P::State>,
    local: &mut Local<P>,
) -> Walk {
    let mut out = Walk::default();
    // A time limit or a stop is noticed within one unit.
    if ctx.point.expired() {
        out.timed_out = true;
        return out;
    }
    let k = head.len();
    let valid = prefix.states.len() - 1;
    let common = head
        .iter()
        .zip(&prefix.actions[..k])
        .take_while(|(a, b)| a == b)
        .count();
    if let Some(j) = prefix.dead
        && common > j
    {
        return out;
    }
    prefix.dead = None;
    prefix.states.truncate(common.min(valid) + 1);
    prefix.actions[..k].copy_from_slice(head);
    for j in prefix.states.len() - 1..k {
        let before = &prefix.states[j];
        let remaining = depth - j - 1;
        let scratch = &mut local.0;
        // Heads are shorter than the depth: an infeasible one is not a
        // node of this depth (without pruning, it was found at a shallower
        // one).
        if ctx.is_pruned(&head[..=j])
            || ctx.skip(None, |p, target| {
                p.action_lower_bound(before, head[j], target, remaining, scratch)
            })
        {
            prefix.dead = Some(j);
            return out;
        }
        let Some(state) = ctx.apply(before, &head[..=j], scratch, &mut out.applied) else {
            if ctx.records(depth) {
                out.infeasible.push(Seq::of(&head[..=j]));
            }
            prefix.dead = Some(j);
            return out;
        };
        if ctx.skip(None, |p, target| {
            p.lower_bound(&state, target, remaining, scratch)
        }) {
            prefix.dead = Some(j);
            return out;
        }
        prefix.states.push(state);
    }
    let mut walk = walk(ctx, head, prefix.states[k], depth, local);
    walk.applied += out.applied;
    walk.infeasible.extend(out.infeasible);
    walk
}

/// One depth level. A small one (at most [`GRAIN`] nodes) is one
/// sequential walk; a larger one is cut into units, the subtrees below
/// the prefixes of length [`unit_length`], which the pool's threads take
/// one at a time in lexicographic order from a shared counter (touched
/// once per unit, never inside a walk), each with its own buffers. Once a
/// unit holds an accepted node (or ran out of time), no later unit is
/// started; the units are combined in lexicographic order and only those
/// up to the first accepted node count, so the outcome is the same
/// whatever the thread count or timing (only the work done past the
/// accepted node, [`Walk::applied`], depends on them).
pub(super) fn level<P: Problem>(ctx: &Context<'_, '_, P>, depth: usize) -> Walk {
    let point = ctx.point;
    let problem = point.problem;
    let n = problem.actions();
    if depth == 1 || leaves(n, depth) <= GRAIN {
        return walk(ctx, &[], point.start, depth, &mut buffers(problem));
    }
    let k = unit_length(n, depth);
    let units = leaves(n, k);
    let next = AtomicU64::new(0);
    // The lowest unit found to hold an accepted node (or to time out).
    let first_stop = AtomicU64::new(u64::MAX);
    // The walks that hold something to combine, and the actions applied
    // by the empty ones (most units of a point that is not met).
    let done: Mutex<(Vec<(u64, Walk)>, u64)> = Mutex::new((Vec::new(), 0));
    let worker = || {
        let mut local = buffers(problem);
        let mut prefix = Prefix::new(point.start);
        let mut mine = Vec::new();
        let mut empty_applied = 0;
        let mut head = [0usize; MAX_DEPTH];
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= units || i > first_stop.load(Ordering::Relaxed) {
                break;
            }
            // The i-th prefix of length k in lexicographic order.
            let mut rest = i;
            for slot in head[..k].iter_mut().rev() {
                *slot = (rest % n as u64) as usize;
                rest /= n as u64;
            }
            let walk = unit(ctx, &head[..k], depth, &mut prefix, &mut local);
            if walk.accepted.is_some() || walk.timed_out {
                first_stop.fetch_min(i, Ordering::Relaxed);
            }
            if walk.is_empty() {
                empty_applied += walk.applied;
            } else {
                mine.push((i, walk));
            }
        }
        let mut done = done
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        done.0.append(&mut mine);
        done.1 += empty_applied;
    };
    let threads = rayon::current_num_threads().max(1);
    rayon::scope(|s| {
        for _ in 1..threads {
            s.spawn(|_| worker());
        }
        worker();
    });
    let (mut done, empty_applied) = done
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    done.sort_unstable_by_key(|(i, _)| *i);
    let mut out = combine(done.into_iter().map(|(_, w)| w).collect());
    out.applied += empty_applied;
    out
}
