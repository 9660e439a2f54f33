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
//!     search moves to X_{i+1} (beyond the paper, a problem may refuse a C
//!     under ε for what its path did, [`Problem::is_acceptable`]: such a C
//!     is not accepted but stays a fallback candidate);
//! - if no C has cost < ε, the lowest-cost C seen at any depth is taken
//!   (ties: the shallower, then the lexicographically smaller) and the
//!   point is marked unmet; if no C is feasible at all, P is unchanged.
//!
//! The paper prunes nothing by cost: a longer sequence can cost less,
//! because the actions live in joint space and the costs in feature space.
//!
//! ## Exact pruning
//! A longer sequence can cost less, but not arbitrarily less: a problem may
//! bound the cost of every node below a state ([`Problem::lower_bound`]),
//! or below an action from a state before applying it
//! ([`Problem::action_lower_bound`]). With [`Options::prune`] (the default)
//! the incremental engine skips a subtree when its bound is at least ε
//! (none of its nodes can be accepted) and at least the lowest cost seen
//! so far (none can replace the fallback). Every node skipped then comes,
//! in the order above, after a node that costs no more, and the best
//! replaces only on a strictly lower cost: it would lose the tie. So the
//! chosen sequences, their costs and the met flags are exactly those of the
//! unpruned search; only the nodes evaluated (and the actions applied)
//! differ. "The lowest cost seen so far" is the lowest of the shallower
//! depths and of the nodes before it in its own sequential subtree, never
//! one from a subtree run in parallel, so the node counts, too, do not
//! depend on the thread count. The naive engine stays the paper's
//! Algorithm 1, literally: it never prunes.
//!
//! ## Strategies
//! The per-point loop is shared: [`search`] walks the targets in order,
//! hands each one to a [`Strategy`] as a [`Point`] (the state after P, P
//! itself, the options), appends the actions it chose and tells the
//! [`Observer`]. A strategy searches one point. The registered ones are
//! listed in [`ENGINES`] and run by name with [`search_named`]; adding one
//! is a file beside this one and a line in the `engines!` registration.
//!
//! ## Engines
//! - [`Naive`] does what Algorithm 1 says: every node resets the problem
//!   and re-executes all of P+C from the start. It is the reference.
//! - [`Incremental`] (the default) starts each point from the stored state
//!   after P and walks each depth's tree depth-first with a stack of
//!   states, so a node costs one action (plus, once per subtree, its
//!   shallower prefixes). It cuts a level into small subtrees that the
//!   pool's threads take in lexicographic order; their results are
//!   combined in that order, so the outcome does not depend on the thread
//!   count or timing (unless a time limit cuts a point short, below). It
//!   prunes exactly (above) unless told not to.
//!
//! Both call the same [`Problem::apply`], so they give the same sequences
//! and the same costs to the bit.
//!
//! Beyond the paper, two engines look past the point being searched, for
//! the greedy commitments that make SICS fail (an early point met by a
//! sequence that leaves no way to the later ones); their module docs say
//! what each guarantees and costs:
//! - [`Pilot`], the pilot method: tries the first M acceptable sequences
//!   ([`Options::candidates`]) and commits the one whose SICS rollout over
//!   the following points meets most in a row. It meets every point up to
//!   SICS's first miss, and where SICS meets all, it chooses as SICS does.
//! - [`Beam`]: keeps W partial solutions ([`Options::width`]) over the
//!   points, ranked by points met and then cost, M candidates each.
//!
//! A strategy may carry what it learnt from one point to the next in its
//! [`Strategy::Memory`], fresh for each search: both keep there the steps
//! they found ahead (a rollout, the best partial).
//!
//! ## Our interpretations
//! - "Nodes evaluated" counts the sequences C executed, feasible or not, up
//!   to the accepted one in lexicographic order: what the sequential
//!   algorithm executes (for the look-ahead engines, every node they
//!   evaluate for a point, rollouts and partials included; a rollout
//!   search the pilot takes from an equal state's counts as if run). Extensions of infeasible prefixes are not counted,
//!   nor are nodes skipped by pruning (their bounds are computed, their
//!   actions not applied). Work done in parallel past the accepted node is
//!   not counted.
//! - "Actions applied" ([`Work::applied`]) counts every call of
//!   [`Problem::apply`]: all threads, work past the accepted node, the
//!   naive engine's replays of P, and the appending of each point's chosen
//!   actions (not the short prefixes whose states a deeper depth takes
//!   from a shallower one, see the incremental engine). Each walk counts its own calls and the counts are summed, so
//!   nothing is shared between threads. With more than one thread, how
//!   much work was done past the accepted node depends on timing, so this
//!   count does too (with one thread it is a function of the inputs).
//! - An infeasible prefix found at one depth prunes its extensions at every
//!   greater depth. (With pruning, an infeasible prefix inside a skipped
//!   subtree is only found at a greater depth, as an inner node: it is not
//!   a node of that depth and is not counted.)
//!
//! ## Determinism
//! A search is a function of its problem and [`Options`]: the same inputs
//! give the same sequences, costs and node counts with any number of
//! threads, and either engine. [`Options::time_limit`] is the one
//! exception, the one option whose results depend on timing. When it runs
//! out, the point keeps the best sequence seen so far, and how far the walk
//! got depends on the machine's speed, its load and the thread count (with
//! several threads, which subtrees were finished). Such a point is marked
//! [`Step::time_limited`]; a search where no point is marked gives exactly
//! the result it gives without a limit. The node budget
//! ([`Options::max_nodes`]) is checked against the tree's size before the
//! search starts, and does not depend on timing (only the estimate of
//! seconds in its error message does: [`estimate`] walks point 1's first
//! depths as a warm-up and extrapolates their node counts and rate).
//!
//! The search knows nothing of robots: a [`Problem`] gives states, actions
//! and a cost, as in `pathfinding`'s closures and `argmin`'s problems.
//!
//! ## References
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "On using guided
//!   motor primitives to execute Continuous Goal-Directed Actions", IEEE
//!   RO-MAN 2014.

