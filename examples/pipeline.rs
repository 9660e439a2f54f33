//! The whole CGDA pipeline through the library API, on the embedded
//! `teo-paint` task: demonstrations → generalized trajectory → guided
//! trajectory → primitives → SICS → the joint trajectory a
//! position-controlled robot would run.
//!
//! `cargo run --release --example pipeline`

use std::sync::atomic::AtomicBool;

use cgda::execute::{Motions, execute};
use cgda::guide::simulate;
use cgda::primitives::{library, segment, xi_for_count};
use cgda::search::{self, Incremental, Silent};
use cgda::task::{SceneProblem, Task};

fn main() -> Result<(), cgda::Error> {
    // 1. The task file names the scene and every setting; its instance
    //    holds the synthetic demonstrations, generalized, and the target
    //    points (16, on whole cells).
    let task = Task::load("teo-paint")?;
    let paint = task.instance()?;

    // 2. Extract primitives (τ = 0.5 s, 15 of them) from a simulated guided
    //    movement.
    let guided = simulate(&paint.scene.chain, &task.guide_options(&paint.scene))?;
    let p = task.primitives;
    let segments = segment(&guided, p.tau_s)?;
    let lib = p.derive(library(
        &segments,
        xi_for_count(&segments, p.count)?.xi,
        "simulated",
    )?);
    let motions = Motions::bind(&paint.scene, &lib, "library")?;

    // 3. Search, point by point, within the task's ε (0.1 %) to its depth.
    let problem = SceneProblem::new(&paint.scene, &motions, &paint.points);
    let outcome = search::search(
        &Incremental,
        &problem,
        &task.search_options(),
        &Silent,
        &AtomicBool::new(false),
    )?;

    // 4. Execute the sequence found and report.
    let run = execute(&paint.scene, &motions, &outcome.sequence)?;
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
