//! SICS on toy problems whose answers can be worked out by hand.

use std::sync::atomic::AtomicBool;

use proptest::prelude::*;

use super::Strategy;
use super::*;
use crate::error::{Field, Result};

/// The feature is the sum of the chosen primitives' values; a sum beyond
/// ±`limit` is infeasible.
#[derive(Clone)]
struct Sum {
    values: Vec<f64>,
    limit: f64,
    targets: Vec<f64>,
}

impl Problem for Sum {
    type State = f64;
    type Scratch = ();

    fn initial(&self) -> f64 {
        0.0
    }
    fn actions(&self) -> usize {
        self.values.len()
    }
    fn scratch(&self) {}
    fn apply(&self, state: &f64, action: usize, (): &mut ()) -> Option<f64> {
        let next = state + self.values[action];
        (next.abs() <= self.limit).then_some(next)
    }
    fn cost(&self, state: &f64, target: usize, (): &mut ()) -> f64 {
        (state - self.targets[target]).abs()
    }
    fn targets(&self) -> usize {
        self.targets.len()
    }
}

fn run<S: Strategy>(problem: &Sum, epsilon: f64, depth: usize, strategy: &S) -> Outcome {
    let options = Options {
        epsilon,
        depth,
        ..Options::default()
    };
    search(
        strategy,
        problem,
        &options,
        &Silent,
        &AtomicBool::new(false),
    )
    .unwrap()
}

fn both(problem: &Sum, epsilon: f64, depth: usize) -> Outcome {
    let a = run(problem, epsilon, depth, &Naive);
    let b = run(problem, epsilon, depth, &Incremental);
    assert_eq!(a, b, "engines disagree");
    a
}

#[test]
fn worked_example() {
    // Sums: 1 or 2 or 5 per primitive. Point 1 (2): [1] at depth 1.
    // Point 2 (7): from 2, [2] gives 7. Point 3 (8): from 7, [0] gives 8.
    let p = Sum {
        values: vec![1.0, 2.0, 5.0],
        limit: 100.0,
        targets: vec![2.0, 7.0, 8.0],
    };
    let out = both(&p, 0.5, 2);
    assert_eq!(out.sequence, [1, 2, 0]);
    assert!(out.steps.iter().all(|s| s.met && s.cost == Some(0.0)));
    // Nodes: 2 for point 1 ([0] then [1]), 3 for point 2, 1 for point 3.
    assert_eq!(
        out.steps.iter().map(|s| s.nodes).collect::<Vec<_>>(),
        [2, 3, 1]
    );
}

#[test]
fn depth_two_beats_every_depth_one_node() {
    let p = Sum {
        values: vec![2.0, 3.0],
        limit: 100.0,
        targets: vec![5.0],
    };
    let out = both(&p, 0.5, 3);
    assert_eq!(
        out.steps[0].actions,
        [0, 1],
        "(0,0) = 4 misses, (0,1) = 5 is the first under ε"
    );
    assert!(out.steps[0].met);
    assert_eq!(out.steps[0].nodes, 2 + 2);
}

#[test]
fn falls_back_to_the_lowest_cost_shallower_first() {
    let p = Sum {
        values: vec![2.0, 3.0],
        limit: 100.0,
        targets: vec![100.0],
    };
    let out = both(&p, 0.5, 2);
    assert_eq!(out.steps[0].actions, [1, 1]);
    assert_eq!(out.steps[0].cost, Some(94.0));
    assert!(!out.steps[0].met);
    // Ties: [0] and (0,1) both cost 0.5 for target 0.5; the shallower wins.
    let p = Sum {
        values: vec![1.0, -1.0],
        limit: 100.0,
        targets: vec![0.5],
    };
    let out = both(&p, 0.1, 2);
    assert_eq!(out.steps[0].actions, [0]);
    // And among equal depths, the lexicographically smaller: (0,1) and
    // (1,0) both give 0 for target 0.25 (cost 0.25), [0]/[1] cost 0.75/1.25.
    let p = Sum {
        values: vec![1.0, -1.0],
        limit: 100.0,
        targets: vec![0.25],
    };
    let out = both(&p, 0.1, 2);
    assert_eq!(out.steps[0].actions, [0, 1]);
}

#[test]
fn infeasible_branches_are_skipped() {
    // |sum| ≤ 4: [0] = 5 is infeasible, so (0,·) is never executed.
    let p = Sum {
        values: vec![5.0, 1.0],
        limit: 4.0,
        targets: vec![2.0],
    };
    let out = both(&p, 0.5, 2);
    assert_eq!(out.steps[0].actions, [1, 1]);
    // [0] (infeasible), [1], then (1,0) (infeasible), (1,1) accepted.
    assert_eq!(out.steps[0].nodes, 4);
}

#[test]
fn nothing_feasible_leaves_the_sequence_unchanged() {
    let p = Sum {
        values: vec![5.0],
        limit: 4.0,
        targets: vec![1.0, 2.0],
    };
    let out = both(&p, 0.5, 3);
    assert!(out.sequence.is_empty());
    assert!(
        out.steps
            .iter()
            .all(|s| !s.met && s.cost.is_none() && s.actions.is_empty())
    );
}

