//! Grid parsing, run order, fingerprints and shards; the results file's
//! resume and merge are in `results`' tests below.

use super::*;

const GOOD: &str = r#"
format = 1
[guided]
seeds = "1..3"
[primitives]
tau_s = [0.5]
counts = [10, 12]
[search]
engines = ["incremental", "naive"]
[[tasks]]
task = "teo-paint"
depths = [2, 3]
[[tasks]]
task = "teo-clean"
"#;

fn parse(text: &str) -> Result<Grid> {
    Grid::parse(text, "grid.toml", None)
}

fn error(text: &str) -> String {
    parse(text).unwrap_err().to_string()
}

#[test]
fn a_grid_is_the_product_in_the_documented_order() {
    let grid = parse(GOOD).unwrap();
    assert_eq!(
        grid.sources,
        vec![Source::Seed(1), Source::Seed(2), Source::Seed(3)]
    );
    // paint: 3 seeds × 2 counts × 2 engines × 2 depths; clean at its own d = 4.
    assert_eq!(grid.run_count(), 24 + 12);
    let runs = grid.runs();
    assert_eq!(runs.len(), grid.run_count());
    assert!(runs.iter().enumerate().all(|(i, r)| r.id == i));
    // Innermost depth, then engine, then the size, then the source.
    let cells = |i: usize| grid.input_cells(&runs[i]).join(",");
    assert_eq!(
        cells(0),
        "teo-paint,simulate,1,0.5,10,,false,false,incremental,2"
    );
    assert_eq!(
        cells(1),
        "teo-paint,simulate,1,0.5,10,,false,false,incremental,3"
    );
    assert_eq!(cells(2), "teo-paint,simulate,1,0.5,10,,false,false,naive,2");
    assert_eq!(
        cells(4),
        "teo-paint,simulate,1,0.5,12,,false,false,incremental,2"
    );
    assert_eq!(
        cells(8),
        "teo-paint,simulate,2,0.5,10,,false,false,incremental,2"
    );
    assert_eq!(
        cells(24),
        "teo-clean,simulate,1,0.5,10,,false,false,incremental,4"
    );
    assert_eq!(
        cells(35),
        "teo-clean,simulate,3,0.5,12,,false,false,naive,4"
    );
}

#[test]
fn the_fingerprint_follows_the_runs_not_the_spelling() {
    let grid = parse(GOOD).unwrap();
    let fp = grid.fingerprint();
    assert_eq!(fp.len(), 16);
    let respelled = GOOD
        .replace("\"1..3\"", "[1, 2, 3]")
        .replace("format = 1", "format = 1 # v1");
    assert_eq!(parse(&respelled).unwrap().fingerprint(), fp);
    let other = GOOD.replace("1..3", "1..4");
    assert_ne!(parse(&other).unwrap().fingerprint(), fp);
    let budget = GOOD.replace("engines = [", "max_nodes = 1000000\nengines = [");
    assert_ne!(parse(&budget).unwrap().fingerprint(), fp);
}

#[test]
fn the_streamed_fingerprint_is_the_hash_of_the_runs_text() {
    // Built as the text it hashes, as before it was streamed: results
    // written then still resume.
    use std::fmt::Write as _;
    let grid = parse(GOOD).unwrap();
    let mut text = format!("cgda sweep grid {FORMAT}\nmax_nodes {}\n", grid.max_nodes);
    for t in &grid.tasks {
        let _ = writeln!(text, "task {} {:016x}", t.spec, t.digest);
    }
    for run in grid.runs() {
        text.push_str(&grid.input_cells(&run).join(","));
        text.push('\n');
    }
    assert_eq!(
        grid.fingerprint(),
        format!("{:016x}", fnv1a(text.as_bytes()))
    );
}

