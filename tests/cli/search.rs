//! `cgda scene`, `execute` and `search`.

use super::*;

#[test]
fn scene_show_check_execute_and_search_write_what_they_promise() {
    let dir = pipeline_dir();
    let o = cgda(&["scene", "check", "teo-paint", "--guided"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("16 of 16 targets reachable"),
        "{}",
        stdout(&o)
    );
    let o = cgda(
        &["scene", "show", "teo-clean", "-o", "clean.svg"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cgda(
        &[
            "scene",
            "show",
            "teo-paint",
            "--library",
            "lib.json",
            "--sequence",
            "0,1",
            "-o",
            "paint.svg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(dir.path().join("paint.svg"))
            .unwrap()
            .contains("hand path")
    );
    let o = cgda(
        &[
            "execute",
            "--scene",
            "teo-paint",
            "--library",
            "lib.json",
            "--sequence",
            "0,1,2",
            "-o",
            "f.csv",
            "--joints",
            "j.csv",
            "--plot",
            "f.svg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("painted_pct"), "{}", stdout(&o));
    let joints = std::fs::read_to_string(dir.path().join("j.csv")).unwrap();
    assert!(joints.starts_with("t,FrontalRightShoulder,SagittalRightShoulder,AxialRightShoulder,FrontalRightElbow,AxialRightWrist,FrontalRightWrist\n"));
    assert_eq!(joints.lines().count(), 2 + 3 * 25);
    let o = cgda(
        &[
            "search",
            "--scene",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "--points",
            "16",
            "--snap",
            "--epsilon",
            "0.1",
            "--depth",
            "2",
            "-o",
            "sol.json",
            "--joints",
            "sj.csv",
            "--features",
            "sf.csv",
            "--plot",
            "sol.svg",
            "--threads",
            "1",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let sol: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("sol.json")).unwrap())
            .unwrap();
    assert_eq!(sol["format"], 2);
    assert_eq!(sol["points"].as_array().unwrap().len(), 16);
    for key in [
        "index",
        "time_s",
        "target",
        "primitives",
        "depth",
        "cost",
        "met",
        "nodes",
    ] {
        assert!(sol["points"][0].get(key).is_some(), "point field {key}");
    }
    for key in [
        "nodes",
        "fk_samples",
        "seconds",
        "engine",
        "threads",
        "nodes_per_second",
    ] {
        assert!(sol["stats"].get(key).is_some(), "stats field {key}");
    }
    assert_eq!(sol["parameters"]["epsilon"], 0.1);
    for file in ["sj.csv", "sf.csv", "sol.svg"] {
        assert!(dir.path().join(file).exists(), "{file}");
    }
    // Unmet points are a result (exit 0) unless --require-all.
    let o = cgda(
        &[
            "search",
            "--scene",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "--points",
            "16",
            "--epsilon",
            "0.01",
            "--depth",
            "1",
            "-o",
            "sol2.json",
            "--require-all",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}

#[test]
fn search_takes_its_defaults_from_a_task_and_flags_override_them() {
    let dir = pipeline_dir();
    let solve = |extra: &[&str], out: &str| -> serde_json::Value {
        let mut args = vec![
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "-q",
            "-o",
            out,
        ];
        args.extend_from_slice(extra);
        let o = cgda(&args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str(&std::fs::read_to_string(dir.path().join(out)).unwrap()).unwrap()
    };
    let task = cgda::task::Task::load("teo-paint").unwrap();
    let sol = solve(&[], "task.json");
    let p = &sol["parameters"];
    assert_eq!(p["task"], "teo-paint");
    assert_eq!(p["scene"], task.scene.as_str());
    assert_eq!(p["epsilon"], task.search.epsilon);
    assert_eq!(p["depth"], task.search.depth);
    assert_eq!(p["points"], task.search.points.unwrap());
    assert_eq!(p["snap"], task.search.snap);
    let sol = solve(
        &[
            "--epsilon",
            "7",
            "--depth",
            "1",
            "--points",
            "4",
            "--no-snap",
        ],
        "override.json",
    );
    let p = &sol["parameters"];
    assert_eq!(
        (&p["epsilon"], &p["depth"], &p["points"], &p["snap"]),
        (&7.0.into(), &1.into(), &4.into(), &false.into())
    );
    // Pruning (on by default) changes the nodes evaluated, not the choice.
    let plain = solve(&["--no-prune", "--threads", "2"], "plain.json");
    let pruned = solve(&["--threads", "2"], "pruned.json");
    assert_eq!(
        (
            &plain["parameters"]["prune"],
            &pruned["parameters"]["prune"]
        ),
        (&false.into(), &true.into())
    );
    let choices =
        |s: &serde_json::Value| -> Vec<(serde_json::Value, serde_json::Value, serde_json::Value)> {
            s["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| (p["primitives"].clone(), p["cost"].clone(), p["met"].clone()))
                .collect()
        };
    assert_eq!(choices(&plain), choices(&pruned));
    assert!(
        pruned["stats"]["nodes"].as_u64() < plain["stats"]["nodes"].as_u64(),
        "{} vs {}",
        pruned["stats"]["nodes"],
        plain["stats"]["nodes"]
    );
    // Without a task, the scene, ε and depth are required.
    let o = cgda(
        &[
            "search",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "-o",
            "none.json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--scene"), "{}", stderr(&o));
    assert!(!dir.path().join("none.json").exists());
}

#[test]
fn scene_and_execute_bad_inputs_exit_2_without_output() {
    let dir = pipeline_dir();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    let head = "format = 1\n[robot]\npreset = \"teo\"\n";
    let wall = "[[features]]\nkind = \"paint\"\ncenter = [0.6, -0.5, 0.62]\nnormal = [-1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\ncolumns = 4\ncell = 0.2\n";
    write(
        "kind.toml",
        &format!("{head}[[features]]\nkind = \"colour\"\n"),
    );
    write("missing.toml", &format!("{head}{wall}rows = 4\n"));
    write(
        "zero.toml",
        &format!("{head}{wall}rows = 0\nradius = 0.12\n"),
    );
    write(
        "joint.toml",
        &format!("{head}[initial_deg]\nKnee = 10.0\n[[features]]\nkind = \"position\"\n"),
    );
    let lib = std::fs::read_to_string(dir.path().join("lib.json")).unwrap();
    write("other.json", &lib.replace("FrontalRightElbow", "LeftKnee"));
    let out = dir.path().join("out.csv");
    let cases: &[(&[&str], &[&str])] = &[
        (&["--scene", "kind.toml"], &["kind.toml", "colour"]),
        (&["--scene", "missing.toml"], &["missing.toml", "radius"]),
        (
            &["--scene", "zero.toml"],
            &["zero.toml", "at least one cell"],
        ),
        (&["--scene", "joint.toml"], &["joint.toml", "Knee"]),
        (
            &["--scene", "teo-paint", "--library", "other.json"],
            &["other.json", "LeftKnee"],
        ),
        (
            &["--scene", "teo-paint", "--sequence", "0,99"],
            &["99", "out of range"],
        ),
        (&["--scene", "teo-paint", "--sequence", ""], &["empty"]),
    ];
    for (args, needles) in cases {
        let mut all = vec!["execute"];
        all.extend_from_slice(args);
        if !args.contains(&"--library") {
            all.extend_from_slice(&["--library", "lib.json"]);
        }
        if !args.contains(&"--sequence") {
            all.extend_from_slice(&["--sequence", "0"]);
        }
        all.extend_from_slice(&["-o", "out.csv"]);
        assert_bad_input(&cgda(&all, dir.path()), needles, &out);
    }
}

#[test]
fn search_bad_inputs_exit_2_without_output() {
    let dir = pipeline_dir();
    std::fs::write(dir.path().join("wrong.csv"), "t,x_mm\n0,1\n1,2\n").unwrap();
    let lib = std::fs::read_to_string(dir.path().join("lib.json")).unwrap();
    let start = lib.find("\"primitives\": [").unwrap();
    std::fs::write(
        dir.path().join("empty.json"),
        format!("{}\"primitives\": []\n}}", &lib[..start]),
    )
    .unwrap();
    let out = dir.path().join("sol.json");
    let base = ["search", "--scene", "teo-paint", "-o", "sol.json"];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "--library",
                "lib.json",
                "--reference",
                "wrong.csv",
                "--epsilon",
                "0.1",
                "--depth",
                "2",
            ],
            &["wrong.csv", "painted_pct"],
        ),
        (
            &[
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "--epsilon",
                "0",
                "--depth",
                "2",
            ],
            &["--epsilon"],
        ),
        (
            &[
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "--epsilon",
                "-1",
                "--depth",
                "2",
            ],
            &["--epsilon"],
        ),
        (
            &[
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "--epsilon",
                "0.1",
                "--depth",
                "0",
            ],
            &["--depth"],
        ),
        (
            &[
                "--library",
                "empty.json",
                "--reference",
                "paint.csv",
                "--epsilon",
                "0.1",
                "--depth",
                "2",
            ],
            &["empty.json", "no primitives"],
        ),
        (
            &[
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "--epsilon",
                "0.1",
                "--depth",
                "2",
                "--points",
                "0",
            ],
            &["--points"],
        ),
        (
            &[
                "--library",
                "lib.json",
                "--reference",
                "paint.csv",
                "--epsilon",
                "0.1",
                "--depth",
                "8",
            ],
            &["nodes per point", "--max-nodes", "about"],
        ),
    ];
    for (args, needles) in cases {
        let mut all = base.to_vec();
        all.extend_from_slice(args);
        assert_bad_input(&cgda(&all, dir.path()), needles, &out);
    }
}

/// Beyond the paper: derived primitives in the library, and the look-ahead
/// engines on the command line (their search results are tested on toy
/// problems in the library and measured over seeds with `cgda sweep`).
#[test]
fn reversible_and_hold_primitives_and_the_look_ahead_engines() {
    let dir = pipeline_dir();
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "12",
            "--reversible",
            "--hold",
            "-o",
            "derived.json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("12 primitives kept") && stdout(&o).contains("25 in all"),
        "{}",
        stdout(&o)
    );
    let lib: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("derived.json")).unwrap())
            .unwrap();
    let p = lib["primitives"].as_array().unwrap();
    assert_eq!(p.len(), 25);
    assert!(p[..12].iter().all(|q| q.get("derived").is_none()));
    assert_eq!(p[12]["derived"]["kind"], "reversed");
    assert_eq!(p[12]["derived"]["of"], 0);
    assert_eq!(p[24]["derived"]["kind"], "hold");
    for (engine, flag, value) in [("pilot", "--candidates", "3"), ("beam", "--width", "2")] {
        let o = cgda(
            &[
                "search",
                "--task",
                "teo-paint",
                "--library",
                "derived.json",
                "--reference",
                "paint.csv",
                "--engine",
                engine,
                flag,
                value,
                "-q",
                "-o",
                "s.json",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{engine}: {}", stderr(&o));
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("s.json")).unwrap())
                .unwrap();
        let key = flag.trim_start_matches("--");
        assert_eq!(s["parameters"]["engine"], engine);
        assert_eq!(s["parameters"][key], value.parse::<u64>().unwrap());
    }
    // Out of range: refused before anything runs.
    let o = cgda(
        &[
            "search",
            "--task",
            "teo-paint",
            "--library",
            "derived.json",
            "--reference",
            "paint.csv",
            "--engine",
            "pilot",
            "--candidates",
            "0",
            "-o",
            "zero.json",
        ],
        dir.path(),
    );
    assert_bad_input(&o, &["--candidates", "0"], &dir.path().join("zero.json"));
}