#[test]
fn bad_parameters_and_budget() {
    let p = Sum {
        values: vec![1.0; 10],
        limit: 100.0,
        targets: vec![1.0],
    };
    let stop = AtomicBool::new(false);
    let with = |epsilon, depth, max_nodes| {
        let options = Options {
            epsilon,
            depth,
            max_nodes,
            ..Options::default()
        };
        search(&Incremental, &p, &options, &Silent, &stop)
    };
    assert!(with(0.0, 2, 1000).is_err());
    assert!(with(-1.0, 2, 1000).is_err());
    assert!(with(1.0, 0, 1000).is_err());
    let e = with(1.0, 4, 1000).unwrap_err();
    assert!(
        matches!(e, Error::BudgetExceeded { nodes: 11_110, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("raise the node budget"), "{e}");
    let empty = Sum {
        values: vec![],
        limit: 1.0,
        targets: vec![1.0],
    };
    assert!(search(&Incremental, &empty, &Options::default(), &Silent, &stop).is_err());
    assert_eq!(tree_size(15, 3), 15 + 225 + 3375);
    assert_eq!(tree_size(1000, 10), u64::MAX);
}

#[test]
fn the_extrapolation_is_exact_where_feasibility_is_uniform() {
    let census = |counts: &[(u64, u64)]| -> Vec<Census> {
        counts
            .iter()
            .map(|&(nodes, feasible)| Census { nodes, feasible })
            .collect()
    };
    // Every action feasible: the whole tree.
    assert_eq!(
        extrapolate(&census(&[(10, 10)]), 10, 4),
        tree_size(10, 4) as f64
    );
    assert_eq!(
        extrapolate(&census(&[(10, 10), (100, 100)]), 10, 4),
        11_110.0
    );
    assert_eq!(extrapolate(&[], 10, 4), 11_110.0);
    // Half the children feasible at each depth: 10, 50, 250, 1250, from
    // depth 1 alone or from depths 1 and 2.
    assert_eq!(extrapolate(&census(&[(10, 5)]), 10, 4), 1560.0);
    assert_eq!(extrapolate(&census(&[(10, 5), (50, 25)]), 10, 4), 1560.0);
    // The next depth is n·F exactly, whatever the ratio: 10, 50, 10·20.
    assert_eq!(extrapolate(&census(&[(10, 5), (50, 20)]), 10, 3), 260.0);
    // Nothing feasible past depth 1.
    assert_eq!(extrapolate(&census(&[(10, 0)]), 10, 4), 10.0);
    // Already walked to the depth: the counts themselves.
    assert_eq!(
        extrapolate(&census(&[(10, 5), (50, 25), (7, 3)]), 10, 3),
        67.0
    );
}

#[test]
fn the_warm_up_counts_what_the_full_tree_walks() {
    // Sums beyond ±2 are infeasible with steps of ±1: the feasible share
    // shrinks with depth, so the extrapolation from depth 2 is an estimate
    // and not the count; with every sum feasible it is the count.
    let stop = AtomicBool::new(false);
    for (limit, exact) in [(100.0, true), (2.0, false)] {
        let p = Sum {
            values: vec![1.0, -1.0, 0.5, -0.5],
            limit,
            targets: vec![1000.0],
        };
        let options = Options {
            epsilon: 1e-9,
            depth: 6,
            prune: false,
            ..Options::default()
        };
        let e = estimate(&p, &options, &stop).unwrap();
        assert_eq!(e.warm_up_depth, 5);
        let full = search(&Incremental, &p, &options, &Silent, &stop).unwrap();
        let actual = full.work.nodes as f64;
        assert!(e.seconds.is_finite() && e.seconds >= 0.0, "{e:?}");
        if exact {
            assert_eq!(e.nodes, actual);
        } else {
            assert!(
                e.nodes >= 0.5 * actual && e.nodes <= 2.0 * actual,
                "{e:?} against {actual}"
            );
        }
    }
}

#[test]
fn a_stop_request_interrupts() {
    let p = Sum {
        values: vec![1.0, 2.0],
        limit: 100.0,
        targets: vec![1000.0],
    };
    let stop = AtomicBool::new(true);
    let e = search(&Incremental, &p, &Options::default(), &Silent, &stop).unwrap_err();
    assert!(matches!(e, Error::Interrupted { point: 1, .. }), "{e}");
}

/// A toy engine, in test code alone: the lowest-cost single action, every
/// action evaluated. It shows what a strategy has to do and that the
/// shared loop needs nothing else.
#[derive(Debug, Default)]
struct Greedy;

impl Strategy for Greedy {
    const NAME: &'static str = "greedy";
    const SUMMARY: &'static str = "The lowest-cost single action";

    type Memory<P: Problem> = ();

    fn point<P: Problem>(&self, point: &Point<'_, P>, (): &mut ()) -> Result<Found> {
        if point.stopped() {
            return Err(point.interrupted(1));
        }
        let problem = point.problem;
        let mut scratch = problem.scratch();
        let mut best: Option<(usize, f64)> = None;
        for a in 0..problem.actions() {
            if let Some(s) = problem.apply(&point.start, a, &mut scratch) {
                let cost = problem.cost(&s, point.target, &mut scratch);
                if best.is_none_or(|(_, c)| cost < c) {
                    best = Some((a, cost));
                }
            }
        }
        point.observer().nodes_evaluated(problem.actions() as u64);
        let cost = best.map(|(_, c)| c);
        Ok(Found {
            step: Step {
                actions: best.map(|(a, _)| vec![a]).unwrap_or_default(),
                cost,
                met: cost.is_some_and(|c| c < point.options.epsilon),
                nodes: problem.actions() as u64,
                time_limited: false,
            },
            applied: problem.actions() as u64,
        })
    }

    fn nodes_bound(&self, actions: usize, _depth: usize) -> u64 {
        actions as u64
    }
}

/// Records what the shared loop tells it.
#[derive(Default)]
struct Recorder(std::sync::Mutex<Vec<String>>);

impl Observer for Recorder {
    fn point_started(&self, index: usize, count: usize) {
        self.0
            .lock()
            .unwrap()
            .push(format!("start {index}/{count}"));
    }
    fn nodes_evaluated(&self, nodes: u64) {
        self.0.lock().unwrap().push(format!("{nodes} nodes"));
    }
    fn point_done(&self, index: usize, step: &Step) {
        self.0
            .lock()
            .unwrap()
            .push(format!("done {index}: {:?}", step.actions));
    }
}

#[test]
fn a_toy_strategy_runs_through_the_shared_loop() {
    let p = Sum {
        values: vec![1.0, 2.0, 5.0],
        limit: 100.0,
        targets: vec![2.0, 7.0, 8.0],
    };
    let options = Options {
        epsilon: 0.5,
        depth: 1,
        ..Options::default()
    };
    let recorder = Recorder::default();
    let out = search(&Greedy, &p, &options, &recorder, &AtomicBool::new(false)).unwrap();
    // From 0: 1, 2, 5 → [1]; from 2: 3, 4, 7 → [2]; from 7: 8 → [0].
    assert_eq!(out.sequence, [1, 2, 0]);
    assert!(out.steps.iter().all(|s| s.met && s.cost == Some(0.0)));
    assert!(out.steps.iter().all(|s| s.nodes == 3));
    assert_eq!(
        out.work,
        Work {
            engine: "greedy",
            nodes: 9,
            // 3 per point, plus the 3 chosen actions appended.
            applied: 12,
            samples: 12,
        }
    );
    assert_eq!(
        *recorder.0.lock().unwrap(),
        [
            "start 0/3",
            "3 nodes",
            "done 0: [1]",
            "start 1/3",
            "3 nodes",
            "done 1: [2]",
            "start 2/3",
            "3 nodes",
            "done 2: [0]",
        ]
    );
    // Where one action is not enough, SICS looks deeper and greedy cannot:
    // 4 = 2 + 2, while 2 and 3 alone miss by 2 and 1.
    let p = Sum {
        values: vec![2.0, 3.0],
        limit: 100.0,
        targets: vec![4.0],
    };
    let greedy = run(&p, 0.5, 2, &Greedy);
    assert_eq!(greedy.steps[0].actions, [1]);
    assert_eq!(greedy.steps[0].cost, Some(1.0));
    assert!(!greedy.steps[0].met);
    let sics = both(&p, 0.5, 2);
    assert_eq!(sics.steps[0].actions, [0, 0]);
    assert!(sics.steps[0].met);
    // The node budget asks the strategy: greedy's is n, not the tree.
    let p = Sum {
        values: vec![1.0; 10],
        limit: 100.0,
        targets: vec![1.0],
    };
    let options = Options {
        depth: 8,
        max_nodes: 1000,
        ..Options::default()
    };
    let stop = AtomicBool::new(false);
    assert!(search(&Greedy, &p, &options, &Silent, &stop).is_ok());
    let e = search(&Incremental, &p, &options, &Silent, &stop).unwrap_err();
    assert!(matches!(e, Error::BudgetExceeded { .. }), "{e}");
    let e = search(&Greedy, &p, &options, &Silent, &AtomicBool::new(true)).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Interrupted {
                point: 1,
                depth: 1,
                met: 0,
                ..
            }
        ),
        "{e}"
    );
}

