//! `cgda recognize`: scores, JSON, leave-one-out, and bad input.

use super::{assert_bad_input, cgda, stderr, stdout};

/// A directory with the clean and paint demonstrations and their
/// generalizations (`gclean.csv`, `gpaint.csv`).
fn actions_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    run(&["demos", "clean", "-o", "clean"]);
    run(&["demos", "paint", "-o", "paint"]);
    let mut clean = vec!["generalize"];
    let files: Vec<String> = (0..7).map(|i| format!("clean/clean_{i}.csv")).collect();
    clean.extend(files.iter().map(String::as_str));
    clean.extend(["-o", "gclean.csv"]);
    run(&clean);
    let mut paint = vec!["generalize"];
    let files: Vec<String> = (0..4).map(|i| format!("paint/paint_{i}.csv")).collect();
    paint.extend(files.iter().map(String::as_str));
    paint.extend(["-o", "gpaint.csv"]);
    run(&paint);
    dir
}

#[test]
fn scores_a_query_against_the_actions_it_shares_features_with() {
    let dir = actions_dir();
    let o = cgda(
        &[
            "recognize",
            "clean/clean_0.csv",
            "paint/paint_1.csv",
            "--action",
            "clean=gclean.csv",
            "--action",
            "paint=gpaint.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(text.matches("best match: clean").count(), 1, "{text}");
    assert_eq!(text.matches("best match: paint").count(), 1, "{text}");
    assert!(text.contains("the query lacks painted_pct"), "{text}");
    assert!(
        text.contains("mm ") && text.contains("(x_mm,y_mm,z_mm)"),
        "{text}"
    );

    let o = cgda(
        &[
            "recognize",
            "clean/clean_3.csv",
            "--action",
            "clean=gclean.csv",
            "--action",
            "paint=gpaint.csv",
            "--json",
            "--window",
            "0.1",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let q = &json["queries"][0];
    assert_eq!(q["best"], "clean");
    assert_eq!(q["scores"].as_array().unwrap().len(), 1);
    assert!(q["scores"][0]["score"].as_f64().unwrap() > 0.0);
    assert_eq!(q["skipped"][0]["missing"][0], "painted_pct");
    assert_eq!(json["settings"]["window"], 0.1);
    assert_eq!(json["scales"][0]["group"], "mm");
}

#[test]
fn leave_one_out_prints_the_confusion_matrix() {
    let dir = actions_dir();
    let o = cgda(
        &["recognize", "--leave-one-out", "clean", "paint"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("correct: 11/11"), "{text}");
    assert!(text.contains("clean: x_mm,y_mm,z_mm"), "{text}");
    let o = cgda(
        &["recognize", "--leave-one-out", "clean", "paint", "--json"],
        dir.path(),
    );
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["confusion"], serde_json::json!([[7, 0], [0, 4]]));
    assert_eq!(json["trials"].as_array().unwrap().len(), 11);
}

#[test]
fn bad_input_exits_2_naming_the_problem() {
    let dir = actions_dir();
    let never = dir.path().join("never-written");
    let cases: &[(&[&str], &[&str])] = &[
        (&["clean/clean_0.csv"], &["no action to compare with"]),
        (
            &["clean/clean_0.csv", "--action", "gclean"],
            &["NAME=FILE", "--action gclean"],
        ),
        (
            &["clean/clean_0.csv", "--action", "clean=missing.csv"],
            &["--action clean=missing.csv", "missing.csv"],
        ),
        (
            &["clean/clean_0.csv", "--action", "paint=gpaint.csv"],
            &["clean/clean_0.csv", "paint: painted_pct"],
        ),
        (
            &[
                "clean/clean_0.csv",
                "--action",
                "clean=gclean.csv",
                "--window",
                "2",
            ],
            &["--window"],
        ),
        (
            &[
                "clean/clean_0.csv",
                "--action",
                "clean=gclean.csv",
                "--samples",
                "1",
            ],
            &["--samples"],
        ),
        (
            &[
                "clean/clean_0.csv",
                "--action",
                "clean=gclean.csv",
                "--scaling",
                "z",
            ],
            &["--scaling", "unit, feature, raw"],
        ),
        (
            &["--leave-one-out", "clean/clean_0.csv"],
            &["clean/clean_0.csv", "directories"],
        ),
        (
            &["--leave-one-out", "clean", "--interval", "0"],
            &["--interval"],
        ),
    ];
    for (args, needles) in cases {
        let mut all = vec!["recognize"];
        all.extend(*args);
        assert_bad_input(&cgda(&all, dir.path()), needles, &never);
    }
}
