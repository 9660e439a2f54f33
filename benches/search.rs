//! SICS on the embedded paint task (16 points, 15 primitives, depth 3),
//! naive and incremental, one thread and two; and the FK throughput of the
//! incremental engine at depth 3.
//!
//! Run with `cargo bench --bench search`.

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use cgda::demos;
use cgda::execute::Motions;
use cgda::generalize::generalize;
use cgda::guide::{SimulateOptions, simulate};
use cgda::primitives::{library, segment, xi_for_count};
use cgda::scene::Scene;
use cgda::search::{self, Options, ScenePoints, SceneProblem, Silent};

fn paint() -> (Scene, Motions, ScenePoints) {
    let scene = Scene::load("teo-paint").unwrap();
    let reps = demos::paint(&demos::Options {
        repetitions: 4,
        seed: 1,
        noise_mm: 5.0,
    })
    .unwrap();
    let reference = generalize(&reps, 1.0).unwrap().sample(200).unwrap();
    let quanta = scene.quanta();
    let points =
        search::points_from_reference(&reference, scene.columns(), Some(16), Some(&quanta))
            .unwrap();
    let guided = simulate(&scene.chain, &SimulateOptions::default()).unwrap();
    let segments = segment(&guided, 0.5).unwrap();
    let lib = library(&segments, xi_for_count(&segments, 15).unwrap().xi, "guided").unwrap();
    let motions = Motions::bind(&scene, &lib, "library").unwrap();
    (scene, motions, points)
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
    let (scene, motions, points) = paint();
    let run = |engine, depth, epsilon| solve(&scene, &motions, &points, engine, depth, epsilon);
    let (reference, _) = run("naive", 3, 0.1);
    assert_eq!(reference.steps.iter().filter(|s| s.met).count(), 16);
    let mut group = c.benchmark_group("sics_paint_16pts_15prims_d3");
    group.sample_size(20);
    for (name, engine, threads) in [
        ("naive_1t", "naive", 1),
        ("incremental_1t", "incremental", 1),
        ("incremental_2t", "incremental", 2),
    ] {
        let p = pool(threads);
        assert_eq!(
            p.install(|| run(engine, 3, 0.1)).0,
            reference,
            "same output"
        );
        group.bench_function(name, |b| b.iter(|| p.install(|| run(engine, 3, 0.1))));
    }
    group.finish();

    // Full trees at depth 3 (unsnapped targets, ε so small that nothing is
    // accepted): the parallel speed-up and the FK rate.
    let reference = generalize(
        &demos::paint(&demos::Options {
            repetitions: 4,
            seed: 1,
            noise_mm: 5.0,
        })
        .unwrap(),
        1.0,
    )
    .unwrap()
    .sample(200)
    .unwrap();
    let points =
        search::points_from_reference(&reference, scene.columns(), Some(16), None).unwrap();
    let run = |engine, depth, epsilon| solve(&scene, &motions, &points, engine, depth, epsilon);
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
