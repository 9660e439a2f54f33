//! Every registered engine on both embedded tasks over many guided
//! recordings: how often each meets every point, and at what cost.
//!
//! `cargo run --release --example engines -- ENGINES COUNTS SEEDS [reversible]`,
//! e.g. `-- incremental,pilot 20,30 1..40`: one line per run, then a
//! summary per task, engine and count.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use cgda::execute::Motions;
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::search::{self, Silent};
use cgda::task::{SceneProblem, Task};
use rayon::prelude::*;

fn list(arg: &str) -> Vec<usize> {
    if let Some((a, b)) = arg.split_once("..") {
        (a.parse().unwrap()..=b.parse().unwrap()).collect()
    } else {
        arg.split(',').map(|s| s.parse().unwrap()).collect()
    }
}

fn main() -> Result<(), cgda::Error> {
    let args: Vec<String> = std::env::args().collect();
    let engines: Vec<&str> = args[1].split(',').collect();
    let counts = list(&args[2]);
    let seeds = list(&args[3]);
    let reversible = args.get(4).is_some_and(|a| a == "reversible");
    let tasks: Vec<_> = Task::embedded()
        .iter()
        .map(Task::instance)
        .collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for &count in &counts {
        let runs: Vec<_> = seeds
            .par_iter()
            .map(|&seed| -> Result<_, cgda::Error> {
                let first = &tasks[0];
                let mut guide = first.task.guide_options(&first.scene);
                guide.seed = seed as u64;
                let guided = simulate(&first.scene.chain, &guide)?;
                let s = segment(&guided, 0.5)?;
                let mut lib = library(&s, xi_for_count(&s, count)?.xi, "guided")?;
                if reversible {
                    lib = lib.with_reversed();
                }
                let mut out = Vec::new();
                for data in &tasks {
                    let motions = Motions::bind(&data.scene, &lib, "library")?;
                    let problem = SceneProblem::new(&data.scene, &motions, &data.points);
                    for engine in &engines {
                        let options = data.task.search_options();
                        let t = Instant::now();
                        let o = search::search_named(
                            engine,
                            &problem,
                            &options,
                            &Silent,
                            &AtomicBool::new(false),
                        )?;
                        let met = o.steps.iter().filter(|s| s.met).count();
                        out.push((
                            data.task.label.clone(),
                            (*engine).to_owned(),
                            count,
                            seed,
                            met,
                            o.steps.len(),
                            o.work.nodes,
                            t.elapsed().as_secs_f64(),
                        ));
                    }
                }
                Ok(out)
            })
            .collect::<Result<_, _>>()?;
        for r in runs.into_iter().flatten() {
            println!(
                "{} {} n={} seed={} met {}/{} nodes {} {:.2}s",
                r.0, r.1, r.2, r.3, r.4, r.5, r.6, r.7
            );
            rows.push(r);
        }
    }
    for task in ["clean", "paint"] {
        for &count in &counts {
            for engine in &engines {
                let sel: Vec<_> = rows
                    .iter()
                    .filter(|r| r.0 == task && r.1 == *engine && r.2 == count)
                    .collect();
                let ok = sel.iter().filter(|r| r.4 == r.5).count();
                let mut nodes: Vec<u64> = sel.iter().map(|r| r.6).collect();
                nodes.sort_unstable();
                let max_s = sel.iter().map(|r| r.7).fold(0.0, f64::max);
                println!(
                    "SUMMARY {task} n={count} {engine}: {ok}/{} all met, median nodes {}, max {max_s:.2}s",
                    sel.len(),
                    nodes[nodes.len() / 2]
                );
            }
        }
    }
    Ok(())
}
