//! SICS on the embedded tasks.
//!
//! - paint (its 16 points, 15 primitives, depth 3): naive and incremental,
//!   one thread and two, pruned and not;
//! - nodes evaluated with and without pruning, at the tasks' own settings
//!   (clean: 20 primitives, d = 4; paint: 15 primitives, d = 3) and on the
//!   full trees (ε so small that nothing is accepted), printed once;
//! - full trees without pruning at depth 3 (paint) and 4 (clean): the FK
//!   rate and 2 threads against 1, in criterion's groups and, printed
//!   once, as the median ratio of back-to-back runs (steadier on a shared
//!   machine whose speed drifts), with the one-thread FK rate against the
//!   batched kinematics alone's (`cargo bench --bench fk`'s
//!   `cgda/batched`) measured the same way.
//!
//! Run with `cargo bench --bench search`.

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::robot::kinematics;
use cgda::search::{self, Options, Silent};
use cgda::task::{Instance, Task};
use cgda::task::{ScenePoints, SceneProblem};

#[path = "common/fk.rs"]
mod fk;

/// An embedded task and its library at the task's primitive count.
fn task(name: &str) -> (Instance, Motions) {
    let t = Task::load(name).unwrap().instance().unwrap();
    let task = &t.task;
    let guided = simulate(&t.scene.chain, &task.guide_options(&t.scene)).unwrap();
    let p = task.primitives;
    let segments = segment(&guided, p.tau_s).unwrap();
    let xi = xi_for_count(&segments, p.count).unwrap().xi;
    let lib = library(&segments, xi, "guided").unwrap();
    let motions = Motions::bind(&t.scene, &lib, "library").unwrap();
    (t, motions)
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// The task's points without snapping: on the paint wall, targets between
/// two achievable values, so that nothing is met at a tiny ε.
fn unsnapped(t: &Instance) -> ScenePoints {
    cgda::task::points_from_reference(&t.reference, t.scene.columns(), t.task.search.points, None)
        .unwrap()
}

/// One search.
fn solve(
    t: &Instance,
    motions: &Motions,
    points: &ScenePoints,
    engine: &str,
    options: &Options,
) -> search::Outcome {
    let problem = SceneProblem::new(&t.scene, motions, points);
    search::search_named(engine, &problem, options, &Silent, &AtomicBool::new(false)).unwrap()
}

/// Prints the nodes evaluated with and without pruning.
fn report_nodes(label: &str, t: &Instance, motions: &Motions, points: &ScenePoints, epsilon: f64) {
    let options = Options {
        epsilon,
        ..t.task.search_options()
    };
    let plain = Options {
        prune: false,
        ..options
    };
    let pruned = solve(t, motions, points, "incremental", &options);
    let unpruned = solve(t, motions, points, "incremental", &plain);
    assert!(pruned.same_choices(&unpruned), "pruning is exact");
    eprintln!(
        "nodes {label} ({} primitives, d = {}, ε = {epsilon}, {} of {} points met): \
         {} unpruned, {} pruned, {:.1}× fewer; actions applied {} / {}",
        motions.len(),
        options.depth,
        pruned.steps.iter().filter(|s| s.met).count(),
        pruned.steps.len(),
        unpruned.work.nodes,
        pruned.work.nodes,
        unpruned.work.nodes as f64 / pruned.work.nodes.max(1) as f64,
        unpruned.work.applied,
        pruned.work.applied,
    );
}

/// A full tree's options: ε so small that nothing is accepted, no
/// pruning, so every feasible node to `depth` is evaluated.
fn full_tree(depth: usize) -> Options {
    Options {
        epsilon: 1e-9,
        depth,
        prune: false,
        ..Options::default()
    }
}

/// The batched forward kinematics alone, as `cargo bench --bench fk`'s
/// `cgda/batched` runs it (TEO's tool point at 4096 configurations, trig
/// by `sin_cos`), for the full trees' FK rate to be compared with.
struct FkAlone {
    chain: cgda::robot::Chain,
    q: Vec<f64>,
    out: [Vec<f64>; 3],
}

impl FkAlone {
    const N: usize = 4096;
    /// Batches per timed run: 262,144 samples, 5–14 ms on this machine
    /// (paint's full tree takes 40–90 ms), long enough for the clock.
    const BATCHES: usize = 64;

    fn new() -> Self {
        let chain = cgda::robot::teo();
        let q = fk::joint_major(&fk::configurations(&chain, Self::N));
        Self {
            chain,
            q,
            out: [(); 3].map(|()| vec![0.0; Self::N]),
        }
    }

    /// Seconds for [`FkAlone::BATCHES`] batches.
    fn time(&mut self) -> f64 {
        let began = std::time::Instant::now();
        for _ in 0..Self::BATCHES {
            let [x, y, z] = &mut self.out;
            kinematics::tool_points(&self.chain, std::hint::black_box(&self.q), x, y, z);
            std::hint::black_box(&self.out);
        }
        began.elapsed().as_secs_f64()
    }

    fn samples() -> f64 {
        (Self::N * Self::BATCHES) as f64
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Prints, for a full tree (ε = 1e-9, no pruning), 2 threads against 1
/// and the FK rate on one thread against the batched kinematics alone's
/// ([`FkAlone`]), each measured in `rounds` rounds of one run of each,
/// back to back: the median of the rounds' ratios, with each run's median
/// time and rate. Criterion's groups run one case after the other, for
/// seconds each, and this shared machine's speed changes by up to 2× from
/// one minute to the next: a ratio of runs seconds apart is the steadier
/// figure. Each round also runs two 1-thread searches at once, on two
/// threads of their own: how much the machine gives two independent
/// workers in that minute, whatever limits it, the yardstick for the
/// search's own 2 threads.
fn report_rates(
    label: &str,
    t: &Instance,
    motions: &Motions,
    points: &ScenePoints,
    depth: usize,
    rounds: usize,
) {
    let options = full_tree(depth);
    let pools = [pool(1), pool(2)];
    let pair = [pool(1), pool(1)];
    let mut alone = FkAlone::new();
    let mut seconds = [Vec::new(), Vec::new()];
    let mut pair_seconds = Vec::new();
    let mut fk_seconds = Vec::new();
    let mut samples = 0;
    for _ in 0..rounds {
        fk_seconds.push(alone.time());
        for (p, times) in pools.iter().zip(&mut seconds) {
            let began = std::time::Instant::now();
            samples = p.install(|| {
                solve(t, motions, points, "incremental", &options)
                    .work
                    .samples
            });
            times.push(began.elapsed().as_secs_f64());
        }
        let began = std::time::Instant::now();
        std::thread::scope(|s| {
            for p in &pair {
                s.spawn(|| p.install(|| solve(t, motions, points, "incremental", &options)));
            }
        });
        pair_seconds.push(began.elapsed().as_secs_f64());
    }
    let samples = samples as f64;
    let threads: Vec<f64> = seconds[0]
        .iter()
        .zip(&seconds[1])
        .map(|(a, b)| a / b)
        .collect();
    // Two searches' work in the pair's time, against one's in one's.
    let machine: Vec<f64> = seconds[0]
        .iter()
        .zip(&pair_seconds)
        .map(|(one, both)| 2.0 * one / both)
        .collect();
    let share = threads.iter().zip(&machine).map(|(t, m)| t / m).collect();
    // Rate against rate: the FK alone's time per sample over the tree's.
    let against = fk_seconds
        .iter()
        .zip(&seconds[0])
        .map(|(f, one)| (samples / one) / (FkAlone::samples() / f))
        .collect();
    let fk = median(fk_seconds);
    let [one, two] = seconds.map(median);
    eprintln!(
        "rates {label} full tree (d = {depth}, {samples} FK samples), {rounds} rounds of the batched FK \
         alone, then the tree on 1 thread, then on 2: median FK alone {:.1} M samples/s; 1 thread \
         {one:.3} s ({:.1} M samples/s, median ratio to the FK alone of a round {:.2}); 2 threads \
         {two:.3} s ({:.1} M/s); 2 threads against 1, median ratio of a round {:.2}×; two \
         1-thread searches at once against one, median {:.2}× the work per second, so the 2 \
         threads reach a median {:.2} of what the machine gives two workers",
        FkAlone::samples() / fk / 1e6,
        samples / one / 1e6,
        median(against),
        samples / two / 1e6,
        median(threads),
        median(machine),
        median(share),
    );
}

fn bench(c: &mut Criterion) {
    let (paint, motions) = task("teo-paint");
    let (clean, clean_motions) = task("teo-clean");
    let points = &paint.points;
    let options = paint.task.search_options();
    let plain = Options {
        prune: false,
        ..options
    };

    report_nodes(
        "clean",
        &clean,
        &clean_motions,
        &clean.points,
        clean.task.search.epsilon,
    );
    report_nodes("paint", &paint, &motions, points, paint.task.search.epsilon);
    report_nodes(
        "clean full tree",
        &clean,
        &clean_motions,
        &clean.points,
        1e-9,
    );
    report_nodes(
        "paint full tree",
        &paint,
        &motions,
        &unsnapped(&paint),
        1e-9,
    );

    // The paint task as it is shipped; since contact painting and the new
    // start pose its library does not meet every point (what is timed is
    // the search, met or not), and every engine must choose as naive does.
    let reference = solve(&paint, &motions, points, "naive", &options);
    eprintln!(
        "paint, the task's search: {} of {} points met",
        reference.steps.iter().filter(|s| s.met).count(),
        points.values.len()
    );
    let mut group = c.benchmark_group(format!(
        "sics_paint_{}pts_{}prims_d{}",
        points.values.len(),
        motions.len(),
        options.depth
    ));
    group.sample_size(20);
    for (name, engine, threads, options) in [
        ("naive_1t", "naive", 1, &options),
        ("incremental_unpruned_1t", "incremental", 1, &plain),
        ("incremental_1t", "incremental", 1, &options),
        ("incremental_2t", "incremental", 2, &options),
    ] {
        let p = pool(threads);
        let run = || solve(&paint, &motions, points, engine, options);
        assert!(p.install(run).same_choices(&reference), "same output");
        group.bench_function(name, |b| b.iter(|| p.install(run)));
    }
    group.finish();

    // Full trees without pruning (ε so small that nothing is accepted):
    // the parallel speed-up and the FK rate.
    report_rates("paint", &paint, &motions, &unsnapped(&paint), 3, 9);
    report_rates("clean", &clean, &clean_motions, &clean.points, 4, 5);
    for (label, t, m, points, depth) in [
        ("paint", &paint, &motions, unsnapped(&paint), 3),
        ("clean", &clean, &clean_motions, clean.points.clone(), 4),
    ] {
        let options = full_tree(depth);
        let mut group = c.benchmark_group(format!("sics_{label}_full_tree_d{depth}"));
        group.sample_size(10);
        let samples =
            pool(1).install(|| solve(t, m, &points, "incremental", &options).work.samples);
        group.throughput(Throughput::Elements(samples));
        for threads in [1, 2] {
            let p = pool(threads);
            group.bench_function(format!("incremental_{threads}t_fk_samples"), |b| {
                b.iter(|| p.install(|| solve(t, m, &points, "incremental", &options)));
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
