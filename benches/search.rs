//! SICS on the embedded paint task (its 16 points, 15 primitives, depth
//! 3), naive and incremental, one thread and two; and the FK throughput of
//! the incremental engine at depth 3.
//!
//! Run with `cargo bench --bench search`.

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::scene::Scene;
use cgda::search::{self, Options, Silent};
use cgda::task::{Instance, Task};
use cgda::task::{ScenePoints, SceneProblem};

fn paint() -> (Instance, Motions) {
    let paint = Task::load("teo-paint").unwrap().instance().unwrap();
    let task = &paint.task;
    let guided = simulate(&paint.scene.chain, &task.guide_options(&paint.scene)).unwrap();
    let p = task.primitives;
    let segments = segment(&guided, p.tau_s).unwrap();
    let xi = xi_for_count(&segments, p.count).unwrap().xi;
    let lib = library(&segments, xi, "guided").unwrap();
    let motions = Motions::bind(&paint.scene, &lib, "library").unwrap();
    (paint, motions)
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// One search: its outcome and the FK samples it computed.
fn solve(
    scene: &Scene,
    motions: &Motions,
    points: &ScenePoints,
    engine: &str,
    depth: usize,
    epsilon: f64,
) -> (search::Outcome, u64) {
    let problem = SceneProblem::new(scene, motions, points);
    let options = Options {
        epsilon,
        depth,
        ..Options::default()
    };
    let out =
        search::search_named(engine, &problem, &options, &Silent, &AtomicBool::new(false)).unwrap();
    let samples = out.work.samples;
    (out, samples)
}

fn bench(c: &mut Criterion) {
    let (paint, motions) = paint();
    let (scene, points) = (&paint.scene, &paint.points);
    let (epsilon, depth) = (paint.task.search.epsilon, paint.task.search.depth);
    let run = |engine, depth, epsilon| solve(scene, &motions, points, engine, depth, epsilon);
    let (reference, _) = run("naive", depth, epsilon);
    assert_eq!(
        reference.steps.iter().filter(|s| s.met).count(),
        points.values.len()
    );
    let mut group = c.benchmark_group(format!(
        "sics_paint_{}pts_{}prims_d{depth}",
        points.values.len(),
        motions.len()
    ));
    group.sample_size(20);
    for (name, engine, threads) in [
        ("naive_1t", "naive", 1),
        ("incremental_1t", "incremental", 1),
        ("incremental_2t", "incremental", 2),
    ] {
        let p = pool(threads);
        assert_eq!(
            p.install(|| run(engine, depth, epsilon)).0,
            reference,
            "same output"
        );
        group.bench_function(name, |b| {
            b.iter(|| p.install(|| run(engine, depth, epsilon)));
        });
    }
    group.finish();

    // Full trees at depth 3 (unsnapped targets, ε so small that nothing is
    // accepted): the parallel speed-up and the FK rate.
    let points = cgda::task::points_from_reference(
        &paint.reference,
        scene.columns(),
        paint.task.search.points,
        None,
    )
    .unwrap();
    let run = |engine, depth, epsilon| solve(scene, &motions, &points, engine, depth, epsilon);
    let mut group = c.benchmark_group("sics_paint_full_tree_d3");
    group.sample_size(10);
    let (_, samples) = pool(1).install(|| run("incremental", 3, 1e-9));
    group.throughput(Throughput::Elements(samples));
    for threads in [1, 2] {
        let p = pool(threads);
        group.bench_function(format!("incremental_{threads}t_fk_samples"), |b| {
            b.iter(|| p.install(|| run("incremental", 3, 1e-9)));
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
