//! A problem that refuses nodes for what their path did
//! ([`Problem::is_acceptable`]), on every engine: the toy of the scene's
//! corridor.

use std::sync::atomic::AtomicBool;

use proptest::prelude::*;

use super::super::*;
use super::{Bounded, Sum, halves, in_pool};

/// [`Bounded`] with a band: a node whose running sum, after any action of
/// its point's sequence, is beyond ±`band` is not acceptable (the state
/// carries whether it was), though it stays feasible up to ±`limit`.
struct Banded {
    inner: Bounded,
    band: f64,
}

impl Problem for Banded {
    /// The sum, and whether the point's actions left the band.
    type State = (f64, bool);
    type Scratch = ();

    fn initial(&self) -> (f64, bool) {
        (0.0, false)
    }
    fn actions(&self) -> usize {
        self.inner.actions()
    }
    fn scratch(&self) {}
    fn apply(&self, state: &(f64, bool), action: usize, (): &mut ()) -> Option<(f64, bool)> {
        let next = self.inner.apply(&state.0, action, &mut ())?;
        Some((next, state.1 || next.abs() > self.band))
    }
    fn cost(&self, state: &(f64, bool), target: usize, (): &mut ()) -> f64 {
        self.inner.cost(&state.0, target, &mut ())
    }
    fn targets(&self) -> usize {
        self.inner.targets()
    }
    fn begin(&self, state: &(f64, bool), _target: usize) -> (f64, bool) {
        (state.0, false)
    }
    fn is_acceptable(&self, state: &(f64, bool), _target: usize) -> bool {
        !state.1
    }
    fn lower_bound(
        &self,
        state: &(f64, bool),
        target: usize,
        remaining: usize,
        (): &mut (),
    ) -> f64 {
        self.inner.lower_bound(&state.0, target, remaining, &mut ())
    }
    fn action_lower_bound(
        &self,
        state: &(f64, bool),
        action: usize,
        target: usize,
        remaining: usize,
        (): &mut (),
    ) -> f64 {
        self.inner
            .action_lower_bound(&state.0, action, target, remaining, &mut ())
    }
}

fn banded(values: Vec<f64>, limit: f64, targets: Vec<f64>, band: f64) -> Banded {
    Banded {
        inner: Bounded(Sum {
            values,
            limit,
            targets,
        }),
        band,
    }
}

/// `engine` on `p` with M = `m`, W = `m` and pruning as given.
fn run_engine<P: Problem>(
    engine: &str,
    p: &P,
    (epsilon, depth): (f64, usize),
    m: usize,
    prune: bool,
) -> Outcome {
    let options = Options {
        epsilon,
        depth,
        prune,
        candidates: m,
        width: m,
        ..Options::default()
    };
    search_named(engine, p, &options, &Silent, &AtomicBool::new(false)).unwrap()
}

/// Whether every met step's running sums stay within the band.
fn met_steps_keep_the_band(p: &Banded, outcome: &Outcome) -> bool {
    let mut sum = 0.0;
    outcome.steps.iter().all(|step| {
        let mut inside = true;
        for &a in &step.actions {
            sum += p.inner.0.values[a];
            inside &= sum.abs() <= p.band;
        }
        inside || !step.met
    })
}

