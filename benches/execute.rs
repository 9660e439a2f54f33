//! Executing a sequence of 1,000 primitives of 25 samples on TEO with the
//! paint features: the per-node cost budget of the search. Each embedded
//! scene runs as it is (obstacles checked, contact painting) and without
//! its obstacles (`_no_obstacles`: no `[[obstacles]]`, `contact = "none"`),
//! for the obstacle check's cost.
//!
//! Run with `cargo bench --bench execute`.

use criterion::{Criterion, criterion_group, criterion_main};

use cgda::execute::{Motions, Scratch};

#[path = "common/kernel.rs"]
mod kernel;

fn bench(c: &mut Criterion) {
    for (name, scene) in kernel::scenes() {
        let motions = Motions::bind(&scene, &kernel::library(), "bench").unwrap();
        let mut scratch = Scratch::new(&scene, &motions);
        c.bench_function(&format!("execute_1000_primitives_25_samples_{name}"), |b| {
            b.iter(|| kernel::run_steps(&scene, &motions, &mut scratch, 1000));
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
