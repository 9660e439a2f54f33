//! The timed trajectory as an MCAP file, for Foxglove and any MCAP
//! reader.
//!
//! Every channel's messages are JSON (message encoding `json`) described
//! by a JSON Schema (schema encoding `jsonschema`): Foxglove shows them
//! (raw messages, plots, the state transitions of the painted cells)
//! without configuration, and any reader can decode them without a
//! message definition. The channels:
//!
//! | topic | schema | one message |
//! |---|---|---|
//! | `/joint_states` | `sensor_msgs/msg/JointState` | per row: names, positions (rad), velocities (rad/s), `effort` empty |
//! | `/tool_point` | `geometry_msgs/msg/PointStamped` | per row: the tool point, metres, in the chain's base frame |
//! | `/features` | `cgda/Features` | per row: each feature column by name, in its units |
//! | `/paint/cells` | `cgda/PaintCells` | per row, per paint feature: the grid's shape, `painted` per cell (row-major), the count and percentage |
//! | `/targets` | `cgda/PointTarget` | per reference point, at its time t_k: the wanted features |
//! | `/scene/targets` | `cgda/SceneTargets` | once, at 0: the points the hand must reach (cell centres, circle points), metres |
//!
//! A scene with several paint features has `/paint/cells/0`, `/1`, …
//! The JointState and PointStamped messages have the ROS 2 messages'
//! field names (`header.frame_id`, `name`, `position`, `point.x`…), but
//! every time is Foxglove's JSON time, `{"sec", "nsec"}` (its
//! `foxglove.Timestamp`; a JSON Schema property titled `time`), which
//! Foxglove recognises as a time, rather than ROS 2's `nanosec`.
//!
//! It is not a ROS 2 bag that `ros2 bag play` replays: that is
//! [`super::ros2bag`], with CDR messages and `ros2msg` schemas. This
//! file is what any JSON reader decodes without a message definition.
//!
//! **Clock.** Log and publish times are the trajectory's own clock,
//! starting at 0 (the Unix epoch): row `r` is logged at `r / rate` exactly
//! ([`super::row_time`]); the messages' stamps say the same time.
//! Chunks are not compressed (the crate is built without zstd and lz4).
//!
//! ## References
//! - MCAP format specification, <https://mcap.dev/spec> (records, the
//!   `json` message encoding and `jsonschema` schema encoding in the
//!   well-known encodings appendix).
//! - Foxglove, message schemas: `Timestamp` (`sec`, `nsec`) and the JSON
//!   Schemas of its `foxglove.*` types (`"title": "time"`).
//! - ROS 2 `common_interfaces`: `sensor_msgs/msg/JointState.msg`,
//!   `geometry_msgs/msg/PointStamped.msg`, `std_msgs/msg/Header.msg`.

use std::collections::BTreeMap;
use std::io::Cursor;

use ::mcap::records::MessageHeader;
use ::mcap::{WriteOptions, Writer};
use serde_json::{Value, json};

use super::{PointTarget, Track, row_time, seconds};
use crate::error::{Error, Result};
use crate::scene::Scene;
use crate::task::TimedSolution;

/// The MCAP profile: none of the well-known ones (the messages are not
/// CDR), so empty, as the specification asks for custom data.
const PROFILE: &str = "";

/// Foxglove's JSON time (its `foxglove.Timestamp` schemas' `timestamp`):
/// an object titled `time` of `sec` and `nsec`.
fn time_schema() -> Value {
    json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
        }
    })
}

fn header_schema() -> Value {
    json!({
        "type": "object",
        "properties": {
            "stamp": time_schema(),
            "frame_id": {"type": "string"}
        }
    })
}

fn numbers() -> Value {
    json!({"type": "array", "items": {"type": "number"}})
}

fn stamp(row: usize, rate: f64) -> Value {
    let (sec, nsec) = row_time(row, rate);
    json!({"sec": sec, "nsec": nsec})
}

fn encode(what: &str, e: &::mcap::McapError) -> Error {
    Error::Encode {
        what: what.to_owned(),
        message: e.to_string(),
    }
}

/// One channel being written.
struct Channel {
    id: u16,
    sequence: u32,
}

struct File {
    writer: Writer<Cursor<Vec<u8>>>,
}

