//! `cgda export` and `cgda replay`: the timed trajectory for robots and
//! browsers, checked against `cgda search --joints` and `cgda retime`.

use std::collections::BTreeMap;
use std::path::Path;

use yaml_rust2::{Yaml, YamlLoader};

use super::{assert_bad_input, cgda, pipeline_dir, stderr, stdout};

/// The header and rows of a CSV of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn field<'a>(y: &'a Yaml, name: &str) -> &'a Yaml {
    &y[name]
}

fn reals(y: &Yaml) -> Vec<f64> {
    y.as_vec()
        .unwrap()
        .iter()
        .map(|v| match v {
            Yaml::Real(t) => t.parse().unwrap(),
            other => panic!("not a float: {other:?}"),
        })
        .collect()
}

/// Every point of a JointTrajectory (parsed from YAML or JSON) is the row
/// of `joints.csv` at its time_from_start, to 1e-12.
fn matches_joints_csv(trajectory: &Yaml, header: &[String], rows: &[Vec<f64>], every: usize) {
    let dof = (header.len() - 1) / 3;
    let names: Vec<&str> = field(trajectory, "joint_names")
        .as_vec()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(names, header[1..=dof]);
    let points = field(trajectory, "points").as_vec().unwrap();
    assert_eq!(points.len(), (rows.len() - 1).div_ceil(every) + 1);
    for (k, p) in points.iter().enumerate() {
        let t = &p["time_from_start"];
        let (Yaml::Integer(sec), Yaml::Integer(nanosec)) = (&t["sec"], &t["nanosec"]) else {
            panic!("time_from_start is not two integers: {t:?}")
        };
        let time = *sec as f64 + *nanosec as f64 * 1e-9;
        let r = (k * every).min(rows.len() - 1);
        assert!((time - rows[r][0]).abs() < 1e-12, "point {k}: {time} s");
        for (name, range) in [
            ("positions", 1..=dof),
            ("velocities", dof + 1..=2 * dof),
            ("accelerations", 2 * dof + 1..=3 * dof),
        ] {
            let values = reals(&p[name]);
            assert_eq!(values.len(), dof);
            for (v, csv) in values.iter().zip(&rows[r][range.clone()]) {
                assert!((v - csv).abs() <= 1e-12, "point {k} {name}: {v} vs {csv}");
            }
        }
        assert!(p["effort"].as_vec().unwrap().is_empty());
    }
}

