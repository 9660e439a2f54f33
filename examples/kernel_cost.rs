//! The step kernel's workload of `cargo bench --bench execute` for a fixed
//! number of steps, so that an instruction counter gives a repeatable
//! figure where wall times are noisy (issue 12's obstacles on against off):
//!
//! ```sh
//! cargo build --release --example kernel_cost
//! valgrind --tool=callgrind target/release/examples/kernel_cost teo-clean 20000
//! valgrind --tool=callgrind target/release/examples/kernel_cost teo-clean_no_obstacles 20000
//! ```
//!
//! The scene is one of the bench's names (`teo-clean`, `teo-paint`, each
//! also with `_no_obstacles`); compare the two runs' totals (`summary:` in
//! the callgrind output), which include the same fixed setup.

use cgda::execute::{Motions, Scratch};

#[path = "../benches/common/kernel.rs"]
mod kernel;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(name), steps) = (args.first(), args.get(1)) else {
        eprintln!(
            "usage: kernel_cost <scene> [steps]   (scenes: teo-clean, teo-paint, each also with _no_obstacles)"
        );
        std::process::exit(2);
    };
    let steps: usize = match steps.map(|s| s.parse()) {
        None => 20_000,
        Some(Ok(n)) => n,
        Some(Err(_)) => {
            eprintln!("kernel_cost: steps must be a whole number");
            std::process::exit(2);
        }
    };
    let Some((_, scene)) = kernel::scenes().into_iter().find(|(n, _)| n == name) else {
        eprintln!(
            "kernel_cost: no scene {name:?} (teo-clean, teo-paint, each also with _no_obstacles)"
        );
        std::process::exit(2);
    };
    let motions = Motions::bind(&scene, &kernel::library(), "bench").unwrap();
    let mut scratch = Scratch::new(&scene, &motions);
    let state = kernel::run_steps(&scene, &motions, &mut scratch, steps);
    println!(
        "{name}: {steps} steps, tool point at the end {:?} m",
        state.point
    );
}
