//! One request through the command line and through the library's
//! pipeline: the same `solution.json`, byte for byte but for the wall-clock
//! figures, for a task with a corridor (the Python bindings' side is
//! `python/tests/test_pipeline.py`).

use std::path::Path;
use std::sync::atomic::AtomicBool;

use super::{cgda, pipeline_dir, stderr};

use cgda::format::VersionedFile;
use cgda::pipeline::{Input, Opened, Request};
use cgda::primitives::Library;
use cgda::search::Silent;
use cgda::series::TimeSeries;

/// The text without its wall-clock lines (`seconds`, `nodes_per_second`).
fn less_timings(text: &str) -> String {
    text.lines()
        .filter(|l| {
            let key = l.trim_start();
            !(key.starts_with("\"seconds\"") || key.starts_with("\"nodes_per_second\""))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `teo-clean` with a corridor and depth 2, as a task file in `dir`.
fn corridor_task(dir: &Path) -> std::path::PathBuf {
    let (_, text) = cgda::task::EMBEDDED
        .iter()
        .find(|(n, _)| *n == "teo-clean")
        .unwrap();
    let text = text
        .replace("[search]\n", "[search]\ncorridor_mm = 60.0\n")
        .replace("depth = 4", "depth = 2");
    assert!(text.contains("depth = 2"), "the clean task's depth moved");
    let path = dir.join("clean-corridor.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_command_line_and_the_library_write_the_same_solution_with_a_corridor() {
    let dir = pipeline_dir();
    let d = dir.path();
    for args in [
        &["demos", "clean", "-o", "clean"][..],
        &[
            "generalize",
            "clean/clean_0.csv",
            "clean/clean_1.csv",
            "-o",
            "clean.csv",
        ],
    ] {
        let o = cgda(args, d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    let task = corridor_task(d);
    let (library, reference) = (d.join("lib.json"), d.join("clean.csv"));
    let [task_s, library_s, reference_s] =
        [&task, &library, &reference].map(|p| p.display().to_string());
    let o = cgda(
        &[
            "search",
            "--task",
            &task_s,
            "--library",
            &library_s,
            "--reference",
            &reference_s,
            "--threads",
            "1",
            "-q",
            "-o",
            "cli.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let cli = std::fs::read_to_string(d.join("cli.json")).unwrap();

    let opened = Opened::open(Some(&task_s), None).unwrap();
    let request = Request {
        threads: Some(1),
        ..Request::default()
    };
    let run = request
        .resolve(opened.setting())
        .unwrap()
        .run(
            &Input::<Library>::read(&library).unwrap(),
            &Input::<TimeSeries>::read(&reference, None).unwrap(),
            &Silent,
            &AtomicBool::new(false),
        )
        .unwrap();
    let library_text = run.solution.to_json();
    assert_eq!(less_timings(&library_text), less_timings(&cli));
    // The corridor came from the task, and was kept to.
    let p = &run.solution.parameters;
    assert_eq!(p.corridor_mm, Some(60.0));
    assert!(run.solution.points.iter().all(|p| p.corridor_mm.is_some()));
    // What was read is recorded: the task file by its absolute path.
    let inputs = p.inputs.as_ref().unwrap();
    assert_eq!(
        inputs.task.as_ref().unwrap().path.as_deref(),
        Some(task.as_path())
    );
    assert_eq!(inputs.scene.name, "teo-clean");
    assert!(inputs.scene.path.is_none());
}

#[test]
fn retime_reopens_the_recorded_files_and_refuses_a_changed_one() {
    let dir = super::solution_dir();
    let d = dir.path();
    // No --library: the solution's own.
    let o = cgda(&["retime", "--solution", "sol.json", "-o", "timed.csv"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    // From another folder, by the recorded absolute paths.
    let other = tempfile::tempdir().unwrap();
    let solution = d.join("sol.json").display().to_string();
    let o = cgda(
        &["retime", "--solution", &solution, "-o", "timed.csv"],
        other.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // The library changed since: refused, naming it.
    let text = std::fs::read_to_string(d.join("lib.json")).unwrap();
    std::fs::write(d.join("lib.json"), format!("{text}\n")).unwrap();
    let o = cgda(&["retime", "--solution", "sol.json", "-o", "again.csv"], d);
    super::assert_bad_input(
        &o,
        &[
            "library",
            "lib.json",
            "changed since the solution was written",
            "--library",
        ],
        &d.join("again.csv"),
    );
    // Named on the command line, it is used as it is.
    let o = cgda(
        &[
            "retime",
            "--solution",
            "sol.json",
            "--library",
            "lib.json",
            "-o",
            "named.csv",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_reference_with_unnamed_columns_says_to_name_them_where_it_is_generalized() {
    let dir = pipeline_dir();
    let d = dir.path();
    // What a YARP log generalized without --names gives: v0.
    let text = std::fs::read_to_string(d.join("paint.csv")).unwrap();
    std::fs::write(d.join("v0.csv"), text.replacen("painted_pct", "v0", 1)).unwrap();
    let o = cgda(
        &[
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "v0.csv",
            "-q",
            "-o",
            "sol.json",
        ],
        d,
    );
    super::assert_bad_input(
        &o,
        &[
            "v0.csv",
            "the reference's columns v0",
            "--names painted_pct",
        ],
        &d.join("sol.json"),
    );
    assert!(!stderr(&o).contains("repetition needs"), "{}", stderr(&o));
}