#[test]
fn export_writes_the_timed_trajectory_for_ros2_csv_mcap_bag_and_yarp() {
    let dir = super::solution_dir();
    let d = dir.path();
    let export = |to: &str, output: &str, extra: &[&str]| {
        let mut args = vec![
            "export",
            "--solution",
            "sol.json",
            "--library",
            "lib.json",
            "--to",
            to,
            "-o",
            output,
        ];
        args.extend_from_slice(extra);
        let o = cgda(&args, d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        o
    };

    // CSV: the very bytes of --joints, and of retime at another rate.
    export("csv", "export.csv", &[]);
    assert_eq!(
        std::fs::read(d.join("export.csv")).unwrap(),
        std::fs::read(d.join("joints.csv")).unwrap()
    );
    export("csv", "export100.csv", &["--rate", "100"]);
    let o = cgda(
        &[
            "retime",
            "--solution",
            "sol.json",
            "--library",
            "lib.json",
            "-o",
            "retime100.csv",
            "--rate",
            "100",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(d.join("export100.csv")).unwrap(),
        std::fs::read(d.join("retime100.csv")).unwrap()
    );

    // ROS 2 YAML goal: the send_goal line, and every point is joints.csv's.
    let (header, rows) = read_csv(&d.join("joints.csv"));
    let o = export(
        "ros2-yaml",
        "goal.yaml",
        &["--controller", "arm_controller"],
    );
    assert!(
        stdout(&o).contains(
            "ros2 action send_goal /arm_controller/follow_joint_trajectory \
             control_msgs/action/FollowJointTrajectory \"$(cat goal.yaml)\""
        ),
        "{}",
        stdout(&o)
    );
    // 801 points do not fit one shell argument: it says what to do.
    assert!(stderr(&o).contains("--every"), "{}", stderr(&o));
    let goal = YamlLoader::load_from_str(&std::fs::read_to_string(d.join("goal.yaml")).unwrap())
        .unwrap()
        .remove(0);
    matches_joints_csv(&goal["trajectory"], &header, &rows, 1);
    assert_eq!(
        goal["goal_time_tolerance"]["nanosec"].as_i64(),
        Some(500_000_000)
    );
    assert_eq!(
        goal["goal_tolerance"][0]["position"].as_f64(),
        Some(1f64.to_radians())
    );

    // ROS 2 JSON message, decimated: still joints.csv's rows, exact times.
    let o = export(
        "ros2-json",
        "trajectory.json",
        &["--message", "trajectory", "--every", "10"],
    );
    assert!(stdout(&o).contains("ros2 topic pub --once /joint_trajectory_controller/joint_trajectory trajectory_msgs/msg/JointTrajectory"));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.join("trajectory.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["header"]["frame_id"], "world");
    let trajectory = YamlLoader::load_from_str(&text).unwrap().remove(0);
    matches_joints_csv(&trajectory, &header, &rows, 10);

    // MCAP: the channels and a message per row.
    export("mcap", "run.mcap", &[]);
    let bytes = std::fs::read(d.join("run.mcap")).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut painted_at_end = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        if m.channel.topic == "/paint/cells" {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            painted_at_end = v["painted_count"].as_u64().unwrap();
        }
    }
    let solution: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("sol.json")).unwrap()).unwrap();
    let points = solution["points"].as_array().unwrap();
    let expected: BTreeMap<String, usize> = [
        ("/features", rows.len()),
        ("/joint_states", rows.len()),
        ("/paint/cells", rows.len()),
        ("/scene/targets", 1),
        ("/targets", points.len()),
        ("/tool_point", rows.len()),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_owned(), n))
    .collect();
    assert_eq!(counts, expected);
    let last_pct = points.last().unwrap()["achieved"][0].as_f64().unwrap();
    assert!(
        painted_at_end > 0,
        "the solution paints, so the check compares cells"
    );
    assert!((painted_at_end as f64 * 6.25 - last_pct).abs() < 1e-9);

    // The ROS 2 bag: CDR on ros2msg schemas, a message per row per topic
    // and the trajectory once (the library's tests decode every message;
    // .ci/run reads it with rosbags).
    let o = export("ros2-bag", "run_bag.mcap", &[]);
    assert!(
        stdout(&o).contains("ros2 bag play run_bag.mcap --topics /joint_trajectory --remap /joint_trajectory:=/joint_trajectory_controller/joint_trajectory"),
        "{}",
        stdout(&o)
    );
    let bytes = std::fs::read(d.join("run_bag.mcap")).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.channel.message_encoding, "cdr");
        assert_eq!(m.channel.schema.as_ref().unwrap().encoding, "ros2msg");
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
    }
    let expected: BTreeMap<String, usize> = [
        ("/features/painted_pct", rows.len()),
        ("/joint_states", rows.len()),
        ("/joint_trajectory", 1),
        ("/tool_point", rows.len()),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_owned(), n))
    .collect();
    assert_eq!(counts, expected);

    // YARP: a dumper folder that `cgda primitives` reads back, degrees.
    let o = export("yarp", "arm", &[]);
    assert!(
        stdout(&o).contains("/teo/rightArm/state:o"),
        "{}",
        stdout(&o)
    );
    let info = std::fs::read_to_string(d.join("arm/info.log")).unwrap();
    assert!(info.starts_with("Type: Bottle;\nStamp: tx;\n"), "{info}");
    export("yarp", "arm2", &["--port", "/cgda/rightArm/state:o"]);
    let info2 = std::fs::read_to_string(d.join("arm2/info.log")).unwrap();
    assert!(
        info2.ends_with("] /cgda/rightArm/state:o [connected]\n"),
        "{info2}"
    );
    let log = std::fs::read_to_string(d.join("arm/data.log")).unwrap();
    let dof = (header.len() - 1) / 3;
    assert_eq!(log.lines().count(), rows.len());
    for (line, row) in log.lines().zip(&rows) {
        let v: Vec<f64> = line.split(' ').map(|f| f.parse().unwrap()).collect();
        assert!((v[1] - row[0]).abs() <= 0.5e-6, "{line}");
        for (deg, rad) in v[2..].iter().zip(&row[1..=dof]) {
            assert!((deg.to_radians() - rad).abs() <= 1e-14, "{line}");
        }
    }
    let names = header[1..=dof].join(",");
    let o = cgda(
        &[
            "primitives",
            "arm/data.log",
            "--names",
            &names,
            "--degrees",
            "--tau",
            "0.5",
            "--count",
            "3",
            "-o",
            "from_yarp.json",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Read at the file's 50 Hz: as many whole 0.5 s segments as rows give.
    let segments = (rows.len() - 1) / 25;
    assert!(
        stdout(&o).starts_with(&format!("{segments} segments of 0.5 s")),
        "{}",
        stdout(&o)
    );
}

#[test]
fn replay_writes_a_page_and_says_what_it_shows_at_a_time() {
    let dir = pipeline_dir();
    let d = dir.path();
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
            "--features",
            "features.csv",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let replay = |extra: &[&str]| {
        let mut args = vec!["replay", "--solution", "sol.json", "--library", "lib.json"];
        args.extend_from_slice(extra);
        cgda(&args, d)
    };
    let o = replay(&["-o", "replay.html", "--state-at", "12.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = stdout(&o).lines().last().unwrap().to_owned();
    let state: serde_json::Value = serde_json::from_str(&line).unwrap();
    // 50 Hz shown at 25 frames per second: t = 12.5 s is frame 313, row 626.
    assert_eq!(state["frame"], 313);
    assert_eq!(state["time"], 12.52);
    let (_, features) = read_csv(&d.join("features.csv"));
    let painted = state["painted"].as_array().unwrap().len() as f64;
    assert!(
        painted > 0.0,
        "cells are painted by 12.5 s, so the check compares them"
    );
    assert!((painted * 6.25 - features[626][1]).abs() < 1e-9);
    let html = std::fs::read_to_string(d.join("replay.html")).unwrap();
    assert!(html.contains(r#"<div id="state""#));

    for (extra, needles) in [
        (&["--fps", "0"][..], &["--fps", "positive"][..]),
        (&["--state-at", "-1"][..], &["--state-at"][..]),
    ] {
        let mut args = vec!["-o", "bad.html"];
        args.extend_from_slice(extra);
        assert_bad_input(&replay(&args), needles, &d.join("bad.html"));
    }
    let o = replay(&["-o", "sol.json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("sol.json"), "{}", stderr(&o));
    let export = |extra: &[&str]| {
        let mut args = vec![
            "export",
            "--solution",
            "sol.json",
            "--library",
            "lib.json",
            "-o",
            "bad.yaml",
        ];
        args.extend_from_slice(extra);
        cgda(&args, d)
    };
    assert_bad_input(
        &export(&["--to", "ros2-yaml", "--every", "0"]),
        &["--every"],
        &d.join("bad.yaml"),
    );
    assert_bad_input(
        &export(&["--to", "ros2-yaml", "--goal-tolerance", "-1"]),
        &["--goal-tolerance"],
        &d.join("bad.yaml"),
    );
    assert_bad_input(&export(&["--to", "bag"]), &["bag"], &d.join("bad.yaml"));
}

/// A little-endian CDR reader (XCDR1: each primitive aligned to its size
/// from the end of the 4-byte header), for the bag's JointState.
struct Cdr<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Cdr<'_> {
    fn take(&mut self, size: usize) -> &[u8] {
        self.at += (size - (self.at - 4) % size) % size;
        self.at += size;
        &self.bytes[self.at - size..self.at]
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take(4).try_into().unwrap())
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take(8).try_into().unwrap())
    }
    fn string(&mut self) {
        let len = self.u32() as usize;
        self.at += len;
    }
    fn f64s(&mut self) -> Vec<f64> {
        let n = self.u32();
        (0..n).map(|_| self.f64()).collect()
    }
}

/// The joint positions a format's output holds, one row per time it
/// states (seconds), read back with a reader of that format's own.
fn positions_read_back(format: &str, path: &Path) -> Vec<(f64, Vec<f64>)> {
    let text = || std::fs::read_to_string(path).unwrap();
    let ros2 = |y: &Yaml| -> Vec<(f64, Vec<f64>)> {
        field(&y["trajectory"], "points")
            .as_vec()
            .unwrap()
            .iter()
            .map(|p| {
                let t = &p["time_from_start"];
                let time = t["sec"].as_i64().unwrap() as f64
                    + t["nanosec"].as_i64().unwrap() as f64 * 1e-9;
                (time, reals(&p["positions"]))
            })
            .collect()
    };
    match format {
        "csv" => {
            let (header, rows) = read_csv(path);
            let dof = (header.len() - 1) / 3;
            rows.iter().map(|r| (r[0], r[1..=dof].to_vec())).collect()
        }
        "ros2-yaml" | "ros2-json" => ros2(&YamlLoader::load_from_str(&text()).unwrap()[0]),
        "mcap" | "ros2-bag" => {
            let bytes = std::fs::read(path).unwrap();
            mcap::MessageStream::new(&bytes)
                .unwrap()
                .map(Result::unwrap)
                .filter(|m| m.channel.topic == "/joint_states")
                .map(|m| {
                    let time = m.log_time as f64 * 1e-9;
                    if format == "mcap" {
                        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
                        let p = v["position"].as_array().unwrap();
                        (time, p.iter().map(|x| x.as_f64().unwrap()).collect())
                    } else {
                        let mut r = Cdr {
                            bytes: &m.data,
                            at: 4,
                        };
                        r.u32(); // stamp
                        r.u32();
                        r.string(); // frame_id
                        for _ in 0..r.u32() {
                            r.string();
                        }
                        (time, r.f64s())
                    }
                })
                .collect()
        }
        "yarp" => std::fs::read_to_string(path.join("data.log"))
            .unwrap()
            .lines()
            .map(|line| {
                let v: Vec<f64> = line.split(' ').map(|f| f.parse().unwrap()).collect();
                (v[1], v[2..].iter().map(|d| d.to_radians()).collect())
            })
            .collect(),
        other => panic!("export format `{other}` has no reader in this test: add one"),
    }
}

#[test]
fn every_registered_format_round_trips_through_the_cli() {
    let dir = super::solution_dir();
    let d = dir.path();
    let (header, rows) = read_csv(&d.join("joints.csv"));
    let dof = (header.len() - 1) / 3;
    for format in cgda::export::FORMATS {
        let output = format!("out-{}", format.name);
        let o = cgda(
            &[
                "export",
                "--solution",
                "sol.json",
                "--library",
                "lib.json",
                "--to",
                format.name,
                "-o",
                &output,
            ],
            d,
        );
        assert!(o.status.success(), "{}: {}", format.name, stderr(&o));
        assert_eq!(d.join(&output).is_dir(), format.folder, "{}", format.name);
        let back = positions_read_back(format.name, &d.join(&output));
        assert_eq!(back.len(), rows.len(), "{}", format.name);
        // YARP's stamps are microseconds and its values degrees in %g's
        // 17 digits; every other format keeps the rows to 1e-12.
        let (dt, dq) = if format.name == "yarp" {
            (0.5e-6, 1e-14)
        } else {
            (1e-9, 1e-12)
        };
        for ((t, q), row) in back.iter().zip(&rows) {
            assert!(
                (t - row[0]).abs() <= dt,
                "{}: t {t} vs {}",
                format.name,
                row[0]
            );
            assert_eq!(q.len(), dof, "{}", format.name);
            for (a, b) in q.iter().zip(&row[1..=dof]) {
                assert!((a - b).abs() <= dq, "{} at {t} s: {a} vs {b}", format.name);
            }
        }
    }
}

#[test]
fn export_help_lists_exactly_the_registered_formats() {
    let dir = tempfile::tempdir().unwrap();
    let o = cgda(&["export", "--help"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let help = stdout(&o);
    // clap lists the choices under `--to`, one `name: summary` a line,
    // up to the next flag.
    let listed: Vec<String> = help
        .lines()
        .skip_while(|l| l.trim() != "--to <TO>")
        .skip(1)
        .take_while(|l| {
            let l = l.trim_start();
            l.starts_with("- ") || !l.starts_with('-')
        })
        .filter_map(|l| l.trim().strip_prefix("- ")?.split(':').next())
        .map(str::to_owned)
        .collect();
    let registered: Vec<&str> = cgda::export::FORMATS.iter().map(|f| f.name).collect();
    assert_eq!(listed, registered, "{help}");
    let words = |text: &str| text.split_whitespace().collect::<Vec<_>>().join(" ");
    let help = words(&help);
    for f in cgda::export::FORMATS {
        let summary = words(f.summary);
        assert!(
            help.contains(&summary),
            "{}'s summary not in: {help}",
            f.name
        );
    }
}
