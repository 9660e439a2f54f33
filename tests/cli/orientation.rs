//! The orientation feature end to end, its bad specs and targets, and the
//! warnings `generalize` gives on clocks and orientation columns.

use super::{assert_bad_input, cgda, stderr, stdout};
use std::fmt::Write as _;
use std::path::Path;

/// `teo-clean` with the hand's orientation measured too.
fn orientation_scene(extra: &str) -> String {
    format!(
        "{}\n[[features]]\nkind = \"orientation\"\n{extra}",
        include_str!("../../scenes/teo-clean.toml")
    )
}

fn run_ok(args: &[&str], dir: &Path) -> String {
    let o = cgda(args, dir);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// A directory with `scene.toml` (see [`orientation_scene`]) and a library
/// of `count` primitives of its default guided trajectory, `lib.json`.
fn scene_with_library(extra: &str, count: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("scene.toml"), orientation_scene(extra)).unwrap();
    run_ok(
        &[
            "guide",
            "simulate",
            "--scene",
            "scene.toml",
            "-o",
            "guided.csv",
        ],
        d,
    );
    run_ok(
        &[
            "primitives",
            "guided.csv",
            "--scene",
            "scene.toml",
            "--count",
            count,
            "-o",
            "lib.json",
        ],
        d,
    );
    dir
}

/// A CSV's header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The rotation vector, degrees, of a unit quaternion `[x, y, z, w]`,
/// written out here independently of the library.
fn rotation_vector(q: [f64; 4]) -> [f64; 3] {
    let q = if q[3] < 0.0 { q.map(|c| -c) } else { q };
    let s = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    if s == 0.0 {
        return [0.0; 3];
    }
    let angle = 2.0 * s.atan2(q[3]);
    [q[0], q[1], q[2]].map(|c| (c / s * angle).to_degrees())
}

