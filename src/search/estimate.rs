//! What a point's full tree costs, estimated from a short warm-up: the
//! node budget's "about N s per point".
//!
//! ## How
//! The full tree is point 1's, to depth d, with nothing accepted and
//! nothing pruned: the worst case the budget guards.
//! - **Counts.** A warm-up walks point 1's tree with the incremental
//!   engine, accepting nothing, to the deepest depth w below d whose tree
//!   has at most [`WARM_UP_NODES`] nodes, and counts each depth's nodes
//!   L_k and how many of them are feasible, F_k. A sequence's infeasible
//!   prefixes are never extended, so L_{k+1} = n·F_k exactly: the first
//!   depth past the warm-up is known, and deeper ones grow by the last
//!   measured ratio of feasible nodes, F_w / F_{w−1} (F_0 = 1, the root):
//!   the share of feasible children stays as measured ([`extrapolate`],
//!   exact where it is uniform).
//! - **Time.** Every thread of the pool walks the depth-w tree on its own,
//!   over and over, for a tenth of a second, and the actions they applied
//!   in all give the rate, in actions per second with every thread busy.
//!   The full tree's actions are counted as the engine applies them: depth
//!   k's walk applies its L_k nodes and, once each, the F_j feasible
//!   prefixes of every shallower length j. Timing the threads' throughput
//!   rather than one parallel walk of the small warm-up tree keeps the
//!   rate from depending on how well that tree spreads over the threads
//!   (a depth-2 tree has too few subtrees to keep two threads busy; the
//!   full tree has many); a tenth of a second outweighs cold caches and
//!   timer noise. Where no depth fits (d = 1, or too many actions), single
//!   actions from the start are timed instead.
//!
//! The estimate is the one part of the budget check that depends on
//! timing: the check itself compares the tree's size with the budget.

use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use super::incremental::{self, buffers};
use super::sics::{Context, Seq};
use super::{MAX_DEPTH, Point, Problem, Silent, tree_size};
use crate::error::Result;

/// The most nodes a warm-up walks (see [`estimate`]): a few tenths of a
/// second at the scene problem's rates.
pub const WARM_UP_NODES: u64 = 1 << 17;

/// How long the warm-up's timing runs.
const TIMING: Duration = Duration::from_millis(100);

/// What a point's full tree is estimated to cost (see [`estimate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Nodes evaluated per point.
    pub nodes: f64,
    /// Seconds per point, on the threads the warm-up ran on.
    pub seconds: f64,
    /// The depth of the warm-up walk (0: single actions were timed).
    pub warm_up_depth: usize,
}

/// One depth of a warm-up walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Census {
    /// Its nodes, L_k.
    pub nodes: u64,
    /// How many of them are feasible, F_k.
    pub feasible: u64,
}

/// The nodes of a tree of depth `depth` over `actions` actions whose first
/// depths were counted as `levels` (see the module docs): the counts
/// themselves, then L_{k+1} = n·F_k with F growing by the last measured
/// ratio (every action feasible when nothing was counted). Never more than
/// the whole tree.
#[must_use]
pub fn extrapolate(levels: &[Census], actions: usize, depth: usize) -> f64 {
    if levels.is_empty() {
        return tree_size(actions, depth) as f64;
    }
    let total: f64 = per_depth(levels, actions, depth).iter().map(|l| l.0).sum();
    total.min(tree_size(actions, depth) as f64)
}

/// Each depth's (L_k, F_k), 1..=`depth`: the counted `levels`, then the
/// extrapolation of [`extrapolate`].
fn per_depth(levels: &[Census], actions: usize, depth: usize) -> Vec<(f64, f64)> {
    let n = actions as f64;
    let mut out: Vec<(f64, f64)> = levels
        .iter()
        .map(|l| (l.nodes as f64, l.feasible as f64))
        .collect();
    let (before, last) = match out.as_slice() {
        [.., a, b] => (a.1, b.1),
        [a] => (1.0, a.1),
        [] => (1.0, n),
    };
    let ratio = if before > 0.0 { last / before } else { 0.0 };
    while out.len() < depth {
        let feasible = out.last().map_or(1.0, |l| l.1);
        out.push((n * feasible, feasible * ratio));
    }
    out
}

