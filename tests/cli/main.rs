//! End-to-end tests of the `cgda` binary: outputs, messages, exit codes.

// Scenario tests read best as one story each.
#![allow(clippy::too_many_lines)]

use std::fmt::Write as _;
use std::path::Path;
use std::process::{Command, Output};

fn cgda(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cgda"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("cgda runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Bad input: exit 2, a message containing every `needle`, no output file.
fn assert_bad_input(o: &Output, needles: &[&str], output: &Path) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    for n in needles {
        assert!(stderr(o).contains(n), "`{n}` not in: {}", stderr(o));
    }
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
    assert!(!output.exists(), "{} was written", output.display());
}

/// A directory with a guided trajectory, the paint task's 15-primitive
/// library (whose search paints cells from the task's start pose; 12
/// primitives paint none, which would leave the paint checks comparing
/// zeros), and the paint demonstrations generalized.
fn pipeline_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    run(&["guide", "simulate", "-o", "guided.csv"]);
    run(&[
        "primitives",
        "guided.csv",
        "--count",
        "15",
        "-o",
        "lib.json",
    ]);
    run(&["demos", "paint", "-o", "paint"]);
    run(&[
        "generalize",
        "paint/paint_0.csv",
        "paint/paint_1.csv",
        "paint/paint_2.csv",
        "paint/paint_3.csv",
        "-o",
        "paint.csv",
    ]);
    dir
}

/// [`pipeline_dir`] with `sol.json` and its timed `joints.csv`, the paint
/// task searched on its library and reference.
fn solution_dir() -> tempfile::TempDir {
    let dir = pipeline_dir();
    let o = cgda(
        &[
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "-o",
            "sol.json",
            "--joints",
            "joints.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    dir
}

mod aliases;
mod audit;
mod body;
mod demo;
mod embedded_tasks;
mod export;
mod friction;
mod limits;
mod numeric_flags;
mod obstacles;
mod orientation;
mod outputs;
mod pipeline;
mod recognize;
mod reliability;
mod robot;
mod search;
mod self_collision;
mod stages;
mod sweep;
mod timing;
