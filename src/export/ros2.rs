//! The timed trajectory as ROS 2 messages: a
//! `trajectory_msgs/msg/JointTrajectory`, or the
//! `control_msgs/action/FollowJointTrajectory` goal that carries it, as
//! YAML or JSON with the messages' own field names and types.
//!
//! ## The messages
//! ```text
//! trajectory_msgs/msg/JointTrajectory
//!   std_msgs/Header header            # stamp (builtin_interfaces/Time), frame_id
//!   string[] joint_names
//!   JointTrajectoryPoint[] points
//! trajectory_msgs/msg/JointTrajectoryPoint
//!   float64[] positions               # rad (m for a prismatic joint)
//!   float64[] velocities              # rad/s
//!   float64[] accelerations           # rad/s²
//!   float64[] effort                  # N·m: left empty
//!   builtin_interfaces/Duration time_from_start   # int32 sec, uint32 nanosec
//! control_msgs/action/FollowJointTrajectory (goal)
//!   trajectory_msgs/JointTrajectory trajectory
//!   JointTolerance[] path_tolerance   # string name, float64 position,
//!   JointTolerance[] goal_tolerance   #   velocity, acceleration
//!   builtin_interfaces/Duration goal_time_tolerance
//! ```
//! `JointTolerance` has no `effort` on any ROS 2 release (humble, jazzy,
//! rolling): a goal that names one is refused by `ros2 action send_goal`
//! (`AttributeError`). The tests check every message written here, field
//! by field, against the definitions of those three distros, vendored
//! under `tests/fixtures/ros2/` with the commits they came from.
//! The goal also has `multi_dof_trajectory` and, since control_msgs 5,
//! `component_path_tolerance` and `component_goal_tolerance`. They are
//! left out: `ros2 action send_goal` keeps a field's default when the
//! YAML omits it, and refuses a field its version of the message does not
//! have, so the goal written here is accepted by every ROS 2 release.
//!
//! ## Our choices
//! - One point per row of the timed trajectory (every `every`-th row, and
//!   always the last one), `time_from_start` computed from the row index
//!   and the rate ([`super::row_time`]). The header's stamp is zero: the
//!   controller starts the trajectory on receipt.
//! - Tolerances: the path tolerance is left to the controller (empty);
//!   the goal tolerance is one position tolerance per joint (velocity and
//!   acceleration 0, "unspecified" in `JointTolerance`).
//! - Floats are written so that YAML 1.1 (PyYAML, which the ROS 2 tools
//!   use) reads them as floats ([`super::float`]); strings are JSON
//!   strings, which are YAML double-quoted strings.
//!
//! ## References
//! - ROS 2 `common_interfaces`: `trajectory_msgs/msg/JointTrajectory.msg`,
//!   `JointTrajectoryPoint.msg`, `std_msgs/msg/Header.msg`;
//!   `rcl_interfaces`: `builtin_interfaces/msg/Duration.msg`, `Time.msg`.
//! - ros-controls `control_msgs`: `action/FollowJointTrajectory.action`,
//!   `msg/JointTolerance.msg`.

use std::fmt::Write as _;

use super::{float, row_time, seconds};
use crate::task::TimedSolution;

/// What to write: the message alone or the action goal around it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Message {
    /// A `trajectory_msgs/msg/JointTrajectory` (for `ros2 topic pub` to a
    /// controller's `joint_trajectory` topic).
    Trajectory,
    /// A `control_msgs/action/FollowJointTrajectory` goal (for
    /// `ros2 action send_goal`).
    Goal,
}

/// How the messages are filled.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The header's `frame_id`.
    pub frame_id: String,
    /// Keep every `every`-th row (and the last); 1 keeps them all.
    pub every: usize,
    /// The goal's position tolerance per joint, radians (metres).
    pub goal_tolerance: f64,
    /// The goal's `goal_time_tolerance`, seconds.
    pub goal_time_tolerance_s: f64,
}

/// A message as an ordered tree, written as YAML or JSON.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Map(Vec<(&'static str, Node)>),
    List(Vec<Node>),
    Floats(Vec<f64>),
    Text(String),
    Int(u64),
    Float(f64),
}

fn duration(sec: u64, nanosec: u32) -> Node {
    Node::Map(vec![
        ("sec", Node::Int(sec)),
        ("nanosec", Node::Int(u64::from(nanosec))),
    ])
}

/// The rows a message keeps.
#[must_use]
pub fn rows(len: usize, every: usize) -> Vec<usize> {
    let every = every.max(1);
    let mut rows: Vec<usize> = (0..len).step_by(every).collect();
    if len > 0 && rows.last() != Some(&(len - 1)) {
        rows.push(len - 1);
    }
    rows
}

