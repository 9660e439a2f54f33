//! The timed trajectory: `search --joints`, `retime`, and replaying a
//! solution with `execute` and `scene show`.

// Rows and features are compared exactly: that is the promise.
#![allow(clippy::float_cmp)]

use super::*;

/// A CSV as its header and rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Largest |first| and |second| differences of column `c` at `rate`.
fn peaks(rows: &[Vec<f64>], c: usize, rate: f64) -> (f64, f64) {
    let (mut v, mut a) = (0.0_f64, 0.0_f64);
    for r in 1..rows.len() {
        v = v.max(((rows[r][c] - rows[r - 1][c]) * rate).abs());
        if r + 1 < rows.len() {
            let d2 = rows[r + 1][c] - 2.0 * rows[r][c] + rows[r - 1][c];
            a = a.max((d2 * rate * rate).abs());
        }
    }
    (v, a)
}

/// Checks a timed CSV: rows at exactly k/rate, every joint within the
/// plain path's range and within `speed` (deg/s) and `accel` (deg/s²).
fn check_timed_csv(path: &Path, plain: &[Vec<f64>], rate: f64, speed: f64, accel: f64) {
    let (header, rows) = read_csv(path);
    let joints = (header.len() - 1) / 3;
    assert_eq!(header.len(), 1 + 3 * joints);
    assert!(header[1 + joints].ends_with("_vel") && header[1 + 2 * joints].ends_with("_acc"));
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k as f64 / rate, "row {k}");
    }
    for c in 1..=joints {
        let lo = plain.iter().map(|r| r[c]).fold(f64::INFINITY, f64::min);
        let hi = plain.iter().map(|r| r[c]).fold(f64::NEG_INFINITY, f64::max);
        assert!(
            rows.iter().all(|r| r[c] >= lo && r[c] <= hi),
            "{}",
            header[c]
        );
        let (v, a) = peaks(&rows, c, rate);
        assert!(
            v.to_degrees() <= speed * (1.0 + 1e-9),
            "{}: {v} rad/s",
            header[c]
        );
        assert!(
            a.to_degrees() <= accel * (1.0 + 1e-9),
            "{}: {a} rad/s²",
            header[c]
        );
    }
    // The same path: it starts and ends where the plain one does.
    assert_eq!(rows[0][1..=joints], plain[0][1..=joints]);
    assert_eq!(
        rows[rows.len() - 1][1..=joints],
        plain[plain.len() - 1][1..=joints]
    );
}

/// The pipeline's directory after a paint search writing `sol.json` and
/// the outputs `extra` names.
fn searched(extra: &[&str]) -> tempfile::TempDir {
    let dir = pipeline_dir();
    let mut args = vec![
        "search",
        "--task",
        "teo-paint",
        "--library",
        "lib.json",
        "--reference",
        "paint.csv",
        "-o",
        "sol.json",
    ];
    args.extend_from_slice(extra);
    let o = cgda(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("\ntimed: "), "{}", stdout(&o));
    dir
}

/// `cgda retime --solution sol.json --library LIBRARY -o OUTPUT EXTRA…` in
/// `d`.
fn retime(d: &Path, library: &str, output: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "retime",
        "--solution",
        "sol.json",
        "--library",
        library,
        "-o",
        output,
    ];
    args.extend_from_slice(extra);
    cgda(&args, d)
}