#[test]
fn a_node_under_epsilon_that_leaves_the_band_is_refused_but_kept_as_fallback() {
    // Values +2 and −1, target 1, ε = 0.5, band ±1.5. (0, 1) reaches 1
    // through 2, beyond the band: refused; (1, 0) reaches 1 through −1:
    // accepted. Without the band, (0, 1) is.
    let p = banded(vec![2.0, -1.0], 10.0, vec![1.0], 1.5);
    for engine in ENGINES {
        let free = run_engine(engine.name, &p.inner, (0.5, 2), 1, true);
        assert_eq!(free.sequence, [0, 1], "{}", engine.name);
        let out = run_engine(engine.name, &p, (0.5, 2), 1, true);
        assert_eq!(out.sequence, [1, 0], "{}", engine.name);
        assert!(out.steps[0].met && out.steps[0].cost == Some(0.0));
    }
    let sics = run_engine("incremental", &p, (0.5, 2), 1, false);
    // [0], [1], (0, 0), (0, 1) refused, (1, 0) accepted.
    assert_eq!(sics.steps[0].nodes, 2 + 3);
    // Band ±0.5: (1, 0) goes through −1 too, so nothing is acceptable; the
    // fallback is the lowest cost, (0, 1) (cost 0, before (1, 0)), unmet.
    let p = banded(vec![2.0, -1.0], 10.0, vec![1.0], 0.5);
    for engine in ENGINES {
        let out = run_engine(engine.name, &p, (0.5, 2), 1, true);
        assert_eq!(out.sequence, [0, 1], "{}", engine.name);
        assert!(!out.steps[0].met, "{}", engine.name);
        assert_eq!(out.steps[0].cost, Some(0.0), "{}", engine.name);
    }
}

#[test]
fn each_point_starts_inside_the_band() {
    // Point 1 (3) can only be reached beyond the band ±2.5: its fallback
    // (1, 1) leaves it. Point 2 (2): [0] = 2 from 3 is back inside, and
    // is acceptable: what point 1's path did does not count.
    let p = banded(vec![-1.0, 1.5], 10.0, vec![3.0, 2.0], 2.5);
    for engine in ENGINES {
        let out = run_engine(engine.name, &p, (0.25, 2), 1, true);
        assert_eq!(out.sequence, [1, 1, 0], "{}", engine.name);
        assert!(!out.steps[0].met && out.steps[1].met, "{}", engine.name);
    }
}

proptest! {
    #[test]
    fn refusals_keep_the_engines_exact_and_a_wide_band_changes_nothing(
        values in prop::collection::vec(halves(-6, 6), 1..6),
        limit in halves(2, 12),
        targets in prop::collection::vec(halves(-10, 10), 1..5),
        epsilon in prop_oneof![Just(1e-9), 0.05f64..2.0],
        depth in 1usize..=3,
        band in halves(0, 12),
        m in 1usize..4,
        threads in 1usize..4,
    ) {
        let p = banded(values, limit, targets, band);
        let plain = run_engine("incremental", &p, (epsilon, depth), m, false);
        // The naive engine is the reference; pruning changes only the
        // nodes; the thread count nothing.
        prop_assert_eq!(&plain, &run_engine("naive", &p, (epsilon, depth), m, false));
        let pruned = in_pool(threads, || run_engine("incremental", &p, (epsilon, depth), m, true));
        prop_assert!(pruned.same_choices(&plain), "{:?}\n{:?}", pruned.steps, plain.steps);
        prop_assert!(pruned.work.nodes <= plain.work.nodes);
        for engine in ["pilot", "beam"] {
            let a = run_engine(engine, &p, (epsilon, depth), m, true);
            let b = in_pool(threads, || run_engine(engine, &p, (epsilon, depth), m, false));
            prop_assert!(a.same_choices(&b), "{}: {:?}\n{:?}", engine, a.steps, b.steps);
            prop_assert!(met_steps_keep_the_band(&p, &a), "{}: {:?}", engine, a.steps);
        }
        prop_assert!(met_steps_keep_the_band(&p, &plain), "{:?}", plain.steps);
        // A band wider than every feasible sum refuses nothing: the same
        // outcome, node counts included, as without one.
        let wide = Banded { inner: p.inner, band: limit };
        for engine in ENGINES {
            let with = run_engine(engine.name, &wide, (epsilon, depth), m, true);
            let without = run_engine(engine.name, &wide.inner, (epsilon, depth), m, true);
            prop_assert_eq!(&with, &without, "{}", engine.name);
            prop_assert_eq!(with.work.nodes, without.work.nodes, "{}", engine.name);
        }
    }
}
