//! The timed trajectory as a ROS 2 bag: an MCAP file in the layout of
//! rosbag2's `mcap` storage plugin, which `ros2 bag play` replays and
//! Foxglove and rosbags read with the ROS message definitions.
//!
//! ## The file
//! - Profile `ros2`; every schema has the encoding `ros2msg` and is named
//!   `pkg/msg/Type`; every channel has the message encoding `cdr` and the
//!   metadata `offered_qos_profiles` (empty: the player's default QoS).
//! - A schema's data is the type's `.msg` text followed by each message
//!   type it uses (depth first, a type's dependencies in name order, each
//!   once), each as an empty line, a line of 80 `=`, a line
//!   `MSG: pkg/Type` and that type's text: how rosbag2 stores
//!   definitions ([`schema_text`]). The texts are the vendored jazzy definitions
//!   (`tests/fixtures/ros2/jazzy`, with their licences; humble's and
//!   rolling's differ from them only in comments).
//! - Messages are little-endian CDR ([`super::cdr`]).
//!
//! | topic | type | messages |
//! |---|---|---|
//! | `/joint_states` | `sensor_msgs/msg/JointState` | per row: names, positions (rad), velocities (rad/s), `effort` empty |
//! | `/tool_point` | `geometry_msgs/msg/PointStamped` | per row: the tool point, metres, in the chain's base frame |
//! | `/features/<column>` | `std_msgs/msg/Float64` | per row, one topic per feature column, in its units |
//! | `/joint_trajectory` | `trajectory_msgs/msg/JointTrajectory` | once, at 0: the whole trajectory, every row a point |
//!
//! **Features.** One `std_msgs/msg/Float64` topic per column, named after
//! it (`/features/x_mm`, `/features/painted_pct`): the column's name and
//! unit stay in the topic's name, and every ROS tool plots a `Float64`.
//! A `Float64MultiArray` would hold all of them in one message but has
//! no place for a name per element. `Float64` has no header: its time is
//! the message's log time.
//!
//! **The trajectory** is what a `joint_trajectory_controller` takes on
//! its `~/joint_trajectory` topic; its header stamp is 0, so the
//! controller starts it on receipt. It goes out at the start of the
//! replay, remapped to the controller's topic.
//!
//! **Clock.** As the JSON MCAP: row `r` is logged and stamped at
//! `r / rate` seconds after the Unix epoch ([`super::row_time`]).
//!
//! **No `metadata.yaml`.** rosbag2 (humble onwards, with the mcap storage
//! plugin) and rosbags open a bare `.mcap` file from its summary, so the
//! file is the bag.
//!
//! ## References
//! - rosbag2 `rosbag2_storage_mcap` (the profile, schema and channel
//!   layout) and `rosbag2_cpp`'s `LocalMessageDefinitionSource` (the
//!   concatenated definitions: `get_full_text`, `delimiter`).
//! - MCAP specification, well-known profiles appendix: `ros2`.

use std::collections::BTreeMap;
use std::io::Cursor;

use ::mcap::records::MessageHeader;
use ::mcap::{WriteOptions, Writer};

use super::cdr;
use super::{Track, row_time};
use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::task::TimedSolution;

/// The definitions the bag carries, `pkg/Type` and the `.msg` text.
pub const DEFINITIONS: [(&str, &str); 9] = [
    (
        "builtin_interfaces/Time",
        include_str!("../../tests/fixtures/ros2/jazzy/builtin_interfaces/msg/Time.msg"),
    ),
    (
        "builtin_interfaces/Duration",
        include_str!("../../tests/fixtures/ros2/jazzy/builtin_interfaces/msg/Duration.msg"),
    ),
    (
        "std_msgs/Header",
        include_str!("../../tests/fixtures/ros2/jazzy/std_msgs/msg/Header.msg"),
    ),
    (
        "std_msgs/Float64",
        include_str!("../../tests/fixtures/ros2/jazzy/std_msgs/msg/Float64.msg"),
    ),
    (
        "sensor_msgs/JointState",
        include_str!("../../tests/fixtures/ros2/jazzy/sensor_msgs/msg/JointState.msg"),
    ),
    (
        "geometry_msgs/Point",
        include_str!("../../tests/fixtures/ros2/jazzy/geometry_msgs/msg/Point.msg"),
    ),
    (
        "geometry_msgs/PointStamped",
        include_str!("../../tests/fixtures/ros2/jazzy/geometry_msgs/msg/PointStamped.msg"),
    ),
    (
        "trajectory_msgs/JointTrajectory",
        include_str!("../../tests/fixtures/ros2/jazzy/trajectory_msgs/msg/JointTrajectory.msg"),
    ),
    (
        "trajectory_msgs/JointTrajectoryPoint",
        include_str!(
            "../../tests/fixtures/ros2/jazzy/trajectory_msgs/msg/JointTrajectoryPoint.msg"
        ),
    ),
];

