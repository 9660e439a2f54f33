//! Executing a sequence of 1,000 primitives of 25 samples on TEO with the
//! paint features: the per-node cost budget of the search. Each embedded
//! scene runs as it is (obstacles checked, contact painting) and without
//! its obstacles (`_no_obstacles`: no `[[obstacles]]`, `contact = "none"`),
//! for the obstacle check's cost.
//!
//! Run with `cargo bench --bench execute`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use cgda::execute::{Motions, Scratch, step};
use cgda::primitives::{Library, LibraryParts, Primitive};
use cgda::scene::Scene;

/// Two primitives that undo each other (a 5° swing of the shoulder and
/// elbow, there and back), so 1,000 of them stay within the limits.
fn library() -> Library {
    let forward: Vec<Vec<f64>> = (0..26)
        .map(|k| {
            let s = (f64::from(k) / 25.0) * 5f64.to_radians();
            vec![-s, 0.5 * s, 0.2 * s, -s]
        })
        .collect();
    let back: Vec<Vec<f64>> = forward
        .iter()
        .map(|r| r.iter().map(|v| -v).collect())
        .collect();
    let parts = LibraryParts {
        source: "bench".into(),
        tau_s: 0.5,
        rate_hz: 50.0,
        joints: cgda::robot::preset::TEO
            .guided
            .iter()
            .map(|j| (*j).to_owned())
            .collect(),
        xi_rad: 1.0,
        segments: 2,
        kept_j_range: None,
        primitives: [forward, back]
            .into_iter()
            .enumerate()
            .map(|(id, samples)| Primitive {
                id,
                segment: id,
                start_s: 0.0,
                samples,
                derived: None,
            })
            .collect(),
    };
    Library::new(parts, "bench library").unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, text) in cgda::scene::EMBEDDED {
        let scene = Scene::load(name).unwrap();
        assert!(scene.body.pairs() > 0, "{name} checks obstacles");
        run(c, name, &scene);
        let bare = Scene::parse(&without_obstacles(text), name, None).unwrap();
        assert_eq!(bare.body.pairs(), 0);
        run(c, &format!("{name}_no_obstacles"), &bare);
    }
}

/// A scene's TOML without its `[[obstacles]]` tables and with the paper's
/// paint rule (`contact = "none"`, no solid wall).
fn without_obstacles(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line == "[[obstacles]]";
        }
        if skipping || line.starts_with("thickness") {
            continue;
        }
        if line.starts_with("contact") {
            out.push_str("contact = \"none\"\n");
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn run(c: &mut Criterion, name: &str, scene: &Scene) {
    let motions = Motions::bind(scene, &library(), "bench").unwrap();
    let mut scratch = Scratch::new(scene, &motions);
    c.bench_function(&format!("execute_1000_primitives_25_samples_{name}"), |b| {
        b.iter(|| {
            let mut state = scene.initial_state();
            for i in 0..1000 {
                state = step(
                    scene,
                    &motions,
                    black_box(&state),
                    i % 2,
                    &mut scratch,
                    |_, _, _| {},
                )
                .unwrap();
            }
            state
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
