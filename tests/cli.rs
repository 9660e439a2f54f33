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

#[test]
fn robot_info_lists_teo_joints_with_limits() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(&["robot", "info"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for name in [
        "FrontalRightShoulder",
        "FrontalRightElbow",
        "FrontalRightWrist",
        "-99.6000",
        "30.0 deg/s",
    ] {
        assert!(out.contains(name), "{name} missing:\n{out}");
    }
}

#[test]
fn robot_info_reads_a_urdf_with_transmissions_and_missing_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ur5.urdf");
    let o = cgda(
        &[
            "robot",
            "info",
            "--robot",
            urdf.to_str().unwrap(),
            "--tip",
            "tool0",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("shoulder_pan_joint"));
    assert!(stdout(&o).contains("6 moving joints"));
}

#[test]
fn robot_fk_writes_poses_with_time() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("q.csv"),
        "t,FrontalRightShoulder,FrontalRightElbow\n0,0,0\n0.02,-0.5,-1.0\n",
    )
    .unwrap();
    let o = cgda(&["robot", "fk", "q.csv", "-o", "poses.csv"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("poses.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,z,qx,qy,qz,qw"));
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // Arm hanging down: hand at (0, -0.338, 0), identity orientation.
    assert!(
        (first[2] + 0.338).abs() < 1e-12 && first[3].abs() < 1e-12,
        "{first:?}"
    );
    assert!((first[7] - 1.0).abs() < 1e-12);
    assert_eq!(lines.count(), 1);
}

#[test]
fn robot_fk_without_time_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("q.csv"),
        "FrontalRightElbow\n0.1\n0.2\n0.3\n",
    )
    .unwrap();
    let o = cgda(
        &["robot", "fk", "q.csv", "-o", "p.csv", "--tool", "0,0,-0.2"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    assert!(text.starts_with("x,y,z,qx,qy,qz,qw\n"));
    assert_eq!(text.lines().count(), 4);
}

#[test]
fn robot_fk_bad_inputs_exit_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let cases: &[(&str, &[&str])] = &[
        ("", &["empty"]),
        ("t,FrontalRightElbow\n", &["only a header"]),
        ("t,FrontalRightElbow\n0,1\n1,2,3\n", &["line 3", "3 fields"]),
        (
            "t,FrontalRightElbow\n0,abc\n",
            &["line 2", "`abc` is not a number"],
        ),
        ("t,FrontalRightElbow\n0,NaN\n", &["line 2", "not finite"]),
        (
            "t,FrontalRightElbow\n0,0\n0,1\n",
            &["line 3", "strictly increasing"],
        ),
        (
            "t,FrontalRightElbow,FrontalRightElbow\n0,0,0\n",
            &["more than once"],
        ),
        ("t,Elbow\n0,0\n", &["no joint `Elbow`", "FrontalRightElbow"]),
    ];
    for (text, needles) in cases {
        std::fs::write(dir.path().join("in.csv"), text).unwrap();
        let o = cgda(&["robot", "fk", "in.csv", "-o", "out.csv"], dir.path());
        assert_bad_input(&o, needles, &out);
        assert!(
            stderr(&o).contains("in.csv"),
            "file not named: {}",
            stderr(&o)
        );
    }
}

#[test]
fn bad_urdf_and_links_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.urdf"),
        "<robot name=\"x\"><link name=\"a\">",
    )
    .unwrap();
    let o = cgda(&["robot", "info", "--robot", "bad.urdf"], dir.path());
    assert_bad_input(
        &o,
        &["bad.urdf", "not a valid URDF"],
        &dir.path().join("none"),
    );
    let o = cgda(&["robot", "info", "--tip", "nowhere"], dir.path());
    assert_bad_input(&o, &["no link `nowhere`"], &dir.path().join("none"));
    let o = cgda(&["robot", "info", "--robot", "missing.urdf"], dir.path());
    assert_bad_input(&o, &["missing.urdf"], &dir.path().join("none"));
    let o = cgda(&["robot", "info", "--tool", "1,2"], dir.path());
    assert_bad_input(&o, &["x,y,z"], &dir.path().join("none"));
}