impl File {
    fn channel(&mut self, topic: &str, schema_name: &str, schema: &Value) -> Result<Channel> {
        let data = schema.to_string();
        let schema_id = self
            .writer
            .add_schema(schema_name, "jsonschema", data.as_bytes())
            .map_err(|e| encode("an MCAP schema", &e))?;
        let id = self
            .writer
            .add_channel(schema_id, topic, "json", &BTreeMap::new())
            .map_err(|e| encode("an MCAP channel", &e))?;
        Ok(Channel { id, sequence: 0 })
    }

    fn write(&mut self, channel: &mut Channel, nanos: u64, message: &Value) -> Result<()> {
        let header = MessageHeader {
            channel_id: channel.id,
            sequence: channel.sequence,
            log_time: nanos,
            publish_time: nanos,
        };
        channel.sequence += 1;
        self.writer
            .write_to_known_channel(&header, message.to_string().as_bytes())
            .map_err(|e| encode("an MCAP message", &e))
    }
}

fn nanos((sec, nanosec): (u64, u32)) -> u64 {
    sec * 1_000_000_000 + u64::from(nanosec)
}

/// The MCAP file of `timed` in `scene`, with the reference's `targets`.
///
/// # Errors
/// [`Error::Encode`] if the MCAP writer fails (it writes to memory: only
/// on more channels or schemas than the format allows).
pub fn to_mcap(scene: &Scene, timed: &TimedSolution, targets: &[PointTarget]) -> Result<Vec<u8>> {
    let options = WriteOptions::new()
        .profile(PROFILE)
        .library(concat!("cgda ", env!("CARGO_PKG_VERSION")))
        .compression(None);
    let writer = options
        .create(Cursor::new(Vec::new()))
        .map_err(|e| encode("an MCAP header", &e))?;
    let mut file = File { writer };
    let track = Track::new(scene, timed);
    let t = &timed.timed;
    let rate = t.rate_hz();
    let columns = scene.columns();
    let frame = scene.chain.base();

    let mut ch = channels(&mut file, scene, track.walls.len())?;
    let targets_of_scene: Vec<Value> = scene
        .targets()
        .iter()
        .map(|t| {
            json!({
                "name": t.name,
                "point": {"x": t.point[0], "y": t.point[1], "z": t.point[2]},
                "tolerance": t.tolerance
            })
        })
        .collect();
    file.write(
        &mut ch.scene_targets,
        0,
        &json!({"frame_id": frame, "targets": targets_of_scene}),
    )?;
    // The reference's points interleaved with the rows, in time order.
    let mut pending = targets.iter().enumerate().peekable();
    for r in 0..t.len() {
        let now = nanos(row_time(r, rate));
        while let Some((k, p)) = pending.next_if(|(_, p)| nanos(seconds(p.time_s)) <= now) {
            write_target(&mut file, &mut ch.point_targets, timed, columns, k, p)?;
        }
        write_row(&mut file, &mut ch, scene, timed, &track, r)?;
    }
    for (k, p) in pending {
        write_target(&mut file, &mut ch.point_targets, timed, columns, k, p)?;
    }
    let mut writer = file.writer;
    writer
        .finish()
        .map_err(|e| encode("the MCAP summary", &e))?;
    Ok(writer.into_inner().into_inner())
}

/// The channels of a file.
struct Channels {
    joint_states: Channel,
    tool_point: Channel,
    features: Channel,
    /// One per paint feature.
    cells: Vec<Channel>,
    point_targets: Channel,
    scene_targets: Channel,
}

