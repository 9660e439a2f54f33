//! Stage 4: Sequential Incremental Combinatorial Search (SICS).
//!
//! ## Algorithm (the paper's Algorithm 1)
//! Let P be the sequence chosen so far, initially empty, and X_1..X_K the
//! target points. For each point X_i in order:
//! - for depth = 1, 2, …, d, walk every sequence C of that many actions in
//!   lexicographic order (0,0,…), (0,1,…), …; execute P+C;
//!   - if it is infeasible, skip C and every extension of it;
//!   - otherwise cost = ‖features after P+C − X_i‖₂;
//!   - the first C in this order with cost < ε is accepted: P ← P+C, and the
//!     search moves to X_{i+1};
//! - if no C has cost < ε, the lowest-cost C seen at any depth is taken
//!   (ties: the shallower, then the lexicographically smaller) and the
//!   point is marked unmet; if no C is feasible at all, P is unchanged.
//!
//! Nothing is pruned by cost: a longer sequence can cost less, because the
//! actions live in joint space and the costs in feature space.
//!
//! ## Engines
//! - [`Engine::Naive`] does what Algorithm 1 says: every node resets the
//!   problem and re-executes all of P+C from the start. It is the reference.
//! - [`Engine::Incremental`] starts each point from the stored state after
//!   P and walks each depth's tree depth-first with a stack of states, so a
//!   node costs one action (plus, once per subtree, its shallower prefixes).
//!   From depth 2 on it splits a level into subtrees evaluated in parallel
//!   with rayon; the subtrees' results are combined in lexicographic order,
//!   so the outcome does not depend on the thread count or timing.
//!
//! Both call the same [`Problem::apply`], so they give the same sequences
//! and the same costs to the bit.
//!
//! ## Our interpretations
//! - "Nodes evaluated" counts the sequences C executed, feasible or not, up
//!   to the accepted one in lexicographic order: what the sequential
//!   algorithm executes. Extensions of infeasible prefixes are not counted.
//!   Work done in parallel past the accepted node is not counted.
//! - An infeasible prefix found at one depth prunes its extensions at every
//!   greater depth.
//!
//! The search knows nothing of robots: a [`Problem`] gives states, actions
//! and a cost, as in `pathfinding`'s closures and `argmin`'s problems.
//!
//! ## References
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "On using guided
//!   motor primitives to execute Continuous Goal-Directed Actions", IEEE
//!   RO-MAN 2014.

mod scene_problem;
mod solution;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

pub use scene_problem::{ScenePoints, SceneProblem, points_from_reference, replay};
pub use solution::{PointResult, Run, Solution, Stats, figure};

use crate::error::{Error, Field, Result};

/// A search problem: states, a number of actions, and a cost.
pub trait Problem: Sync {
    /// What an action leads to. Small and `Copy`: branches copy it.
    type State: Copy + Send + Sync;
    /// Per-thread buffers.
    type Scratch: Send;
    /// The start of the whole search.
    fn initial(&self) -> Self::State;
    /// How many actions there are; they are `0..actions()`.
    fn actions(&self) -> usize;
    /// Fresh buffers for one thread.
    fn scratch(&self) -> Self::Scratch;
    /// The state after `action`, or `None` if it is infeasible.
    fn apply(
        &self,
        state: &Self::State,
        action: usize,
        scratch: &mut Self::Scratch,
    ) -> Option<Self::State>;
    /// The cost of `state` for target `target` (index into the targets).
    fn cost(&self, state: &Self::State, target: usize, scratch: &mut Self::Scratch) -> f64;
    /// How many targets there are.
    fn targets(&self) -> usize;
}

/// Which engine walks the tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Engine {
    /// Re-execute P+C from the start for every node (the paper, literally).
    Naive,
    /// Stored state after P, depth-first stacks, parallel subtrees.
    #[default]
    Incremental,
}

/// Search parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Acceptance threshold ε: a cost below it meets the point.
    pub epsilon: f64,
    /// Maximum depth d.
    pub depth: usize,
    /// The engine.
    pub engine: Engine,
    /// Refuse a point whose tree has more nodes than this.
    pub max_nodes: u64,
    /// Stop a point's search after this long and take the best seen.
    pub time_limit: Option<Duration>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            epsilon: 1.0,
            depth: 3,
            engine: Engine::Incremental,
            max_nodes: 50_000_000,
            time_limit: None,
        }
    }
}