mod estimate;
mod sics;

pub use estimate::{Census, Estimate, WARM_UP_NODES, estimate, extrapolate};

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::error::{Error, Field, Result};

/// A search problem: states, a number of actions, and a cost.
pub trait Problem: Sync {
    /// What an action leads to. Small and `Copy`: branches copy it.
    /// Equal states must be interchangeable: the same actions from them
    /// lead to equal states at equal costs and bounds (a look-ahead reuses
    /// the search of a state equal to one it searched, [`Pilot`]).
    type State: Copy + Send + Sync + PartialEq;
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
    /// The state a point's search for `target` starts from, given the
    /// state after P: lets a problem reset what it tracks over one point's
    /// actions (the scene's corridor). Every engine starts each point, its
    /// look-ahead's included, from it. By default the state itself.
    fn begin(&self, state: &Self::State, target: usize) -> Self::State {
        let _ = target;
        *state
    }
    /// Whether a node whose cost is below ε may be accepted for `target`:
    /// a problem may refuse one for what its path did (the scene's
    /// corridor). A refused node is not accepted but stays a fallback
    /// candidate, ranked by its cost. Refusing only makes acceptance
    /// stricter, so the lower bounds stay valid for the exact pruning. By
    /// default every node is acceptable.
    fn is_acceptable(&self, state: &Self::State, target: usize) -> bool {
        let _ = (state, target);
        true
    }
    /// How a node that is not accepted ranks as a fallback candidate for
    /// `target`: the lowest rank is the fallback (ties: the shallower, then
    /// the lexicographically smaller). A node that costs `cost` < `epsilon`
    /// but is refused ([`is_acceptable`](Problem::is_acceptable)) may rank
    /// anywhere in `[0, epsilon)`; any other rank must be at least `cost`,
    /// and [`lower_bound`](Problem::lower_bound) bounds the ranks from
    /// below, so the exact pruning stays exact (a subtree is skipped only
    /// when its bound is at least ε and the lowest rank seen). By default
    /// its cost: the paper's fallback, the lowest cost seen.
    fn fallback_rank(&self, state: &Self::State, target: usize, cost: f64, epsilon: f64) -> f64 {
        let _ = (state, target, epsilon);
        cost
    }
    /// Samples (e.g. forward-kinematics evaluations) one [`apply`] costs,
    /// for [`Work::samples`]; 1 unless the problem says otherwise.
    ///
    /// [`apply`]: Problem::apply
    fn samples_per_action(&self) -> u64 {
        1
    }
    /// A lower bound on the cost, for target `target`, of every state that
    /// `remaining` (≥ 1) more actions lead to from `state`, for the exact
    /// pruning of [`Options::prune`]. It must never exceed the cost of any
    /// such state the problem may accept, nor the fallback rank
    /// ([`fallback_rank`](Problem::fallback_rank)) of any, or the search
    /// may miss a node. By default 0: no bound,
    /// nothing is pruned.
    fn lower_bound(
        &self,
        _state: &Self::State,
        _target: usize,
        _remaining: usize,
        _scratch: &mut Self::Scratch,
    ) -> f64 {
        0.0
    }
    /// A lower bound on the cost, for target `target`, of the state that
    /// `action` leads to from `state` and of every state that `remaining`
    /// more actions lead to from there (if `action` is feasible): lets the
    /// search skip a node without applying its action, where the problem
    /// can bound it cheaper than it can apply it. By default
    /// [`lower_bound`](Problem::lower_bound) of `state` with
    /// `remaining + 1`.
    fn action_lower_bound(
        &self,
        state: &Self::State,
        action: usize,
        target: usize,
        remaining: usize,
        scratch: &mut Self::Scratch,
    ) -> f64 {
        let _ = action;
        self.lower_bound(state, target, remaining + 1, scratch)
    }
    /// [`action_lower_bound`](Problem::action_lower_bound) of every action
    /// from `state` into `out` (one per action): lets a problem share the
    /// work between them, as a batched evaluation. By default one call
    /// each.
    fn action_lower_bounds(
        &self,
        state: &Self::State,
        target: usize,
        remaining: usize,
        out: &mut [f64],
        scratch: &mut Self::Scratch,
    ) {
        for (action, bound) in out.iter_mut().enumerate() {
            *bound = self.action_lower_bound(state, action, target, remaining, scratch);
        }
    }
}