fn trajectory(joint_names: &[String], timed: &TimedSolution, options: &Options) -> Node {
    let t = &timed.timed;
    let points = rows(t.len(), options.every)
        .into_iter()
        .map(|r| {
            let (sec, nanosec) = row_time(r, t.rate_hz());
            Node::Map(vec![
                ("positions", Node::Floats(t.position(r).to_vec())),
                ("velocities", Node::Floats(t.velocity(r).to_vec())),
                ("accelerations", Node::Floats(t.acceleration(r).to_vec())),
                ("effort", Node::Floats(Vec::new())),
                ("time_from_start", duration(sec, nanosec)),
            ])
        })
        .collect();
    Node::Map(vec![
        (
            "header",
            Node::Map(vec![
                ("stamp", duration(0, 0)),
                ("frame_id", Node::Text(options.frame_id.clone())),
            ]),
        ),
        (
            "joint_names",
            Node::List(joint_names.iter().cloned().map(Node::Text).collect()),
        ),
        ("points", Node::List(points)),
    ])
}

fn message(
    kind: Message,
    joint_names: &[String],
    timed: &TimedSolution,
    options: &Options,
) -> Node {
    let trajectory = trajectory(joint_names, timed, options);
    if kind == Message::Trajectory {
        return trajectory;
    }
    let tolerance = joint_names
        .iter()
        .map(|n| {
            Node::Map(vec![
                ("name", Node::Text(n.clone())),
                ("position", Node::Float(options.goal_tolerance)),
                ("velocity", Node::Float(0.0)),
                ("acceleration", Node::Float(0.0)),
            ])
        })
        .collect();
    let (sec, nanosec) = seconds(options.goal_time_tolerance_s);
    Node::Map(vec![
        ("trajectory", trajectory),
        ("path_tolerance", Node::List(Vec::new())),
        ("goal_tolerance", Node::List(tolerance)),
        ("goal_time_tolerance", duration(sec, nanosec)),
    ])
}

/// `kind` as YAML (block style, lists of numbers in flow style).
#[must_use]
pub fn to_yaml(
    kind: Message,
    joint_names: &[String],
    timed: &TimedSolution,
    options: &Options,
) -> String {
    let mut out = String::new();
    yaml(&message(kind, joint_names, timed, options), 0, &mut out);
    out
}

/// `kind` as JSON (one line per point).
#[must_use]
pub fn to_json(
    kind: Message,
    joint_names: &[String],
    timed: &TimedSolution,
    options: &Options,
) -> String {
    let mut out = String::new();
    json(&message(kind, joint_names, timed, options), &mut out);
    out.push('\n');
    out
}

fn quoted(text: &str) -> String {
    serde_json::Value::String(text.to_owned()).to_string()
}

fn floats(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| float(*v)).collect();
    format!("[{}]", items.join(", "))
}

/// A scalar or a flow list, if `node` is written on its key's line.
fn inline(node: &Node) -> Option<String> {
    match node {
        Node::Floats(v) => Some(floats(v)),
        Node::Text(s) => Some(quoted(s)),
        Node::Int(i) => Some(i.to_string()),
        Node::Float(v) => Some(float(*v)),
        Node::List(items) if items.is_empty() => Some("[]".into()),
        Node::List(items) => items.iter().all(|i| matches!(i, Node::Text(_))).then(|| {
            let items: Vec<String> = items.iter().filter_map(inline).collect();
            format!("[{}]", items.join(", "))
        }),
        Node::Map(_) => None,
    }
}

/// Writes a map's entries at `indent`, or a list's items.
fn yaml(node: &Node, indent: usize, out: &mut String) {
    let pad = " ".repeat(indent);
    match node {
        Node::Map(entries) => {
            for (key, value) in entries {
                if let Some(text) = inline(value) {
                    let _ = writeln!(out, "{pad}{key}: {text}");
                } else {
                    let _ = writeln!(out, "{pad}{key}:");
                    yaml(value, indent + 2, out);
                }
            }
        }
        Node::List(items) => {
            for item in items {
                if let Some(text) = inline(item) {
                    let _ = writeln!(out, "{pad}- {text}");
                } else {
                    // The item's first entry goes on the dash's line.
                    let mut body = String::new();
                    yaml(item, indent + 2, &mut body);
                    let _ = write!(out, "{pad}- {}", &body[indent + 2..]);
                }
            }
        }
        scalar => {
            let _ = writeln!(out, "{pad}{}", inline(scalar).unwrap_or_default());
        }
    }
}

fn json(node: &Node, out: &mut String) {
    match node {
        Node::Map(entries) => {
            out.push('{');
            for (i, (key, value)) in entries.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                let _ = write!(out, "\"{key}\": ");
                json(value, out);
            }
            out.push('}');
        }
        Node::List(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                if matches!(item, Node::Map(_)) {
                    out.push('\n');
                }
                json(item, out);
            }
            out.push(']');
        }
        scalar => out.push_str(&inline(scalar).unwrap_or_default()),
    }
}