/// What the search found for one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The accepted (or lowest-cost) actions appended for this point.
    pub actions: Vec<usize>,
    /// Its cost; `None` if nothing was feasible.
    pub cost: Option<f64>,
    /// Whether the cost is below ε.
    pub met: bool,
    /// Nodes evaluated (see the module docs).
    pub nodes: u64,
    /// Whether the time limit cut the search short.
    pub time_limited: bool,
}

/// The outcome of a whole search.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// One entry per target, in order.
    pub steps: Vec<Step>,
    /// The full sequence, all steps' actions in order.
    pub sequence: Vec<usize>,
}

/// Watches a search: progress bars, logs. Every method has a no-op default.
pub trait Observer: Sync {
    /// Point `index` (0-based) of `count` starts.
    fn point_started(&self, _index: usize, _count: usize) {}
    /// Depth `depth` of the current point starts.
    fn depth_started(&self, _depth: usize) {}
    /// A depth of the current point evaluated `nodes` nodes.
    fn nodes_evaluated(&self, _nodes: u64) {}
    /// Point `index` is done.
    fn point_done(&self, _index: usize, _step: &Step) {}
}

/// An observer that watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

/// Σ_{k=1..d} n^k, saturating.
#[must_use]
pub fn tree_size(actions: usize, depth: usize) -> u64 {
    let n = actions as u64;
    let mut total: u64 = 0;
    let mut level: u64 = 1;
    for _ in 0..depth {
        level = level.saturating_mul(n);
        total = total.saturating_add(level);
    }
    total
}

/// Why a search stopped early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// Ctrl-C or another external request.
    Interrupted,
}

/// The deepest search supported (sequences are kept in fixed arrays).
pub const MAX_DEPTH: usize = 16;

/// A node's actions without allocation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Seq {
    ids: [u32; MAX_DEPTH],
    len: usize,
}

impl Seq {
    fn of(c: &[usize]) -> Self {
        let mut ids = [0; MAX_DEPTH];
        for (d, s) in ids.iter_mut().zip(c) {
            *d = *s as u32;
        }
        Self { ids, len: c.len() }
    }

    fn to_vec(self) -> Vec<usize> {
        self.ids[..self.len].iter().map(|&i| i as usize).collect()
    }
}

/// The best node so far. Nodes are met shallower first, then in
/// lexicographic order, so "strictly smaller cost replaces" gives the
/// required ties (shallower, then lexicographically smaller).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Best {
    cost: f64,
    seq: Seq,
}

fn better(candidate: Option<&Best>, current: Option<&Best>) -> bool {
    match (candidate, current) {
        (Some(c), Some(b)) => c.cost < b.cost,
        (Some(_), None) => true,
        _ => false,
    }
}

/// Result of walking one subtree (or one level).
#[derive(Debug, Clone, Default)]
struct Walk {
    /// First accepted node in lexicographic order, if any.
    accepted: Option<Best>,
    /// Lowest-cost node seen before the accepted one (or in all).
    best: Option<Best>,
    /// Nodes up to and including the accepted one.
    nodes: u64,
    /// Prefixes found infeasible (each pruning its extensions).
    infeasible: Vec<Vec<usize>>,
    /// The time limit ran out inside.
    timed_out: bool,
}

struct Context<'a, P: Problem> {
    problem: &'a P,
    options: &'a Options,
    target: usize,
    /// The state after P (incremental) and P itself (naive).
    start: P::State,
    prefix: &'a [usize],
    deadline: Option<Instant>,
    stop: &'a AtomicBool,
    /// Infeasible prefixes (relative to P) found at shallower depths.
    pruned: &'a [Vec<usize>],
}