/// The bag's message types and the types each uses, in the order
/// rosbag2 appends them: depth first, each type's own dependencies in
/// name order (a `std::set`), each type once (the tests derive these
/// lists from the definitions).
pub const TYPES: [(&str, &[&str]); 4] = [
    (
        "sensor_msgs/JointState",
        &["std_msgs/Header", "builtin_interfaces/Time"],
    ),
    (
        "geometry_msgs/PointStamped",
        &[
            "geometry_msgs/Point",
            "std_msgs/Header",
            "builtin_interfaces/Time",
        ],
    ),
    ("std_msgs/Float64", &[]),
    (
        "trajectory_msgs/JointTrajectory",
        &[
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "trajectory_msgs/JointTrajectoryPoint",
            "builtin_interfaces/Duration",
        ],
    ),
];

/// The `.msg` text of `pkg/Type`.
fn text(ty: &str) -> &'static str {
    DEFINITIONS
        .iter()
        .find(|(name, _)| *name == ty)
        .map_or("", |(_, text)| text)
}

/// `pkg/Type` as a schema name, `pkg/msg/Type`.
#[must_use]
pub fn schema_name(ty: &str) -> String {
    ty.replacen('/', "/msg/", 1)
}

/// The schema data of `ty`: its `.msg` text, then for each type it uses
/// an empty line, a line of 80 `=`, `MSG: pkg/Type` and that type's text,
/// byte for byte as rosbag2's `LocalMessageDefinitionSource` writes it.
#[must_use]
pub fn schema_text(ty: &str) -> String {
    let uses = TYPES
        .iter()
        .find(|(name, _)| *name == ty)
        .map_or(&[][..], |(_, uses)| uses);
    let mut out = text(ty).to_owned();
    for used in uses {
        out.push('\n');
        out.push_str(&"=".repeat(80));
        out.push_str("\nMSG: ");
        out.push_str(used);
        out.push('\n');
        out.push_str(text(used));
    }
    out
}

/// A ROS topic name for feature column `column` under `/features/`:
/// characters other than letters, digits and `_` become `_`, and a
/// leading digit gets a `c` before it (a ROS name's tokens start with a
/// letter or `_`).
#[must_use]
pub fn feature_topic(column: &str) -> String {
    let mut token: String = column
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    while token.contains("__") {
        token = token.replace("__", "_");
    }
    if token.is_empty() || token.starts_with(|c: char| c.is_ascii_digit()) {
        token.insert(0, 'c');
    }
    format!("/features/{token}")
}

/// The feature topics of `columns`, in order: [`feature_topic`], with
/// `_2`, `_3`… after a name an earlier column already took.
#[must_use]
pub fn feature_topics(columns: &[String]) -> Vec<String> {
    let mut topics: Vec<String> = Vec::with_capacity(columns.len());
    for column in columns {
        let base = feature_topic(column);
        let mut topic = base.clone();
        let mut n = 1;
        while topics.contains(&topic) {
            n += 1;
            topic = format!("{base}_{n}");
        }
        topics.push(topic);
    }
    topics
}

fn encode(what: &str, e: &::mcap::McapError) -> Error {
    Error::Encode {
        what: what.to_owned(),
        message: e.to_string(),
    }
}

/// The bag's writer.
struct Bag {
    writer: Writer<Cursor<Vec<u8>>>,
    schemas: BTreeMap<&'static str, u16>,
}

/// A channel and its next sequence number.
struct Channel {
    id: u16,
    sequence: u32,
}

