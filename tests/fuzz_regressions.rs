//! Replays the inputs that crashed a fuzz target (`fuzz/`, nightly only)
//! on stable: every file of `tests/fuzz_regressions/<target>/` goes through
//! the same code as that target, which must return (with a value or an
//! error) instead of panicking, aborting or hanging.

use std::path::Path;
use std::time::{Duration, Instant};

#[path = "../fuzz/src/lib.rs"]
mod harness;

/// Runs `target` on every file of `tests/fuzz_regressions/<name>/`; returns
/// how many there were.
fn replay(name: &str, target: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_regressions")
        .join(name);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return 0;
    };
    let mut paths: Vec<_> = entries
        .map(|e| e.expect("a readable entry").path())
        .collect();
    paths.sort();
    for path in &paths {
        let data = std::fs::read(path).expect("a readable regression input");
        let start = Instant::now();
        target(&data);
        // The fuzzers run with a 10 s timeout; a debug build is slower, so
        // this only catches a hang coming back.
        assert!(
            start.elapsed() < Duration::from_mins(1),
            "{} took {:?}",
            path.display(),
            start.elapsed()
        );
    }
    paths.len()
}

#[test]
fn series() {
    assert!(
        replay("series", harness::series) > 0,
        "inputs under tests/fuzz_regressions/series"
    );
}

#[test]
fn urdf() {
    assert!(
        replay("urdf", harness::urdf) > 0,
        "inputs under tests/fuzz_regressions/urdf"
    );
}

#[test]
fn scene() {
    assert!(
        replay("scene", harness::scene) > 0,
        "inputs under tests/fuzz_regressions/scene"
    );
}

#[test]
fn task() {
    assert!(
        replay("task", harness::task) > 0,
        "inputs under tests/fuzz_regressions/task"
    );
}

#[test]
fn library() {
    replay("library", harness::library);
}

#[test]
fn solution() {
    replay("solution", harness::solution);
}

#[test]
fn sweep() {
    replay("sweep", harness::sweep);
}

#[test]
fn merge() {
    replay("merge", harness::merge);
}