#[test]
fn the_fingerprint_covers_the_scene_a_task_names_and_the_inputs_list_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let paint = include_str!("../../tasks/teo-paint.toml");
    std::fs::write(
        d.join("t.toml"),
        paint.replace("scene = \"teo-paint\"", "scene = \"s.toml\""),
    )
    .unwrap();
    let scene = include_str!("../../scenes/teo-paint.toml");
    std::fs::write(d.join("s.toml"), scene).unwrap();
    std::fs::write(d.join("g.csv"), "t,a\n0,1\n").unwrap();
    let text = GOOD
        .replace("seeds = \"1..3\"", "files = [\"g.csv\"]")
        .replace("task = \"teo-clean\"", "task = \"t.toml\"");
    std::fs::write(d.join("grid.toml"), text).unwrap();
    let grid = Grid::load(&d.join("grid.toml")).unwrap();
    assert_eq!(
        grid.inputs(),
        [d.join("t.toml"), d.join("s.toml"), d.join("g.csv")]
    );
    let fp = grid.fingerprint();
    std::fs::write(d.join("s.toml"), format!("{scene}# edited\n")).unwrap();
    let edited = Grid::load(&d.join("grid.toml")).unwrap().fingerprint();
    assert_ne!(edited, fp, "the scene's bytes changed");
    std::fs::write(d.join("s.toml"), scene).unwrap();
    assert_eq!(Grid::load(&d.join("grid.toml")).unwrap().fingerprint(), fp);
}

#[test]
fn seeds_lists_ranges_files_and_xi() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("g.csv"), "t,a\n0,1\n").unwrap();
    let text = GOOD
        .replace("seeds = \"1..3\"", "seeds = [7, 5]\nfiles = [\"g.csv\"]")
        .replace("counts = [10, 12]", "xi_rad = [0.25]");
    let grid = Grid::parse(&text, "grid.toml", Some(dir.path())).unwrap();
    assert_eq!(grid.sources.len(), 3);
    assert!(matches!(&grid.sources[0], Source::File { name, .. } if name == "g.csv"));
    assert_eq!(grid.sources[1..], [Source::Seed(7), Source::Seed(5)]);
    assert_eq!(grid.selections, vec![Selection::Xi(0.25)]);
    let runs = grid.runs();
    assert_eq!(
        grid.input_cells(&runs[0]).join(","),
        "teo-paint,g.csv,,0.5,,0.25,false,false,incremental,2"
    );
}

#[test]
#[allow(clippy::too_many_lines)] // one table of cases
fn bad_grids_name_the_key_and_what_to_do() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "format = 1",
            "format = 2",
            &["grid.toml: format", "2 is not the supported 1"],
        ),
        (
            "[search]",
            "[search]\ntabu = 3",
            &["unknown field `tabu`", "line 9, column 1"],
        ),
        (
            "[guided]",
            "[guided]\nseed = 3",
            &["unknown field `seed`", "line 4, column 1"],
        ),
        (
            "\"1..3\"",
            "\"3..1\"",
            &["line 4, column 9", "the range `3..1` is empty"],
        ),
        (
            "\"1..3\"",
            "\"1-3\"",
            &["`1-3` is not a range of seeds like \"1..40\""],
        ),
        (
            "\"1..3\"",
            "[1, 1]",
            &["grid.toml: [guided] seeds", "1 is listed twice"],
        ),
        (
            "\"1..3\"",
            "[]",
            &["grid.toml: [guided]", "no guided source"],
        ),
        ("\"1..3\"", "\"1..2000000\"", &["more seeds than"]),
        (
            "\"incremental\", \"naive\"",
            "\"tabu\"",
            &[
                "grid.toml: [search] engines",
                "no engine `tabu`; available: incremental, naive, pilot, beam",
            ],
        ),
        (
            "\"incremental\", \"naive\"",
            "",
            &["give at least one engine; available: incremental"],
        ),
        (
            "counts = [10, 12]",
            "counts = [0]",
            &["[primitives] counts", "at least 1"],
        ),
        (
            "counts = [10, 12]",
            "counts = []",
            &["[primitives]", "no library size"],
        ),
        (
            "tau_s = [0.5]",
            "tau_s = [-1.0]",
            &["[primitives] tau_s", "must be positive seconds, got -1"],
        ),
        (
            "counts = [10, 12]",
            "counts = [10]\nxi_rad = [0.0]",
            &["[primitives] xi_rad", "positive"],
        ),
        (
            "depths = [2, 3]",
            "depths = [0]",
            &[
                "[[tasks]] `teo-paint`",
                "depths: must be between 1 and 16, got 0",
            ],
        ),
        ("depths = [2, 3]", "depths = []", &["depths is empty"]),
        (
            "task = \"teo-clean\"",
            "task = \"teo-paint\"",
            &["[[tasks]] task", "teo-paint is listed twice"],
        ),
        (
            "task = \"teo-clean\"",
            "task = \"nope.toml\"",
            &["nope.toml", "teo-clean, teo-paint"],
        ),
        (
            "[primitives]\ntau_s",
            "[primitives]\ntau = [0.5]\ntau_s",
            &[
                "unknown field `tau`, expected one of `tau_s`, `counts`, `xi_rad`",
                "line 6",
            ],
        ),
    ];
    let mut failed = Vec::new();
    for (from, to, needles) in cases {
        assert!(GOOD.contains(from), "{from}");
        let text = GOOD.replacen(from, to, 1);
        let e = error(&text);
        failed.extend(
            needles
                .iter()
                .filter(|n| !e.contains(*n))
                .map(|n| format!("`{n}` not in: {e}")),
        );
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
    let e = error("format = 1\n");
    assert!(e.starts_with("grid.toml: not a valid sweep grid"), "{e}");
    assert!(e.contains("missing field `guided`"), "{e}");
}

