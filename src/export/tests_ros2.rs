//! Every ROS 2 message `export` writes, checked field by field against the
//! vendored definitions of humble, jazzy and rolling
//! (`tests/fixtures/ros2/`, see its PROVENANCE.md), the way rosidl fills
//! a message ([`super::rosidl`]).

use yaml_rust2::YamlLoader;

use super::rosidl::{self, DISTROS, Registry, Value};
use super::tests::{names, options, timed_in};
use super::*;

const GOAL: &str = "control_msgs/FollowJointTrajectory_Goal";
const TRAJECTORY: &str = "trajectory_msgs/JointTrajectory";

fn yaml(text: &str) -> Value {
    let docs = YamlLoader::load_from_str(text).unwrap();
    assert_eq!(docs.len(), 1);
    Value::from_yaml(&docs[0])
}

fn json(text: &str) -> Value {
    Value::from_json(&serde_json::from_str(text).unwrap())
}

/// `v` with every map's keys in order (serde_json sorts them).
fn sorted(v: Value) -> Value {
    match v {
        Value::Map(mut entries) => {
            entries.sort_by(|a, b| a.0.cmp(&b.0));
            Value::Map(entries.into_iter().map(|(k, v)| (k, sorted(v))).collect())
        }
        Value::List(items) => Value::List(items.into_iter().map(sorted).collect()),
        other => other,
    }
}

fn field_names(registry: &Registry, ty: &str) -> Vec<String> {
    registry.messages[ty]
        .iter()
        .map(|f| f.name.clone())
        .collect()
}

#[test]
fn the_vendored_definitions_parse_and_name_only_vendored_types() {
    for distro in DISTROS {
        let r = rosidl::distro(distro);
        // What the issue found: JointTolerance has no `effort` anywhere.
        assert_eq!(
            field_names(&r, "control_msgs/JointTolerance"),
            ["name", "position", "velocity", "acceleration"],
            "{distro}"
        );
        assert_eq!(
            field_names(&r, "builtin_interfaces/Duration"),
            ["sec", "nanosec"]
        );
        let sec = &r.messages["builtin_interfaces/Duration"][0];
        assert_eq!(
            sec.base,
            rosidl::Base::Integer(i128::from(i32::MIN), i128::from(i32::MAX))
        );
        let nanosec = &r.messages["builtin_interfaces/Duration"][1];
        assert_eq!(nanosec.base, rosidl::Base::Integer(0, i128::from(u32::MAX)));
        assert!(field_names(&r, GOAL).contains(&"goal_time_tolerance".to_owned()));
    }
    // Rolling's feedback gained `index`; the goal is the same in all three.
    let humble = rosidl::distro("humble");
    let rolling = rosidl::distro("rolling");
    let feedback = "control_msgs/FollowJointTrajectory_Feedback";
    assert!(!field_names(&humble, feedback).contains(&"index".to_owned()));
    assert!(field_names(&rolling, feedback).contains(&"index".to_owned()));
    assert_eq!(humble.messages[GOAL], rolling.messages[GOAL]);
}

/// Every message kind, in YAML and JSON, for both embedded scenes and two
/// decimations, against every distro.
#[test]
fn every_exported_goal_and_trajectory_fills_the_messages_of_every_distro() {
    let registries: Vec<Registry> = DISTROS.iter().map(|d| rosidl::distro(d)).collect();
    for scene in ["teo-paint", "teo-clean"] {
        let (scene, timed, _) = timed_in(scene);
        let names = names(&scene);
        for every in [1, 7] {
            let options = ros2::Options { every, ..options() };
            for (kind, ty) in [
                (ros2::Message::Goal, GOAL),
                (ros2::Message::Trajectory, TRAJECTORY),
            ] {
                let from_yaml = yaml(&ros2::to_yaml(kind, &names, &timed, &options));
                let from_json = json(&ros2::to_json(kind, &names, &timed, &options));
                for (distro, r) in DISTROS.iter().zip(&registries) {
                    for (what, v) in [("yaml", &from_yaml), ("json", &from_json)] {
                        r.check(v, ty)
                            .unwrap_or_else(|e| panic!("{distro} {ty} {what}: {e}"));
                    }
                }
                // Both texts are the same message.
                assert_eq!(sorted(from_yaml), sorted(from_json));
            }
        }
    }
}