#[test]
fn search_writes_the_path_timed_on_the_reference_clock_within_the_limits() {
    let dir = searched(&[
        "--joints",
        "j.csv",
        "--joints-raw",
        "raw.csv",
        "--features",
        "f.csv",
        "--features-raw",
        "fraw.csv",
        "--plot-timing",
        "t.svg",
    ]);
    let d = dir.path();
    let (raw_header, plain) = read_csv(&d.join("raw.csv"));
    assert_eq!(
        raw_header.len(),
        7,
        "t and TEO's six joints: {raw_header:?}"
    );
    // TEO: 30 deg/s from the URDF, 100 deg/s² from the preset.
    check_timed_csv(&d.join("j.csv"), &plain, 50.0, 30.0, 100.0);

    let solution: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("sol.json")).unwrap()).unwrap();
    let timing = &solution["timing"];
    assert_eq!(timing["rate_hz"], 50.0);
    assert!(timing["peak_velocity_ratio"].as_f64().unwrap() <= 1.0 + 1e-9);
    assert!(timing["peak_acceleration_ratio"].as_f64().unwrap() <= 1.0 + 1e-9);
    assert_eq!(timing["same_order"], true);
    let (_, features) = read_csv(&d.join("f.csv"));
    let (_, joints) = read_csv(&d.join("j.csv"));
    let mut late = 0;
    for p in solution["points"].as_array().unwrap() {
        let arrival = p["arrival_s"].as_f64().unwrap();
        let lateness = p["lateness_s"].as_f64().unwrap();
        let t = p["time_s"].as_f64().unwrap();
        assert!((arrival - t - lateness).abs() < 1e-9);
        if lateness > 0.02 {
            late += 1;
        } else {
            assert!(
                lateness.abs() <= 0.01 + 1e-9,
                "on time within half a sample: {p}"
            );
        }
        // The features at the arrival row are the search's.
        let row = (arrival * 50.0).round() as usize;
        assert!((joints[row][0] - arrival).abs() < 1e-12);
        let achieved = p["achieved"][0].as_f64().unwrap();
        assert!((features[row][1] - achieved).abs() < 1e-6, "{p}");
        assert_eq!(p["remeasured"][0].as_f64().unwrap(), features[row][1]);
    }
    assert_eq!(timing["late_points"], late);
    // The raw features are the plain path's, on the robot's clock.
    let (_, raw_features) = read_csv(&d.join("fraw.csv"));
    assert_eq!(raw_features.len(), plain.len());
    let svg = std::fs::read_to_string(d.join("t.svg")).unwrap();
    roxmltree::Document::parse(&svg).unwrap();
    assert!(svg.contains("limit ±30") && svg.contains("limit ±100"));
}

