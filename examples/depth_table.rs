//! Search time against depth and library size, with the node budget's
//! estimate ([`cgda::search::estimate`]) beside each, as a Markdown table.
//!
//! ```text
//! RAYON_NUM_THREADS=1 cargo run --release --example depth_table
//! cargo run --release --example depth_table -- teo-paint 5 10,20 30
//! ```
//!
//! Arguments (all optional): the tasks (comma-separated; default
//! `teo-clean,teo-paint`), the deepest depth (default 5), the primitive
//! counts (default `10,20,30,40`), and the most seconds a cell may be
//! estimated to take (default 60): a cell estimated over it is not run,
//! and says so. The thread count is rayon's (`RAYON_NUM_THREADS`).
//!
//! Each cell is point 1's full tree, the workload of `examples/full_tree`
//! and of the NumPy comparison: the task's guided library cut to that many
//! primitives, ε = 1e-9 (nothing is accepted; paint's targets unsnapped),
//! no pruning, so every sequence of 1..d primitives whose proper prefixes
//! are feasible is evaluated. The estimate is made first, as the budget
//! check makes it, then the search is timed.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::search::{self, Incremental, Options, Silent};
use cgda::task::{ScenePoints, SceneProblem, Task, points_from_reference};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let tasks = args.first().map_or("teo-clean,teo-paint", String::as_str);
    let deepest: usize = args.get(1).map_or(Ok(5), |d| d.parse())?;
    let counts: Vec<usize> = args
        .get(2)
        .map_or("10,20,30,40", String::as_str)
        .split(',')
        .map(str::parse)
        .collect::<Result<_, _>>()?;
    let limit: f64 = args.get(3).map_or(Ok(60.0), |s| s.parse())?;
    let stop = AtomicBool::new(false);
    println!(
        "Point 1's full tree (ε = 1e-9, no pruning), {} thread(s); cells estimated over {limit} s are not run.\n",
        rayon::current_num_threads()
    );
    println!(
        "| task | primitives | depth | nodes | estimated nodes | seconds | estimated seconds | estimated/actual |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for name in tasks.split(',') {
        let t = Task::load(name)?.instance()?;
        let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene))?;
        let segments = segment(&guided, t.task.primitives.tau_s)?;
        let all =
            points_from_reference(&t.reference, t.scene.columns(), t.task.search.points, None)?;
        let first = ScenePoints {
            times: all.times[..1].to_vec(),
            values: all.values[..1].to_vec(),
        };
        for &count in &counts {
            let xi = xi_for_count(&segments, count)?.xi;
            let motions = Motions::bind(&t.scene, &library(&segments, xi, "guided")?, "library")?;
            let problem = SceneProblem::new(&t.scene, &motions, &first);
            for depth in 1..=deepest {
                let options = Options {
                    epsilon: 1e-9,
                    depth,
                    prune: false,
                    max_nodes: u64::MAX,
                    ..Options::default()
                };
                let estimate = search::estimate(&problem, &options, &stop)?;
                let row = format!("| {name} | {} | {depth} |", motions.len());
                if estimate.seconds > limit {
                    println!(
                        "{row} not run | {:.0} | | {:.1} | |",
                        estimate.nodes, estimate.seconds
                    );
                    continue;
                }
                let began = Instant::now();
                let out = search::search(&Incremental, &problem, &options, &Silent, &stop)?;
                let seconds = began.elapsed().as_secs_f64();
                println!(
                    "{row} {} | {:.0} | {seconds:.4} | {:.4} | {:.2} |",
                    out.work.nodes,
                    estimate.nodes,
                    estimate.seconds,
                    estimate.seconds / seconds,
                );
            }
        }
    }
    Ok(())
}
