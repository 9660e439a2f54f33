//! The paint search's motion against the wall, re-checked by forward
//! kinematics independently of the obstacle check.

use super::{cgda, pipeline_dir, stderr};

use cgda::robot::kinematics::joint_points;
use cgda::scene::Scene;
use cgda::series::parse_table;

#[test]
fn no_sample_of_the_paint_joints_goes_past_the_wall_face_by_more_than_the_margin() {
    let dir = pipeline_dir();
    let o = cgda(
        &[
            "search",
            "--task",
            "teo-paint",
            "--library",
            "lib.json",
            "--reference",
            "paint.csv",
            "-o",
            "sol.json",
            "--joints",
            "joints.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let scene = Scene::load("teo-paint").unwrap();
    let text = std::fs::read_to_string(dir.path().join("joints.csv")).unwrap();
    let table = parse_table(&text, "joints.csv").unwrap();
    let columns: Vec<usize> = scene
        .chain
        .joint_names()
        .map(|j| table.position(j).unwrap())
        .collect();
    // The wall: face x = 0.6 facing the robot, cells over y ∈ [−0.9, −0.1],
    // z ∈ [0.22, 1.02]; links 4 cm capsules, the hand (to the tool point)
    // a line; 5 mm margin.
    let (face, margin, link) = (0.6, 0.005, 0.04);
    let mut deepest = f64::NEG_INFINITY;
    for i in 0..table.len() {
        let q: Vec<f64> = columns.iter().map(|&c| table.row(i)[c]).collect();
        let points = joint_points(&scene.chain, &q);
        let last = points.len() - 1;
        for (s, w) in points.windows(2).enumerate() {
            let radius = if s + 1 == last { 0.0 } else { link };
            for k in 0..=20 {
                let t = f64::from(k) / 20.0;
                let p: Vec<f64> = (0..3).map(|j| w[0][j] + t * (w[1][j] - w[0][j])).collect();
                let over = (-0.9 - radius..=-0.1 + radius).contains(&p[1])
                    && (0.22 - radius..=1.02 + radius).contains(&p[2]);
                if over {
                    deepest = deepest.max(p[0] + radius - face);
                }
            }
        }
    }
    assert!(
        deepest <= margin + 1e-9,
        "a part is {deepest} m past the face"
    );
}

#[test]
fn clean_search_reports_each_points_corridor_error_and_paint_none() {
    let dir = pipeline_dir();
    let run = |args: &[&str]| {
        let o = cgda(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        String::from_utf8(o.stdout).unwrap()
    };
    run(&["demos", "clean", "-o", "clean"]);
    run(&[
        "generalize",
        "clean/clean_0.csv",
        "clean/clean_1.csv",
        "clean/clean_2.csv",
        "-o",
        "clean.csv",
    ]);
    let out = run(&[
        "search",
        "--task",
        "teo-clean",
        "--library",
        "lib.json",
        "--reference",
        "clean.csv",
        "--depth",
        "2",
        "-o",
        "clean.json",
        "--quiet",
    ]);
    assert!(out.contains("corridor (mm)"), "{out}");
    let solution: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("clean.json")).unwrap())
            .unwrap();
    let points = solution["points"].as_array().unwrap();
    assert!(!points.is_empty());
    for p in points {
        let c = p["corridor_mm"].as_f64().unwrap();
        assert!(c >= 0.0 && c.is_finite(), "{p}");
    }
    let out = run(&[
        "search",
        "--task",
        "teo-paint",
        "--library",
        "lib.json",
        "--reference",
        "paint.csv",
        "--depth",
        "1",
        "-o",
        "paint.json",
        "--quiet",
    ]);
    assert!(!out.contains("corridor"), "{out}");
    let text = std::fs::read_to_string(dir.path().join("paint.json")).unwrap();
    assert!(!text.contains("corridor_mm"));
}

#[test]
fn corridor_flag_refuses_points_met_off_the_reference_and_is_recorded() {
    let dir = pipeline_dir();
    let run = |args: &[&str]| cgda(args, dir.path());
    for args in [
        &["demos", "clean", "-o", "clean"][..],
        &[
            "generalize",
            "clean/clean_0.csv",
            "clean/clean_1.csv",
            "clean/clean_2.csv",
            "-o",
            "clean.csv",
        ],
    ] {
        let o = run(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    let search = |corridor: Option<&str>, out: &str| {
        let mut args = vec![
            "search",
            "--task",
            "teo-clean",
            "--library",
            "lib.json",
            "--reference",
            "clean.csv",
            "--depth",
            "2",
            // The paper's search: this test is about the corridor, and
            // with time in the search this library meets no point on time.
            "--timing",
            "off",
            "-o",
            out,
            "--quiet",
        ];
        if let Some(c) = corridor {
            args.extend(["--corridor", c]);
        }
        let o = run(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let text = std::fs::read_to_string(dir.path().join(out)).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()
    };
    let free = search(None, "free.json");
    assert!(free["parameters"]["corridor_mm"].is_null());
    let worst_met = free["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["met"].as_bool().unwrap())
        .map(|p| p["corridor_mm"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(worst_met > 1.0, "{free}");
    // A corridor a little under the free search's worst met point.
    let limit = (worst_met * 0.9).to_string();
    let kept = search(Some(&limit), "kept.json");
    assert_eq!(
        kept["parameters"]["corridor_mm"].as_f64(),
        Some(worst_met * 0.9)
    );
    for p in kept["points"].as_array().unwrap() {
        if p["met"].as_bool().unwrap() {
            assert!(p["corridor_mm"].as_f64().unwrap() <= worst_met * 0.9, "{p}");
        }
    }
    assert_ne!(free["points"], kept["points"]);
    // No position feature (paint), or a limit that is not positive: bad
    // input, naming the flag.
    for (task, reference, value, needle) in [
        ("teo-paint", "paint.csv", "40", "no position feature"),
        ("teo-clean", "clean.csv", "0", "positive"),
    ] {
        let o = run(&[
            "search",
            "--task",
            task,
            "--library",
            "lib.json",
            "--reference",
            reference,
            "--depth",
            "1",
            "--corridor",
            value,
            "-o",
            "bad.json",
            "--quiet",
        ]);
        super::assert_bad_input(&o, &["--corridor", needle], &dir.path().join("bad.json"));
    }
}
