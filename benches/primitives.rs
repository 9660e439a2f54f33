//! Extracting primitives from 10 minutes of 100 Hz guided data at
//! τ = 0.5 s (1,200 segments), and the exact ξ search for the paint task's
//! library on its 47 s of guided motion.
//!
//! Run with `cargo bench --bench primitives`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use cgda::guide::{SimulateOptions, simulate};
use cgda::primitives::{extract, segment, xi_for_count};
use cgda::task::Task;

fn bench(c: &mut Criterion) {
    let task = Task::load("teo-paint").unwrap();
    let scene = task.load_scene().unwrap();
    let chain = &scene.chain;
    let guide = task.guide_options(&scene);
    let long = simulate(
        chain,
        &SimulateOptions {
            duration: 600.0,
            rate: 100.0,
            ..guide.clone()
        },
    )
    .unwrap();
    assert_eq!(segment(&long, 0.5).unwrap().len(), 1200);
    for xi in [1.0, 2.0] {
        let kept = extract(&long, 0.5, xi).unwrap().len();
        c.bench_function(
            &format!("extract_600s_100hz_tau0.5_xi{xi}_{kept}prims"),
            |b| {
                b.iter(|| extract(black_box(&long), 0.5, xi).unwrap());
            },
        );
    }
    let demo = simulate(chain, &guide).unwrap();
    let p = task.primitives;
    let segments = segment(&demo, p.tau_s).unwrap();
    c.bench_function(
        &format!("xi_for_count_{}_segments_n{}", segments.len(), p.count),
        |b| {
            b.iter(|| xi_for_count(black_box(&segments), p.count).unwrap());
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
