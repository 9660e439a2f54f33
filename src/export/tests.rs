use std::collections::BTreeMap;

use yaml_rust2::{Yaml, YamlLoader};

use super::*;
use crate::guide::{SimulateOptions, simulate};
use crate::primitives::extract;
use crate::robot::preset::TEO;
use crate::task::{PointPath, limit_specs, time_path};

/// A paint scene and three points of one primitive each, timed at 50 Hz.
fn timed_paint() -> (Scene, TimedSolution, Vec<PointTarget>) {
    timed_in("teo-paint")
}

/// Three points of one primitive each in an embedded scene, timed at 50 Hz.
pub(super) fn timed_in(scene: &str) -> (Scene, TimedSolution, Vec<PointTarget>) {
    let scene = Scene::load(scene).unwrap();
    let guided = simulate(&scene.chain, &SimulateOptions::for_preset(&TEO)).unwrap();
    let library = extract(&guided, 0.5, 1.2).unwrap();
    let achieved = vec![0.0; scene.width()];
    let sequences = [[0], [1], [2]];
    let points: Vec<PointPath<'_>> = sequences
        .iter()
        .enumerate()
        .map(|(k, s)| PointPath {
            primitives: s,
            time_s: 1.0 + k as f64,
            achieved: &achieved,
        })
        .collect();
    let specs = limit_specs(None, &scene);
    let timed = time_path(&scene, &library, &points, &specs, Some(50.0)).unwrap();
    let targets = (0..3)
        .map(|k| PointTarget {
            time_s: 1.0 + f64::from(k),
            values: vec![6.25 * f64::from(k); scene.width()],
        })
        .collect();
    (scene, timed, targets)
}

pub(super) fn names(scene: &Scene) -> Vec<String> {
    scene.chain.joint_names().map(String::from).collect()
}

pub(super) fn options() -> ros2::Options {
    ros2::Options {
        frame_id: "world".into(),
        every: 1,
        goal_tolerance: 0.01,
        goal_time_tolerance_s: 0.5,
    }
}

#[test]
fn row_times_are_exact_integer_nanoseconds() {
    assert_eq!(row_time(0, 50.0), (0, 0));
    assert_eq!(row_time(1, 50.0), (0, 20_000_000));
    assert_eq!(row_time(50, 50.0), (1, 0));
    assert_eq!(row_time(1, 30.0), (0, 33_333_333));
    assert_eq!(row_time(2, 30.0), (0, 66_666_667));
    // No drift over a day at 100 Hz, where summing 0.01 would drift.
    assert_eq!(row_time(8_640_000, 100.0), (86_400, 0));
    assert_eq!(row_time(8_640_001, 100.0), (86_400, 10_000_000));
    assert_eq!(row_time(3, 12.5), (0, 240_000_000));
    assert_eq!(seconds(0.5), (0, 500_000_000));
    assert_eq!(seconds(2.25), (2, 250_000_000));
}

#[test]
fn floats_read_as_floats_in_yaml_1_1_and_round_trip() {
    assert_eq!(float(0.0), "0.0");
    assert_eq!(float(-2.0), "-2.0");
    assert_eq!(float(1e-7), "1.0e-7");
    assert_eq!(float(-4.5e-7), "-4.5e-7");
    assert_eq!(float(1e20), "1.0e+20");
    for v in [0.1, -0.698_131_700_797_731_8, 1.234_5e-12, 6.02e23, 5e-324] {
        assert_eq!(float(v).parse::<f64>().unwrap(), v);
        // YAML 1.1's float: a dot, and a signed exponent if any.
        let text = float(v);
        assert!(text.contains('.'), "{text}");
        if let Some((_, e)) = text.split_once('e') {
            assert!(e.starts_with('-') || e.starts_with('+'), "{text}");
        }
    }
}

fn key<'a>(map: &'a Yaml, name: &str) -> &'a Yaml {
    let Yaml::Hash(h) = map else {
        panic!("not a map: {map:?}")
    };
    h.get(&Yaml::String(name.into()))
        .unwrap_or_else(|| panic!("no `{name}` in {map:?}"))
}

