//! The reference experiments with the default synthetic data, every
//! setting read from the embedded task files.

use std::sync::atomic::AtomicBool;

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::search::{self, Incremental, Naive, Options, Outcome, Silent, Strategy};
use cgda::task::{Instance, SceneProblem, Task};

fn task(name: &str) -> Instance {
    Task::load(name).unwrap().instance().unwrap()
}

/// The task's library at `count` primitives (τ from the task).
fn motions(t: &Instance, count: usize) -> Motions {
    let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene)).unwrap();
    let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
    let choice = xi_for_count(&segments, count).unwrap();
    assert!(choice.exact);
    Motions::bind(
        &t.scene,
        &library(&segments, choice.xi, "guided").unwrap(),
        "library",
    )
    .unwrap()
}

fn solve<S: Strategy>(t: &Instance, m: &Motions, depth: usize, engine: &S) -> Outcome {
    let problem = SceneProblem::new(&t.scene, m, &t.points);
    let options = Options {
        depth,
        ..t.task.search_options()
    };
    search::search(engine, &problem, &options, &Silent, &AtomicBool::new(false)).unwrap()
}

/// A regression test on the default seed (chosen, not typical: see
/// `guide::DEFAULT_SEED`), at the task's own settings. With obstacles,
/// contact painting and TEO's real body it meets 11 of 16 points (14 with
/// the radii model's capsules, all 16 under the paper's distance-only rule
/// and the old start pose): the last five targets stay 6.25 to 31.25 %
/// short.
#[test]
fn default_seed_regression_paint_meets_11_of_16_points_with_15_primitives_at_depth_3() {
    let t = task("teo-paint");
    assert_eq!(t.points.values.len(), 16);
    let (count, depth) = (t.task.primitives.count, t.task.search.depth);
    assert_eq!((count, depth), (15, 3));
    let m = motions(&t, count);
    let out = solve(&t, &m, depth, &Incremental);
    let costs: Vec<Option<f64>> = out.steps.iter().map(|s| s.cost).collect();
    let met = out.steps.iter().filter(|s| s.met).count();
    assert_eq!(met, 11, "{costs:?}");
    assert_eq!(
        costs[11..],
        [Some(6.25), Some(12.5), Some(18.75), Some(25.0), Some(31.25)]
    );
    // The engines agree on the whole search, sequence and costs (the
    // nodes differ: the incremental engine prunes).
    let naive = solve(&t, &m, depth, &Naive);
    assert!(naive.same_choices(&out));
}

/// A regression test on the default seed, at the task's own settings.
#[test]
fn default_seed_regression_clean_meets_all_points_with_20_primitives_at_depth_4() {
    let t = task("teo-clean");
    let (count, depth) = (t.task.primitives.count, t.task.search.depth);
    assert_eq!((count, depth), (20, 4));
    let m = motions(&t, count);
    let out = solve(&t, &m, depth, &Incremental);
    let costs: Vec<f64> = out.steps.iter().map(|s| s.cost.unwrap()).collect();
    assert!(costs.iter().all(|c| *c < 20.0), "{costs:?}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let t = task("teo-clean");
    let m = motions(&t, 15);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| solve(&t, &m, 3, &Incremental))
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    assert!(one.same_choices(&solve(&t, &m, 3, &Naive)));
}