/// The worked example's problem, with 25 samples per action.
struct Sampled(Sum);

impl Problem for Sampled {
    type State = f64;
    type Scratch = ();

    fn initial(&self) -> f64 {
        self.0.initial()
    }
    fn actions(&self) -> usize {
        self.0.actions()
    }
    fn scratch(&self) {}
    fn apply(&self, state: &f64, action: usize, (): &mut ()) -> Option<f64> {
        self.0.apply(state, action, &mut ())
    }
    fn cost(&self, state: &f64, target: usize, (): &mut ()) -> f64 {
        self.0.cost(state, target, &mut ())
    }
    fn targets(&self) -> usize {
        self.0.targets()
    }
    fn samples_per_action(&self) -> u64 {
        25
    }
}

#[test]
fn the_engines_count_their_work() {
    let p = Sampled(Sum {
        values: vec![1.0, 2.0, 5.0],
        limit: 100.0,
        targets: vec![2.0, 7.0, 8.0],
    });
    let options = Options {
        epsilon: 0.5,
        depth: 2,
        ..Options::default()
    };
    let stop = AtomicBool::new(false);
    let incremental = search(&Incremental, &p, &options, &Silent, &stop).unwrap();
    let naive = search(&Naive, &p, &options, &Silent, &stop).unwrap();
    assert_eq!(incremental, naive);
    // Every point is met at depth 1 (see `worked_example`): incremental
    // applies 2, 3 and 1 actions from the stored states; naive also
    // replays P = [], [1], [1, 2] before each of those nodes: 2, 6, 3.
    // Both append the 3 chosen actions.
    assert_eq!(
        incremental.work,
        Work {
            engine: "incremental",
            nodes: 6,
            applied: 2 + 3 + 1 + 3,
            samples: 25 * 9,
        }
    );
    assert_eq!(
        naive.work,
        Work {
            engine: "naive",
            nodes: 6,
            applied: 2 + 6 + 3 + 3,
            samples: 25 * 14,
        }
    );
}