#[test]
fn shards_split_by_id_modulo_their_count() {
    let s = Shard::parse("1/3").unwrap();
    assert_eq!(s, Shard { index: 1, count: 3 });
    let ids: Vec<usize> = (0..8).filter(|&i| s.contains(i)).collect();
    assert_eq!(ids, [1, 4, 7]);
    for (text, needle) in [
        ("3/3", "0 ≤ i < n, got i = 3, n = 3"),
        ("0/0", "got i = 0, n = 0"),
        ("1", "expected i/n"),
        ("a/2", "whole numbers"),
        ("-1/2", "whole numbers"),
    ] {
        let e = Shard::parse(text).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains(text), "{text}: {e}");
    }
}

#[test]
fn fnv1a_is_the_published_function() {
    // Test vectors of the FNV reference (draft-eastlake-fnv).
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
}

mod files {
    use std::path::PathBuf;

    use super::super::LibraryOptions;
    use super::super::results::{self, Record};
    use crate::error::Error;

    fn record(run: usize, grid: &str, runs: usize) -> Record {
        Record {
            run,
            grid: grid.to_owned(),
            runs,
            task: "teo-paint".into(),
            source: "simulate".into(),
            seed: Some(run as u64 + 1),
            tau_s: 0.5,
            count: Some(10),
            xi_rad: None,
            library: LibraryOptions::default(),
            engine: "incremental".into(),
            depth: 3,
            points: 16,
            met: 15,
            all_met: false,
            nodes: 1234,
            applied: 2345,
            library_primitives: 10,
            library_xi_rad: 2.310_232_419_768_770_5,
            max_cost: Some(6.25),
            met_on_time: 3,
            late_points: 12,
            max_lateness_s: 1.25,
            all_met_on_time: false,
            failed: None,
            seconds: 0.25,
        }
    }

