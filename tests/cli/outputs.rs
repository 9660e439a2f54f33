//! All-or-nothing outputs, outputs that are inputs, exit codes and determinism.

use super::*;

/// A run of a multi-output command that failed: exit 2, a message naming
/// `needle`, `kept` still holding "keep", none of `absent` created, and no
/// temporary left in `dir`.
fn assert_nothing_written(o: &Output, needle: &str, kept: &Path, absent: &[&str], dir: &Path) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    assert!(
        stderr(o).contains(needle),
        "`{needle}` not in: {}",
        stderr(o)
    );
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
    assert_eq!(
        std::fs::read_to_string(kept).unwrap(),
        "keep",
        "{} was changed",
        kept.display()
    );
    for name in absent {
        assert!(!dir.join(name).exists(), "{name} was written");
    }
    let left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "temporaries left: {left:?}");
}

#[test]
fn multi_output_commands_write_nothing_when_the_last_output_fails() {
    let dir = pipeline_dir();
    let d = dir.path();
    let keep = |name: &str| {
        std::fs::write(d.join(name), "keep").unwrap();
        d.join(name)
    };
    let search = [
        "search",
        "--task",
        "teo-paint",
        "--library",
        "lib.json",
        "--reference",
        "paint.csv",
        "--depth",
        "2",
        "-q",
    ];
    // (arguments, the message names, the output kept, outputs not created)
    let cases: &[(&[&str], &str, &str, &[&str])] = &[
        (
            &[
                "-o",
                "out.json",
                "--joints",
                "j.csv",
                "--features",
                "f.csv",
                "--plot",
                "nodir/p.svg",
            ],
            "nodir/p.svg",
            "out.json",
            &["j.csv", "f.csv"],
        ),
        // An output that is a directory: the others are not written either.
        (
            &[
                "-o",
                "out.json",
                "--joints",
                "j.csv",
                "--features",
                "adir",
                "--plot",
                "p.svg",
            ],
            "adir",
            "out.json",
            &["j.csv", "p.svg"],
        ),
    ];
    std::fs::create_dir(d.join("adir")).unwrap();
    for (args, needle, kept, absent) in cases {
        let kept = keep(kept);
        let mut all = search.to_vec();
        all.extend_from_slice(args);
        assert_nothing_written(&cgda(&all, d), needle, &kept, absent, d);
    }

    let kept = keep("feat.csv");
    let o = cgda(
        &[
            "execute",
            "--scene",
            "teo-paint",
            "--library",
            "lib.json",
            "--sequence",
            "1,2",
            "-o",
            "feat.csv",
            "--joints",
            "j.csv",
            "--plot",
            "nodir/p.svg",
        ],
        d,
    );
    assert_nothing_written(&o, "nodir/p.svg", &kept, &["j.csv"], d);

    let kept = keep("g.csv");
    let o = cgda(
        &[
            "generalize",
            "paint/paint_0.csv",
            "paint/paint_1.csv",
            "-o",
            "g.csv",
            "--plot",
            "nodir/p.svg",
        ],
        d,
    );
    assert_nothing_written(&o, "nodir/p.svg", &kept, &["g.json"], d);

    let kept = keep("lib2.json");
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "5",
            "-o",
            "lib2.json",
            "--plot",
            "nodir/p.svg",
        ],
        d,
    );
    assert_nothing_written(&o, "nodir/p.svg", &kept, &[], d);

    let kept = keep("guided2.csv");
    let o = cgda(
        &[
            "guide",
            "simulate",
            "--duration",
            "5",
            "-o",
            "guided2.csv",
            "--plot",
            "nodir/p.svg",
        ],
        d,
    );
    assert_nothing_written(&o, "nodir/p.svg", &kept, &[], d);
}

