//! What a new user tripped over (issue 30), each as it behaves now.

use std::fmt::Write as _;

use super::{cgda, pipeline_dir, stderr, stdout};

#[test]
fn primitives_with_a_task_takes_its_count_and_tau() {
    let dir = pipeline_dir();
    let d = dir.path();
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--task",
            "teo-paint",
            "-o",
            "t.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let task = cgda::task::Task::load("teo-paint").unwrap().primitives;
    assert!(
        stdout(&o).contains(&format!("{} primitives kept", task.count))
            && stdout(&o).contains(&format!("segments of {} s", task.tau_s)),
        "{}",
        stdout(&o)
    );
    // Without a task, what to give is said.
    let o = cgda(&["primitives", "guided.csv", "-o", "n.json"], d);
    super::assert_bad_input(
        &o,
        &["give --xi, --count, --sweep or a --task"],
        &d.join("n.json"),
    );
}

#[test]
fn primitives_warn_about_a_trajectory_that_hardly_moves() {
    let dir = pipeline_dir();
    let d = dir.path();
    // Radians read as degrees: every offset 57 times too small.
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--degrees",
            "--count",
            "5",
            "-o",
            "tiny.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("hardly moves")
            && stderr(&o).contains("--degrees given for a log in radians"),
        "{}",
        stderr(&o)
    );
    // The library of the real motion says nothing of the kind.
    let o = cgda(
        &[
            "primitives",
            "guided.csv",
            "--count",
            "5",
            "-o",
            "real.json",
        ],
        d,
    );
    assert!(
        o.status.success() && !stderr(&o).contains("hardly moves"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_tau_refused_at_a_measured_rate_names_the_rate_that_makes_it_whole() {
    let dir = pipeline_dir();
    let d = dir.path();
    // The guided trajectory on a clock 0.4 % slow: 49.8 Hz.
    let text = std::fs::read_to_string(d.join("guided.csv")).unwrap();
    let mut lines = text.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let (t, rest) = line.split_once(',').unwrap();
        let t: f64 = t.parse().unwrap();
        writeln!(out, "{},{rest}", t * 50.0 / 49.8).unwrap();
    }
    std::fs::write(d.join("slow.csv"), out).unwrap();
    let o = cgda(
        &["primitives", "slow.csv", "--count", "5", "-o", "s.json"],
        d,
    );
    super::assert_bad_input(
        &o,
        &["--tau", "not a whole number", "`--rate 50`"],
        &d.join("s.json"),
    );
    let o = cgda(
        &[
            "primitives",
            "slow.csv",
            "--count",
            "5",
            "--rate",
            "50",
            "-o",
            "s.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The first data row of a CSV in `dir`.
fn first_row(dir: &std::path::Path, file: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    text.lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn robot_ik_reads_a_quaternion_in_the_order_robot_fk_writes_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/ur5/ur5-paint-scene.toml"
    );
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ur5/ur5.urdf");
    let fk = |q: &str, out: &str| {
        let o = cgda(
            &[
                "robot", "fk", "--robot", urdf, "--tip", "tool0", q, "-o", out,
            ],
            d,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        first_row(d, out)
    };
    let ik = |orientation: &[&str], out: &str| {
        let mut args = vec![
            "robot",
            "ik",
            "--scene",
            scene,
            "--target",
            "0.45,0,0.45",
            "-o",
            out,
        ];
        args.extend_from_slice(orientation);
        let o = cgda(&args, d);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    // A pose, and fk's quaternion of it (columns x,y,z,qx,qy,qz,qw).
    ik(&["--rpy-deg", "0,90,0"], "a.csv");
    let pose = fk("a.csv", "pa.csv");
    let quat: Vec<String> = pose[3..7].iter().map(ToString::to_string).collect();
    // That quaternion, as written, asked of ik: the same orientation.
    ik(&["--quat", &quat.join(",")], "b.csv");
    let again = fk("b.csv", "pb.csv");
    let dot: f64 = pose[3..7]
        .iter()
        .zip(&again[3..7])
        .map(|(a, b)| a * b)
        .sum();
    assert!(dot.abs() > 1.0 - 1e-6, "{pose:?} vs {again:?}");
}

#[test]
fn primitives_pick_the_joint_columns_of_a_log_that_records_more() {
    let dir = pipeline_dir();
    let d = dir.path();
    // The guided trajectory with a column no joint has (a log's extra).
    let text = std::fs::read_to_string(d.join("guided.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let joints = header.split_once(',').unwrap().1.to_owned();
    let mut out = format!("{header},current_a\n");
    for line in lines {
        writeln!(out, "{line},0.5").unwrap();
    }
    std::fs::write(d.join("more.csv"), out).unwrap();
    let o = cgda(
        &["primitives", "more.csv", "--count", "5", "-o", "m.json"],
        d,
    );
    super::assert_bad_input(&o, &["current_a"], &d.join("m.json"));
    let o = cgda(
        &[
            "primitives",
            "more.csv",
            "--columns",
            &joints,
            "--count",
            "5",
            "-o",
            "m.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // The same primitives as from the joints alone.
    let o = cgda(
        &["primitives", "guided.csv", "--count", "5", "-o", "g.json"],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let primitives = |f: &str| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(f)).unwrap()).unwrap();
        v["primitives"].clone()
    };
    assert_eq!(primitives("m.json"), primitives("g.json"));
}