fn keys(map: &Yaml) -> Vec<String> {
    let Yaml::Hash(h) = map else {
        panic!("not a map: {map:?}")
    };
    h.keys().map(|k| k.as_str().unwrap().to_owned()).collect()
}

fn reals(list: &Yaml) -> Vec<f64> {
    list.as_vec()
        .unwrap()
        .iter()
        .map(|v| match v {
            Yaml::Real(text) => text.parse().unwrap(),
            other => panic!("not a float: {other:?}"),
        })
        .collect()
}

/// Checks a `builtin_interfaces/Duration` (or `Time`): two integers.
fn duration_of(d: &Yaml) -> (i64, i64) {
    assert_eq!(keys(d), ["sec", "nanosec"]);
    let sec = key(d, "sec").as_i64().expect("sec is an integer");
    let nanosec = key(d, "nanosec").as_i64().expect("nanosec is an integer");
    assert!((0..1_000_000_000).contains(&nanosec));
    (sec, nanosec)
}

/// Checks a `JointTrajectory` against `timed`, row by row (every `every`).
fn check_trajectory(y: &Yaml, names: &[String], timed: &TimedSolution, every: usize) {
    assert_eq!(keys(y), ["header", "joint_names", "points"]);
    let header = key(y, "header");
    assert_eq!(keys(header), ["stamp", "frame_id"]);
    assert_eq!(duration_of(key(header, "stamp")), (0, 0));
    assert_eq!(key(header, "frame_id").as_str(), Some("world"));
    let joint_names: Vec<&str> = key(y, "joint_names")
        .as_vec()
        .unwrap()
        .iter()
        .map(|n| n.as_str().expect("a joint name is a string"))
        .collect();
    assert_eq!(joint_names, names);
    let points = key(y, "points").as_vec().unwrap();
    let rows = ros2::rows(timed.timed.len(), every);
    assert_eq!(points.len(), rows.len());
    for (p, &r) in points.iter().zip(&rows) {
        assert_eq!(
            keys(p),
            [
                "positions",
                "velocities",
                "accelerations",
                "effort",
                "time_from_start"
            ]
        );
        assert_eq!(reals(key(p, "positions")), timed.timed.position(r));
        assert_eq!(reals(key(p, "velocities")), timed.timed.velocity(r));
        assert_eq!(reals(key(p, "accelerations")), timed.timed.acceleration(r));
        assert!(key(p, "effort").as_vec().unwrap().is_empty());
        let (sec, nanosec) = duration_of(key(p, "time_from_start"));
        assert_eq!(
            sec * 1_000_000_000 + nanosec,
            i64::try_from(r).unwrap() * 20_000_000
        );
    }
}

#[test]
fn the_goal_yaml_has_the_messages_field_names_and_types() {
    let (scene, timed, _) = timed_paint();
    let names = names(&scene);
    let text = ros2::to_yaml(ros2::Message::Goal, &names, &timed, &options());
    let docs = YamlLoader::load_from_str(&text).unwrap();
    let goal = &docs[0];
    assert_eq!(
        keys(goal),
        [
            "trajectory",
            "path_tolerance",
            "goal_tolerance",
            "goal_time_tolerance"
        ]
    );
    check_trajectory(key(goal, "trajectory"), &names, &timed, 1);
    assert!(key(goal, "path_tolerance").as_vec().unwrap().is_empty());
    let tolerances = key(goal, "goal_tolerance").as_vec().unwrap();
    assert_eq!(tolerances.len(), names.len());
    for (t, n) in tolerances.iter().zip(&names) {
        assert_eq!(keys(t), ["name", "position", "velocity", "acceleration"]);
        assert_eq!(key(t, "name").as_str(), Some(n.as_str()));
        assert_eq!(key(t, "position").as_f64(), Some(0.01));
    }
    assert_eq!(
        duration_of(key(goal, "goal_time_tolerance")),
        (0, 500_000_000)
    );
}