/// Estimates what point 1's full tree to `options.depth` costs, without
/// acceptance or pruning (see the module docs for how).
///
/// # Errors
/// [`crate::Error::Interrupted`] when `stop` is set during the warm-up.
pub fn estimate<P: Problem>(
    problem: &P,
    options: &super::Options,
    stop: &AtomicBool,
) -> Result<Estimate> {
    let n = problem.actions();
    let depth = options.depth.min(MAX_DEPTH);
    let warm_up_depth = (1..depth)
        .take_while(|&k| tree_size(n, k) <= WARM_UP_NODES)
        .last()
        .unwrap_or(0);
    if warm_up_depth == 0 || problem.targets() == 0 {
        return Ok(single_actions(problem, depth));
    }
    let warm = super::Options {
        // Nothing is accepted (a cost is never below 0) and nothing pruned:
        // every node of the first depths is walked.
        epsilon: 0.0,
        depth: warm_up_depth,
        time_limit: None,
        prune: false,
        ..*options
    };
    let point = Point {
        problem,
        options: &warm,
        target: 0,
        start: problem.initial(),
        prefix: &[],
        observer: &Silent,
        stop,
        deadline: None,
        met: 0,
        fallback: true,
    };
    // The counts, depth by depth, as the engine walks them.
    let mut pruned: Vec<Seq> = Vec::new();
    let mut levels = Vec::with_capacity(warm_up_depth);
    for k in 1..=warm_up_depth {
        let walk = incremental::level(&Context::new(&point, &pruned, None), k);
        if point.stopped() {
            return Err(point.interrupted(k));
        }
        levels.push(Census {
            nodes: walk.nodes,
            feasible: walk.nodes - walk.infeasible_nodes,
        });
        pruned.extend(walk.infeasible);
        pruned.sort_unstable();
        pruned.dedup();
    }
    // The rate: every thread walks the depth-w tree by itself, repeatedly.
    let ctx = Context::new(&point, &pruned, None);
    let applied = Mutex::new(0u64);
    let began = Instant::now();
    let time = || {
        let mut local = buffers(problem);
        let mut mine = 0u64;
        while !point.stopped() {
            let walk = incremental::walk(&ctx, &[], point.start, warm_up_depth, &mut local);
            mine += walk.applied.max(1);
            if began.elapsed() >= TIMING {
                break;
            }
        }
        *applied
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner) += mine;
    };
    rayon::scope(|s| {
        for _ in 1..rayon::current_num_threads().max(1) {
            s.spawn(|_| time());
        }
        time();
    });
    if point.stopped() {
        return Err(point.interrupted(warm_up_depth));
    }
    let rate = applied
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner) as f64
        / began.elapsed().as_secs_f64();
    // Depth k's walk applies its nodes and every feasible shorter prefix.
    let counts = per_depth(&levels, n, depth);
    let applies: f64 = (1..=depth)
        .map(|k| counts[k - 1].0 + counts[..k - 1].iter().map(|l| l.1).sum::<f64>())
        .sum();
    Ok(Estimate {
        nodes: extrapolate(&levels, n, depth),
        seconds: applies / rate,
        warm_up_depth,
    })
}

/// The estimate where no depth fits the warm-up: single actions from the
/// start, timed for up to a tenth of a second, and the whole tree.
fn single_actions<P: Problem>(problem: &P, depth: usize) -> Estimate {
    let n = problem.actions();
    let mut scratch = problem.scratch();
    let start = problem.initial();
    let began = Instant::now();
    let mut done = 0u64;
    while done < 2000 && began.elapsed() < TIMING {
        let a = (done as usize) % n.max(1);
        if let Some(s) = problem.apply(&start, a, &mut scratch) {
            let _ = problem.cost(&s, 0, &mut scratch);
        }
        done += 1;
    }
    let nodes = tree_size(n, depth) as f64;
    Estimate {
        nodes,
        seconds: began.elapsed().as_secs_f64() / done.max(1) as f64 * nodes,
        warm_up_depth: 0,
    }
}
