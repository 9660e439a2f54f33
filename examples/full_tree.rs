//! One search on an embedded task, for profiling and timing outside
//! criterion (e.g. under `valgrind --tool=callgrind`): prints the nodes,
//! the actions applied, the FK samples and the time, and the node budget's
//! estimate of a point's full tree ([`cgda::search::estimate`]) beside it.
//!
//! ```text
//! cargo run --release --example full_tree -- teo-clean 4 1e-9 noprune
//! RAYON_NUM_THREADS=1 cargo run --release --example full_tree -- \
//!     teo-paint 3 1e-9 noprune export=paint.json
//! ```
//!
//! Arguments: the task (`teo-clean`, `teo-paint`), the depth, ε (default:
//! the task's), `noprune` to turn pruning off (or `prune` to keep it), and
//! then any of `primitives=N` (the library's size; default the task's),
//! `export=FILE`, `estimate=no` (no budget estimate: its warm-up is
//! timed, so it would make instruction counts vary from run to run) and
//! `obstacles=no` (the same library searched in the scene without its
//! obstacles and with the paper's paint rule, as `cargo bench --bench
//! execute`'s `_no_obstacles` scenes) or `body=radii` (the same library
//! searched in the scene with the former body model, `[collision] body =
//! "radii"` with `link_radius = 0.04`, the scenes' comment on it: the
//! kernel's cost of the real body is measured against it). The thread count is rayon's
//! (`RAYON_NUM_THREADS`). With a tiny ε nothing is met and every point walks its full tree (paint's
//! targets are then left unsnapped, so that none is reachable exactly).
//!
//! `export=FILE` writes the workload and what the engine did with it, as
//! JSON, for `tools/sics_numpy.py` (the NumPy comparison): the start
//! configuration, the joint limits, the library's offsets bound to the
//! chain, the targets, and per point the nodes, the chosen actions, their
//! cost and the seconds the point took.

use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::scene::Scene;
use cgda::search::{self, Incremental, Observer, Options};
use cgda::task::{Instance, ScenePoints, SceneProblem, Task, points_from_reference};

// For `without_obstacles` only.
#[allow(dead_code)]
#[path = "../benches/common/kernel.rs"]
mod kernel;

/// When each point started, and how long each took, seconds.
#[derive(Default)]
struct PointTimes(Mutex<(Option<Instant>, Vec<f64>)>);