#[test]
fn the_trajectory_message_decimated_keeps_the_last_row_and_exact_times() {
    let (scene, timed, _) = timed_paint();
    let names = names(&scene);
    let options = ros2::Options {
        every: 7,
        ..options()
    };
    let text = ros2::to_yaml(ros2::Message::Trajectory, &names, &timed, &options);
    let docs = YamlLoader::load_from_str(&text).unwrap();
    check_trajectory(&docs[0], &names, &timed, 7);
    let rows = ros2::rows(timed.timed.len(), 7);
    assert_eq!(rows.last(), Some(&(timed.timed.len() - 1)));
    // The JSON is the same message: YAML reads JSON too.
    let json = ros2::to_json(ros2::Message::Trajectory, &names, &timed, &options);
    let from_json = YamlLoader::load_from_str(&json).unwrap();
    check_trajectory(&from_json[0], &names, &timed, 7);
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(value["points"][0]["time_from_start"]["nanosec"].is_u64());
}

#[test]
fn the_track_paints_what_the_timed_features_measure() {
    let (scene, timed, _) = timed_paint();
    let track = Track::new(&scene, &timed);
    assert_eq!(track.tool.len(), timed.timed.len());
    assert_eq!(track.walls.len(), 1);
    let wall = &track.walls[0];
    assert_eq!(wall.shape, (4, 4));
    for r in 0..timed.timed.len() {
        let pct = 100.0 * wall.painted(r).len() as f64 / 16.0;
        assert!((pct - timed.features.row(r)[0]).abs() < 1e-9, "row {r}");
    }
    // The replay's state at a time is that frame's row.
    let last = timed.timed.len() - 1;
    let (frame, time, painted) = replay::state_at(&track, 25.0, 1e9);
    assert_eq!(time, last as f64 / 50.0);
    assert_eq!(painted, wall.painted(last));
    assert_eq!(frame, ros2::rows(last + 1, 2).len() - 1);
    let (frame, time, _) = replay::state_at(&track, 25.0, 0.5);
    assert_eq!((frame, time), (13, 0.52));
}

#[test]
fn the_mcap_file_reads_back_with_its_channels_schemas_and_counts() {
    let (scene, timed, targets) = timed_paint();
    let bytes = mcap::to_mcap(&scene, &timed, &targets).unwrap();
    let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
    let rows = timed.timed.len();
    let mut channels: BTreeMap<String, (String, String, String)> = BTreeMap::new();
    for c in summary.channels.values() {
        let schema = c.schema.as_ref().unwrap();
        let parsed: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(parsed["type"], "object", "{}", c.topic);
        // Every time is Foxglove's JSON time, as its foxglove.* schemas
        // write it: an object titled "time" of sec and nsec.
        let stamp = match c.topic.as_str() {
            "/joint_states" | "/tool_point" => {
                &parsed["properties"]["header"]["properties"]["stamp"]
            }
            "/features" | "/paint/cells" => &parsed["properties"]["timestamp"],
            _ => &serde_json::Value::Null,
        };
        if !stamp.is_null() {
            assert_eq!(stamp["title"], "time", "{}", c.topic);
            let keys: Vec<&String> = stamp["properties"].as_object().unwrap().keys().collect();
            assert_eq!(keys, ["nsec", "sec"], "{}", c.topic);
        }
        channels.insert(
            c.topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                c.message_encoding.clone(),
            ),
        );
    }
    let expected = [
        ("/features", "cgda/Features"),
        ("/joint_states", "sensor_msgs/msg/JointState"),
        ("/paint/cells", "cgda/PaintCells"),
        ("/scene/targets", "cgda/SceneTargets"),
        ("/targets", "cgda/PointTarget"),
        ("/tool_point", "geometry_msgs/msg/PointStamped"),
    ];
    assert_eq!(
        channels.keys().map(String::as_str).collect::<Vec<_>>(),
        expected.map(|e| e.0)
    );
    for (topic, schema) in expected {
        let (name, encoding, message) = &channels[topic];
        assert_eq!(
            (name.as_str(), encoding.as_str(), message.as_str()),
            (schema, "jsonschema", "json")
        );
    }
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last_log = 0;
    for m in ::mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let value: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        if m.channel.topic == "/joint_states" {
            let r = m.sequence as usize;
            assert_eq!(m.log_time, r as u64 * 20_000_000);
            let position: Vec<f64> = value["position"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(position, timed.timed.position(r));
            // Foxglove's JSON time.
            assert_eq!(
                value["header"]["stamp"],
                serde_json::json!({"sec": m.log_time / 1_000_000_000, "nsec": m.log_time % 1_000_000_000})
            );
        }
        assert!(m.log_time >= last_log, "messages in time order");
        last_log = m.log_time;
    }
    let stats = summary.stats.unwrap();
    assert_eq!(stats.message_count, (4 * rows + targets.len() + 1) as u64);
    assert_eq!(counts["/joint_states"], rows);
    assert_eq!(counts["/tool_point"], rows);
    assert_eq!(counts["/features"], rows);
    assert_eq!(counts["/paint/cells"], rows);
    assert_eq!(counts["/targets"], targets.len());
    assert_eq!(counts["/scene/targets"], 1);
}