#[test]
fn demos_and_demo_write_no_file_of_the_set_when_one_fails() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("paint_0.csv"), "keep").unwrap();
    std::fs::create_dir(out.join("paint_3.csv")).unwrap();
    let o = cgda(&["demos", "paint", "-o", "out"], d);
    assert_nothing_written(
        &o,
        "paint_3.csv",
        &out.join("paint_0.csv"),
        &["paint_1.csv", "paint_2.csv"],
        &out,
    );

    // An output directory that is a file.
    std::fs::write(d.join("file"), "keep").unwrap();
    let o = cgda(&["demos", "clean", "-o", "file/sub"], d);
    assert_nothing_written(&o, "file/sub", &d.join("file"), &[], d);

    std::fs::write(out.join("results.csv"), "keep").unwrap();
    std::fs::create_dir(out.join("report.html")).unwrap();
    let o = cgda(&["demo", "--quick", "-o", "out"], d);
    assert_nothing_written(
        &o,
        "report.html",
        &out.join("results.csv"),
        &["report.md", "paint.svg", "wall.svg", "guided.svg"],
        &out,
    );
}

#[test]
fn outputs_that_are_inputs_or_each_other_are_refused_before_any_work() {
    let dir = pipeline_dir();
    let d = dir.path();
    let search = |extra: &[&str]| {
        let mut args = vec![
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "--depth",
            "2",
        ];
        args.extend_from_slice(extra);
        args.iter().map(|a| (*a).to_owned()).collect::<Vec<_>>()
    };
    let owned = |args: &[&str]| args.iter().map(|a| (*a).to_owned()).collect::<Vec<_>>();
    // (arguments, what the message names, the input that must be unchanged)
    let cases: Vec<(Vec<String>, &[&str], &str)> = vec![
        (
            search(&["-o", "lib.json"]),
            &["lib.json (-o)", "(--library)", "overwrite that input"],
            "lib.json",
        ),
        (
            search(&["-o", "sol.json", "--joints", "./paint.csv"]),
            &["./paint.csv (--joints)", "paint.csv (--reference)"],
            "paint.csv",
        ),
        (
            search(&["-o", "sol.json", "--plot", "paint/../sol.json"]),
            &["(--plot)", "sol.json (-o)", "two outputs"],
            "paint.csv",
        ),
        (
            owned(&["generalize", "paint/paint_0.csv", "-o", "X.json"]),
            &["X.json (the sidecar of -o)", "X.json (-o)"],
            "paint/paint_0.csv",
        ),
        (
            owned(&[
                "generalize",
                "paint/paint_0.csv",
                "paint/paint_1.csv",
                "-o",
                "paint/paint_1.csv",
            ]),
            &["paint/paint_1.csv (-o)", "(a demonstration)"],
            "paint/paint_1.csv",
        ),
        (
            owned(&[
                "execute",
                "--scene",
                "teo-paint",
                "--library",
                "lib.json",
                "--sequence",
                "1",
                "--joints",
                "lib.json",
            ]),
            &["lib.json (--joints)", "lib.json (--library)"],
            "lib.json",
        ),
        (
            owned(&[
                "primitives",
                "guided.csv",
                "--count",
                "5",
                "-o",
                "guided.csv",
            ]),
            &["guided.csv (-o)", "(the guided trajectory)"],
            "guided.csv",
        ),
        (
            owned(&["robot", "fk", "guided.csv", "-o", "guided.csv"]),
            &["guided.csv (-o)", "(the configurations)"],
            "guided.csv",
        ),
        (
            owned(&[
                "scene",
                "show",
                "teo-paint",
                "--library",
                "lib.json",
                "--sequence",
                "1",
                "-o",
                "lib.json",
            ]),
            &["lib.json (-o)", "(--library)"],
            "lib.json",
        ),
        (
            owned(&["guide", "simulate", "-o", "g.csv", "--plot", "g.csv"]),
            &["g.csv (--plot)", "g.csv (-o)"],
            "guided.csv",
        ),
    ];
    for (args, needles, input) in cases {
        let before = std::fs::read(d.join(input)).unwrap();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = cgda(&args, d);
        assert_bad_input(&o, needles, &d.join("sol.json"));
        assert!(!d.join("X.json").exists() && !d.join("g.csv").exists());
        assert_eq!(std::fs::read(d.join(input)).unwrap(), before, "{args:?}");
    }

    // A task file and the scene file it names are inputs too.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = std::fs::read_to_string(root.join("scenes/teo-paint.toml")).unwrap();
    std::fs::write(d.join("my-scene.toml"), &scene).unwrap();
    let task = std::fs::read_to_string(root.join("tasks/teo-paint.toml"))
        .unwrap()
        .replace("scene = \"teo-paint\"", "scene = \"my-scene.toml\"");
    std::fs::write(d.join("my-task.toml"), &task).unwrap();
    for (output, role) in [
        ("my-task.toml", "(--task)"),
        ("my-scene.toml", "(the task's scene)"),
    ] {
        let o = cgda(
            &[
                "search",
                "--task",
                "my-task.toml",
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "-o",
                output,
            ],
            d,
        );
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(role), "{}", stderr(&o));
        assert_eq!(
            std::fs::read_to_string(d.join("my-task.toml")).unwrap(),
            task
        );
        assert_eq!(
            std::fs::read_to_string(d.join("my-scene.toml")).unwrap(),
            scene
        );
    }
}

