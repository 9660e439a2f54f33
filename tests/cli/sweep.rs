//! `cgda sweep`: shards merged equal one run, resuming, a killed row,
//! and bad input.

use std::path::Path;

use super::{assert_bad_input, cgda, stderr, stdout};

/// A grid of 12 quick runs: 3 seeds × 2 counts × 2 tasks, at d = 2.
const GRID: &str = r#"format = 1
[guided]
seeds = "1..3"
[primitives]
tau_s = [0.5]
counts = [6, 8]
[search]
engines = ["incremental"]
[[tasks]]
task = "teo-paint"
depths = [2]
[[tasks]]
task = "teo-clean"
depths = [2]
"#;

/// The file without its last two columns, `applied` and `seconds` (they
/// depend on the machine and the thread count).
fn untimed(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let cut = l.rfind(',').unwrap();
            &l[..l[..cut].rfind(',').unwrap()]
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn sweep_ok(args: &[&str], dir: &Path) -> String {
    let o = cgda(args, dir);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

#[test]
fn shards_merged_equal_one_run_and_a_rerun_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("grid.toml"), GRID).unwrap();
    let out = sweep_ok(
        &[
            "sweep",
            "grid.toml",
            "-o",
            "all.csv",
            "--threads",
            "1",
            "--plot",
            "all.svg",
        ],
        d,
    );
    assert!(out.contains("12 runs in"), "{out}");
    assert!(
        out.contains("| teo-paint | incremental | 0.5 | 6 primitives | false | false | 2 | "),
        "{out}"
    );
    assert!(
        std::fs::read_to_string(d.join("all.svg"))
            .unwrap()
            .contains("<svg")
    );
    let single = untimed(&d.join("all.csv"));
    assert_eq!(single.lines().count(), 13);

    for i in 0..3 {
        let shard = format!("{i}/3");
        let part = format!("part{i}.csv");
        let out = sweep_ok(&["sweep", "grid.toml", "-o", &part, "--shard", &shard], d);
        assert!(out.contains(&format!("4 runs of shard {i}/3")), "{out}");
    }
    let out = sweep_ok(
        &[
            "sweep",
            "merge",
            "part2.csv",
            "part0.csv",
            "part1.csv",
            "-o",
            "merged.csv",
        ],
        d,
    );
    assert!(out.contains("12 runs from 3 parts"), "{out}");
    assert_eq!(
        untimed(&d.join("merged.csv")),
        single,
        "merged parts = one run"
    );

    // A rerun finds every row and runs nothing: the file is unchanged.
    let before = std::fs::read_to_string(d.join("all.csv")).unwrap();
    let out = sweep_ok(&["sweep", "grid.toml", "-o", "all.csv"], d);
    assert!(
        out.contains("0 runs in") && out.contains("(12 already in the file, skipped)"),
        "{out}"
    );
    assert_eq!(std::fs::read_to_string(d.join("all.csv")).unwrap(), before);

    // Killed while writing row 8: rows 0-6 whole, row 7 cut short.
    let lines: Vec<&str> = before.lines().collect();
    let mut killed = lines[..8].join("\n");
    killed.push('\n');
    killed.push_str(&lines[8][..20]);
    std::fs::write(d.join("all.csv"), killed).unwrap();
    let o = cgda(&["sweep", "grid.toml", "-o", "all.csv"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("all.csv: dropped line 9, a row cut short"),
        "{}",
        stderr(&o)
    );
    assert!(
        stdout(&o).contains("5 runs in") && stdout(&o).contains("(7 already"),
        "{}",
        stdout(&o)
    );
    assert_eq!(untimed(&d.join("all.csv")), single, "resumed = one run");

    // Merging a part with a gap names the missing runs.
    let o = cgda(
        &["sweep", "merge", "part0.csv", "part2.csv", "-o", "gap.csv"],
        d,
    );
    assert_bad_input(
        &o,
        &["4 of the grid's 12 runs are in no part: 1, 4, 7, 10"],
        &d.join("gap.csv"),
    );

    // A part of another grid is refused, and so is resuming into it.
    std::fs::write(d.join("other.toml"), GRID.replace("1..3", "1..4")).unwrap();
    sweep_ok(
        &["sweep", "other.toml", "-o", "other.csv", "--shard", "0/4"],
        d,
    );
    let o = cgda(
        &[
            "sweep",
            "merge",
            "part0.csv",
            "other.csv",
            "-o",
            "mixed.csv",
        ],
        d,
    );
    assert_bad_input(
        &o,
        &["other.csv: holds rows of grid", "like part0.csv"],
        &d.join("mixed.csv"),
    );
    let o = cgda(&["sweep", "other.toml", "-o", "all.csv"], d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("written for another grid"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn bad_sweep_input_says_what_and_where() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("r.csv");
    std::fs::write(d.join("grid.toml"), GRID).unwrap();
    std::fs::write(
        d.join("engine.toml"),
        GRID.replace("\"incremental\"", "\"tabu\""),
    )
    .unwrap();
    let o = cgda(&["sweep", "engine.toml", "-o", "r.csv"], d);
    assert_bad_input(
        &o,
        &[
            "engine.toml: [search] engines: no engine `tabu`; available: incremental, naive, pilot, beam",
        ],
        &out,
    );
    std::fs::write(
        d.join("key.toml"),
        GRID.replace("[search]", "[search]\ndepth = 3"),
    )
    .unwrap();
    let o = cgda(&["sweep", "key.toml", "-o", "r.csv"], d);
    assert_bad_input(
        &o,
        &[
            "key.toml: not a valid sweep grid",
            "line 8",
            "unknown field `depth`",
        ],
        &out,
    );
    for shard in ["3/3", "1", "x/2"] {
        let o = cgda(&["sweep", "grid.toml", "-o", "r.csv", "--shard", shard], d);
        assert_bad_input(&o, &["--shard", "expected"], &out);
    }
    let o = cgda(&["sweep", "grid.toml", "-o", "grid.toml"], d);
    assert_bad_input(&o, &["grid"], &out);
    std::fs::write(
        d.join("big.toml"),
        GRID.replace("counts = [6, 8]", "counts = [500]"),
    )
    .unwrap();
    let o = cgda(&["sweep", "big.toml", "-o", "r.csv"], d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "big.toml: the library of seed 1 at τ = 0.5 s, 500 primitives, for teo-paint"
        ),
        "{}",
        stderr(&o)
    );
    assert!(
        !out.exists(),
        "a grid failing before any run leaves no file"
    );
}

/// A folder with a task file naming its own scene file (the paint task and
/// scene), a guided file, and a grid of two runs (the file, and seed 1)
/// over them: files a sweep reads through its grid.
fn grid_with_files() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let paint = include_str!("../../tasks/teo-paint.toml");
    std::fs::write(
        d.join("t.toml"),
        paint.replace("scene = \"teo-paint\"", "scene = \"s.toml\""),
    )
    .unwrap();
    std::fs::write(
        d.join("s.toml"),
        include_str!("../../scenes/teo-paint.toml"),
    )
    .unwrap();
    let o = cgda(&["guide", "simulate", "-o", "guided.csv"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(
        d.join("g.toml"),
        "format = 1\n[guided]\nfiles = [\"guided.csv\"]\nseeds = [1]\n\
         [primitives]\ntau_s = [0.5]\ncounts = [6]\n\
         [search]\nengines = [\"incremental\"]\n\
         [[tasks]]\ntask = \"t.toml\"\ndepths = [2]\n",
    )
    .unwrap();
    dir
}

/// Every file of `dir` and its bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p.file_name().unwrap().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn no_output_of_a_sweep_may_be_a_file_its_grid_reads_nor_in_a_missing_folder() {
    // `--plot task.toml` once overwrote the grid's task after every run,
    // and `--plot nodir/p.svg` failed only after all the runs.
    let dir = grid_with_files();
    let d = dir.path();
    let before = snapshot(d);
    for (flag, victim) in [
        ("--plot", "t.toml"),
        ("--plot", "s.toml"),
        ("--plot", "guided.csv"),
        ("-o", "s.toml"),
        ("-o", "./t.toml"),
    ] {
        let mut args = vec!["sweep", "g.toml"];
        if flag == "--plot" {
            args.extend(["-o", "r.csv"]);
        }
        args.extend([flag, victim]);
        let o = cgda(&args, d);
        assert_bad_input(
            &o,
            &[victim.trim_start_matches("./"), "a file the grid reads"],
            &d.join("r.csv"),
        );
        assert_eq!(snapshot(d), before, "{args:?} changed a file");
    }
    for (flag, path) in [("--plot", "nodir/p.svg"), ("-o", "nodir/r.csv")] {
        let mut args = vec!["sweep", "g.toml", flag, path];
        if flag == "--plot" {
            args.extend(["-o", "r.csv"]);
        }
        let o = cgda(&args, d);
        assert_bad_input(
            &o,
            &[path, "its folder nodir does not exist"],
            &d.join("r.csv"),
        );
        assert_eq!(snapshot(d), before, "{args:?} changed a file");
    }
}

#[test]
fn a_sweep_is_keyed_by_its_scenes_bytes_and_a_refused_rerun_changes_nothing() {
    // Editing the scene and rerunning once gave "2 already in the file,
    // skipped"; a refused rerun once cut the file's partial last row.
    let dir = grid_with_files();
    let d = dir.path();
    sweep_ok(&["sweep", "g.toml", "-o", "r.csv"], d);
    let whole = std::fs::read_to_string(d.join("r.csv")).unwrap();
    assert_eq!(whole.lines().count(), 3, "{whole}");
    // The last row cut short, as by a kill.
    let cut = &whole[..whole.len() - 30];
    std::fs::write(d.join("r.csv"), cut).unwrap();
    let scene = std::fs::read_to_string(d.join("s.toml")).unwrap();
    std::fs::write(d.join("s.toml"), format!("{scene}# edited\n")).unwrap();
    let o = cgda(&["sweep", "g.toml", "-o", "r.csv"], d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("r.csv: holds rows of grid")
            && stderr(&o).contains("written for another grid"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(d.join("r.csv")).unwrap(),
        cut,
        "the refused sweep changed its output"
    );
    // The scene as it was: the sweep resumes, runs the cut row again and
    // gives the file one run writes.
    std::fs::write(d.join("s.toml"), scene).unwrap();
    let out = sweep_ok(&["sweep", "g.toml", "-o", "r.csv"], d);
    assert!(
        out.contains("1 runs in") && out.contains("(1 already"),
        "{out}"
    );
    assert_eq!(untimed(&d.join("r.csv")), {
        std::fs::write(d.join("whole.csv"), &whole).unwrap();
        untimed(&d.join("whole.csv"))
    });
    assert!(!d.join(".r.csv.lock").exists(), "the lock is removed");
}

#[test]
fn a_run_over_the_node_budget_is_recorded_as_failed_and_the_sweep_goes_on() {
    // Once the whole sweep aborted, and could never finish.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 6 primitives to depth 2: 42 nodes a point; 12: 156, over 100.
    let grid = GRID
        .replace("\"1..3\"", "[1]")
        .replace("[search]", "[search]\nmax_nodes = 100")
        .replace("[6, 8]", "[6, 12]");
    std::fs::write(d.join("grid.toml"), grid).unwrap();
    let o = cgda(&["sweep", "grid.toml", "-o", "r.csv"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o)
            .contains("2 runs have a search tree over the node budget of 100: recorded as failed"),
        "{}",
        stderr(&o)
    );
    let text = std::fs::read_to_string(d.join("r.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let failed = header.iter().position(|c| *c == "failed").unwrap();
    let count = header.iter().position(|c| *c == "count").unwrap();
    let all_met = header.iter().position(|c| *c == "all_met").unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for row in &rows {
        if row[count] == "12" {
            assert_eq!(
                row[failed],
                "search tree of 156 nodes per point (12 primitives to depth 2) over the node budget of 100"
            );
            assert_eq!(row[all_met], "false");
        } else {
            assert_eq!(row[failed], "", "{row:?}");
        }
    }
}

/// Sends SIGINT to `child` and waits for it, at most `limit` (then kills
/// it and fails): a liveness bound, not a timing.
#[cfg(unix)]
fn interrupt_and_wait(
    child: &mut std::process::Child,
    limit: std::time::Duration,
) -> std::process::ExitStatus {
    let _ = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let start = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("still running {limit:?} after SIGINT");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[cfg(unix)]
#[test]
fn a_second_sweep_on_one_output_is_refused_and_a_million_seeds_stop_on_ctrl_c() {
    // Two sweeps on one -o both reported success, the second's rows lost;
    // 999,999 seeds built every library first and ignored SIGINT.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let grid = GRID
        .replace("\"1..3\"", "\"1..999999\"")
        .replace("[6, 8]", "[6]")
        .replace("[[tasks]]\ntask = \"teo-clean\"\ndepths = [2]\n", "");
    std::fs::write(d.join("grid.toml"), grid).unwrap();
    let mut first = std::process::Command::new(env!("CARGO_BIN_EXE_cgda"))
        .args(["sweep", "grid.toml", "-o", "r.csv", "--threads", "1"])
        .current_dir(d)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Until it holds the lock: it is reading the grid's million runs or
    // building the first libraries.
    let start = std::time::Instant::now();
    while !d.join(".r.csv.lock").exists() {
        assert!(
            start.elapsed() < std::time::Duration::from_mins(2),
            "no lock after 2 minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let o = cgda(&["sweep", "grid.toml", "-o", "r.csv"], d);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("r.csv: another sweep is writing it (it holds the lock")
            && stderr(&o).contains(".r.csv.lock"),
        "{}",
        stderr(&o)
    );
    let status = interrupt_and_wait(&mut first, std::time::Duration::from_secs(30));
    assert_eq!(status.code(), Some(130));
    let mut message = String::new();
    std::io::Read::read_to_string(first.stderr.as_mut().unwrap(), &mut message).unwrap();
    assert!(
        message.contains("of the 999999 runs are in r.csv"),
        "{message}"
    );
    if let Ok(text) = std::fs::read_to_string(d.join("r.csv")) {
        assert!(text.ends_with('\n'), "only whole rows");
    }
    assert!(!d.join(".r.csv.lock").exists(), "the lock is removed");
}