/// A one-seed regression test (guided seed 11, the default): TEO's clean
/// scene with position and orientation features. The features of an
/// executed sequence are FK's orientation at every sample; searching that
/// execution's own features meets every point at cost 0; and three
/// time-scaled copies of it, generalized, are met at all 10 points within
/// the clean task's ε = 20 (mm and degrees), pruned as unpruned.
#[test]
fn orientation_runs_end_to_end_one_seed_regression() {
    let dir = scene_with_library("", "20");
    let d = dir.path();
    let out = run_ok(
        &[
            "execute",
            "--scene",
            "scene.toml",
            "--library",
            "lib.json",
            "--sequence",
            "0,1,2,3,10,11,12,13,14,15",
            "-o",
            "run.csv",
            "--joints",
            "joints.csv",
        ],
        d,
    );
    assert!(out.contains("rx_deg = "), "{out}");
    let (header, rows) = read_csv(&d.join("run.csv"));
    assert_eq!(
        header,
        ["t", "x_mm", "y_mm", "z_mm", "rx_deg", "ry_deg", "rz_deg"]
    );
    // Every sample's rotation vector is its configuration's, from
    // `robot fk`'s quaternion (the last sample of each primitive included).
    run_ok(&["robot", "fk", "joints.csv", "-o", "fk.csv"], d);
    let (fk_header, fk) = read_csv(&d.join("fk.csv"));
    let col = |name: &str| fk_header.iter().position(|h| h == name).unwrap();
    let (qx, qw) = (col("qx"), col("qw"));
    assert_eq!((rows.len(), fk.len()), (251, 251));
    let mut turned = 0.0f64;
    for (row, pose) in rows.iter().zip(&fk) {
        let expected = rotation_vector([pose[qx], pose[qx + 1], pose[qx + 2], pose[qw]]);
        for k in 0..3 {
            assert!(
                (row[4 + k] - expected[k]).abs() < 1e-9,
                "{row:?} {expected:?}"
            );
            turned = turned.max((row[4 + k] - rows[0][4 + k]).abs());
        }
    }
    assert!(turned > 10.0, "the hand turns: {turned}°");

    // The execution's own features: met exactly.
    let out = run_ok(
        &[
            "search",
            "--scene",
            "scene.toml",
            "--library",
            "lib.json",
            "--reference",
            "run.csv",
            "--points",
            "10",
            "--depth",
            "1",
            "--epsilon",
            "5",
            // The paper's search: the execution's own features are met
            // exactly, but its primitives cannot be crossed at the
            // reference's pace (the run's clock is not the timing stage's).
            "--timing",
            "off",
            "-o",
            "own.json",
            "-q",
        ],
        d,
    );
    assert!(
        out.contains("10 of 10 points met; max cost 0.0000"),
        "{out}"
    );

    // Three repetitions at 0.9, 1 and 1.1 times its speed, generalized.
    let text = std::fs::read_to_string(d.join("run.csv")).unwrap();
    let mut reps = Vec::new();
    for (i, factor) in [0.9, 1.0, 1.1].iter().enumerate() {
        let mut lines = text.lines();
        let mut rep = format!("{}\n", lines.next().unwrap());
        for line in lines {
            let (t, rest) = line.split_once(',').unwrap();
            writeln!(rep, "{:?},{rest}", t.parse::<f64>().unwrap() * factor).unwrap();
        }
        let name = format!("rep{i}.csv");
        std::fs::write(d.join(&name), rep).unwrap();
        reps.push(name);
    }
    let mut args = vec!["generalize"];
    args.extend(reps.iter().map(String::as_str));
    args.extend(["--interval", "0.1", "-o", "reference.csv"]);
    let out = cgda(&args, d);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
    let search = |depth: &str, extra: &[&str], output: &str| {
        let mut args = vec![
            "search",
            "--scene",
            "scene.toml",
            "--library",
            "lib.json",
            "--reference",
            "reference.csv",
            "--points",
            "10",
            "--depth",
            depth,
            "--epsilon",
            "20",
            // The paper's search, as for the execution's own features.
            "--timing",
            "off",
            "-o",
            output,
            "-q",
        ];
        args.extend(extra);
        run_ok(&args, d)
    };
    for depth in ["2", "3"] {
        let out = search(depth, &[], "pruned.json");
        assert!(out.contains("10 of 10 points met"), "d = {depth}: {out}");
        search(depth, &["--no-prune"], "unpruned.json");
        let sequence = |file: &str| {
            let text = std::fs::read_to_string(d.join(file)).unwrap();
            let json: serde_json::Value = serde_json::from_str(&text).unwrap();
            (json["sequence"].clone(), json["met"].clone())
        };
        assert_eq!(sequence("pruned.json"), sequence("unpruned.json"));
        assert_eq!(sequence("pruned.json").1, 10);
    }
}

#[test]
fn bad_orientation_specs_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (extra, says) in [
        ("form = \"euler\"\n", "features[1]: form `euler` is not"),
        (
            "weight = 0.0\n",
            "features[1]: weight (0) must be a positive number",
        ),
        (
            "reference = [0.0, 0.0, 0.0, 0.0]\n",
            "features[1]: reference [0.0, 0.0, 0.0, 0.0]",
        ),
        (
            "reference = [0.0, 0.0, 1.0]\n",
            "features[1]: reference [0.0, 0.0, 1.0] must be a quaternion [x, y, z, w]",
        ),
        ("axes = [\"x\"]\n", "unknown field `axes`"),
    ] {
        std::fs::write(d.join("bad.toml"), orientation_scene(extra)).unwrap();
        let o = cgda(
            &[
                "execute",
                "--scene",
                "bad.toml",
                "--library",
                "lib.json",
                "--sequence",
                "0",
                "-o",
                "out.csv",
            ],
            d,
        );
        assert_bad_input(&o, &["bad.toml", says], &d.join("out.csv"));
    }
}