#[test]
fn exit_status_is_documented_and_threads_are_bounded() {
    let dir = pipeline_dir();
    let d = dir.path();
    let help = stdout(&cgda(&["--help"], d));
    for needle in [
        "Exit status",
        "0 success",
        "--require-all",
        "2 bad input",
        "130",
    ] {
        assert!(help.contains(needle), "`{needle}` not in --help:\n{help}");
    }
    let out = d.join("sol.json");
    let search = |extra: &[&str]| {
        let mut args = vec![
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "--depth",
            "2",
            "-o",
            "sol.json",
        ];
        args.extend_from_slice(extra);
        cgda(&args, d)
    };
    assert_bad_input(
        &search(&["--threads", "0"]),
        &["--threads", "1..=1024"],
        &out,
    );
    assert_bad_input(
        &search(&["--threads", "100000"]),
        &["--threads", "1..=1024"],
        &out,
    );
    let o = search(&["--threads", "1", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(&out).unwrap();

    // The operating system's message once, not once per layer.
    let o = search(&["--plot", "nodir/p.svg"]);
    assert_bad_input(&o, &["nodir/p.svg"], &out);
    assert_eq!(stderr(&o).matches("os error").count(), 1, "{}", stderr(&o));
    let o = cgda(&["robot", "fk", "missing.csv", "-o", "p.csv"], d);
    assert_bad_input(&o, &["missing.csv"], &d.join("p.csv"));
    assert_eq!(stderr(&o).matches("os error").count(), 1, "{}", stderr(&o));
}

#[cfg(unix)]
#[test]
fn ctrl_c_exits_130_and_writes_nothing() {
    let dir = pipeline_dir();
    let d = dir.path();
    // Unmeetable targets (unsnapped, ε tiny) at depth 6: every point walks
    // its whole tree, far longer than the wait below.
    let child = Command::new(env!("CARGO_BIN_EXE_cgda"))
        .args([
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "--no-snap",
            "--epsilon",
            "1e-9",
            "--depth",
            "6",
            "-o",
            "sol.json",
            "--joints",
            "j.csv",
        ])
        .current_dir(d)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(2));
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "stderr: {}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    assert!(!d.join("sol.json").exists() && !d.join("j.csv").exists());
}

#[test]
fn a_time_limit_that_cuts_points_short_is_recorded_as_not_deterministic() {
    let dir = pipeline_dir();
    let d = dir.path();
    let help = stdout(&cgda(&["search", "--help"], d));
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        help.contains("The one option whose results depend on timing"),
        "{help}"
    );
    let run = |extra: &[&str]| {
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
        let o = cgda(&args, d);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(d.join("sol.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        (o, json)
    };
    let (_, json) = run(&["--depth", "2"]);
    assert_eq!(json["parameters"]["deterministic"], true);
    // A generous limit that never runs out changes nothing.
    let (_, json) = run(&["--depth", "2", "--time-limit", "1000"]);
    assert_eq!(json["parameters"]["deterministic"], true);
    // Unmeetable targets walk whole trees of 12^5 leaves; a microsecond cuts
    // them short.
    let (o, json) = run(&[
        "--depth",
        "5",
        "--no-snap",
        "--epsilon",
        "1e-9",
        "--time-limit",
        "1e-6",
    ]);
    assert_eq!(json["parameters"]["deterministic"], false);
    assert!(
        json["points"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["time_limited"] == true)
    );
    assert!(stdout(&o).contains("depends on timing"), "{}", stdout(&o));
}