#[test]
fn retime_re_times_a_solution_for_other_limits_and_rates() {
    let dir = searched(&["--joints-raw", "raw.csv", "-q"]);
    let d = dir.path();
    let (_, plain) = read_csv(&d.join("raw.csv"));
    let o = retime(
        d,
        "lib.json",
        "slow.csv",
        &[
            "--rate",
            "100",
            "--acceleration",
            "40",
            "--velocity",
            "20",
            "--plot",
            "slow.svg",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("declared in the command line"),
        "{}",
        stdout(&o)
    );
    check_timed_csv(&d.join("slow.csv"), &plain, 100.0, 20.0, 40.0);
    // The solution names its task: its scene and limits apply unless
    // --scene or --task say otherwise.
    let o = retime(d, "lib.json", "j.csv", &["--scene", "teo-paint"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("the teo preset's assumption"),
        "{}",
        stdout(&o)
    );

    // A library four times faster than the guide moved: warned about, and
    // the output still keeps to the limits.
    let text = std::fs::read_to_string(d.join("lib.json")).unwrap();
    let mut lib: serde_json::Value = serde_json::from_str(&text).unwrap();
    lib["rate_hz"] = serde_json::json!(lib["rate_hz"].as_f64().unwrap() * 4.0);
    lib["tau_s"] = serde_json::json!(lib["tau_s"].as_f64().unwrap() / 4.0);
    std::fs::write(d.join("fast.json"), lib.to_string()).unwrap();
    let o = retime(d, "fast.json", "fast.csv", &["--rate", "50"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: fast.json: joint")
            && stderr(&o).contains("above its limit of 30.0 deg/s"),
        "{}",
        stderr(&o)
    );
    check_timed_csv(&d.join("fast.csv"), &plain, 50.0, 30.0, 100.0);
}

#[test]
fn execute_and_scene_show_replay_a_solution() {
    let dir = searched(&["--features-raw", "fraw.csv", "-q"]);
    let d = dir.path();
    let o = cgda(
        &[
            "execute",
            "--scene",
            "teo-paint",
            "--library",
            "lib.json",
            "--solution",
            "sol.json",
            "-o",
            "replayed.csv",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(d.join("replayed.csv")).unwrap(),
        std::fs::read(d.join("fraw.csv")).unwrap()
    );
    let o = cgda(
        &[
            "scene",
            "show",
            "teo-paint",
            "--library",
            "lib.json",
            "--solution",
            "sol.json",
            "-o",
            "after.svg",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(d.join("after.svg")).unwrap();
    assert!(svg.contains("after the solution sol.json"));
}

#[test]
fn bad_timing_inputs_exit_2_without_output() {
    let dir = searched(&["-q"]);
    let d = dir.path();
    let to_out = |extra: &[&str]| retime(d, "lib.json", "out.csv", extra);
    let out = d.join("out.csv");
    for (flag, value) in [
        ("--acceleration", "-1"),
        ("--acceleration", "nan"),
        ("--velocity", "0"),
        ("--acceleration", "inf"),
    ] {
        assert_bad_input(&to_out(&[flag, value]), &[flag, "not a limit"], &out);
    }
    for rate in ["0", "-50", "inf"] {
        assert_bad_input(&to_out(&["--rate", rate]), &["--rate", "sample rate"], &out);
    }
    assert_bad_input(&to_out(&["--rate", "1e12"]), &["--rate", "rows"], &out);
    // The output is an input.
    let o = retime(d, "lib.json", "sol.json", &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // A failing last output leaves the earlier ones as they were.
    std::fs::write(d.join("kept.csv"), "kept").unwrap();
    let o = retime(
        d,
        "lib.json",
        "kept.csv",
        &["--features", "f.csv", "--plot", "nodir/p.svg"],
    );
    assert_bad_input(&o, &["nodir/p.svg"], &d.join("f.csv"));
    assert_eq!(std::fs::read_to_string(d.join("kept.csv")).unwrap(), "kept");
    // A library the solution was not searched with (its ids reach 11).
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "3",
            "-o",
            "lib3.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = retime(d, "lib3.json", "out.csv", &[]);
    assert_bad_input(&o, &["does not fit lib3.json", "out of range"], &out);
    // Limits a scene declares are checked when it is read.
    let scene = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/teo-paint.toml"),
    )
    .unwrap();
    for (limits, needle) in [
        ("acceleration_deg_s2 = -5.0", "-5 is not a limit"),
        ("acceleration_deg_s2 = { Elbow = 5.0 }", "no joint `Elbow`"),
        ("acceleration = 5.0", "unknown field `acceleration`"),
    ] {
        std::fs::write(d.join("s.toml"), format!("{scene}\n[limits]\n{limits}\n")).unwrap();
        let o = to_out(&["--scene", "s.toml"]);
        assert_bad_input(&o, &["s.toml", needle], &out);
    }
    std::fs::write(
        d.join("s.toml"),
        format!("{scene}\n[limits]\nacceleration_deg_s2 = {{ FrontalRightElbow = 20.0 }}\n"),
    )
    .unwrap();
    let o = to_out(&["--scene", "s.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("declared in scene teo-paint"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn a_guided_recording_faster_than_the_limits_is_warned_about() {
    let dir = pipeline_dir();
    let d = dir.path();
    // The guided recording four times faster: up to 108 deg/s.
    let text = std::fs::read_to_string(d.join("guided.csv")).unwrap();
    let mut lines = text.lines();
    let mut fast = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let (t, rest) = line.split_once(',').unwrap();
        let t: f64 = t.parse().unwrap();
        let _ = writeln!(fast, "{},{rest}", t / 4.0);
    }
    std::fs::write(d.join("fast.csv"), fast).unwrap();
    let o = cgda(
        &[
            "primitives",
            "fast.csv",
            "--tau",
            "0.125",
            "--count",
            "10",
            "-o",
            "fast.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: fast.csv: joint")
            && stderr(&o).contains("above its limit of 30.0 deg/s"),
        "{}",
        stderr(&o)
    );
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "10",
            "-o",
            "slow.json",
        ],
        d,
    );
    assert!(
        o.status.success() && !stderr(&o).contains("warning"),
        "{}",
        stderr(&o)
    );
}

/// Over the population (guided seeds 1–40, both embedded tasks at their
/// own settings), every written column keeps its limit: the `_vel` and
/// `_acc` columns and the positions' differences, and the summary's peak
/// ratios are exactly what the file gives (the CSV's numbers round-trip,
/// so the tolerance is only the division's rounding, 1e-12 relative).
#[test]
fn over_seeds_1_to_40_the_written_columns_keep_the_limits_and_the_summary_is_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run = |args: &[&str]| {
        let o = cgda(args, d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    let mut worst_acc_column = 0.0_f64;
    for (task, count) in [("teo-paint", "15"), ("teo-clean", "20")] {
        run(&["demos", "task", task, "-o", task]);
        let demos: Vec<String> = std::fs::read_dir(d.join(task))
            .unwrap()
            .map(|e| format!("{task}/{}", e.unwrap().file_name().to_string_lossy()))
            .collect();
        let mut args = vec!["generalize", "-o", "ref.csv"];
        args.extend(demos.iter().map(String::as_str));
        run(&args);
        for seed in 1..=40 {
            let seed = seed.to_string();
            run(&[
                "guide", "simulate", "--task", task, "--seed", &seed, "-o", "g.csv",
            ]);
            run(&[
                "primitives",
                "--task",
                task,
                "--count",
                count,
                "g.csv",
                "-o",
                "lib.json",
            ]);
            let o = cgda(
                &[
                    "search",
                    "--task",
                    task,
                    "--library",
                    "lib.json",
                    "--reference",
                    "ref.csv",
                    "-o",
                    "sol.json",
                    "--joints",
                    "j.csv",
                    "-q",
                ],
                d,
            );
            assert!(o.status.success(), "{task} seed {seed}: {}", stderr(&o));
            let solution: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(d.join("sol.json")).unwrap())
                    .unwrap();
            let timing = &solution["timing"];
            let rate = timing["rate_hz"].as_f64().unwrap();
            let limit = |key: &str, j: usize| timing[key][j].as_f64().unwrap().to_radians();
            let (header, rows) = read_csv(&d.join("j.csv"));
            let joints = (header.len() - 1) / 3;
            let column = |c: usize| rows.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let (mut speed, mut accel) = (0.0_f64, 0.0_f64);
            for j in 0..joints {
                let (v, a) = peaks(&rows, 1 + j, rate);
                let (vc, ac) = (column(1 + joints + j), column(1 + 2 * joints + j));
                let (vl, al) = (
                    limit("velocity_limit_deg_s", j),
                    limit("acceleration_limit_deg_s2", j),
                );
                for (what, value, lim) in [
                    ("speed", v, vl),
                    ("_vel", vc, vl),
                    ("acceleration", a, al),
                    ("_acc", ac, al),
                ] {
                    assert!(
                        value <= lim * (1.0 + 1e-9),
                        "{task} seed {seed} {}: {what} {value} > {lim}",
                        header[1 + j]
                    );
                }
                speed = speed.max(v.max(vc) / vl);
                accel = accel.max(a.max(ac) / al);
                worst_acc_column = worst_acc_column.max(ac / al);
            }
            for (key, file) in [
                ("peak_velocity_ratio", speed),
                ("peak_acceleration_ratio", accel),
            ] {
                let summary = timing[key].as_f64().unwrap();
                assert!(
                    (summary - file).abs() <= 1e-12 * file,
                    "{task} seed {seed}: {key} {summary} but the file gives {file}"
                );
            }
        }
    }
    // The limits bind somewhere in the population (else this proves little).
    assert!(worst_acc_column > 0.99, "{worst_acc_column}");
}