/// Search parameters, shared by every engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Acceptance threshold ε: a cost below it meets the point.
    pub epsilon: f64,
    /// Maximum depth d.
    pub depth: usize,
    /// Refuse a point whose tree has more nodes than this.
    pub max_nodes: u64,
    /// Stop a point's search after this long and take the best seen. The
    /// one option whose results depend on timing (see the module docs).
    pub time_limit: Option<Duration>,
    /// Skip the subtrees that [`Problem::lower_bound`] shows can neither
    /// be accepted nor beat the lowest cost seen (exact pruning, see the
    /// module docs). Engines that do not prune ignore it.
    pub prune: bool,
    /// How many candidate sequences a look-ahead engine ([`Pilot`]) tries
    /// per point, M. Engines that do not look ahead ignore it.
    pub candidates: usize,
    /// How many partial solutions the beam engine ([`Beam`]) keeps, W.
    /// Other engines ignore it.
    pub width: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            epsilon: 1.0,
            depth: 3,
            max_nodes: 50_000_000,
            time_limit: None,
            prune: true,
            // The prototype study's M (see the pilot module docs), not
            // tuned on the tests.
            candidates: 10,
            // The prototype study's width (see the beam module docs).
            width: 8,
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
    /// Whether the time limit cut the search short; then the step depends
    /// on timing, not only on the inputs.
    pub time_limited: bool,
}

/// What a search cost, counted by the engine (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Work {
    /// The engine's name ([`Strategy::NAME`]).
    pub engine: &'static str,
    /// Nodes evaluated, all points: the sum of the steps' nodes.
    pub nodes: u64,
    /// Actions applied: every call of [`Problem::apply`].
    pub applied: u64,
    /// `applied` × [`Problem::samples_per_action`].
    pub samples: u64,
}

/// The outcome of a whole search.
///
/// Two outcomes are equal when they chose the same steps: the [`Work`]
/// differs between engines and thread counts and is not compared.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// One entry per target, in order.
    pub steps: Vec<Step>,
    /// The full sequence, all steps' actions in order.
    pub sequence: Vec<usize>,
    /// What the search cost.
    pub work: Work,
}

