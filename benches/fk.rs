//! Forward kinematics throughput on TEO's right arm: `cgda`'s scalar and
//! batched tool-point evaluation, beside the `k` crate on the same URDF.
//!
//! Run with `cargo bench --bench fk`; throughput is in tool points per
//! second, single-threaded.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

use cgda::robot::{self, kinematics};

#[path = "common/fk.rs"]
mod fk;

const N: usize = 4096;

fn bench(c: &mut Criterion) {
    let chain = robot::teo();
    let qs = fk::configurations(&chain, N);
    let soa = fk::joint_major(&qs);

    let mut group = c.benchmark_group("fk_teo");
    group.throughput(Throughput::Elements(N as u64));

    group.bench_function(BenchmarkId::new("cgda", "scalar"), |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for q in &qs {
                acc += kinematics::tool_point(&chain, black_box(q))[2];
            }
            acc
        });
    });

    let (mut x, mut y, mut z) = (vec![0.0; N], vec![0.0; N], vec![0.0; N]);
    group.bench_function(BenchmarkId::new("cgda", "batched"), |b| {
        b.iter(|| {
            kinematics::tool_points(&chain, black_box(&soa), &mut x, &mut y, &mut z);
            z[N - 1]
        });
    });

    let k_chain =
        k::Chain::<f64>::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/teo.urdf"))
            .expect("TEO URDF loads in k");
    let end = k_chain.find("FrontalRightWrist").expect("joint in k chain");
    let serial = k::SerialChain::from_end(end);
    let tool = nalgebra_k_point(robot::preset::TEO.tool);
    group.bench_function(BenchmarkId::new("k", "scalar"), |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for q in &qs {
                serial.set_joint_positions_unchecked(black_box(q));
                acc += (serial.end_transform() * tool).z;
            }
            acc
        });
    });
    group.finish();

    // Same numbers from both: a benchmark of a wrong answer is worthless.
    serial.set_joint_positions_unchecked(&qs[7]);
    let theirs = serial.end_transform() * tool;
    let ours = kinematics::tool_point(&chain, &qs[7]);
    assert!(
        (theirs.x - ours[0]).abs() + (theirs.y - ours[1]).abs() + (theirs.z - ours[2]).abs()
            < 1e-12
    );
}

fn nalgebra_k_point(p: [f64; 3]) -> k::nalgebra::Point3<f64> {
    k::nalgebra::Point3::new(p[0], p[1], p[2])
}

criterion_group!(benches, bench);
criterion_main!(benches);