#[test]
fn engines_are_registered_once_and_run_by_name() {
    let names: Vec<&str> = ENGINES.iter().map(|e| e.name).collect();
    assert_eq!(names, ["incremental", "naive", "pilot", "beam"]);
    assert_eq!(DEFAULT_ENGINE, Incremental::NAME);
    assert!(ENGINES.iter().all(|e| !e.summary.is_empty()));
    let p = Sum {
        values: vec![2.0, 3.0, -1.0],
        limit: 6.0,
        targets: vec![4.0, 1.0, 5.5],
    };
    let stop = AtomicBool::new(false);
    let options = Options {
        epsilon: 0.25,
        depth: 3,
        ..Options::default()
    };
    let reference = search(&Naive, &p, &options, &Silent, &stop).unwrap();
    // The pilot looks further, and meets at least what SICS does in a row.
    let pilot = search_named("pilot", &p, &options, &Silent, &stop).unwrap();
    assert!(met_in_a_row(&pilot) >= met_in_a_row(&reference));
    assert_eq!(pilot.work.engine, "pilot");
    let beam = search_named("beam", &p, &options, &Silent, &stop).unwrap();
    assert_eq!(beam.work.engine, "beam");
    for engine in ENGINES
        .iter()
        .filter(|e| !["pilot", "beam"].contains(&e.name))
    {
        let out = search_named(engine.name, &p, &options, &Silent, &stop).unwrap();
        assert_eq!(out, reference, "{} agrees with naive", engine.name);
        assert_eq!(out.work.engine, engine.name);
        assert_eq!(out.work.nodes, reference.work.nodes);
    }
    let e = search_named("tabu", &p, &options, &Silent, &stop).unwrap_err();
    assert!(
        matches!(&e, Error::UnknownEngine { name, available } if name == "tabu" && available == "incremental, naive, pilot, beam"),
        "{e}"
    );
}