#[test]
fn the_replay_page_is_self_contained_and_carries_every_frame() {
    let (scene, timed, targets) = timed_paint();
    let options = replay::Options {
        title: "a <test> & more".into(),
        fps: 25.0,
    };
    let html = replay::to_html(&scene, &timed, &targets, &options);
    assert!(html.contains("<title>a &lt;test&gt; &amp; more</title>"));
    for banned in ["http://", "https://", "<script src", "<link"] {
        assert!(!html.contains(banned), "{banned}");
    }
    let start = html
        .find(r#"<script type="application/json" id="data">"#)
        .unwrap();
    let json = &html[start..];
    let json = &json[json.find('>').unwrap() + 1..json.find("</script>").unwrap()];
    let data: serde_json::Value = serde_json::from_str(&json.replace("<\\/", "</")).unwrap();
    let frames = ros2::rows(timed.timed.len(), 2).len();
    assert_eq!(data["rows"].as_array().unwrap().len(), frames);
    assert_eq!(data["arm"].as_array().unwrap().len(), frames);
    assert_eq!(data["tool"].as_array().unwrap().len(), frames);
    assert_eq!(data["cells"].as_array().unwrap().len(), 16);
    assert!(html.contains("painted cell") && html.contains("cell centres"));
    assert!(html.contains(r#"addEventListener("hashchange""#));
    assert_eq!(data["step"], 2);
}

#[test]
fn a_scene_without_a_wall_has_no_cells_channel_and_positions_as_targets() {
    let (scene, timed, targets) = timed_in("teo-clean");
    assert!(Track::new(&scene, &timed).walls.is_empty());
    let bytes = mcap::to_mcap(&scene, &timed, &targets).unwrap();
    let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    topics.sort_unstable();
    assert_eq!(
        topics,
        [
            "/features",
            "/joint_states",
            "/scene/targets",
            "/targets",
            "/tool_point"
        ]
    );
    let rows = timed.timed.len();
    assert_eq!(
        summary.stats.unwrap().message_count,
        (3 * rows + targets.len() + 1) as u64
    );
    let options = replay::Options {
        title: "clean".into(),
        fps: 25.0,
    };
    let html = replay::to_html(&scene, &timed, &targets, &options);
    let (_, _, painted) = replay::state_at(&Track::new(&scene, &timed), 25.0, 1.0);
    assert!(painted.is_empty());
    // The circle's points and the three position targets.
    let circle = scene.targets().len();
    let start = html.find(r#"id="data">"#).unwrap() + 10;
    let end = start + html[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
    // Drawn apart: the scene's points (the circle) and the reference's.
    assert_eq!(data["scene_targets"].as_array().unwrap().len(), circle);
    assert_eq!(data["targets"].as_array().unwrap().len(), 3);
    // The legend names only what this page draws.
    assert!(!html.contains("painted cell"), "clean has no wall");
    assert!(html.contains("reference targets") && html.contains("the scene's target points"));
    assert!(data["cells"].as_array().unwrap().is_empty());
}
