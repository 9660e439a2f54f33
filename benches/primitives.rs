//! Extracting primitives from 10 minutes of 100 Hz guided data at
//! τ = 0.5 s (1,200 segments), and the exact ξ search on the demo's 47 s.
//!
//! Run with `cargo bench --bench primitives`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use cgda::guide::{SimulateOptions, simulate};
use cgda::primitives::{extract, segment, xi_for_count};
use cgda::robot;

fn bench(c: &mut Criterion) {
    let chain = robot::teo();
    let long = simulate(
        &chain,
        &SimulateOptions {
            duration: 600.0,
            rate: 100.0,
            ..SimulateOptions::default()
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
    let demo = simulate(&chain, &SimulateOptions::default()).unwrap();
    let segments = segment(&demo, 0.5).unwrap();
    c.bench_function("xi_for_count_94_segments_n15", |b| {
        b.iter(|| xi_for_count(black_box(&segments), 15).unwrap());
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