#[test]
fn demos_then_generalize_writes_trajectory_sidecar_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(
        &["demos", "clean", "--repetitions", "3", "-o", "demos"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cgda(
        &[
            "generalize",
            "demos/clean_0.csv",
            "demos/clean_1.csv",
            "demos/clean_2.csv",
            "--columns",
            "x_mm,2",
            "-o",
            "action.csv",
            "--plot",
            "action.svg",
            "--samples",
            "50",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("action.csv")).unwrap();
    assert!(csv.starts_with("t,x_mm,z_mm\n"), "{csv}");
    assert_eq!(csv.lines().count(), 51);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("action.json")).unwrap())
            .unwrap();
    assert_eq!(json["format"], 1);
    assert_eq!(json["features"], serde_json::json!(["x_mm", "z_mm"]));
    assert!(json["intervals"].as_u64().unwrap() >= 8);
    let svg = std::fs::read_to_string(dir.path().join("action.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("x (mm)"));
    let o = cgda(&["demos", "paint", "-o", "paint"], dir.path());
    assert!(o.status.success());
    assert!(stdout(&o).starts_with("4 repetitions"), "{}", stdout(&o));
}

#[test]
fn generalize_bad_inputs_exit_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    write("good.csv", "t,x_mm\n0,1\n0.5,2\n1,3\n1.5,4\n2,5\n");
    write("single.csv", "t,x_mm\n0,1\n");
    write("other.csv", "t,y_mm\n0,1\n1,2\n2,3\n");
    write("sparse.csv", "t,x_mm\n0,1\n10,2\n");
    write("flat.csv", "t,x_mm\n3,1\n3,1\n");
    let out = dir.path().join("action.csv");
    let cases: &[(&[&str], &[&str])] = &[
        (&["single.csv"], &["single.csv", "at least 2 samples"]),
        (&["good.csv", "other.csv"], &["other.csv", "y_mm", "x_mm"]),
        (&["sparse.csv"], &["interval 1", "--interval"]),
        (
            &["flat.csv"],
            &["flat.csv", "line 3", "strictly increasing"],
        ),
        (&["good.csv", "--interval", "0"], &["--interval"]),
        (&["good.csv", "--columns", "z"], &["no column `z`"]),
    ];
    for (args, needles) in cases {
        let mut all = vec!["generalize"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", "action.csv", "--plot", "action.svg"]);
        let o = cgda(&all, dir.path());
        assert_bad_input(&o, needles, &out);
        assert!(
            !dir.path().join("action.json").exists() && !dir.path().join("action.svg").exists()
        );
    }
    let o = cgda(&["generalize", "-o", "action.csv"], dir.path());
    assert_bad_input(&o, &["DEMOS"], &out);
}

#[test]
fn guide_then_primitives_by_count_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(
        &[
            "guide",
            "simulate",
            "-o",
            "guided.csv",
            "--plot",
            "guided.svg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "12",
            "-o",
            "lib.json",
            "--plot",
            "lib.svg",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("94 segments"), "{}", stdout(&o));
    let lib: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("lib.json")).unwrap())
            .unwrap();
    assert_eq!(lib["format"], 1);
    assert_eq!(lib["primitives"].as_array().unwrap().len(), 12);
    assert_eq!(
        lib["primitives"][0]["samples"].as_array().unwrap().len(),
        26
    );
    assert!(
        std::fs::read_to_string(dir.path().join("lib.svg"))
            .unwrap()
            .contains("<svg")
    );
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--sweep",
            "--tau",
            "1",
            "-o",
            "sweep.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let sweep = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    assert!(sweep.starts_with("xi_rad,primitives\n"));
    assert!(sweep.lines().nth(1).unwrap().ends_with(",47.0"), "{sweep}");
}

#[test]
fn primitives_bad_inputs_exit_2_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    let rows = (0..=20).fold(String::new(), |mut s, i| {
        let _ = writeln!(s, "{},{}", f64::from(i) * 0.02, -0.01 * f64::from(i));
        s
    });
    write("short.csv", &format!("t,FrontalRightElbow\n{rows}"));
    write("other.csv", &format!("t,Knee\n{rows}"));
    write("far.csv", "t,FrontalRightElbow\n0,0\n0.5,-2.5\n1,0\n");
    write("nan.csv", "t,FrontalRightElbow\n0,0\n0.5,nan\n1,0\n");
    let out = dir.path().join("lib.json");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["short.csv", "--xi", "1"],
            &["short.csv", "shorter than one segment"],
        ),
        (&["other.csv", "--xi", "1"], &["no joint `Knee`"]),
        (&["short.csv", "--tau", "0", "--xi", "1"], &["--tau"]),
        (&["short.csv", "--tau", "-1", "--xi", "1"], &["--tau"]),
        (&["short.csv", "--tau", "0.1", "--xi", "0"], &["--xi"]),
        (&["short.csv", "--tau", "0.1", "--xi", "-1"], &["--xi"]),
        (
            &["far.csv", "--tau", "0.5", "--xi", "1"],
            &["far.csv", "outside its limits", "--allow-out-of-limits"],
        ),
        (
            &["nan.csv", "--xi", "1"],
            &["nan.csv", "line 3", "not finite"],
        ),
    ];
    for (args, needles) in cases {
        let mut all = vec!["primitives"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", "lib.json"]);
        assert_bad_input(&cgda(&all, dir.path()), needles, &out);
    }
    let o = cgda(
        &[
            "primitives",
            "far.csv",
            "--tau",
            "0.5",
            "--xi",
            "1",
            "--allow-out-of-limits",
            "-o",
            "lib.json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning"), "{}", stderr(&o));
}