/// Adds the schemas and channels of `scene`'s file, with `walls` paint
/// features.
fn channels(file: &mut File, scene: &Scene, walls: usize) -> Result<Channels> {
    let joint_states = file.channel(
        "/joint_states",
        "sensor_msgs/msg/JointState",
        &json!({
            "type": "object",
            "properties": {
                "header": header_schema(),
                "name": {"type": "array", "items": {"type": "string"}},
                "position": numbers(),
                "velocity": numbers(),
                "effort": numbers()
            }
        }),
    )?;
    let tool_point = file.channel(
        "/tool_point",
        "geometry_msgs/msg/PointStamped",
        &json!({
            "type": "object",
            "properties": {
                "header": header_schema(),
                "point": {
                    "type": "object",
                    "properties": {
                        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}
                    }
                }
            }
        }),
    )?;
    let columns = scene.columns();
    let mut properties = serde_json::Map::new();
    properties.insert("timestamp".into(), time_schema());
    for c in columns {
        properties.insert(c.clone(), json!({"type": "number"}));
    }
    let features = file.channel(
        "/features",
        "cgda/Features",
        &json!({"type": "object", "properties": properties}),
    )?;
    let cells_schema = json!({
        "type": "object",
        "properties": {
            "timestamp": time_schema(),
            "rows": {"type": "integer"},
            "columns": {"type": "integer"},
            "painted": {"type": "array", "items": {"type": "boolean"}},
            "painted_count": {"type": "integer"},
            "painted_pct": {"type": "number"}
        }
    });
    let mut cells = Vec::new();
    for i in 0..walls {
        let topic = if walls == 1 {
            "/paint/cells".to_owned()
        } else {
            format!("/paint/cells/{i}")
        };
        cells.push(file.channel(&topic, "cgda/PaintCells", &cells_schema)?);
    }
    let point_targets = file.channel(
        "/targets",
        "cgda/PointTarget",
        &json!({
            "type": "object",
            "properties": {
                "index": {"type": "integer"},
                "time_s": {"type": "number"},
                "columns": {"type": "array", "items": {"type": "string"}},
                "target": numbers(),
                "arrival_s": {"type": "number"}
            }
        }),
    )?;
    let scene_targets = file.channel(
        "/scene/targets",
        "cgda/SceneTargets",
        &json!({
            "type": "object",
            "properties": {
                "frame_id": {"type": "string"},
                "targets": {"type": "array", "items": {"type": "object", "properties": {
                    "name": {"type": "string"},
                    "point": {"type": "object", "properties": {
                        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}
                    }},
                    "tolerance": {"type": "number"}
                }}}
            }
        }),
    )?;

    Ok(Channels {
        joint_states,
        tool_point,
        features,
        cells,
        point_targets,
        scene_targets,
    })
}

/// Row `r`'s messages.
fn write_row(
    file: &mut File,
    ch: &mut Channels,
    scene: &Scene,
    timed: &TimedSolution,
    track: &Track,
    r: usize,
) -> Result<()> {
    let t = &timed.timed;
    let rate = t.rate_hz();
    let now = nanos(row_time(r, rate));
    let frame = scene.chain.base();
    let names: Vec<&str> = scene.chain.joint_names().collect();
    let columns = scene.columns();
    let header = json!({"stamp": stamp(r, rate), "frame_id": frame});
    file.write(
        &mut ch.joint_states,
        now,
        &json!({
            "header": header,
            "name": names,
            "position": t.position(r),
            "velocity": t.velocity(r),
            "effort": []
        }),
    )?;
    let p = track.tool[r];
    file.write(
        &mut ch.tool_point,
        now,
        &json!({"header": header, "point": {"x": p[0], "y": p[1], "z": p[2]}}),
    )?;
    let mut values = serde_json::Map::new();
    values.insert("timestamp".into(), stamp(r, rate));
    for (c, v) in columns.iter().zip(timed.features.row(r)) {
        values.insert(c.clone(), json!(v));
    }
    file.write(&mut ch.features, now, &Value::Object(values))?;
    for (wall, channel) in track.walls.iter().zip(&mut ch.cells) {
        let painted: Vec<bool> = (0..wall.corners.len())
            .map(|c| wall.painted_at(c, r))
            .collect();
        let count = painted.iter().filter(|p| **p).count();
        file.write(
            channel,
            now,
            &json!({
                "timestamp": stamp(r, rate),
                "rows": wall.shape.0,
                "columns": wall.shape.1,
                "painted": painted,
                "painted_count": count,
                "painted_pct": 100.0 * count as f64 / wall.corners.len().max(1) as f64
            }),
        )?;
    }
    Ok(())
}

fn write_target(
    file: &mut File,
    channel: &mut Channel,
    timed: &TimedSolution,
    columns: &[String],
    k: usize,
    p: &PointTarget,
) -> Result<()> {
    let arrival = timed.points.get(k).map(|a| a.arrival_s);
    file.write(
        channel,
        nanos(seconds(p.time_s)),
        &json!({
            "index": k,
            "time_s": p.time_s,
            "columns": columns,
            "target": p.values,
            "arrival_s": arrival
        }),
    )
}