#[test]
fn engine_errors_name_the_parameter_not_a_flag() {
    let p = Sum {
        values: vec![1.0; 10],
        limit: 100.0,
        targets: vec![1.0],
    };
    let empty = Sum {
        values: vec![],
        limit: 1.0,
        targets: vec![1.0],
    };
    let stop = AtomicBool::new(false);
    let with = |p: &Sum, epsilon, depth| {
        let options = Options {
            epsilon,
            depth,
            max_nodes: 1000,
            ..Options::default()
        };
        search(&Incremental, p, &options, &Silent, &stop).unwrap_err()
    };
    for (e, expected) in [
        (with(&p, 0.0, 2), Field::Epsilon),
        (with(&p, f64::NAN, 2), Field::Epsilon),
        (with(&p, 1.0, 0), Field::Depth),
        (with(&p, 1.0, MAX_DEPTH + 1), Field::Depth),
        (with(&empty, 1.0, 2), Field::Actions),
    ] {
        assert!(
            matches!(e, Error::InvalidParameter { field, .. } if field == expected),
            "{e}"
        );
        assert!(!e.to_string().contains("--"), "{e}");
    }
    assert_eq!(
        with(&p, 0.0, 2).to_string(),
        "epsilon (ε): must be positive, got 0"
    );
    let e = with(&p, 1.0, 4);
    assert!(!e.to_string().contains("--"), "{e}");
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

proptest! {
    #[test]
    fn engines_and_thread_counts_agree(
        values in prop::collection::vec(-3.0f64..3.0, 1..7),
        limit in 1.0f64..6.0,
        targets in prop::collection::vec(-5.0f64..5.0, 1..5),
        epsilon in 0.05f64..1.0,
        depth in 1usize..5,
    ) {
        let p = Sum { values, limit, targets };
        let naive = run(&p, epsilon, depth, &Naive);
        let one = in_pool(1, || run(&p, epsilon, depth, &Incremental));
        let four = in_pool(4, || run(&p, epsilon, depth, &Incremental));
        prop_assert_eq!(&naive, &one);
        prop_assert_eq!(&one, &four);
    }
}

/// [`Sum`] with lower bounds: an action moves the sum by at most the
/// largest |value|, and one action's own result is known exactly.
struct Bounded(Sum);

impl Bounded {
    fn step(&self) -> f64 {
        self.0.values.iter().fold(0.0, |a: f64, v| a.max(v.abs()))
    }
}

impl Problem for Bounded {
    type State = f64;
    type Scratch = ();

    fn initial(&self) -> f64 {
        0.0
    }
    fn actions(&self) -> usize {
        self.0.actions()
    }
    fn scratch(&self) {}
    fn apply(&self, state: &f64, action: usize, (): &mut ()) -> Option<f64> {
        self.0.apply(state, action, &mut ())
    }
    fn cost(&self, state: &f64, target: usize, (): &mut ()) -> f64 {
        self.0.cost(state, target, &mut ())
    }
    fn targets(&self) -> usize {
        self.0.targets()
    }
    fn lower_bound(&self, state: &f64, target: usize, remaining: usize, (): &mut ()) -> f64 {
        ((state - self.0.targets[target]).abs() - remaining as f64 * self.step()).max(0.0)
    }
    fn action_lower_bound(
        &self,
        state: &f64,
        action: usize,
        target: usize,
        remaining: usize,
        (): &mut (),
    ) -> f64 {
        let next = state + self.0.values[action];
        ((next - self.0.targets[target]).abs() - remaining as f64 * self.step()).max(0.0)
    }
}

fn run_bounded(p: &Bounded, epsilon: f64, depth: usize, prune: bool) -> Outcome {
    let options = Options {
        epsilon,
        depth,
        prune,
        ..Options::default()
    };
    search(&Incremental, p, &options, &Silent, &AtomicBool::new(false)).unwrap()
}

#[test]
fn pruning_skips_what_cannot_win_and_keeps_the_ties() {
    // Values ±1, target 0, ε = 0.5. Depth 1: [0] and [1] both cost 1, so
    // [0] is the fallback and [1], which could only tie it, is skipped.
    let p = Bounded(Sum {
        values: vec![1.0, -1.0],
        limit: 100.0,
        targets: vec![0.0],
    });
    let pruned = run_bounded(&p, 0.5, 1, true);
    let plain = run_bounded(&p, 0.5, 1, false);
    assert!(pruned.same_choices(&plain));
    assert_eq!(pruned.steps[0].actions, [0]);
    assert!(!pruned.steps[0].met);
    assert_eq!(plain.steps[0].nodes, 2);
    assert_eq!(pruned.steps[0].nodes, 1, "[1] ties [0] and loses: skipped");
    // Depth 2: (0, 0) = 2 cannot beat [0] and is skipped; (0, 1) = 0 is
    // met.
    let pruned = run_bounded(&p, 0.5, 2, true);
    assert!(pruned.same_choices(&run_bounded(&p, 0.5, 2, false)));
    assert_eq!(pruned.steps[0].actions, [0, 1]);
    assert_eq!(pruned.steps[0].nodes, 1 + 1);
    // Off, and for a problem without bounds, nothing is skipped.
    assert_eq!(run(&p.0, 0.5, 1, &Naive), plain);
    assert_eq!(run(&p.0, 0.5, 1, &Incremental), plain);
}

/// Multiples of ½ in `lo/2..=hi/2`: exact sums, many ties.
fn halves(lo: i32, hi: i32) -> impl proptest::strategy::Strategy<Value = f64> {
    use proptest::strategy::Strategy as _;
    (lo..=hi).prop_map(|v| f64::from(v) / 2.0)
}

proptest! {
    #[test]
    fn pruning_changes_nothing_but_the_nodes(
        values in prop::collection::vec(halves(-6, 6), 1..6),
        limit in halves(2, 12),
        targets in prop::collection::vec(halves(-10, 10), 1..5),
        // From "nothing is met" (every point a fallback) to loose.
        epsilon in prop_oneof![Just(1e-9), 0.05f64..2.0],
        depth in 1usize..=4,
        threads in 1usize..4,
    ) {
        let p = Bounded(Sum { values, limit, targets });
        let plain = run_bounded(&p, epsilon, depth, false);
        let pruned = in_pool(threads, || run_bounded(&p, epsilon, depth, true));
        prop_assert_eq!(&plain, &run(&p.0, epsilon, depth, &Naive));
        prop_assert!(pruned.same_choices(&plain), "{:?}\n{:?}", pruned.steps, plain.steps);
        prop_assert!(pruned.work.nodes <= plain.work.nodes);
        // Pruned node counts do not depend on the thread count either.
        prop_assert_eq!(&pruned, &in_pool(1, || run_bounded(&p, epsilon, depth, true)));
    }
}

/// The pilot on [`Sum`] (or [`Bounded`]) with `m` candidates.
fn run_pilot<P: Problem>(p: &P, epsilon: f64, depth: usize, m: usize, prune: bool) -> Outcome {
    let options = Options {
        epsilon,
        depth,
        prune,
        candidates: m,
        ..Options::default()
    };
    search(&Pilot, p, &options, &Silent, &AtomicBool::new(false)).unwrap()
}

/// How many points from the first are met in a row.
fn met_in_a_row(o: &Outcome) -> usize {
    o.steps.iter().take_while(|s| s.met).count()
}

#[test]
fn the_pilot_avoids_the_dead_end_that_greedy_sics_commits_to() {
    // Steps of +1 or +2, ε = 0.6. Point 1 (1.5) accepts both 1 and 2, and
    // SICS takes the first, 1; from there point 2 (4) is out of reach in
    // one step (2 or 3, the fallback). From 2 it is not: the pilot sees it
    // in the rollouts and commits 2.
    let p = Sum {
        values: vec![1.0, 2.0],
        limit: 10.0,
        targets: vec![1.5, 4.0],
    };
    let sics = run(&p, 0.6, 1, &Incremental);
    assert_eq!(sics.sequence, [0, 1]);
    assert_eq!(sics.steps.iter().filter(|s| s.met).count(), 1);
    let pilot = run_pilot(&p, 0.6, 1, 10, true);
    assert_eq!(pilot.sequence, [1, 1]);
    assert!(pilot.steps.iter().all(|s| s.met));
    // Nodes: point 1 walks both actions (two acceptable) and rolls each
    // out (2 nodes each: point 2 is missed from 1, met at its second
    // node from 2); point 2 is the last and only walks its tree, which has
    // one acceptable node, the second.
    assert_eq!(pilot.steps[0].nodes, 2 + 2 + 2);
    assert_eq!(pilot.steps[1].nodes, 2);
    // One candidate is SICS.
    assert!(run_pilot(&p, 0.6, 1, 1, true).same_choices(&sics));
}

#[test]
fn the_pilot_reuses_the_rollout_it_commits() {
    // SICS meets all four points with one +1 each: the first point's
    // rollout of its first candidate meets the other three, so it is
    // committed and no later point rolls out again.
    let p = Sum {
        values: vec![1.0, 5.0],
        limit: 100.0,
        targets: vec![1.0, 2.0, 3.0, 4.0],
    };
    let sics = run(&p, 0.5, 1, &Incremental);
    assert!(sics.steps.iter().all(|s| s.met));
    let pilot = run_pilot(&p, 0.5, 1, 10, true);
    assert!(pilot.same_choices(&sics));
    // One acceptable node per point: it is committed without a rollout,
    // and every point walks its two actions, nothing more.
    assert_eq!(
        pilot.steps.iter().map(|s| s.nodes).collect::<Vec<_>>(),
        [2, 2, 2, 2]
    );
    // With two acceptable candidates per point, the first point rolls its
    // first out (3 points, met after one node each), and the later points
    // reuse that rollout: they only walk their trees.
    let p = Sum {
        values: vec![1.0, 1.25],
        limit: 100.0,
        targets: vec![1.0, 2.0, 3.0, 4.0],
    };
    let sics = run(&p, 0.5, 1, &Incremental);
    assert!(sics.steps.iter().all(|s| s.met));
    let pilot = run_pilot(&p, 0.5, 1, 10, true);
    assert!(pilot.same_choices(&sics));
    assert_eq!(
        pilot.steps.iter().map(|s| s.nodes).collect::<Vec<_>>(),
        [2 + 3, 2, 2, 2]
    );
}

#[test]
fn every_engine_stops_when_asked() {
    let p = Sum {
        values: vec![1.0; 8],
        limit: 100.0,
        targets: vec![100.0; 3],
    };
    let stop = AtomicBool::new(true);
    for engine in ENGINES {
        let e = search_named(engine.name, &p, &Options::default(), &Silent, &stop).unwrap_err();
        assert!(
            matches!(e, Error::Interrupted { point: 1, .. }),
            "{}: {e}",
            engine.name
        );
    }
}

proptest! {
    #[test]
    fn the_pilot_keeps_what_sics_meets_and_is_deterministic(
        values in prop::collection::vec(halves(-6, 6), 1..6),
        limit in halves(2, 12),
        targets in prop::collection::vec(halves(-10, 10), 1..6),
        epsilon in prop_oneof![Just(1e-9), 0.05f64..2.0],
        depth in 1usize..=3,
        m in 1usize..5,
        threads in 2usize..4,
    ) {
        let p = Bounded(Sum { values, limit, targets });
        let sics = run(&p.0, epsilon, depth, &Incremental);
        let pilot = run_pilot(&p, epsilon, depth, m, true);
        // Up to SICS's first miss, and where SICS meets all, the same.
        prop_assert!(met_in_a_row(&pilot) >= met_in_a_row(&sics));
        if sics.steps.iter().all(|s| s.met) {
            prop_assert!(pilot.same_choices(&sics));
        }
        // Pruning changes only the nodes; threads change nothing.
        let plain = run_pilot(&p, epsilon, depth, m, false);
        prop_assert!(pilot.same_choices(&plain), "{:?}\n{:?}", pilot.steps, plain.steps);
        prop_assert!(pilot.work.nodes <= plain.work.nodes);
        let many = in_pool(threads, || run_pilot(&p, epsilon, depth, m, true));
        prop_assert_eq!(&pilot, &many);
        prop_assert_eq!(pilot.work.nodes, many.work.nodes);
        // A problem without bounds gives the same.
        let unbounded = run_pilot(&p.0, epsilon, depth, m, true);
        prop_assert!(unbounded.same_choices(&pilot));
        // Reusing the searches of equal states changes nothing but the
        // actions applied: with states that are never equal, the same
        // steps and nodes.
        let distinct = Distinct(p.0.clone());
        let apart = run_pilot(&distinct, epsilon, depth, m, true);
        prop_assert_eq!(&unbounded, &apart);
        prop_assert_eq!(unbounded.work.nodes, apart.work.nodes);
        // The actions applied depend on which thread takes which unit
        // (each re-applies its prefix), so they are compared on one.
        let (reused, apart) = in_pool(1, || {
            (
                run_pilot(&p.0, epsilon, depth, m, true).work.applied,
                run_pilot(&distinct, epsilon, depth, m, true).work.applied,
            )
        });
        prop_assert!(reused <= apart, "{reused} > {apart}");
    }
}

mod pilot_reference;

proptest! {
    #[test]
    fn the_pilot_chooses_as_the_literal_pilot_method(
        values in prop::collection::vec(halves(-6, 6), 1..6),
        limit in halves(2, 12),
        targets in prop::collection::vec(halves(-10, 10), 1..7),
        epsilon in prop_oneof![Just(1e-9), 0.05f64..2.0],
        depth in 1usize..=3,
        m in 1usize..6,
        prune in any::<bool>(),
        threads in 1usize..4,
    ) {
        // The engine's pilot (kept rollout, kept searches of equal states,
        // the incremental engine's walks with their kept prefix states and
        // pruning) against the method written literally over the naive
        // engine: the same steps, costs and met flags, bit for bit.
        let p = Bounded(Sum { values, limit, targets });
        let options = Options {
            epsilon,
            depth,
            prune,
            candidates: m,
            ..Options::default()
        };
        let stop = AtomicBool::new(false);
        let reference = search(&pilot_reference::ReferencePilot, &p.0, &options, &Silent, &stop).unwrap();
        let pilot = in_pool(threads, || search(&Pilot, &p, &options, &Silent, &stop).unwrap());
        prop_assert!(pilot.same_choices(&reference), "{:?}\n{:?}", pilot.steps, reference.steps);
        let distinct = search(&Pilot, &Distinct(p.0.clone()), &options, &Silent, &stop).unwrap();
        prop_assert!(distinct.same_choices(&reference));
    }
}

#[test]
fn deeper_depths_take_the_short_prefixes_states_from_the_shallower() {
    // Two actions, a target out of reach, no bounds: every depth walks its
    // whole tree. Depth 1 applies its 2 leaves; depth 2 takes its 2
    // inner prefixes' states from depth 1 and applies its 4 leaves; depth
    // 3 takes the 2 + 4 prefixes of one and two actions and applies its 8
    // leaves. Without the kept states: 2 + (2 + 4) + (2 + 4 + 8).
    let p = Sum {
        values: vec![1.0, 2.0],
        limit: 100.0,
        targets: vec![1000.0],
    };
    let incremental = in_pool(1, || run(&p, 0.5, 3, &Incremental));
    let naive = run(&p, 0.5, 3, &Naive);
    assert_eq!(incremental, naive, "the same steps and nodes");
    // The fallback's 3 actions are appended.
    assert_eq!(incremental.work.applied, 2 + 4 + 8 + 3);
    // 60 actions: the units of depth 3 are prefixes of two actions, whose
    // states depth 2 left (60 + 60² is within the store's cap): one
    // thread, the same nodes as the naive engine, and each depth applies
    // its leaves only. With 70, 70 + 70² is over the cap: only the
    // prefixes of one action are kept, and depth 3 applies its units'
    // 70² prefixes of two again.
    for (n, again) in [(60i32, 0u64), (70, 70 * 70)] {
        let values: Vec<f64> = (0..n).map(|i| f64::from(i - n / 2) / 64.0).collect();
        let p = Sum {
            values,
            limit: 1000.0,
            targets: vec![1000.0],
        };
        let incremental = in_pool(1, || run(&p, 0.5, 3, &Incremental));
        assert_eq!(incremental, run(&p, 0.5, 3, &Naive));
        let n = u64::from(n.unsigned_abs());
        assert_eq!(incremental.work.applied, n + n * n + again + n * n * n + 3);
    }
}

/// [`Sum`] whose states remember their path: no two paths lead to equal
/// states, so the pilot finds no search to reuse.
struct Distinct(Sum);

impl Problem for Distinct {
    type State = (f64, u64);
    type Scratch = ();

    fn initial(&self) -> (f64, u64) {
        (0.0, 0)
    }
    fn actions(&self) -> usize {
        self.0.actions()
    }
    fn scratch(&self) {}
    fn apply(&self, (sum, path): &(f64, u64), action: usize, (): &mut ()) -> Option<(f64, u64)> {
        let next = self.0.apply(sum, action, &mut ())?;
        Some((
            next,
            path.wrapping_mul(1_000_003).wrapping_add(action as u64 + 1),
        ))
    }
    fn cost(&self, (sum, _): &(f64, u64), target: usize, (): &mut ()) -> f64 {
        self.0.cost(sum, target, &mut ())
    }
    fn targets(&self) -> usize {
        self.0.targets()
    }
}

#[test]
fn the_pilot_reuses_the_search_of_a_state_it_reached_before() {
    // Steps of +1 or +2, ε = 0.5, d = 2. Point 1 (3) accepts [0, 1] and
    // [1, 0], which both lead to 3; point 2 (100) is out of reach. The
    // second candidate's rollout searches point 2 from the state the
    // first's did: it is not searched again, and counts the same nodes.
    let sum = || Sum {
        values: vec![1.0, 2.0],
        limit: 100.0,
        targets: vec![3.0, 100.0],
    };
    let pilot = run_pilot(&sum(), 0.5, 2, 10, true);
    let distinct = run_pilot(&Distinct(sum()), 0.5, 2, 10, true);
    assert_eq!(pilot, distinct, "the same steps and nodes");
    assert_eq!(pilot.work.nodes, distinct.work.nodes);
    // Point 2's search from 3, every action applied (no bounds): depth 1's
    // two leaves and depth 2's four (its two inner nodes' states are
    // depth 1's, kept).
    assert_eq!(distinct.work.applied - pilot.work.applied, 2 + 4);
}

/// The beam on `p` with `m` candidates and width `w`.
fn run_beam<P: Problem>(p: &P, epsilon: f64, depth: usize, m: usize, w: usize) -> Outcome {
    let options = Options {
        epsilon,
        depth,
        candidates: m,
        width: w,
        ..Options::default()
    };
    search(&Beam, p, &options, &Silent, &AtomicBool::new(false)).unwrap()
}

#[test]
fn the_beam_keeps_the_line_that_greedy_sics_drops() {
    // As for the pilot: point 1 accepts 1 and 2, and only 2 leads to point
    // 2. The beam keeps both children and ranks them at point 2.
    let p = Sum {
        values: vec![1.0, 2.0],
        limit: 10.0,
        targets: vec![1.5, 4.0],
    };
    let beam = run_beam(&p, 0.6, 1, 10, 8);
    assert_eq!(beam.sequence, [1, 1]);
    assert!(beam.steps.iter().all(|s| s.met));
    // Point 1: one walk of 2 nodes. Point 2: a walk from each of the two
    // partials (both actions each).
    assert_eq!(beam.steps[0].nodes, 2);
    assert_eq!(beam.steps[1].nodes, 4);
    // One partial and one candidate is SICS.
    assert!(run_beam(&p, 0.6, 1, 1, 1).same_choices(&run(&p, 0.6, 1, &Incremental)));
}

proptest! {
    #[test]
    fn the_beam_is_sics_when_narrow_and_deterministic(
        values in prop::collection::vec(halves(-6, 6), 1..6),
        limit in halves(2, 12),
        targets in prop::collection::vec(halves(-10, 10), 1..6),
        epsilon in prop_oneof![Just(1e-9), 0.05f64..2.0],
        depth in 1usize..=3,
        m in 1usize..5,
        w in 1usize..5,
        threads in 2usize..4,
    ) {
        let p = Bounded(Sum { values, limit, targets });
        let sics = run(&p.0, epsilon, depth, &Incremental);
        prop_assert!(run_beam(&p, epsilon, depth, 1, 1).same_choices(&sics));
        let beam = run_beam(&p, epsilon, depth, m, w);
        let many = in_pool(threads, || run_beam(&p, epsilon, depth, m, w));
        prop_assert_eq!(&beam, &many);
        prop_assert_eq!(beam.work.nodes, many.work.nodes);
        // Bounds change only the nodes.
        prop_assert!(run_beam(&p.0, epsilon, depth, m, w).same_choices(&beam));
        // The sequence replays to the steps' costs.
        let mut state = p.0.initial();
        for step in &beam.steps {
            for &a in &step.actions {
                state = p.0.apply(&state, a, &mut ()).unwrap();
            }
        }
        prop_assert_eq!(state, beam.sequence.iter().map(|&a| p.0.values[a]).sum::<f64>());
    }
}

mod corridor;

#[test]
fn more_actions_than_the_grain_are_walked_as_the_naive_engine_walks_them() {
    // 70 actions: a level's units are prefixes of length d − 1 whose last
    // action's children alone exceed the grain.
    let values: Vec<f64> = (0..70).map(|i| f64::from(i - 35) / 8.0).collect();
    let p = Sum {
        values,
        limit: 6.0,
        targets: vec![9.1, -3.3, 0.05],
    };
    for depth in 1..=3 {
        for epsilon in [1e-9, 0.01] {
            let naive = run(&p, epsilon, depth, &Naive);
            let one = in_pool(1, || run(&p, epsilon, depth, &Incremental));
            let three = in_pool(3, || run(&p, epsilon, depth, &Incremental));
            assert_eq!(naive, one, "depth {depth}, ε {epsilon}");
            assert_eq!(one, three, "depth {depth}, ε {epsilon}");
            assert!(one.work.nodes > 70, "more than one level walked");
        }
    }
}