impl PartialEq for Outcome {
    fn eq(&self, other: &Self) -> bool {
        self.steps == other.steps && self.sequence == other.sequence
    }
}

impl Outcome {
    /// Whether `other` chose the same: the same sequence and, point by
    /// point, the same actions, costs, met flags and time-limit marks. The
    /// node counts are not compared: they are what pruning changes.
    #[must_use]
    pub fn same_choices(&self, other: &Self) -> bool {
        self.sequence == other.sequence
            && self.steps.len() == other.steps.len()
            && self.steps.iter().zip(&other.steps).all(|(a, b)| {
                a.actions == b.actions
                    && a.cost == b.cost
                    && a.met == b.met
                    && a.time_limited == b.time_limited
            })
    }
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

/// A search engine: searches one point from the state after the sequence
/// chosen so far. [`search`] runs it over every point.
pub trait Strategy: Default + Send + Sync {
    /// Its name, as given to [`search_named`] and reported in [`Work`].
    const NAME: &'static str;
    /// One line on what it does.
    const SUMMARY: &'static str;
    /// What the strategy carries from one point to the next within one
    /// search (a look-ahead's plan, say); [`search`] makes a fresh one per
    /// search, so a strategy itself holds no state. `()` for none. It may
    /// hold the problem's states.
    type Memory<P: Problem>: Default + Send;

    /// Searches `point`: the actions to append, their cost, and the work.
    /// `memory` is this search's, as the previous points left it.
    ///
    /// # Errors
    /// [`Error::Interrupted`] (from [`Point::interrupted`]) once
    /// [`Point::stopped`] says so.
    fn point<P: Problem>(
        &self,
        point: &Point<'_, P>,
        memory: &mut Self::Memory<P>,
    ) -> Result<Found>;

    /// The most nodes one point's search can evaluate with `actions`
    /// actions to depth `depth`; [`search`] refuses to start when it is
    /// over [`Options::max_nodes`]. By default the whole tree,
    /// [`tree_size`].
    fn nodes_bound(&self, actions: usize, depth: usize) -> u64 {
        tree_size(actions, depth)
    }
}

/// One point as a [`Strategy`] sees it.
pub struct Point<'a, P: Problem> {
    /// The problem.
    pub problem: &'a P,
    /// The search parameters.
    pub options: &'a Options,
    /// The target's index, for [`Problem::cost`].
    pub target: usize,
    /// The state after P.
    pub start: P::State,
    /// P: the actions chosen for the earlier points.
    pub prefix: &'a [usize],
    observer: &'a dyn Observer,
    stop: &'a AtomicBool,
    deadline: Option<Instant>,
    met: usize,
    /// Whether the lowest-cost node matters when none is accepted: false
    /// in a look-ahead's rollouts, which stop at their first miss, so
    /// pruning may skip every subtree that cannot be accepted.
    fallback: bool,
}

impl<P: Problem> Point<'_, P> {
    /// Whether a stop was requested (Ctrl-C): return
    /// [`interrupted`](Self::interrupted) then.
    #[must_use]
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Whether to stop now: a stop was requested or the point's time limit
    /// ran out.
    #[must_use]
    pub fn expired(&self) -> bool {
        self.stopped() || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// The error to return when [`stopped`](Self::stopped) while searching
    /// at `depth`.
    #[must_use]
    pub fn interrupted(&self, depth: usize) -> Error {
        Error::Interrupted {
            point: self.target + 1,
            points: self.problem.targets(),
            depth,
            met: self.met,
        }
    }

    /// Who watches the search.
    #[must_use]
    pub fn observer(&self) -> &dyn Observer {
        self.observer
    }
}

/// What a [`Strategy`] found for one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The actions to append, their cost, and the nodes evaluated.
    pub step: Step,
    /// Calls of [`Problem::apply`] made.
    pub applied: u64,
}

/// A registered engine, as listed in [`ENGINES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EngineInfo {
    /// [`Strategy::NAME`].
    pub name: &'static str,
    /// [`Strategy::SUMMARY`].
    pub summary: &'static str,
}

