//! Where a paint scene's cells can be painted from: a measurement of the
//! scene and of a guided library, not of a search (issue 17's "show why").
//!
//! - `workspace [STEP] [SCENE]`: a grid over the guided joints (the preset's
//!   guided joints; the others stay at the start pose) within their limits,
//!   `STEP` degrees apart (default 5). For each cell: the share of the
//!   collision-free configurations that paint it, and the one nearest the
//!   start (largest joint change, degrees). SCENE: `teo-paint` (default)
//!   or a scene file, e.g. tests/fixtures/teo-paint-paper.toml.
//! - `library SEED [LEVELS] [BIN]`: the task's library for `guide simulate
//!   --seed SEED` (20 primitives and their reversed copies, τ = 0.5 s),
//!   walked breadth first from the start: every sequence of up to `LEVELS`
//!   primitives (default 10) that stays feasible (joint limits, obstacles),
//!   merging configurations within `BIN` degrees on every joint (default 3)
//!   so the walk stays finite. For each cell, the first level at which a
//!   primitive paints it. A level found is a real sequence; "never" is an
//!   estimate at that resolution.
//!
//! `cargo run --release --example paint_reach -- workspace 2.5`
//! `cargo run --release --example paint_reach -- library 1 10 3`

use std::collections::HashSet;

use cgda::execute::Motions;
use cgda::scene::{Cells, FeatureState, Scene, State};
use cgda::search::Problem;
use cgda::task::{SceneProblem, Task};
use cgda::{guide, primitives};

/// The state with no cell painted: what one primitive paints from it is
/// what it paints on its own.
fn unpainted(mut state: State) -> State {
    for f in &mut state.features {
        if let FeatureState::Paint(cells) = f {
            *cells = Cells::default();
        }
    }
    state
}

/// The cells a state has painted.
fn painted(state: &State, cells: usize) -> Vec<usize> {
    match &state.features[0] {
        FeatureState::Paint(c) => (0..cells).filter(|&i| c.contains(i)).collect(),
        _ => Vec::new(),
    }
}

fn workspace(scene: &Scene, step: f64) {
    let chain = &scene.chain;
    // The guided joints' indices: the preset's, or every joint.
    let moved: Vec<usize> = chain
        .joints()
        .iter()
        .enumerate()
        .filter(|(_, j)| scene.preset.is_none_or(|p| p.guided.contains(&j.name())))
        .map(|(i, _)| i)
        .collect();
    let ranges: Vec<(f64, f64)> = moved
        .iter()
        .map(|&i| (chain.joints()[i].lower(), chain.joints()[i].upper()))
        .collect();
    let counts: Vec<usize> = ranges
        .iter()
        .map(|(lo, hi)| ((hi - lo).to_degrees() / step).floor() as usize + 1)
        .collect();
    let total: usize = counts.iter().product();
    let targets = scene.targets();
    let cells = targets.len();
    let start = unpainted(scene.initial_state());
    let (mut free, mut per_cell) = (0usize, vec![0usize; cells]);
    let mut nearest = vec![(f64::INFINITY, Vec::new()); cells];
    let mut q = scene.initial.clone();
    for index in 0..total {
        let mut rest = index;
        for (j, &c) in counts.iter().enumerate() {
            q[moved[j]] = ranges[j].0 + (rest % c) as f64 * step.to_radians();
            rest /= c;
        }
        let clear = scene
            .body
            .clearances(chain, &q)
            .iter()
            .flatten()
            .all(|&c| c >= -scene.body.margin);
        if !clear {
            continue;
        }
        free += 1;
        let mut state = start;
        state.point = cgda::robot::kinematics::tool_point(chain, &q);
        scene.observe(state.point, &mut state.features);
        let change = moved
            .iter()
            .map(|&i| (q[i] - scene.initial[i]).abs().to_degrees())
            .fold(0.0, f64::max);
        for cell in painted(&state, cells) {
            per_cell[cell] += 1;
            if change < nearest[cell].0 {
                nearest[cell] = (change, moved.iter().map(|&i| q[i].to_degrees()).collect());
            }
        }
    }
    println!("{total} configurations {step}° apart, {free} collision-free");
    println!(
        "cell  centre (m)            painting it (% of free)  nearest the start: max |Δq| (°) at q (°)"
    );
    for (cell, t) in targets.iter().enumerate() {
        let p = t.point;
        let at: Vec<String> = nearest[cell].1.iter().map(|v| format!("{v:.0}")).collect();
        println!(
            "{cell:>4}  ({:.2}, {:.2}, {:.2})  {:>10.3}  {:>10.1}  [{}]",
            p[0],
            p[1],
            p[2],
            100.0 * per_cell[cell] as f64 / free.max(1) as f64,
            nearest[cell].0,
            at.join(", ")
        );
    }
}