#[test]
fn quaternion_targets_of_opposite_signs_averaged_are_refused() {
    let dir = scene_with_library("form = \"quaternion\"\n", "5");
    let d = dir.path();
    // What averaging q and −q leaves: a quaternion of norm 0.1.
    std::fs::write(
        d.join("reference.csv"),
        "t,x_mm,y_mm,z_mm,qx,qy,qz,qw\n0,350,-350,350,0,0.05,0,0.05\n2,350,-350,350,0,0.06,0,0.08\n",
    )
    .unwrap();
    let o = cgda(
        &[
            "search",
            "--scene",
            "scene.toml",
            "--library",
            "lib.json",
            "--reference",
            "reference.csv",
            "--epsilon",
            "20",
            "--depth",
            "1",
            "-o",
            "sol.json",
        ],
        d,
    );
    assert_bad_input(
        &o,
        &[
            "reference.csv: point 1 (t = 1.000 s)",
            "features[1] (qx,qy,qz,qw)",
            "opposite signs",
        ],
        &d.join("sol.json"),
    );
}

/// YARP-like logs `<seq> <timestamp> <x>` of a ramp starting at `start`.
fn yarp_log(start: f64, slope: f64) -> String {
    let mut log = String::new();
    for i in 0..30 {
        writeln!(
            log,
            "{i} {:.3} {:.1}",
            start + f64::from(i) * 0.1,
            slope * f64::from(i)
        )
        .unwrap();
    }
    log
}

#[test]
fn generalize_warns_about_clocks_apart_but_not_on_synthetic_demos() {
    const T0: f64 = 1_700_000_000.0;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("rep0.log"), yarp_log(T0, 10.0)).unwrap();
    std::fs::write(d.join("rep1.log"), yarp_log(T0 + 10.0, 11.0)).unwrap();
    std::fs::write(d.join("rep2.log"), yarp_log(T0 + 20.0, 9.0)).unwrap();
    std::fs::write(d.join("late.log"), yarp_log(T0 + 20.0 + 5285.0, 10.5)).unwrap();
    let o = cgda(
        &[
            "generalize",
            "--names",
            "x_mm",
            "rep0.log",
            "rep1.log",
            "rep2.log",
            "late.log",
            "-o",
            "g.csv",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.matches("warning").count(), 1, "{err}");
    assert!(
        err.contains("warning: late.log: its clock is 5282 s away from the nearest other repetition, rep2.log (starts +5285 s from it)"),
        "{err}"
    );
    // Without the late one, nothing.
    let o = cgda(
        &[
            "generalize",
            "--names",
            "x_mm",
            "rep0.log",
            "rep1.log",
            "rep2.log",
            "-o",
            "g.csv",
        ],
        d,
    );
    assert!(
        o.status.success() && !stderr(&o).contains("warning"),
        "{}",
        stderr(&o)
    );
    // `cgda demos` outputs start at t = 0: their clocks are never compared.
    run_ok(&["demos", "clean", "-o", "demos"], d);
    let mut files: Vec<String> = std::fs::read_dir(d.join("demos"))
        .unwrap()
        .map(|e| format!("demos/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    files.sort();
    assert!(files.len() > 1);
    let mut args = vec!["generalize"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["-o", "clean.csv"]);
    let o = cgda(&args, d);
    assert!(
        o.status.success() && !stderr(&o).contains("warning"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn generalize_warns_where_a_rotation_vector_nears_180_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rep = |peak: f64| {
        let mut text = String::from("t,rx_deg,ry_deg,rz_deg\n");
        for i in 0..=10 {
            writeln!(
                text,
                "{:?},0,0,{:?}",
                f64::from(i) * 0.5,
                peak * f64::from(i) / 10.0
            )
            .unwrap();
        }
        text
    };
    std::fs::write(d.join("a.csv"), rep(175.0)).unwrap();
    std::fs::write(d.join("b.csv"), rep(160.0)).unwrap();
    let o = cgda(&["generalize", "a.csv", "b.csv", "-o", "g.csv"], d);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.matches("warning").count(), 1, "{err}");
    assert!(
        err.contains("warning: a.csv: the rotation vector (rx_deg, ry_deg, rz_deg) turns 175.0°")
            && err.contains("sample 11 (t = 5.000 s)"),
        "{err}"
    );
}