/// The one registration of the engines: `module::Strategy`, the default
/// first. It declares the modules, re-exports the strategies, and builds
/// [`ENGINES`] and [`search_named`].
macro_rules! engines {
    ($($module:ident :: $strategy:ident),+ $(,)?) => {
        $(
            mod $module;
            pub use $module::$strategy;
        )+

        /// The registered engines, the default first.
        pub const ENGINES: &[EngineInfo] = &[$(EngineInfo {
            name: <$strategy as Strategy>::NAME,
            summary: <$strategy as Strategy>::SUMMARY,
        }),+];

        /// Runs the registered engine called `name` (see [`ENGINES`]).
        ///
        /// # Errors
        /// [`Error::UnknownEngine`] for a name not in [`ENGINES`]; otherwise
        /// as [`search`].
        pub fn search_named<P: Problem>(
            name: &str,
            problem: &P,
            options: &Options,
            observer: &dyn Observer,
            stop: &AtomicBool,
        ) -> Result<Outcome> {
            $(
                if name == <$strategy as Strategy>::NAME {
                    return search(&$strategy::default(), problem, options, observer, stop);
                }
            )+
            Err(Error::UnknownEngine {
                name: name.to_owned(),
                available: ENGINES
                    .iter()
                    .map(|e| e.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
        }
    };
}

engines! {
    incremental::Incremental,
    naive::Naive,
    pilot::Pilot,
    beam::Beam,
}

/// The name of the default engine, the first in [`ENGINES`].
pub const DEFAULT_ENGINE: &str = ENGINES[0].name;

/// Runs `strategy` over every target of `problem`.
///
/// # Panics
/// If the problem's `apply` is not deterministic (a chosen sequence turns
/// infeasible when replayed).
///
/// # Errors
/// [`Error::InvalidParameter`] for ε ≤ 0, d = 0 or no actions;
/// [`Error::BudgetExceeded`] when a point's tree exceeds the node budget
/// (before searching); [`Error::Interrupted`] when `stop` is set.
pub fn search<S: Strategy, P: Problem>(
    strategy: &S,
    problem: &P,
    options: &Options,
    observer: &dyn Observer,
    stop: &AtomicBool,
) -> Result<Outcome> {
    check(strategy, problem, options, stop)?;
    let mut work = Work {
        engine: S::NAME,
        ..Work::default()
    };
    let mut sequence = Vec::new();
    let mut state = problem.initial();
    let mut steps: Vec<Step> = Vec::with_capacity(problem.targets());
    let mut scratch = problem.scratch();
    let mut memory = S::Memory::<P>::default();
    for target in 0..problem.targets() {
        observer.point_started(target, problem.targets());
        let point = Point {
            problem,
            options,
            target,
            start: problem.begin(&state, target),
            prefix: &sequence,
            observer,
            stop,
            // A limit past the clock's range is no limit.
            deadline: options
                .time_limit
                .and_then(|t| Instant::now().checked_add(t)),
            met: steps.iter().filter(|s| s.met).count(),
            fallback: true,
        };
        let Found { step, applied } = strategy.point(&point, &mut memory)?;
        work.nodes += step.nodes;
        work.applied += applied;
        state = point.start;
        for &a in &step.actions {
            state = problem
                .apply(&state, a, &mut scratch)
                .expect("the chosen sequence is feasible");
            work.applied += 1;
        }
        sequence.extend_from_slice(&step.actions);
        observer.point_done(target, &step);
        steps.push(step);
    }
    work.samples = work.applied.saturating_mul(problem.samples_per_action());
    Ok(Outcome {
        steps,
        sequence,
        work,
    })
}

/// The checks every engine shares, before anything is searched.
fn check<S: Strategy, P: Problem>(
    strategy: &S,
    problem: &P,
    options: &Options,
    stop: &AtomicBool,
) -> Result<()> {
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
    let size = strategy.nodes_bound(n, options.depth);
    if size > options.max_nodes {
        return Err(Error::BudgetExceeded {
            nodes: size,
            primitives: n,
            depth: options.depth,
            max_nodes: options.max_nodes,
            seconds: estimate(problem, options, stop)?.seconds,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests;