    fn write(dir: &std::path::Path, name: &str, records: &[Record]) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, results::to_csv(records)).unwrap();
        path
    }

    #[test]
    fn a_row_reads_back_to_the_same_bytes() {
        let mut r = record(3, "00ff", 9);
        r.max_cost = None;
        r.xi_rad = Some(0.1 + 0.2);
        r.count = None;
        let line = r.line();
        assert!(
            line.starts_with(
                "3,00ff,9,teo-paint,simulate,4,0.5,,0.30000000000000004,false,false,incremental,3,16,15,false,"
            ),
            "{line}"
        );
        assert!(
            line.ends_with(",,3,12,1.25,false,,2345,0.250000\n"),
            "{line}"
        );
        let back = Record::parse(line.trim_end(), "r.csv", 2).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.line(), line);
        // A failed run's reason reads back; a comma in it is made a space
        // when the row is made.
        r.failed = Some(results::cell("over the budget, d = \"9\""));
        let line = r.line();
        assert!(
            line.ends_with(",false,over the budget  d =  9 ,2345,0.250000\n"),
            "{line}"
        );
        let back = Record::parse(line.trim_end(), "r.csv", 2).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.line(), line);
        assert_eq!(
            results::header().split(',').count(),
            line.split(',').count()
        );
    }

    #[test]
    fn bad_rows_name_the_file_line_and_column() {
        let line = record(0, "ab", 1).line().replace(",1234,", ",many,");
        let e = Record::parse(line.trim_end(), "r.csv", 7)
            .unwrap_err()
            .to_string();
        assert_eq!(e, "r.csv: line 7, column `nodes`: `many` is not a number");
        let e = Record::parse("1,2,3", "r.csv", 2).unwrap_err().to_string();
        assert!(e.contains("line 2: 3 fields, expected 27"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        std::fs::write(&path, "t,x\n0,1\n").unwrap();
        let e = results::read(&path).unwrap_err().to_string();
        assert!(e.contains("line 1: not the results of `cgda sweep`"), "{e}");
    }

    #[test]
    fn a_partial_last_row_is_dropped_and_said() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "r.csv",
            &[record(0, "ab", 3), record(1, "ab", 3)],
        );
        let whole = std::fs::read_to_string(&path).unwrap();
        let cut = &whole[..whole.len() - 9];
        std::fs::write(&path, cut).unwrap();
        let mut notes = Vec::new();
        let resumed = results::resume(&path, "ab", &mut notes).unwrap();
        assert_eq!(resumed.records, [record(0, "ab", 3)]);
        assert_eq!(notes.len(), 1);
        assert!(
            notes[0].contains("dropped line 3, a row cut short"),
            "{}",
            notes[0]
        );
        // Reading changed nothing; the appender cuts the row before its
        // first row, so the file then ends after the last whole row.
        assert_eq!(std::fs::read_to_string(&path).unwrap(), cut);
        drop(results::Appender::open(&path, resumed.keep).unwrap());
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, results::to_csv(&[record(0, "ab", 3)]));
    }

    #[test]
    fn resuming_refuses_rows_of_another_grid() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), "r.csv", &[record(0, "ab", 3)]);
        let Err(e) = results::resume(&path, "cd", &mut Vec::new()) else {
            panic!("rows of grid ab resumed as grid cd");
        };
        assert!(matches!(e, Error::GridMismatch { .. }), "{e}");
        assert!(
            e.to_string()
                .contains("holds rows of grid ab, but expected grid cd"),
            "{e}"
        );
    }

    #[test]
    fn merging_joins_parts_in_run_order() {
        let dir = tempfile::tempdir().unwrap();
        let a = write(
            dir.path(),
            "a.csv",
            &[record(0, "ab", 3), record(2, "ab", 3)],
        );
        let mut again = record(2, "ab", 3);
        again.seconds = 9.0; // timing may differ
        let b = write(dir.path(), "b.csv", &[record(1, "ab", 3), again]);
        let merged = results::merge(&[b, a]).unwrap();
        let runs: Vec<usize> = merged.iter().map(|r| r.run).collect();
        assert_eq!(runs, [0, 1, 2]);
        assert_eq!(merged[2].seconds, 9.0, "the first part's row is kept");
    }

    #[test]
    fn merging_a_part_that_claims_a_billion_runs_lists_the_gaps_without_allocating_them() {
        // Once "memory allocation of 8589934592 bytes failed" (an abort).
        let dir = tempfile::tempdir().unwrap();
        let runs = 1_000_000_000;
        let a = write(
            dir.path(),
            "a.csv",
            &[
                record(0, "ab", runs),
                record(5, "ab", runs),
                record(6, "ab", runs),
            ],
        );
        let e = results::merge(std::slice::from_ref(&a)).unwrap_err();
        assert!(
            e.to_string().starts_with(
                "999999997 of the grid's 1000000000 runs are in no part: 1-4, 7-999999999;"
            ),
            "{e}"
        );
    }

    #[test]
    fn missing_runs_are_listed_as_at_most_twenty_ranges() {
        let dir = tempfile::tempdir().unwrap();
        let every_other: Vec<_> = (0..60).step_by(2).map(|i| record(i, "ab", 60)).collect();
        let a = write(dir.path(), "a.csv", &every_other);
        let e = results::merge(std::slice::from_ref(&a))
            .unwrap_err()
            .to_string();
        let listed = e.split(": ").nth(1).unwrap().split(';').next().unwrap();
        let ranges: Vec<&str> = listed.split(", ").collect();
        assert_eq!(ranges.len(), 21, "{e}");
        assert_eq!(&ranges[..3], ["1", "3", "5"], "{e}");
        assert_eq!(ranges[20], "…", "{e}");
    }

    #[test]
    fn merging_refuses_gaps_other_grids_and_disagreements() {
        let dir = tempfile::tempdir().unwrap();
        let a = write(
            dir.path(),
            "a.csv",
            &[record(0, "ab", 5), record(1, "ab", 5)],
        );
        let e = results::merge(std::slice::from_ref(&a)).unwrap_err();
        assert!(matches!(e, Error::MissingRuns { .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("3 of the grid's 5 runs are in no part: 2-4;"),
            "{e}"
        );

        let other = write(dir.path(), "o.csv", &[record(2, "cd", 5)]);
        let e = results::merge(&[a.clone(), other]).unwrap_err().to_string();
        assert!(e.contains("o.csv: holds rows of grid cd (5 runs)"), "{e}");
        assert!(e.contains("grid ab (5 runs) like"), "{e}");

        let mut changed = record(1, "ab", 5);
        changed.met = 16;
        let c = write(dir.path(), "c.csv", &[changed]);
        let e = results::merge(&[a, c]).unwrap_err();
        assert!(matches!(e, Error::ConflictingRows { run: 1, .. }), "{e}");
        assert!(e.to_string().contains("column `met`: `15` and `16`"), "{e}");

        let empty = write(dir.path(), "e.csv", &[]);
        let e = results::merge(&[empty]).unwrap_err().to_string();
        assert!(e.contains("every part is empty"), "{e}");
    }

    #[test]
    fn summaries_group_the_sources() {
        let mut rows: Vec<Record> = (0..4).map(|i| record(i, "ab", 4)).collect();
        rows[1].all_met = true;
        rows[1].all_met_on_time = true;
        rows[1].met_on_time = 16;
        rows[1].nodes = 10;
        rows[2].seconds = 2.0;
        rows[3].engine = "naive".into();
        let s = results::summarize(&rows);
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].engine.as_str(), s[0].runs, s[0].all_met),
            ("incremental", 3, 1)
        );
        assert_eq!(
            (s[0].median_nodes, s[0].median_seconds, s[0].max_seconds),
            (1234.0, 0.25, 2.0)
        );
        let table = results::summary_table(&s);
        assert_eq!(
            (s[0].all_met_on_time, s[0].points_on_time, s[0].points),
            (1, 22, 48)
        );
        assert!(table.contains("| teo-paint | incremental | 0.5 | 10 primitives | false | false | 3 | 1 / 3 | 22 / 48 | 1 / 3 | 1234 | 0.250 | 2.000 |"), "{table}");
    }
}