mod embedded_tasks {
    //! The reference experiments with the default synthetic data, every
    //! setting read from the embedded task files.
    use std::sync::atomic::AtomicBool;

    use cgda::execute::Motions;
    use cgda::guide::simulate;
    use cgda::primitives::{library, segment, xi_for_count};
    use cgda::search::{self, Incremental, Naive, Options, Outcome, Silent, Strategy};
    use cgda::task::{Instance, SceneProblem, Task};

    fn task(name: &str) -> Instance {
        Task::load(name).unwrap().instance().unwrap()
    }

    /// The task's library at `count` primitives (τ from the task).
    fn motions(t: &Instance, count: usize) -> Motions {
        let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene)).unwrap();
        let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
        let choice = xi_for_count(&segments, count).unwrap();
        assert!(choice.exact);
        Motions::bind(
            &t.scene,
            &library(&segments, choice.xi, "guided").unwrap(),
            "library",
        )
        .unwrap()
    }

    fn solve<S: Strategy>(t: &Instance, m: &Motions, depth: usize, engine: &S) -> Outcome {
        let problem = SceneProblem::new(&t.scene, m, &t.points);
        let options = Options {
            depth,
            ..t.task.search_options()
        };
        search::search(engine, &problem, &options, &Silent, &AtomicBool::new(false)).unwrap()
    }

    /// A regression test on the default seed (chosen, not typical: see
    /// `guide::DEFAULT_SEED`), at the task's own settings.
    #[test]
    fn default_seed_regression_paint_meets_all_16_points_with_15_primitives_at_depth_3() {
        let t = task("teo-paint");
        assert_eq!(t.points.values.len(), 16);
        let (count, depth) = (t.task.primitives.count, t.task.search.depth);
        assert_eq!((count, depth), (15, 3));
        let m = motions(&t, count);
        let out = solve(&t, &m, depth, &Incremental);
        let met = out.steps.iter().filter(|s| s.met).count();
        assert_eq!(
            met,
            16,
            "{:?}",
            out.steps.iter().map(|s| s.cost).collect::<Vec<_>>()
        );
        assert!(out.steps.iter().all(|s| s.cost.unwrap() < 0.1));
        // The engines agree on the whole search, sequence and costs.
        let naive = solve(&t, &m, depth, &Naive);
        assert_eq!(naive, out);
    }

    /// A regression test on the default seed, at the task's own settings.
    #[test]
    fn default_seed_regression_clean_meets_all_points_with_20_primitives_at_depth_4() {
        let t = task("teo-clean");
        let (count, depth) = (t.task.primitives.count, t.task.search.depth);
        assert_eq!((count, depth), (20, 4));
        let m = motions(&t, count);
        let out = solve(&t, &m, depth, &Incremental);
        let costs: Vec<f64> = out.steps.iter().map(|s| s.cost.unwrap()).collect();
        assert!(costs.iter().all(|c| *c < 20.0), "{costs:?}");
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let t = task("teo-clean");
        let m = motions(&t, 15);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| solve(&t, &m, 3, &Incremental))
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert_eq!(one, run(3));
        assert_eq!(one, solve(&t, &m, 3, &Naive));
    }
}

/// A directory with a guided trajectory, a 12-primitive library, and the
/// paint demonstrations generalized.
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
        "12",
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
    assert_eq!(sol["format"], 1);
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

#[test]
fn quick_demo_writes_the_report_and_meets_both_tasks() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(&["demo", "--quick", "-o", "out"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("| task"), "table printed");
    let out = dir.path().join("out");
    let svgs = [
        "generalize_clean.svg",
        "generalize_paint.svg",
        "guided.svg",
        "sweep.svg",
        "comparison.svg",
        "primitives.svg",
        "clean.svg",
        "paint.svg",
        "wall.svg",
    ];
    for name in svgs
        .iter()
        .chain(&["results.csv", "report.md", "report.html"])
    {
        let len = std::fs::metadata(out.join(name)).map_or(0, |m| m.len());
        assert!(len > 0, "{name} missing or empty");
    }
    for name in svgs {
        let svg = std::fs::read_to_string(out.join(name)).unwrap();
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{name} is not XML: {e}"));
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(
        html.matches("<svg").count(),
        svgs.len(),
        "every figure inline"
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "task,tau_s,xi_rad,primitives,depth,points_met,points,max_cost,mean_cost,cost_unit,nodes,seconds"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let all_met = |task: &str| rows.iter().any(|r| r[0] == task && r[5] == r[6]);
    assert!(all_met("clean"), "a clean run meets every point:\n{csv}");
    assert!(all_met("paint"), "a paint run meets every point:\n{csv}");
}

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