fn library(seed: u64, levels: usize, bin: f64) -> cgda::Result<()> {
    let instance = Task::load("teo-paint")?.instance()?;
    let scene = &instance.scene;
    let options = guide::SimulateOptions {
        seed,
        ..instance.task.guide_options(scene)
    };
    let guided = guide::simulate(&scene.chain, &options)?;
    let segments = primitives::segment(&guided, 0.5)?;
    let xi = primitives::xi_for_count(&segments, 20)?.xi;
    let library = primitives::library(&segments, xi, "guided")?.with_reversed();
    let motions = Motions::bind(scene, &library, "guided")?;
    let problem = SceneProblem::new(scene, &motions, &instance.points);
    let mut scratch = problem.scratch();
    let cells = scene.targets().len();
    let bin_of = |q: &[f64]| -> Vec<i64> {
        q.iter()
            .map(|x| (x.to_degrees() / bin).round() as i64)
            .collect()
    };
    let mut start = problem.initial();
    start.scene = unpainted(start.scene);
    let mut seen: HashSet<Vec<i64>> = HashSet::from([bin_of(&start.scene.q)]);
    let mut frontier = vec![start];
    let mut first: Vec<Option<usize>> = vec![None; cells];
    println!(
        "seed {seed}: {} primitives, bins of {bin}°",
        problem.actions()
    );
    for level in 1..=levels {
        let mut next = Vec::new();
        for state in &frontier {
            for a in 0..problem.actions() {
                let Some(mut after) = problem.apply(state, a, &mut scratch) else {
                    continue;
                };
                for cell in painted(&after.scene, cells) {
                    first[cell].get_or_insert(level);
                }
                if seen.insert(bin_of(&after.scene.q)) {
                    after.scene = unpainted(after.scene);
                    next.push(after);
                }
            }
        }
        println!(
            "level {level}: {} new configurations ({} in all); cells painted by then: {}/{cells}",
            next.len(),
            seen.len(),
            first.iter().flatten().count()
        );
        frontier = next;
        if frontier.is_empty() || first.iter().all(Option::is_some) {
            break;
        }
    }
    let row: Vec<String> = first
        .iter()
        .map(|f| f.map_or("never".into(), |l| l.to_string()))
        .collect();
    println!("first level per cell: {}", row.join(" "));
    Ok(())
}

fn main() -> cgda::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: f64| {
        args.get(i)
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(default)
    };
    match args.first().map(String::as_str) {
        Some("library") => library(
            number(1, 11.0) as u64,
            number(2, 10.0) as usize,
            number(3, 3.0),
        ),
        Some("workspace") | None => {
            let scene = args.get(2).map_or("teo-paint", String::as_str);
            workspace(&Scene::load(scene)?, number(1, 5.0));
            Ok(())
        }
        Some(other) => {
            eprintln!(
                "unknown mode `{other}`: `workspace [STEP] [SCENE]` or `library SEED [LEVELS] [BIN]`"
            );
            std::process::exit(2);
        }
    }
}
