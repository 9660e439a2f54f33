//! SICS on toy problems whose answers can be worked out by hand.

use std::sync::atomic::AtomicBool;

use proptest::prelude::*;

use super::Strategy;
use super::*;

/// The feature is the sum of the chosen primitives' values; a sum beyond
/// ±`limit` is infeasible.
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
