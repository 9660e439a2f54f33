//! `cgda demos`, `generalize`, `guide simulate` and `primitives`.

use super::*;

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