/// Issue 31: `cover_seeds` are sources after the seeds, named `cover` in
/// the results, refused twice; their guided motion is the task's own
/// (its scene's targets), so tasks that share a random guide's library do
/// not share a covering one's.
#[test]
fn cover_seeds_are_sources_of_their_tasks_own() {
    let text = GOOD.replace("seeds = \"1..3\"", "seeds = [2]\ncover_seeds = \"4..5\"");
    let grid = parse(&text).unwrap();
    assert_eq!(
        grid.sources,
        [Source::Seed(2), Source::Cover(4), Source::Cover(5)]
    );
    let runs = grid.runs();
    let cover = runs.iter().find(|r| r.source == 1).unwrap();
    assert!(
        grid.input_cells(cover)
            .join(",")
            .starts_with("teo-paint,cover,4,"),
        "{:?}",
        grid.input_cells(cover)
    );
    let twice = GOOD.replace("seeds = \"1..3\"", "cover_seeds = [3, 3]");
    assert!(
        error(&twice).contains("[guided] cover_seeds: 3 is listed twice"),
        "{}",
        error(&twice)
    );
    let instances: Vec<Instance> = grid
        .tasks
        .iter()
        .map(|t| t.task.instance().unwrap())
        .collect();
    let (paint, clean) = (
        guided(&grid, &instances[0], 1).unwrap(),
        guided(&grid, &instances[1], 1).unwrap(),
    );
    assert_ne!(paint.samples, clean.samples, "each scene's own targets");
    assert_eq!(paint.source, "simulated covering guidance, seed 4");
    assert_ne!(
        guided(&grid, &instances[0], 0).unwrap().samples,
        paint.samples
    );
}
