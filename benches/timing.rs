//! Re-timing a 30 s solution at 100 Hz on TEO: the paint task's 15
//! primitives of a 100 Hz guided recording, 60 of them in a row (a
//! direction change at every junction), 30 points one second apart,
//! under TEO's limits (30 deg/s, the preset's 100 deg/s²). The issue's
//! target: under 10 ms. Also with the speed limits alone (accelerations
//! unbounded), to see what the acceleration constraints cost.
//!
//! Run with `cargo bench --bench timing`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use cgda::guide::{SimulateOptions, simulate};
use cgda::primitives::{library, segment, xi_for_count};
use cgda::task::Task;
use cgda::timing::{Limits, Path, Waypoint, limits, retime};

fn bench(c: &mut Criterion) {
    let task = Task::load("teo-paint").unwrap();
    let scene = task.load_scene().unwrap();
    let guide = SimulateOptions {
        rate: 100.0,
        ..task.guide_options(&scene)
    };
    let guided = simulate(&scene.chain, &guide).unwrap();
    let segments = segment(&guided, task.primitives.tau_s).unwrap();
    let xi = xi_for_count(&segments, task.primitives.count).unwrap().xi;
    let lib = library(&segments, xi, "bench").unwrap();
    let m = lib.samples();
    // 60 primitives of 0.5 s: the chain's joints, offsets added in turn.
    let dof = scene.chain.dof();
    let columns: Vec<usize> = lib
        .joints()
        .iter()
        .map(|n| scene.chain.joint_index(n, "bench").unwrap())
        .collect();
    let mut q = scene.initial.clone();
    let mut samples = q.clone();
    let sequence: Vec<usize> = (0..60).map(|k| (k * 7) % lib.len()).collect();
    for &id in &sequence {
        let base = q.clone();
        for row in &lib.primitives()[id].samples[1..] {
            for (c, d) in columns.iter().zip(row) {
                q[*c] = base[*c] + d;
            }
            samples.extend_from_slice(&q);
        }
    }
    let path = Path::new(dof, samples).unwrap();
    assert_eq!(path.len(), 60 * (m - 1) + 1);
    let resolved = limits::resolve(&scene.chain, scene.preset, &[], &lib).unwrap();
    let waypoints: Vec<Waypoint> = (1..=30)
        .map(|k| Waypoint {
            sample: 2 * k * (m - 1),
            time_s: k as f64,
        })
        .collect();
    let timed = retime(&path, &resolved.limits, &waypoints, 100.0).unwrap();
    let late = timed
        .arrivals()
        .iter()
        .filter(|a| a.lateness_s() > 0.01)
        .count();
    eprintln!(
        "30 s solution: {} rows, {:.2} s timed, {late} of 30 points late",
        timed.len(),
        timed.duration_s()
    );
    c.bench_function("retime_30s_solution_100hz_teo", |b| {
        b.iter(|| retime(black_box(&path), &resolved.limits, &waypoints, 100.0).unwrap());
    });
    let unlimited = Limits::new(resolved.limits.velocity().to_vec(), vec![1e6; dof]).unwrap();
    c.bench_function("retime_30s_solution_100hz_speed_limits_only", |b| {
        b.iter(|| retime(black_box(&path), &unlimited, &waypoints, 100.0).unwrap());
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