#[test]
fn the_check_refuses_what_rosidl_refuses() {
    let r = rosidl::distro("rolling");
    let (scene, timed, _) = timed_in("teo-paint");
    let goal = yaml(&ros2::to_yaml(
        ros2::Message::Goal,
        &names(&scene),
        &timed,
        &options(),
    ));
    r.check(&goal, GOAL).unwrap();
    // Edits `goal` at a path of keys (and list indices) and checks it.
    let refused = |path: &[&str], edit: &dyn Fn(&mut Value)| -> String {
        let mut v = goal.clone();
        let mut at = &mut v;
        for step in path {
            at = match at {
                Value::Map(entries) => &mut entries.iter_mut().find(|(k, _)| k == step).unwrap().1,
                Value::List(items) => &mut items[step.parse::<usize>().unwrap()],
                _ => panic!("{step}"),
            };
        }
        edit(at);
        r.check(&v, GOAL).unwrap_err()
    };
    // The goal this crate wrote before: an `effort` per tolerance.
    let e = refused(&["goal_tolerance", "0"], &|t| {
        let Value::Map(entries) = t else { panic!() };
        entries.push(("effort".into(), Value::Real(0.0)));
    });
    assert!(
        e.contains("goal_tolerance[0].effort") && e.contains("no field"),
        "{e}"
    );
    let set = |v: Value| move |at: &mut Value| *at = v.clone();
    let point = ["trajectory", "points", "1", "time_from_start"];
    let e = refused(
        &[&point[..], &["nanosec"]].concat(),
        &set(Value::Int(1 << 32)),
    );
    assert!(e.contains("nanosec") && e.contains("outside"), "{e}");
    let e = refused(&[&point[..], &["nanosec"]].concat(), &set(Value::Int(-1)));
    assert!(e.contains("outside"), "{e}");
    let e = refused(&[&point[..], &["sec"]].concat(), &set(Value::Int(1 << 31)));
    assert!(e.contains("outside"), "{e}");
    let e = refused(&[&point[..], &["sec"]].concat(), &set(Value::Real(1.0)));
    assert!(e.contains("is not a Integer"), "{e}");
    let e = refused(
        &["trajectory", "points", "0", "positions", "0"],
        &set(Value::Int(0)),
    );
    assert!(e.contains("positions[0]"), "{e}");
    let e = refused(&["trajectory", "joint_names", "0"], &set(Value::Int(3)));
    assert!(e.contains("joint_names[0]"), "{e}");
    let e = refused(&["trajectory", "points"], &set(Value::Map(Vec::new())));
    assert!(e.contains("must be a list"), "{e}");
    let e = refused(&["trajectory", "header", "stamp"], &set(Value::Real(0.0)));
    assert!(e.contains("must be a map"), "{e}");
    // A field left out keeps its default: an empty goal is a goal.
    r.check(&Value::Map(Vec::new()), GOAL).unwrap();
}

