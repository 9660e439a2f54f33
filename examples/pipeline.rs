//! The whole CGDA pipeline through the library API: demonstrations →
//! generalized trajectory → guided trajectory → primitives → SICS → the
//! joint trajectory a position-controlled robot would run.
//!
//! `cargo run --release --example pipeline`

use std::sync::atomic::AtomicBool;

use cgda::execute::{Motions, execute};
use cgda::guide::{SimulateOptions, simulate};
use cgda::primitives::{library, segment, xi_for_count};
use cgda::scene::Scene;
use cgda::search::{self, Incremental, Options, SceneProblem, Silent};
use cgda::{demos, generalize};

fn main() -> Result<(), cgda::Error> {
    // 1. Generalize four synthetic demonstrations of painting a wall.
    let reps = demos::paint(&demos::Options {
        repetitions: 4,
        seed: 1,
        noise_mm: 0.0,
    })?;
    let reference = generalize::generalize(&reps, 1.0)?.sample(200)?;

    // 2. Extract 15 primitives of 0.5 s from a simulated guided movement.
    let scene = Scene::load("teo-paint")?;
    let guided = simulate(&scene.chain, &SimulateOptions::default())?;
    let segments = segment(&guided, 0.5)?;
    let lib = library(&segments, xi_for_count(&segments, 15)?.xi, "simulated")?;
    let motions = Motions::bind(&scene, &lib, "library")?;

    // 3. Search, point by point: 16 points, targets on whole cells, ε = 0.1 %.
    let quanta = scene.quanta();
    let points =
        search::points_from_reference(&reference, scene.columns(), Some(16), Some(&quanta))?;
    let problem = SceneProblem::new(&scene, &motions, &points);
    let options = Options {
        epsilon: 0.1,
        depth: 3,
        ..Options::default()
    };
    let stop = AtomicBool::new(false);
    let outcome = search::search(&Incremental, &problem, &options, &Silent, &stop)?;

    // 4. Execute the sequence found and report.
    let run = execute(&scene, &motions, &outcome.sequence)?;
    let met = outcome.steps.iter().filter(|s| s.met).count();
    println!(
        "{met} of {} points met with {} primitives ({:.1} s of motion, {} joint samples); wall {:.2} % painted",
        outcome.steps.len(),
        outcome.sequence.len(),
        run.joints.times()[run.joints.len() - 1],
        run.joints.len(),
        run.features.row(run.features.len() - 1)[0]
    );
    Ok(())
}
