//! Tests of the evolutionary engines on the embedded tasks, at small
//! budgets.

use std::sync::atomic::AtomicBool;

use super::trajectory::Space;
use super::{Evolved, Settings, default_budget, run};
use crate::execute::{Motions, execute};
use crate::guide::{SimulateOptions, simulate};
use crate::primitives::{Library, library, segment, xi_for_count};
use crate::task::{Instance, Task};

fn instance(name: &str) -> Instance {
    Task::load(name).unwrap().instance().unwrap()
}

/// The task's library from guided seed `seed`: only its joints, rate and
/// segment length matter to the engines.
fn seeded(t: &Instance, seed: u64) -> Library {
    let guided = simulate(
        &t.scene.chain,
        &SimulateOptions {
            seed,
            ..t.task.guide_options(&t.scene)
        },
    )
    .unwrap();
    let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
    let choice = xi_for_count(&segments, t.task.primitives.count).unwrap();
    library(&segments, choice.xi, "guided").unwrap()
}

fn evolve(t: &Instance, lib: &Library, engine: &str, seed: u64, budget: u64) -> Evolved {
    let settings = Settings::new(seed, budget, t.task.search.epsilon);
    run(
        &t.scene,
        &t.points,
        lib,
        engine,
        &settings,
        &AtomicBool::new(false),
    )
    .unwrap()
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn a_segment_is_relative_and_ends_at_its_via_point() {
    let t = instance("teo-clean");
    let lib = seeded(&t, 1);
    let space = Space::new(&t.scene, &lib).unwrap();
    let from = vec![0.1, -0.2, 0.3, 0.4][..space.width()].to_vec();
    let to = vec![0.3, 0.1, -0.2, 0.5][..space.width()].to_vec();
    let s = space.segment(&from, &to);
    assert_eq!(s.len(), lib.samples());
    assert!(s[0].iter().all(|v| *v == 0.0));
    for ((last, a), b) in s[s.len() - 1].iter().zip(&from).zip(&to) {
        assert!((last - (b - a)).abs() < 1e-15);
    }
    // A repaired coordinate is penalized by its squared excess, and lands
    // on the box.
    let mut q = Vec::new();
    let u: Vec<f64> = (0..space.width())
        .map(|c| if c == 0 { 1.5 } else { 0.5 })
        .collect();
    let penalty = space.repair(&u, &mut q);
    assert!((penalty - 0.25).abs() < 1e-15);
    assert_eq!(space.unit(&expand(&t, &space, &q))[0], 1.0);
}

/// Library-joint values `q` in a chain configuration (the scene's initial
/// values elsewhere).
fn expand(t: &Instance, space: &Space<'_>, q: &[f64]) -> Vec<f64> {
    let lib = seeded(t, 1);
    let motions = Motions::bind(&t.scene, &lib, "guided").unwrap();
    let mut full = t.scene.initial.clone();
    for (c, &j) in motions.joints.iter().enumerate().take(space.width()) {
        full[j] = q[c];
    }
    full
}

/// The outcome is the trajectory's: executing the segments' library in
/// the outcome's sequence gives, after each point's segment, features at
/// the point's cost; the segments are the library's length; the counts
/// add up; and IET's steps keep one segment per point where it moved.
#[test]
fn the_outcome_replays_through_the_kernel() {
    let t = instance("teo-clean");
    let lib = seeded(&t, 3);
    for engine in ["iet", "fte", "fte-dtw"] {
        let e = evolve(&t, &lib, engine, 5, 300);
        assert_eq!(e.outcome.steps.len(), t.points.values.len(), "{engine}");
        assert_eq!(e.library.samples(), lib.samples(), "{engine}");
        assert_eq!(e.library.joints(), lib.joints(), "{engine}");
        let nodes: u64 = e.outcome.steps.iter().map(|s| s.nodes).sum();
        assert_eq!(nodes, e.outcome.work.nodes, "{engine}");
        assert!(
            e.outcome.work.nodes <= 300 * t.points.values.len() as u64,
            "{engine}"
        );
        if engine != "iet" {
            assert!(
                e.outcome.work.nodes <= 300,
                "{engine}: FTE's budget is in all"
            );
        }
        let motions = Motions::bind(&t.scene, &e.library, "evolved").unwrap();
        let run = execute(&t.scene, &motions, &e.outcome.sequence).unwrap();
        let mut done = 0;
        for (k, step) in e.outcome.steps.iter().enumerate() {
            done += step.actions.len();
            if done == 0 {
                continue;
            }
            let features = run.features.row(done * motions.steps);
            let cost = t.scene.distance(features, &t.points.values[k]);
            let want = step.cost.unwrap();
            assert!(
                (cost - want).abs() <= 1e-9 * want.max(1.0),
                "{engine} point {k}: {cost} vs {want}"
            );
            assert_eq!(step.met, want < t.task.search.epsilon);
        }
    }
}

/// Deterministic by seed, whatever the thread count; another seed finds
/// another trajectory.
#[test]
fn deterministic_by_seed_regardless_of_threads() {
    let t = instance("teo-clean");
    let lib = seeded(&t, 2);
    for engine in ["iet", "fte"] {
        let one = in_pool(1, || evolve(&t, &lib, engine, 9, 200));
        let two = in_pool(2, || evolve(&t, &lib, engine, 9, 200));
        assert_eq!(one.outcome, two.outcome, "{engine}");
        assert_eq!(one.outcome.work, two.outcome.work, "{engine}");
        assert_eq!(one.library, two.library, "{engine}");
        let other = evolve(&t, &lib, engine, 10, 200);
        assert_ne!(one.library, other.library, "{engine}");
    }
}

/// Regression, one seed (not a capability: see the sweeps): IET on clean
/// from guided seed 1's library, CMA-ES seed 1, the default budget.
#[test]
fn regression_iet_clean_seed_1() {
    let t = instance("teo-clean");
    let lib = seeded(&t, 1);
    let budget = default_budget(lib.len(), t.task.search.depth, u64::MAX);
    let e = evolve(&t, &lib, "iet", 1, budget);
    let met = e.outcome.steps.iter().filter(|s| s.met).count();
    let nodes = e.outcome.work.nodes;
    eprintln!(
        "IET clean, seed 1: {met} of {} met, {nodes} evaluations",
        e.outcome.steps.len()
    );
    assert_eq!((met, nodes), (REGRESSION_MET, REGRESSION_NODES));
}

/// Measured by `regression_iet_clean_seed_1` when written.
const REGRESSION_MET: usize = 11;
const REGRESSION_NODES: u64 = 11_101;

#[test]
fn refuses_what_cannot_run() {
    let t = instance("teo-clean");
    let lib = seeded(&t, 1);
    let stop = AtomicBool::new(false);
    let mut s = Settings::new(1, 10, 20.0);
    assert!(run(&t.scene, &t.points, &lib, "sics", &s, &stop).is_err());
    s.budget = 0;
    assert!(run(&t.scene, &t.points, &lib, "iet", &s, &stop).is_err());
    s.budget = 10;
    s.epsilon = 0.0;
    assert!(run(&t.scene, &t.points, &lib, "fte", &s, &stop).is_err());
    s.epsilon = 20.0;
    let stopped = AtomicBool::new(true);
    assert!(matches!(
        run(&t.scene, &t.points, &lib, "iet", &s, &stopped),
        Err(crate::Error::Interrupted { .. })
    ));
}
