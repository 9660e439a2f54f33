//! The pilot engine's CPU time against SICS's (the incremental engine) over
//! a population of guided libraries, on one thread (issue 31's last
//! bullet): per seed, the library of `guide simulate --seed S` (20
//! primitives and their reversed copies, τ = 0.5 s, as the issue's sweep),
//! each engine searched once with the task's ε and depth, time in the
//! search off (the issue's figures; `on` puts it in), its thread's CPU
//! time read from
//! `/proc/thread-self/schedstat` around the search alone.
//!
//! ```sh
//! cargo run --release --example pilot_cost -- teo-paint 1 40
//! cargo run --release --example pilot_cost -- teo-paint 1 40 off pilot   # one engine
//! ```
//!
//! Per seed it prints each engine's CPU seconds, points met, nodes and a
//! digest of the chosen steps (actions, costs, met flags), so that two
//! builds' choices can be compared line by line; then each engine's median
//! and the ratio of the medians and the median of the per-seed ratios.
//! Both are ratios within one run; the absolute seconds depend on the
//! machine. Under `valgrind --tool=callgrind`, with one engine named, the
//! instruction totals of two runs (pilot, incremental) give the same
//! comparison without the clock (both include the same setup).

use std::sync::atomic::AtomicBool;

use cgda::search::{Outcome, Silent};
use cgda::task::Task;
use cgda::{guide, primitives};

/// This thread's CPU time so far, seconds (Linux' schedstat, nanoseconds).
fn thread_cpu() -> f64 {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    let ns: f64 = text
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN);
    ns * 1e-9
}

/// FNV-1a over the steps' actions, costs' bits and met flags.
fn digest(outcome: &Outcome) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for step in &outcome.steps {
        eat(step.actions.len() as u64);
        for &a in &step.actions {
            eat(a as u64);
        }
        eat(step.cost.map_or(u64::MAX, f64::to_bits));
        eat(u64::from(step.met));
    }
    h
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> cgda::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map_or("teo-paint", String::as_str);
    let parse = |i: usize, default: u64| {
        args.get(i)
            .map_or(Ok(default), |s| s.parse::<u64>())
            .unwrap_or_else(|_| {
                eprintln!("usage: pilot_cost [TASK] [FIRST_SEED] [LAST_SEED] [on|off] [ENGINE]");
                std::process::exit(2);
            })
    };
    let (first, last) = (parse(1, 1), parse(2, 40));
    let timing = match args.get(3).map(String::as_str) {
        None | Some("off") => false,
        Some("on") => true,
        Some(_) => {
            eprintln!("pilot_cost: timing is on or off");
            std::process::exit(2);
        }
    };
    let engines: Vec<&str> = match args.get(4) {
        Some(e) => vec![e.as_str()],
        None => vec!["incremental", "pilot"],
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool of one thread");
    pool.install(|| population(task, (first, last), timing, &engines))
}

fn population(
    task: &str,
    (first, last): (u64, u64),
    timing: bool,
    engines: &[&str],
) -> cgda::Result<()> {
    let instance = Task::load(task)?.instance()?;
    let scene = &instance.scene;
    let options = instance.task.search_options();
    let stop = AtomicBool::new(false);
    let mut cpu: Vec<Vec<f64>> = vec![Vec::new(); engines.len()];
    let mut ratios = Vec::new();
    println!("seed engine cpu_s met nodes choices");
    for seed in first..=last {
        let guided = guide::simulate(
            &scene.chain,
            &guide::SimulateOptions {
                seed,
                ..instance.task.guide_options(scene)
            },
        )?;
        let segments = primitives::segment(&guided, 0.5)?;
        let xi = primitives::xi_for_count(&segments, 20)?.xi;
        let library = primitives::library(&segments, xi, "guided")?.with_reversed();
        let mut row = Vec::new();
        for (e, engine) in engines.iter().enumerate() {
            let before = thread_cpu();
            let (_, outcome) = instance
                .search_timed(&library, "guided", engine, &options, timing, &Silent, &stop)?;
            let seconds = thread_cpu() - before;
            let met = outcome.steps.iter().filter(|s| s.met).count();
            println!(
                "{seed} {engine} {seconds:.4} {met}/{} {} {:016x}",
                outcome.steps.len(),
                outcome.work.nodes,
                digest(&outcome)
            );
            cpu[e].push(seconds);
            row.push(seconds);
        }
        if row.len() == 2 {
            ratios.push(row[1] / row[0]);
        }
    }
    let medians: Vec<f64> = cpu.iter_mut().map(|v| median(v)).collect();
    for (engine, m) in engines.iter().zip(&medians) {
        println!("median {engine} {m:.4} s");
    }
    if medians.len() == 2 {
        println!(
            "ratio of medians {}/{} = {:.2}; median of per-seed ratios {:.2}",
            engines[1],
            engines[0],
            medians[1] / medians[0],
            median(&mut ratios)
        );
    }
    Ok(())
}