impl Bag {
    fn channel(&mut self, topic: &str, ty: &'static str) -> Result<Channel> {
        let schema_id = if let Some(id) = self.schemas.get(ty) {
            *id
        } else {
            let id = self
                .writer
                .add_schema(&schema_name(ty), "ros2msg", schema_text(ty).as_bytes())
                .map_err(|e| encode("an MCAP schema", &e))?;
            self.schemas.insert(ty, id);
            id
        };
        let metadata = BTreeMap::from([("offered_qos_profiles".to_owned(), String::new())]);
        let id = self
            .writer
            .add_channel(schema_id, topic, "cdr", &metadata)
            .map_err(|e| encode("an MCAP channel", &e))?;
        Ok(Channel { id, sequence: 0 })
    }

    fn write(&mut self, channel: &mut Channel, nanos: u64, message: cdr::Writer) -> Result<()> {
        let header = MessageHeader {
            channel_id: channel.id,
            sequence: channel.sequence,
            log_time: nanos,
            publish_time: nanos,
        };
        channel.sequence += 1;
        self.writer
            .write_to_known_channel(&header, &message.finish())
            .map_err(|e| encode("an MCAP message", &e))
    }
}

/// `(sec, nanosec)` as CDR's `int32 sec, uint32 nanosec`, saturating
/// `sec` at `i32::MAX` (68 years: no trajectory is that long).
fn time(w: &mut cdr::Writer, (sec, nanosec): (u64, u32)) {
    w.i32(i32::try_from(sec).unwrap_or(i32::MAX)).u32(nanosec);
}

fn header(w: &mut cdr::Writer, stamp: (u64, u32), frame: &str) {
    time(w, stamp);
    w.string(frame);
}

/// The bag of `timed` in `scene`.
///
/// # Errors
/// [`Error::Encode`] if the MCAP writer fails (it writes to memory: only
/// on more channels or schemas than the format allows).
pub fn to_bag(scene: &Scene, timed: &TimedSolution) -> Result<Vec<u8>> {
    let options = WriteOptions::new()
        .profile("ros2")
        .library(concat!("cgda ", env!("CARGO_PKG_VERSION")))
        .compression(None);
    let writer = options
        .create(Cursor::new(Vec::new()))
        .map_err(|e| encode("an MCAP header", &e))?;
    let mut bag = Bag {
        writer,
        schemas: BTreeMap::new(),
    };
    let track = Track::new(scene, timed);
    let t = &timed.timed;
    let rate = t.rate_hz();
    let frame = scene.chain.base();
    let names: Vec<&str> = scene.chain.joint_names().collect();

    let mut trajectory = bag.channel("/joint_trajectory", "trajectory_msgs/JointTrajectory")?;
    let mut states = bag.channel("/joint_states", "sensor_msgs/JointState")?;
    let mut tool = bag.channel("/tool_point", "geometry_msgs/PointStamped")?;
    let mut features = Vec::new();
    for topic in feature_topics(scene.columns()) {
        features.push(bag.channel(&topic, "std_msgs/Float64")?);
    }

    let mut w = cdr::Writer::new();
    header(&mut w, (0, 0), frame);
    w.strings(&names).count(t.len());
    for r in 0..t.len() {
        w.f64s(t.position(r))
            .f64s(t.velocity(r))
            .f64s(t.acceleration(r))
            .f64s(&[]);
        time(&mut w, row_time(r, rate));
    }
    bag.write(&mut trajectory, 0, w)?;

    for r in 0..t.len() {
        let stamp = row_time(r, rate);
        let now = stamp.0 * 1_000_000_000 + u64::from(stamp.1);
        let mut w = cdr::Writer::new();
        header(&mut w, stamp, frame);
        w.strings(&names)
            .f64s(t.position(r))
            .f64s(t.velocity(r))
            .f64s(&[]);
        bag.write(&mut states, now, w)?;
        let p = track.tool[r];
        let mut w = cdr::Writer::new();
        header(&mut w, stamp, frame);
        w.f64(p[0]).f64(p[1]).f64(p[2]);
        bag.write(&mut tool, now, w)?;
        for (channel, v) in features.iter_mut().zip(timed.features.row(r)) {
            let mut w = cdr::Writer::new();
            w.f64(*v);
            bag.write(channel, now, w)?;
        }
    }
    let mut writer = bag.writer;
    writer
        .finish()
        .map_err(|e| encode("the MCAP summary", &e))?;
    Ok(writer.into_inner().into_inner())
}