#[test]
fn the_grammar_reads_arrays_bounds_constants_and_defaults() {
    let fields = rosidl::parse_block(
        "# comment\nint32 A=1\nstring<=8 s \"x\"  # default\nfloat64[3] f\nuint8[<=2] b\nHeader h\npkg/msg/T t\n",
        "mine",
    )
    .unwrap();
    let shape: Vec<(&str, &rosidl::Base, rosidl::Array)> = fields
        .iter()
        .map(|f| (f.name.as_str(), &f.base, f.array))
        .collect();
    assert_eq!(
        shape,
        [
            ("s", &rosidl::Base::Str(Some(8)), rosidl::Array::Scalar),
            ("f", &rosidl::Base::Float(64), rosidl::Array::Fixed(3)),
            (
                "b",
                &rosidl::Base::Integer(0, 255),
                rosidl::Array::Bounded(2)
            ),
            (
                "h",
                &rosidl::Base::Message("mine/Header".into()),
                rosidl::Array::Scalar
            ),
            (
                "t",
                &rosidl::Base::Message("pkg/T".into()),
                rosidl::Array::Scalar
            ),
        ]
    );
    assert!(rosidl::parse_block("float64 BadName", "p").is_err());
    assert!(rosidl::parse_block("float64[x] a", "p").is_err());
    let mut r = Registry::default();
    r.messages.insert("p/M".into(), fields[1..3].to_vec());
    let real = Value::Real(0.0);
    r.check(&json(r#"{"f": [1.0, 2.0, 3.0], "b": [1, 2]}"#), "p/M")
        .unwrap();
    assert!(r.check(&json(r#"{"f": [1.0, 2.0]}"#), "p/M").is_err());
    assert!(r.check(&json(r#"{"b": [1, 2, 3]}"#), "p/M").is_err());
    assert!(r.check(&json(r#"{"b": [256]}"#), "p/M").is_err());
    assert!(
        r.check(
            &Value::Map(vec![("f".into(), real.clone()), ("f".into(), real)]),
            "p/M"
        )
        .is_err()
    );
}

/// `v` without the `...` items that stand for elided ones.
fn drop_elisions(v: &mut Value) {
    match v {
        Value::Map(entries) => entries.iter_mut().for_each(|(_, v)| drop_elisions(v)),
        Value::List(items) => {
            items.retain(|i| *i != Value::Str("...".into()));
            items.iter_mut().for_each(drop_elisions);
        }
        _ => {}
    }
}

/// The README's sample goal, its `...` elisions dropped, is a goal too.
#[test]
fn the_readme_sample_goal_fills_the_message() {
    let readme = include_str!("../../README.md");
    let start = readme.find("```yaml\ntrajectory:").expect("the sample") + 8;
    let end = start + readme[start..].find("```").unwrap();
    let mut sample = yaml(&readme[start..end]);
    drop_elisions(&mut sample);
    assert!(sample.get("goal_tolerance").is_some());
    for distro in DISTROS {
        rosidl::distro(distro)
            .check(&sample, GOAL)
            .unwrap_or_else(|e| panic!("{distro}: {e}"));
    }
}

/// The JSON MCAP's `/joint_states` and `/tool_point` messages carry the
/// ROS 2 messages' names, so they must fill them too, but for the time,
/// which is Foxglove's `{sec, nsec}` (renamed to ROS 2's `nanosec` here).
#[test]
fn the_mcap_joint_states_and_tool_points_fill_their_ros_messages() {
    let (scene, timed, targets) = timed_in("teo-paint");
    let bytes = mcap::to_mcap(&scene, &timed, &targets).unwrap();
    let r = rosidl::distro("rolling");
    let mut checked = 0;
    for m in ::mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let ty = match m.channel.topic.as_str() {
            "/joint_states" => "sensor_msgs/JointState",
            "/tool_point" => "geometry_msgs/PointStamped",
            _ => continue,
        };
        let mut json: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        let stamp = json["header"]["stamp"].as_object_mut().unwrap();
        let keys: Vec<&String> = stamp.keys().collect();
        assert_eq!(keys, ["nsec", "sec"]);
        let nsec = stamp.remove("nsec").unwrap();
        stamp.insert("nanosec".into(), nsec);
        let v = Value::from_json(&json);
        r.check(&v, ty).unwrap_or_else(|e| panic!("{ty}: {e}"));
        checked += 1;
    }
    assert_eq!(checked, 2 * timed.timed.len());
}
