//! Generalizing 10 repetitions of 10,000 samples each (3 features).
//!
//! Run with `cargo bench --bench generalize`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use cgda::generalize::generalize;
use cgda::series::TimeSeries;

fn repetitions() -> Vec<TimeSeries> {
    (0..10)
        .map(|r| {
            let n = 10_000;
            let rate = 1000.0 + 10.0 * f64::from(r);
            let times: Vec<f64> = (0..n).map(|i| f64::from(i) / rate).collect();
            let values = times
                .iter()
                .flat_map(|t| [t.cos() * 150.0, t.sin() * 150.0, 350.0 + f64::from(r)])
                .collect();
            let names = ["x_mm", "y_mm", "z_mm"].map(String::from).to_vec();
            TimeSeries::new(format!("rep{r}"), names, times, values).unwrap()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let reps = repetitions();
    c.bench_function("generalize_10x10000_samples_200", |b| {
        b.iter(|| {
            let g = generalize(black_box(&reps), 1.0).unwrap();
            g.sample(200).unwrap()
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
