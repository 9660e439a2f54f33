//! SICS, incremental: the same nodes in the same order as the naive
//! engine, without re-executing P.
//!
//! Each point starts from the stored state after P. Each depth's tree is
//! split recursively, one child per action, into subtrees of at most
//! [`GRAIN`] nodes, evaluated in parallel with rayon (work stealing
//! balances subtrees of unequal cost, e.g. where pruning cut one short).
//! Each subtree is walked depth-first with a stack of states, so a node
//! costs one action; every parallel task has its own scratch and stack.
//! The first actions go in lexicographic batches of a few per thread; once
//! a batch holds an accepted node, later batches are not started. The
//! walks are combined in lexicographic order and only those up to the
//! first accepted node count, so the outcome does not depend on the batch
//! size, the thread count or timing.
//!
//! With [`Options::prune`](super::Options::prune), each inner node's state
//! is offered to [`Problem::lower_bound`] before its subtree is walked (see
//! the parent module). The best cost it is compared with is the best of
//! the shallower depths and of the nodes walked before it in the same
//! sequential subtree: the split depends only on the number of actions
//! and the depth, so the pruning, and so the node counts, do not depend on
//! the thread count either.

use rayon::prelude::*;

use super::sics::{self, Context, Seq, Walk, combine};
use super::{Found, MAX_DEPTH, Point, Problem, Strategy};
use crate::error::Result;

/// Subtrees with at most this many nodes at the walked depth are walked
/// by one thread; larger ones are split among the threads, one child per
/// action. Small enough to balance two threads' work on the benchmark
/// trees, large enough to outweigh the scheduling.
pub const GRAIN: u64 = 64;

/// One parallel task's own buffers: the problem's scratch, the walk's
/// stack of states, and each level's action bounds (allocated once per
/// task, not per subtree).
type Local<P> = (
    <P as Problem>::Scratch,
    Vec<<P as Problem>::State>,
    Vec<f64>,
);

/// Fresh buffers for one task.
fn buffers<P: Problem>(problem: &P) -> Local<P> {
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

    type Memory = ();

    fn point<P: Problem>(&self, point: &Point<'_, P>, (): &mut ()) -> Result<Found> {
        sics::point(point, level)
    }
}

/// Depth-first over all sequences of length `depth` that start with
/// `head`, from `state` (the state after P + head), in lex order.
fn walk<P: Problem>(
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
        let prefix = &c[..=pos];
        let leaf = pos + 1 == depth;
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
            walk.applied += 1;
            match problem.apply(&stack[level], c[pos], scratch) {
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

/// The subtree of the sequences that start with `head`, from `parent` (the
/// state after P + all of `head` but its last action): split among the
/// threads while it has more than [`GRAIN`] nodes at `depth`.
fn subtree<P: Problem>(
    ctx: &Context<'_, '_, P>,
    head: &[usize],
    parent: &P::State,
    depth: usize,
    local: &mut Local<P>,
) -> Walk {
    let problem = ctx.point.problem;
    let scratch = &mut local.0;
    let n = problem.actions();
    // One action's bound: the batched ones would bound all the siblings,
    // each walked by its own subtree.
    let mut out = Walk::default();
    // Sequential walks are small: check the clock once per subtree too.
    if ctx.point.expired() {
        out.timed_out = true;
        return out;
    }
    // Heads are shorter than the depth: an infeasible one is not a node of
    // this depth (without pruning, it was found at a shallower one).
    let last = head[head.len() - 1];
    let remaining = depth - head.len();
    if ctx.is_pruned(head)
        || ctx.skip(None, |p, target| {
            p.action_lower_bound(parent, last, target, remaining, scratch)
        })
    {
        return out;
    }
    out.applied = 1;
    let Some(state) = problem.apply(parent, last, scratch) else {
        if ctx.records(depth) {
            out.infeasible.push(Seq::of(head));
        }
        return out;
    };
    if ctx.skip(None, |p, target| {
        p.lower_bound(&state, target, remaining, scratch)
    }) {
        return out;
    }
    let mut walk = if leaves(n, remaining) <= GRAIN {
        walk(ctx, head, state, depth, local)
    } else {
        let mut child = [0usize; MAX_DEPTH];
        child[..head.len()].copy_from_slice(head);
        let k = head.len() + 1;
        combine(
            (0..n)
                .into_par_iter()
                .map_init(
                    || buffers(problem),
                    |local, a| {
                        let mut child = child;
                        child[k - 1] = a;
                        subtree(ctx, &child[..k], &state, depth, local)
                    },
                )
                .collect(),
        )
    };
    walk.applied += out.applied;
    walk
}

/// One depth level, split into subtrees run in parallel when worth it.
pub(super) fn level<P: Problem>(ctx: &Context<'_, '_, P>, depth: usize) -> Walk {
    let point = ctx.point;
    let problem = point.problem;
    let n = problem.actions();
    if depth == 1 || leaves(n, depth) <= GRAIN {
        return walk(ctx, &[], point.start, depth, &mut buffers(problem));
    }
    // The first actions go in lexicographic batches of a few per thread:
    // once a batch holds an accepted node, later batches are not started.
    // Only walks up to the first accepted one count, so the outcome is the
    // same whatever the batch size or thread count.
    // The batches stay small: the subtrees inside one are split finely
    // enough that a thread waits little at its end, and larger batches
    // waste more work past an accepted node (doubling them applied 15 %
    // more actions on clean at its settings, two threads).
    let batch = 2 * rayon::current_num_threads().max(1);
    let mut walks: Vec<Walk> = Vec::with_capacity(n);
    let mut first = 0;
    while first < n {
        let last = (first + batch).min(n);
        let done: Vec<Walk> = (first..last)
            .into_par_iter()
            .map_init(
                || buffers(problem),
                |local, a| subtree(ctx, &[a], &point.start, depth, local),
            )
            .collect();
        let accepted = done.iter().any(|w| w.accepted.is_some() || w.timed_out);
        walks.extend(done);
        if accepted {
            break;
        }
        first = last;
    }
    combine(walks)
}
