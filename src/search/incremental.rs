//! SICS, incremental: the same nodes in the same order as the naive
//! engine, at a fraction of the actions.
//!
//! Each point starts from the stored state after P. Each depth's tree is
//! walked depth-first with a stack of states, so a node costs one action
//! (plus, once per subtree, its shallower prefixes). From depth 2 on a
//! level is split into subtrees (heads of one action up to depth 3, of two
//! beyond) that run in parallel with rayon, in lexicographic batches of a
//! few per thread; once a batch holds an accepted node, later batches are
//! not started. The walks are combined in lexicographic order and only
//! those up to the first accepted node count, so the outcome does not
//! depend on the batch size, the thread count or timing.

use rayon::prelude::*;

use super::sics::{self, Context, Walk, combine};
use super::{Found, Point, Problem, Strategy};
use crate::error::Result;

/// Stored state after P, depth-first stacks, parallel subtrees.
#[derive(Debug, Clone, Copy, Default)]
pub struct Incremental;

impl Strategy for Incremental {
    const NAME: &'static str = "incremental";
    const SUMMARY: &'static str = "Stored state after P, depth-first stacks, parallel subtrees";

    fn point<P: Problem>(&self, point: &Point<'_, P>) -> Result<Found> {
        sics::point(point, level)
    }
}

/// Depth-first over all sequences of length `depth` that start with
/// `head`, from `state` (the state after P + head), in lex order.
fn walk<P: Problem>(ctx: &Context<'_, '_, P>, head: &[usize], state: P::State, depth: usize) -> Walk {
    let point = ctx.point;
    let problem = point.problem;
    let n = problem.actions();
    let mut scratch = problem.scratch();
    let mut walk = Walk::default();
    let free = depth - head.len();
    let mut c: Vec<usize> = head.to_vec();
    c.resize(depth, 0);
    // stack[j] = state after P + c[..head.len() + j]
    let mut stack: Vec<P::State> = Vec::with_capacity(free + 1);
    stack.push(state);
    let mut level = 0; // free positions filled so far
    let mut iterations = 0u32;
    loop {
        iterations = iterations.wrapping_add(1);
        if iterations.is_multiple_of(1024) && point.expired() {
            walk.timed_out = true;
            return walk;
        }
        let pos = head.len() + level;
        let prefix = &c[..=pos];
        let next = if ctx.is_pruned(prefix) {
            None
        } else {
            walk.applied += 1;
            let applied = problem.apply(&stack[level], c[pos], &mut scratch);
            if applied.is_none() {
                // Shallower prefixes were nodes of shallower depths and
                // are pruned before this; so this is a leaf.
                debug_assert_eq!(pos + 1, depth);
                walk.nodes += 1;
                walk.infeasible.push(prefix.to_vec());
            }
            applied
        };
        match next {
            Some(s) if pos + 1 == depth && ctx.visit(&s, &c, &mut scratch, &mut walk) => {
                return walk;
            }
            Some(_) if pos + 1 == depth => {}
            Some(s) => {
                stack.truncate(level + 1);
                stack.push(s);
                level += 1;
                continue;
            }
            None => {}
        }
        // Advance the odometer at `level`, backing up when exhausted.
        loop {
            let pos = head.len() + level;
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
        stack.truncate(level + 1);
    }
}

/// One depth level, split into subtrees run in parallel when worth it.
fn level<P: Problem>(ctx: &Context<'_, '_, P>, depth: usize) -> Walk {
    let point = ctx.point;
    let problem = point.problem;
    let n = problem.actions();
    // Subtrees of n^(d−1) nodes up to depth 3, of n^(d−2) beyond: big
    // enough to outweigh the scheduling.
    let split = if depth >= 4 {
        2
    } else {
        usize::from(depth >= 2)
    };
    if split == 0 {
        return walk(ctx, &[], point.start, depth);
    }
    // Heads of length `split` in lex order, with their states.
    let mut scratch = problem.scratch();
    let mut applied = 0;
    let mut apply = |state: &P::State, action: usize| {
        applied += 1;
        problem.apply(state, action, &mut scratch)
    };
    let mut heads: Vec<(Vec<usize>, Option<P::State>)> = Vec::new();
    for a in 0..n {
        let sa = if ctx.is_pruned(&[a]) {
            None
        } else {
            apply(&point.start, a)
        };
        if split == 1 {
            heads.push((vec![a], sa));
        } else {
            for b in 0..n {
                let sb = sa.and_then(|s| {
                    if ctx.is_pruned(&[a, b]) {
                        None
                    } else {
                        apply(&s, b)
                    }
                });
                heads.push((vec![a, b], sb));
            }
        }
    }
    // Subtrees go in lexicographic batches of a few per thread: once a
    // batch holds an accepted node, later batches are not started. Only
    // walks up to the first accepted one count, so the outcome is the
    // same whatever the batch size or thread count.
    let batch = 2 * rayon::current_num_threads().max(1);
    let mut walks: Vec<Walk> = Vec::with_capacity(heads.len());
    for chunk in heads.chunks(batch) {
        let done: Vec<Walk> = chunk
            .par_iter()
            .map(|(head, state)| match state {
                Some(s) => walk(ctx, head, *s, depth),
                // Heads are shorter than the depth, so an infeasible one
                // was a node of a shallower depth, counted and pruned.
                None => Walk::default(),
            })
            .collect();
        let accepted = done.iter().any(|w| w.accepted.is_some() || w.timed_out);
        walks.extend(done);
        if accepted {
            break;
        }
    }
    let mut out = combine(walks);
    out.applied += applied;
    out
}
