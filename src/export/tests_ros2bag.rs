//! The ROS 2 bag checked against the vendored definitions of humble,
//! jazzy and rolling: every message decoded as CDR by a decoder that
//! follows the `.msg` files' fields ([`super::rosidl`]), compared with the
//! timed trajectory, and every schema's concatenated definitions
//! compared with the files.

use super::rosidl::{self, Base, DISTROS, Registry, Value};
use super::tests::timed_in;
use super::*;

/// The message types `ty` uses as rosbag2 walks them: depth first, a
/// type's own dependencies as a sorted set, each type once.
fn uses(registry: &Registry, ty: &str, out: &mut Vec<String>) {
    let direct: std::collections::BTreeSet<&String> = registry.messages[ty]
        .iter()
        .filter_map(|f| match &f.base {
            Base::Message(m) => Some(m),
            _ => None,
        })
        .collect();
    for m in direct {
        if !out.contains(m) {
            out.push(m.clone());
            uses(registry, m, out);
        }
    }
}

#[test]
fn every_schema_is_its_definition_and_those_it_uses_as_rosbag2_concatenates_them() {
    for distro in DISTROS {
        let r = rosidl::distro(distro);
        for (ty, listed) in ros2bag::TYPES {
            let mut found = Vec::new();
            uses(&r, ty, &mut found);
            assert_eq!(found, listed, "{distro}: {ty}");
        }
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ros2/jazzy");
    let file = |ty: &str| {
        let (pkg, name) = ty.split_once('/').unwrap();
        std::fs::read_to_string(root.join(pkg).join("msg").join(format!("{name}.msg"))).unwrap()
    };
    let separator = format!("\n{}\n", "=".repeat(80));
    for (ty, listed) in ros2bag::TYPES {
        let text = ros2bag::schema_text(ty);
        let blocks: Vec<&str> = text.split(&separator).collect();
        assert_eq!(blocks.len(), listed.len() + 1, "{ty}");
        assert_eq!(blocks[0], file(ty), "{ty}");
        for (block, used) in blocks[1..].iter().zip(listed) {
            let body = block
                .strip_prefix(&format!("MSG: {used}\n"))
                .unwrap_or_else(|| panic!("{ty}: {block:.40}"));
            assert_eq!(body, file(used), "{ty}: {used}");
        }
        // Each block parses as the vendored type.
        let parsed = rosidl::parse_block(blocks[0], ty.split('/').next().unwrap()).unwrap();
        assert_eq!(parsed, rosidl::distro("humble").messages[ty]);
    }
    assert_eq!(
        ros2bag::schema_name("sensor_msgs/JointState"),
        "sensor_msgs/msg/JointState"
    );
}

fn reals(v: &Value) -> Vec<f64> {
    match v {
        Value::List(items) => items
            .iter()
            .map(|i| match i {
                Value::Real(x) => *x,
                other => panic!("{other:?} is not a float"),
            })
            .collect(),
        other => panic!("{other:?} is not a list"),
    }
}

fn int(v: Option<&Value>) -> i128 {
    match v {
        Some(Value::Int(i)) => *i,
        other => panic!("{other:?} is not an integer"),
    }
}

fn stamp(v: &Value) -> (i128, i128) {
    let s = v.get("header").and_then(|h| h.get("stamp")).unwrap();
    (int(s.get("sec")), int(s.get("nanosec")))
}

fn ros_time(r: usize, rate: f64) -> (i128, i128) {
    let (s, n) = row_time(r, rate);
    (i128::from(s), i128::from(n))
}

/// Every message of both scenes' bags, decoded against every distro,
/// equals the timed trajectory it was written from, bit for bit.
#[test]
fn every_bag_message_decodes_against_every_distro_as_the_timed_trajectory() {
    for scene_name in ["teo-paint", "teo-clean"] {
        let (scene, timed, _) = timed_in(scene_name);
        let t = &timed.timed;
        let rate = t.rate_hz();
        let track = Track::new(&scene, &timed);
        let bytes = ros2bag::to_bag(&scene, &timed).unwrap();
        let names: Vec<Value> = scene
            .chain
            .joint_names()
            .map(|n| Value::Str(n.to_owned()))
            .collect();
        let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
        for channel in summary.channels.values() {
            let schema = channel.schema.as_ref().unwrap();
            assert_eq!(schema.encoding, "ros2msg");
            assert_eq!(channel.message_encoding, "cdr");
            assert_eq!(channel.metadata["offered_qos_profiles"], "");
        }
        for distro in DISTROS {
            let registry = rosidl::distro(distro);
            let mut counts = std::collections::BTreeMap::<String, usize>::new();
            for m in ::mcap::MessageStream::new(&bytes).unwrap() {
                let m = m.unwrap();
                let topic = m.channel.topic.clone();
                let ty = m
                    .channel
                    .schema
                    .as_ref()
                    .unwrap()
                    .name
                    .replace("/msg/", "/");
                let v = registry
                    .decode_cdr(&m.data, &ty)
                    .unwrap_or_else(|e| panic!("{distro} {topic}: {e}"));
                let row = *counts.get(&topic).unwrap_or(&0);
                counts.insert(topic.clone(), row + 1);
                let now = row_time(row, rate);
                match topic.as_str() {
                    "/joint_states" => {
                        assert_eq!(stamp(&v), ros_time(row, rate));
                        assert_eq!(m.log_time, now.0 * 1_000_000_000 + u64::from(now.1));
                        assert_eq!(v.get("name"), Some(&Value::List(names.clone())));
                        assert_eq!(reals(v.get("position").unwrap()), t.position(row));
                        assert_eq!(reals(v.get("velocity").unwrap()), t.velocity(row));
                        assert!(reals(v.get("effort").unwrap()).is_empty());
                    }
                    "/tool_point" => {
                        assert_eq!(stamp(&v), ros_time(row, rate));
                        let p = v.get("point").unwrap();
                        let xyz: Vec<f64> = ["x", "y", "z"]
                            .iter()
                            .map(|k| match p.get(k) {
                                Some(Value::Real(x)) => *x,
                                other => panic!("{other:?}"),
                            })
                            .collect();
                        assert_eq!(xyz, track.tool[row]);
                    }
                    "/joint_trajectory" => {
                        assert_eq!((row, m.log_time), (0, 0));
                        assert_eq!(stamp(&v), (0, 0));
                        assert_eq!(v.get("joint_names"), Some(&Value::List(names.clone())));
                        let Some(Value::List(points)) = v.get("points") else {
                            panic!("no points");
                        };
                        assert_eq!(points.len(), t.len());
                        for (r, p) in points.iter().enumerate() {
                            assert_eq!(reals(p.get("positions").unwrap()), t.position(r));
                            assert_eq!(reals(p.get("velocities").unwrap()), t.velocity(r));
                            assert_eq!(reals(p.get("accelerations").unwrap()), t.acceleration(r));
                            let d = p.get("time_from_start").unwrap();
                            assert_eq!(
                                (int(d.get("sec")), int(d.get("nanosec"))),
                                ros_time(r, rate)
                            );
                        }
                    }
                    feature => {
                        let column = ros2bag::feature_topics(scene.columns())
                            .iter()
                            .position(|c| c == feature)
                            .unwrap_or_else(|| panic!("{feature}"));
                        assert_eq!(
                            v.get("data"),
                            Some(&Value::Real(timed.features.row(row)[column]))
                        );
                    }
                }
            }
            assert_eq!(counts.remove("/joint_trajectory"), Some(1));
            assert_eq!(counts.len(), 2 + scene.columns().len(), "{counts:?}");
            assert!(counts.values().all(|c| *c == t.len()), "{counts:?}");
        }
    }
}

/// The decoder is strict: a message read as the wrong type, cut short,
/// or with a string that has lost its NUL is refused.
#[test]
fn the_cdr_check_refuses_wrong_types_and_broken_messages() {
    let (scene, timed, _) = timed_in("teo-paint");
    let bytes = ros2bag::to_bag(&scene, &timed).unwrap();
    let r = rosidl::distro("humble");
    let m = ::mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/joint_states")
        .unwrap();
    let data = m.data.to_vec();
    r.decode_cdr(&data, "sensor_msgs/JointState").unwrap();
    assert!(r.decode_cdr(&data, "geometry_msgs/PointStamped").is_err());
    assert!(
        r.decode_cdr(&data[..data.len() - 1], "sensor_msgs/JointState")
            .is_err()
    );
    let mut big_endian = data.clone();
    big_endian[1] = 0;
    assert!(r.decode_cdr(&big_endian, "sensor_msgs/JointState").is_err());
    // The frame id's length counts its NUL: one less reads its last
    // letter as the NUL.
    let mut short = data.clone();
    short[12] -= 1;
    assert!(r.decode_cdr(&short, "sensor_msgs/JointState").is_err());
    // One more reads the NUL into the string, and the padding byte after
    // it as the NUL (rosbags then reads "world\0").
    let mut long = data;
    long[12] += 1;
    assert!(r.decode_cdr(&long, "sensor_msgs/JointState").is_err());
}

#[test]
fn feature_topics_are_ros_names() {
    assert_eq!(ros2bag::feature_topic("x_mm"), "/features/x_mm");
    assert_eq!(ros2bag::feature_topic("painted %"), "/features/painted_");
    assert_eq!(ros2bag::feature_topic("3d"), "/features/c3d");
    assert_eq!(ros2bag::feature_topic("a--b"), "/features/a_b");
    let columns = ["a b", "a_b", "x_mm"].map(String::from);
    assert_eq!(
        ros2bag::feature_topics(&columns),
        ["/features/a_b", "/features/a_b_2", "/features/x_mm"]
    );
}