impl<P: Problem> Context<'_, P> {
    fn expired(&self) -> bool {
        self.stop.load(Ordering::Relaxed) || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether `prefix` was found infeasible at a shallower depth. Only
    /// exact matches matter: the walk never reaches an extension of a
    /// pruned prefix without passing the prefix itself.
    fn is_pruned(&self, prefix: &[usize]) -> bool {
        self.pruned
            .binary_search_by(|p| p.as_slice().cmp(prefix))
            .is_ok()
    }

    /// Evaluates the node's state: accepted, or a candidate for the best.
    fn visit(
        &self,
        state: &P::State,
        c: &[usize],
        scratch: &mut P::Scratch,
        walk: &mut Walk,
    ) -> bool {
        walk.nodes += 1;
        let cost = self.problem.cost(state, self.target, scratch);
        if walk.best.is_none_or(|b| cost < b.cost) {
            walk.best = Some(Best {
                cost,
                seq: Seq::of(c),
            });
        }
        if cost < self.options.epsilon {
            walk.accepted = Some(Best {
                cost,
                seq: Seq::of(c),
            });
            return true;
        }
        false
    }

    /// Depth-first over all sequences of length `depth` that start with
    /// `head`, from `state` (the state after P + head), in lex order.
    fn walk_incremental(&self, head: &[usize], state: P::State, depth: usize) -> Walk {
        let n = self.problem.actions();
        let mut scratch = self.problem.scratch();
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
            if iterations.is_multiple_of(1024) && self.expired() {
                walk.timed_out = true;
                return walk;
            }
            let pos = head.len() + level;
            let prefix = &c[..=pos];
            let next = if self.is_pruned(prefix) {
                None
            } else {
                let applied = self.problem.apply(&stack[level], c[pos], &mut scratch);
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
                Some(s) if pos + 1 == depth && self.visit(&s, &c, &mut scratch, &mut walk) => {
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

    /// All sequences of length `depth` in lex order, each re-executed from
    /// the problem's initial state through P.
    fn walk_naive(&self, depth: usize) -> Walk {
        let n = self.problem.actions();
        let mut scratch = self.problem.scratch();
        let mut walk = Walk::default();
        let mut c = vec![0; depth];
        'nodes: loop {
            if (walk.nodes + walk.infeasible.len() as u64).is_multiple_of(1024) && self.expired() {
                walk.timed_out = true;
                return walk;
            }
            let mut state = self.problem.initial();
            for &a in self.prefix {
                state = self
                    .problem
                    .apply(&state, a, &mut scratch)
                    .expect("the chosen prefix is feasible");
            }
            let mut failed_at = None;
            for (i, &a) in c.iter().enumerate() {
                if let Some(s) = self.problem.apply(&state, a, &mut scratch) {
                    state = s;
                } else {
                    failed_at = Some(i);
                    break;
                }
            }
            let skip_from = if let Some(i) = failed_at {
                // An infeasible prefix of C shorter than C was already a
                // node at a shallower depth: not a node here.
                if i + 1 == depth {
                    walk.nodes += 1;
                }
                walk.infeasible.push(c[..=i].to_vec());
                i
            } else {
                if self.visit(&state, &c, &mut scratch, &mut walk) {
                    return walk;
                }
                depth - 1
            };
            // Advance the odometer at `skip_from`, skipping the extensions.
            let mut pos = skip_from;
            c[pos + 1..].fill(0);
            loop {
                c[pos] += 1;
                if c[pos] < n {
                    continue 'nodes;
                }
                c[pos] = 0;
                if pos == 0 {
                    return walk;
                }
                pos -= 1;
            }
        }
    }

    /// One depth level, split into subtrees run in parallel when worth it.
    fn level(&self, depth: usize) -> Walk {
        if self.options.engine == Engine::Naive {
            return self.walk_naive(depth);
        }
        let n = self.problem.actions();
        // Subtrees of n^(d−1) nodes up to depth 3, of n^(d−2) beyond: big
        // enough to outweigh the scheduling.
        let split = if depth >= 4 {
            2
        } else {
            usize::from(depth >= 2)
        };
        if split == 0 {
            return self.walk_incremental(&[], self.start, depth);
        }
        // Heads of length `split` in lex order, with their states.
        let mut scratch = self.problem.scratch();
        let mut heads: Vec<(Vec<usize>, Option<P::State>)> = Vec::new();
        for a in 0..n {
            let sa = if self.is_pruned(&[a]) {
                None
            } else {
                self.problem.apply(&self.start, a, &mut scratch)
            };
            if split == 1 {
                heads.push((vec![a], sa));
            } else {
                for b in 0..n {
                    let sb = sa.and_then(|s| {
                        if self.is_pruned(&[a, b]) {
                            None
                        } else {
                            self.problem.apply(&s, b, &mut scratch)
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
                    Some(s) => self.walk_incremental(head, *s, depth),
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
        combine(walks)
    }
}

/// Combines subtree walks in lexicographic order: counts up to the first
/// accepted, the best among those, infeasible prefixes from all.
fn combine(walks: Vec<Walk>) -> Walk {
    let mut out = Walk::default();
    for w in walks {
        out.infeasible.extend(w.infeasible);
        if out.accepted.is_some() {
            continue;
        }
        out.nodes += w.nodes;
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

/// Runs SICS over every target of `problem`.
///
/// # Panics
/// If the problem's `apply` is not deterministic (a chosen sequence turns
/// infeasible when replayed).
///
/// # Errors
/// [`Error::InvalidParameter`] for ε ≤ 0, d = 0 or no actions;
/// [`Error::BudgetExceeded`] when a point's tree exceeds the node budget
/// (before searching); [`Error::Interrupted`] when `stop` is set.
pub fn search<P: Problem>(
    problem: &P,
    options: &Options,
    observer: &dyn Observer,
    stop: &AtomicBool,
) -> Result<Outcome> {
    if !(options.epsilon.is_finite() && options.epsilon > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::Epsilon,
            message: format!("must be positive, got {}", options.epsilon),
        });
    }
    if options.depth == 0 || options.depth > MAX_DEPTH {
        return Err(Error::InvalidParameter {
            field: Field::Depth,
            message: format!("must be between 1 and {MAX_DEPTH}, got {}", options.depth),
        });
    }
    let n = problem.actions();
    if n == 0 {
        return Err(Error::InvalidParameter {
            field: Field::Actions,
            message: "there are none to search with".into(),
        });
    }
    let size = tree_size(n, options.depth);
    if size > options.max_nodes {
        return Err(Error::BudgetExceeded {
            nodes: size,
            primitives: n,
            depth: options.depth,
            max_nodes: options.max_nodes,
            seconds: estimate_seconds(problem, size),
        });
    }
    let mut sequence = Vec::new();
    let mut state = problem.initial();
    let mut steps = Vec::with_capacity(problem.targets());
    let mut scratch = problem.scratch();
    for target in 0..problem.targets() {
        observer.point_started(target, problem.targets());
        let deadline = options.time_limit.map(|t| Instant::now() + t);
        let mut pruned: Vec<Vec<usize>> = Vec::new();
        let mut best: Option<Best> = None;
        let mut nodes = 0;
        let mut accepted = None;
        let mut time_limited = false;
        for depth in 1..=options.depth {
            observer.depth_started(depth);
            let ctx = Context {
                problem,
                options,
                target,
                start: state,
                prefix: &sequence,
                deadline,
                stop,
                pruned: &pruned,
            };
            let walk = ctx.level(depth);
            if stop.load(Ordering::Relaxed) {
                return Err(Error::Interrupted {
                    point: target + 1,
                    points: problem.targets(),
                    depth,
                    met: steps.iter().filter(|s: &&Step| s.met).count(),
                });
            }
            nodes += walk.nodes;
            observer.nodes_evaluated(walk.nodes);
            if better(walk.best.as_ref(), best.as_ref()) {
                best = walk.best;
            }
            pruned.extend(walk.infeasible);
            pruned.sort();
            pruned.dedup();
            if walk.accepted.is_some() {
                accepted = walk.accepted;
                break;
            }
            if walk.timed_out {
                time_limited = true;
                break;
            }
        }
        let met = accepted.is_some();
        let chosen = accepted.or(best);
        let step = Step {
            actions: chosen.map(|b| b.seq.to_vec()).unwrap_or_default(),
            cost: chosen.map(|b| b.cost),
            met,
            nodes,
            time_limited,
        };
        for &a in &step.actions {
            state = problem
                .apply(&state, a, &mut scratch)
                .expect("the chosen sequence is feasible");
        }
        sequence.extend_from_slice(&step.actions);
        observer.point_done(target, &step);
        steps.push(step);
    }
    Ok(Outcome { steps, sequence })
}

/// Estimated seconds for `nodes` nodes, from timing a few hundred.
fn estimate_seconds<P: Problem>(problem: &P, nodes: u64) -> f64 {
    let mut scratch = problem.scratch();
    let start = problem.initial();
    let began = Instant::now();
    let mut done = 0u64;
    while done < 2000 && began.elapsed() < Duration::from_millis(100) {
        let a = (done as usize) % problem.actions();
        if let Some(s) = problem.apply(&start, a, &mut scratch) {
            let _ = problem.cost(&s, 0, &mut scratch);
        }
        done += 1;
    }
    began.elapsed().as_secs_f64() / done as f64 * nodes as f64
}

#[cfg(test)]
mod tests;
