//! One search on an embedded task, for profiling and timing outside
//! criterion (e.g. under `valgrind --tool=callgrind`): prints the nodes,
//! the actions applied, the FK samples and the time, and the node budget's
//! estimate of a point's full tree ([`cgda::search::estimate`]) beside it.
//!
//! ```text
//! cargo run --release --example full_tree -- teo-clean 4 1e-9 noprune
//! ```
//!
//! Arguments: the task (`teo-clean`, `teo-paint`), the depth, ε (default:
//! the task's), and `noprune` to turn pruning off. The thread count is
//! rayon's (`RAYON_NUM_THREADS`). With a tiny ε nothing is met and every
//! point walks its full tree (paint's targets are then left unsnapped, so
//! that none is reachable exactly).

use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::search::{self, Incremental, Observer, Options};
use cgda::task::{SceneProblem, Task, points_from_reference};

/// When point 1 ended, seconds after it started.
#[derive(Default)]
struct FirstPoint(Mutex<Option<f64>>, Mutex<Option<Instant>>);

impl Observer for FirstPoint {
    fn point_started(&self, index: usize, _count: usize) {
        if index == 0 {
            *self.1.lock().unwrap() = Some(Instant::now());
        }
    }
    fn point_done(&self, index: usize, _step: &search::Step) {
        if index == 0 {
            let began = self.1.lock().unwrap().expect("point 1 started");
            *self.0.lock().unwrap() = Some(began.elapsed().as_secs_f64());
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("teo-clean", String::as_str);
    let t = Task::load(name)?.instance()?;
    let depth = match args.get(1) {
        Some(d) => d.parse()?,
        None => t.task.search.depth,
    };
    let epsilon = match args.get(2) {
        Some(e) => e.parse()?,
        None => t.task.search.epsilon,
    };
    let prune = args.get(3).is_none_or(|a| a != "noprune");
    let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene))?;
    let segments = segment(&guided, t.task.primitives.tau_s)?;
    let xi = xi_for_count(&segments, t.task.primitives.count)?.xi;
    let motions = Motions::bind(&t.scene, &library(&segments, xi, "guided")?, "library")?;
    let points = if epsilon < t.task.search.epsilon {
        points_from_reference(&t.reference, t.scene.columns(), t.task.search.points, None)?
    } else {
        t.points.clone()
    };
    let problem = SceneProblem::new(&t.scene, &motions, &points);
    let options = Options {
        epsilon,
        depth,
        prune,
        ..Options::default()
    };
    let stop = AtomicBool::new(false);
    // The budget's estimate of one point's full tree (a warm-up), printed
    // beside what the search then takes per point.
    let estimate = search::estimate(&problem, &options, &stop)?;
    let started = Instant::now();
    let first = FirstPoint::default();
    let out = search::search(&Incremental, &problem, &options, &first, &stop)?;
    let seconds = started.elapsed().as_secs_f64();
    let w = out.work;
    println!(
        "{name} primitives={} depth={depth} epsilon={epsilon} prune={prune} threads={} met={}/{} nodes={} applied={} fk_samples={} seconds={seconds:.4} fk_per_s={:.3e}",
        motions.len(),
        rayon::current_num_threads(),
        out.steps.iter().filter(|s| s.met).count(),
        out.steps.len(),
        w.nodes,
        w.applied,
        w.samples,
        w.samples as f64 / seconds,
    );
    let first_seconds = first.0.lock().unwrap().unwrap_or(f64::NAN);
    let first_nodes = out.steps.first().map_or(0, |s| s.nodes);
    println!(
        "estimate (warm-up to depth {}): {:.0} nodes, {:.4} s; point 1: {first_nodes} nodes, {first_seconds:.4} s; estimated/actual: nodes {:.2}, time {:.2}",
        estimate.warm_up_depth,
        estimate.nodes,
        estimate.seconds,
        estimate.nodes / first_nodes as f64,
        estimate.seconds / first_seconds,
    );
    Ok(())
}