impl Observer for PointTimes {
    fn point_started(&self, _index: usize, _count: usize) {
        self.0.lock().unwrap().0 = Some(Instant::now());
    }
    fn point_done(&self, _index: usize, _step: &search::Step) {
        let mut times = self.0.lock().unwrap();
        let began = times.0.expect("the point started");
        times.1.push(began.elapsed().as_secs_f64());
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("teo-clean", String::as_str);
    let mut t = Task::load(name)?.instance()?;
    let depth = match args.get(1) {
        Some(d) => d.parse()?,
        None => t.task.search.depth,
    };
    let epsilon = match args.get(2) {
        Some(e) => e.parse()?,
        None => t.task.search.epsilon,
    };
    let prune = args.get(3).is_none_or(|a| a != "noprune");
    let option = |key: &str| {
        args.iter()
            .skip(4)
            .find_map(|a| a.strip_prefix(key)?.strip_prefix('='))
    };
    let count = match option("primitives") {
        Some(n) => n.parse()?,
        None => t.task.primitives.count,
    };
    let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene))?;
    let segments = segment(&guided, t.task.primitives.tau_s)?;
    let xi = xi_for_count(&segments, count)?.xi;
    if option("obstacles") == Some("no") {
        // The same library (guided in the scene as it is), searched in
        // the scene without its obstacles.
        let text = cgda::scene::EMBEDDED
            .iter()
            .find(|(n, _)| *n == t.task.scene)
            .ok_or("obstacles=no: the task's scene is not an embedded one")?
            .1;
        t.scene = Scene::parse(&kernel::without_obstacles(text), &t.task.scene, None)?;
    }
    if option("body") == Some("radii") {
        let text = cgda::scene::EMBEDDED
            .iter()
            .find(|(n, _)| *n == t.task.scene)
            .ok_or("body=radii: the task's scene is not an embedded one")?
            .1;
        let radii = text.replacen(
            "[collision]\n",
            "[collision]\nbody = \"radii\"\nlink_radius = 0.04\n",
            1,
        );
        if radii == text {
            return Err("body=radii: the scene has no [collision] table".into());
        }
        t.scene = Scene::parse(&radii, &t.task.scene, None)?;
    }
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
    // `estimate=no` leaves it out: its timed warm-up runs for a while,
    // not a fixed number of nodes, so instruction counts vary with it.
    let estimate = match option("estimate") {
        Some("no") => None,
        _ => Some(search::estimate(&problem, &options, &stop)?),
    };
    let started = Instant::now();
    let times = PointTimes::default();
    let out = search::search(&Incremental, &problem, &options, &times, &stop)?;
    let seconds = started.elapsed().as_secs_f64();
    let w = out.work;
    let threads = rayon::current_num_threads();
    println!(
        "{name} primitives={} depth={depth} epsilon={epsilon} prune={prune} threads={threads} met={}/{} nodes={} applied={} fk_samples={} seconds={seconds:.4} fk_per_s={:.3e}",
        motions.len(),
        out.steps.iter().filter(|s| s.met).count(),
        out.steps.len(),
        w.nodes,
        w.applied,
        w.samples,
        w.samples as f64 / seconds,
    );
    let times = times.0.into_inner().unwrap().1;
    let first_seconds = times.first().copied().unwrap_or(f64::NAN);
    let first_nodes = out.steps.first().map_or(0, |s| s.nodes);
    if let Some(estimate) = estimate {
        println!(
            "estimate (warm-up to depth {}): {:.0} nodes, {:.4} s; point 1: {first_nodes} nodes, {first_seconds:.4} s; estimated/actual: nodes {:.2}, time {:.2}",
            estimate.warm_up_depth,
            estimate.nodes,
            estimate.seconds,
            estimate.nodes / first_nodes as f64,
            estimate.seconds / first_seconds,
        );
    }
    if let Some(path) = option("export") {
        export(path, &t, &motions, &points, &options, &out, &times)?;
        println!("wrote {path}");
    }
    Ok(())
}

/// Writes the workload and what the engine did with it (see the module
/// docs) to `path`.
fn export(
    path: &str,
    t: &Instance,
    motions: &Motions,
    points: &ScenePoints,
    options: &Options,
    out: &search::Outcome,
    times: &[f64],
) -> Result<(), Box<dyn std::error::Error>> {
    let scene = &t.scene;
    let joints = scene.chain.joints();
    let workload = serde_json::json!({
        "task": t.task.name,
        "scene": scene.name,
        "depth": options.depth,
        "epsilon": options.epsilon,
        "prune": options.prune,
        "initial": scene.initial,
        "initial_point": scene.initial_state().point,
        "lower": joints.iter().map(cgda::robot::Joint::lower).collect::<Vec<_>>(),
        "upper": joints.iter().map(cgda::robot::Joint::upper).collect::<Vec<_>>(),
        "joint_names": joints.iter().map(|j| j.name().to_owned()).collect::<Vec<_>>(),
        "joints": motions.joints,
        "steps": motions.steps,
        "deltas": (0..motions.len())
            .map(|a| {
                motions
                    .deltas(a)
                    .chunks_exact(motions.joints.len())
                    .map(<[f64]>::to_vec)
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>(),
        "targets": points.values,
        "engine": {
            "threads": rayon::current_num_threads(),
            "seconds": times.iter().sum::<f64>(),
            "nodes": out.work.nodes,
            "applied": out.work.applied,
            "points": out.steps.iter().zip(times).map(|(s, secs)| serde_json::json!({
                "nodes": s.nodes,
                "actions": s.actions,
                "cost": s.cost,
                "seconds": secs,
            })).collect::<Vec<_>>(),
        },
    });
    std::fs::write(path, serde_json::to_string(&workload)?)?;
    Ok(())
}
