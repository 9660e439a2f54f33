//! `cgda robot info|fk` and URDF loading.

use super::*;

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

/// The path of a file in `examples/ur5/`.
fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/ur5")
        .join(name)
        .display()
        .to_string()
}

/// The README's "Your own robot" walk-through, for both example tasks:
/// guide simulate --task, primitives, demos task, generalize, search.
/// Regression test of one seed each (the task's); it checks that every
/// stage runs and that the search meets points, not a success rate.
#[test]
fn the_example_robot_runs_both_tasks_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        stdout(&o)
    };
    for (task, count) in [("ur5-paint", "15"), ("ur5-clean", "20")] {
        let file = example(&format!("{task}.toml"));
        let out = run(&["guide", "simulate", "--task", &file, "-o", "guided.csv"]);
        assert!(out.contains("of 6 joints"), "{out}");
        run(&[
            "primitives",
            "guided.csv",
            "--task",
            &file,
            "--count",
            count,
            "-o",
            "lib.json",
        ]);
        run(&["demos", "task", &file, "-o", "demos"]);
        let demos: Vec<String> = std::fs::read_dir(dir.path().join("demos"))
            .unwrap()
            .map(|e| e.unwrap().path().display().to_string())
            .collect();
        let mut args = vec!["generalize"];
        args.extend(demos.iter().map(String::as_str));
        args.extend(["-o", "reference.csv"]);
        run(&args);
        let out = run(&[
            "search",
            "--task",
            &file,
            "--library",
            "lib.json",
            "--reference",
            "reference.csv",
            // The paper's search: this test is about another robot running
            // the pipeline; with time in the search it meets no point on
            // time with this library.
            "--timing",
            "off",
            "-q",
            "-o",
            "solution.json",
            "--joints",
            "joints.csv",
        ]);
        let solution: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("solution.json")).unwrap(),
        )
        .unwrap();
        let met = solution["met"].as_u64().unwrap();
        assert!(met >= 1, "{task}: no point met\n{out}");
        std::fs::remove_dir_all(dir.path().join("demos")).unwrap();
    }
}

#[test]
fn guide_simulate_from_a_task_is_teo_s_default_file() {
    let dir = tempfile::tempdir().unwrap();
    let plain = cgda(&["guide", "simulate", "-o", "a.csv"], dir.path());
    assert!(plain.status.success(), "{}", stderr(&plain));
    for (flag, name) in [
        ("--task", "teo-paint"),
        ("--task", "teo-clean"),
        ("--scene", "teo-paint"),
    ] {
        let o = cgda(
            &["guide", "simulate", flag, name, "-o", "b.csv"],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            std::fs::read(dir.path().join("a.csv")).unwrap(),
            std::fs::read(dir.path().join("b.csv")).unwrap(),
            "{flag} {name}"
        );
    }
    // Flags override: a narrower range and a slower cap change the file.
    let o = cgda(
        &[
            "guide",
            "simulate",
            "--task",
            "teo-paint",
            "--max-speed-deg",
            "10",
            "-o",
            "c.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(
        std::fs::read(dir.path().join("a.csv")).unwrap(),
        std::fs::read(dir.path().join("c.csv")).unwrap()
    );
    let o = cgda(
        &["guide", "simulate", "--center", "start", "-o", "d.csv"],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &["--center start", "--scene or --task"],
        &dir.path().join("d.csv"),
    );
}

#[test]
fn a_file_for_another_robot_names_the_chain_and_the_flags() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("ur5-paint.toml");
    let o = cgda(
        &["guide", "simulate", "--task", &file, "-o", "guided.csv"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cgda(
        &["primitives", "guided.csv", "--count", "5", "-o", "lib.json"],
        dir.path(),
    );
    assert_bad_input(
        &o,
        &[
            "no joint `shoulder_pan_joint`",
            "preset `teo`",
            "robot `teo_right_arm` from `world` to `right_wrist_frontal_link`",
            "--scene",
            "--task",
            "--robot",
        ],
        &dir.path().join("lib.json"),
    );
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--task",
            &file,
            "--count",
            "5",
            "-o",
            "lib.json",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn robot_ik_reaches_writes_a_configuration_fk_reads_and_reports_the_unreachable() {
    let dir = tempfile::tempdir().unwrap();
    let scene = example("ur5-paint-scene.toml");
    let o = cgda(
        &[
            "robot",
            "ik",
            "--scene",
            &scene,
            "--target",
            "0.45,0,0.45",
            "--rpy-deg",
            "0,90,0",
            "--toml",
            "-o",
            "q.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in [
        "reached",
        "residual: position",
        "[initial_deg]",
        "shoulder_pan_joint = ",
    ] {
        assert!(out.contains(needle), "{needle}: {out}");
    }
    let urdf = example("ur5.urdf");
    let o = cgda(
        &[
            "robot", "fk", "--robot", &urdf, "--tip", "tool0", "q.csv", "-o", "p.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let poses = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    let row: Vec<f64> = poses
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    for (got, want) in row[..3].iter().zip([0.45, 0.0, 0.45]) {
        assert!((got - want).abs() < 1e-4, "{poses}");
    }
    // Out of reach: exit 1, the distance said, nothing written.
    let o = cgda(
        &[
            "robot", "ik", "--scene", &scene, "--target", "3,0,0.5", "-o", "far.csv",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stdout(&o).contains("OUT OF REACH"), "{}", stdout(&o));
    assert!(stderr(&o).contains("mm from the target"), "{}", stderr(&o));
    assert!(!dir.path().join("far.csv").exists());
    // Deterministic: the same seed, the same answer.
    let a = cgda(
        &["robot", "ik", "--target", "0.4,-0.4,0.5", "--seed", "5"],
        dir.path(),
    );
    let b = cgda(
        &["robot", "ik", "--target", "0.4,-0.4,0.5", "--seed", "5"],
        dir.path(),
    );
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(stdout(&a), stdout(&b));
    let o = cgda(&["robot", "ik", "--target", "0.4,-0.4"], dir.path());
    assert_eq!(o.status.code(), Some(2));
}
