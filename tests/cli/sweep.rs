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
