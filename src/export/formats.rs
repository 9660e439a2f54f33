//! The one registry of export formats: [`FORMATS`], one entry per format,
//! each a name, a one-line summary and the function that writes it.
//!
//! Every adapter goes through it: `cgda export --to` takes its choices and
//! their help from it, and Python's `cgda.export` looks its `to` up in it
//! ([`format`]). A new format is one writer and one entry here.
//!
//! A writer gets the scene, the solution and its timed trajectory
//! ([`Trajectory`]) and the [`Options`] (each writer reads the ones it
//! needs), and returns what to write ([`Written`]): one file's bytes, or a
//! folder's files.

use std::path::Path;

use super::{PointTarget, mcap, ros2, ros2bag, yarp};
use crate::error::{Error, Field, Result};
use crate::output::Batch;
use crate::scene::Scene;
use crate::task::{Solution, TimedSolution};

/// What a writer formats: a solution in its scene, timed.
#[derive(Debug, Clone, Copy)]
pub struct Trajectory<'a> {
    /// The scene the solution was searched in.
    pub scene: &'a Scene,
    /// The solution (its points' targets).
    pub solution: &'a Solution,
    /// Its path timed on the reference's clock.
    pub timed: &'a TimedSolution,
}

/// The writers' settings; each format reads the ones it needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// ROS 2 messages: the action goal or the trajectory message alone.
    pub message: ros2::Message,
    /// ROS 2 messages: keep every `every`-th row (and the last); 1 keeps
    /// them all.
    pub every: usize,
    /// ROS 2 messages: the header's `frame_id` (`None`: the chain's base
    /// link).
    pub frame_id: Option<String>,
    /// The goal's position tolerance of every joint at the end, degrees
    /// (mm for a prismatic joint).
    pub goal_tolerance_deg: f64,
    /// The goal's `goal_time_tolerance`: how late the end may be reached,
    /// seconds.
    pub goal_time_tolerance_s: f64,
    /// YARP: the port `info.log` names.
    pub port: String,
}

impl Default for Options {
    /// The goal (what a `FollowJointTrajectory` controller executes),
    /// every row, the chain's base as the frame, 1° at the end and 0.5 s
    /// late (round values, well inside the timed path's own error: its
    /// rows are exact), and TEO's right arm's state port.
    fn default() -> Self {
        Self {
            message: ros2::Message::Goal,
            every: 1,
            frame_id: None,
            goal_tolerance_deg: 1.0,
            goal_time_tolerance_s: 0.5,
            port: yarp::TEO_RIGHT_ARM_STATE.to_owned(),
        }
    }
}

impl Options {
    /// Checks every value.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field: `every` 0, a
    /// tolerance negative or not finite, a time tolerance that does not
    /// fit ROS 2's `Duration` (an `int32` of seconds).
    pub fn check(&self) -> Result<()> {
        let invalid = |field, message: String| Err(Error::InvalidParameter { field, message });
        if self.every == 0 {
            return invalid(
                Field::Every,
                "0 keeps no point; give 1 to keep every row, or more".into(),
            );
        }
        for (field, v) in [
            (Field::GoalTolerance, self.goal_tolerance_deg),
            (Field::GoalTimeTolerance, self.goal_time_tolerance_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return invalid(
                    field,
                    format!("{v} is not a tolerance; give a number, 0 or more"),
                );
            }
        }
        if self.goal_time_tolerance_s > f64::from(i32::MAX) {
            return invalid(
                Field::GoalTimeTolerance,
                format!(
                    "{} s does not fit a ROS 2 Duration, whose sec is an int32 (at most {} s)",
                    self.goal_time_tolerance_s,
                    i32::MAX
                ),
            );
        }
        Ok(())
    }

    /// The ROS 2 messages' settings in `scene`.
    fn ros2(&self, scene: &Scene) -> ros2::Options {
        ros2::Options {
            frame_id: self
                .frame_id
                .clone()
                .unwrap_or_else(|| scene.chain.base().to_owned()),
            every: self.every,
            goal_tolerance: self.goal_tolerance_deg.to_radians(),
            goal_time_tolerance_s: self.goal_time_tolerance_s,
        }
    }
}

/// What a writer returns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Written {
    /// One file's bytes.
    File(Vec<u8>),
    /// A folder's files: each name inside it and its bytes.
    Folder(Vec<(&'static str, Vec<u8>)>),
}

impl Written {
    /// The bytes written, every file together.
    #[must_use]
    pub fn size(&self) -> usize {
        match self {
            Self::File(bytes) => bytes.len(),
            Self::Folder(files) => files.iter().map(|(_, b)| b.len()).sum(),
        }
    }

    /// The batch that writes it at `path` (the file, or the folder and
    /// its files), all or nothing.
    #[must_use]
    pub fn batch(self, path: &Path) -> Batch {
        let mut batch = Batch::new();
        match self {
            Self::File(bytes) => {
                batch.file(path, bytes);
            }
            Self::Folder(files) => {
                batch.dir(path);
                for (name, bytes) in files {
                    batch.file(path.join(name), bytes);
                }
            }
        }
        batch
    }
}

/// A registered export format, as listed in [`FORMATS`].
#[derive(Clone, Copy)]
pub struct Format {
    /// Its name (`cgda export --to`'s value, Python's `to`).
    pub name: &'static str,
    /// One line on what it holds and what reads it.
    pub summary: &'static str,
    /// Whether it writes a folder rather than a file.
    pub folder: bool,
    /// Formats the trajectory.
    pub write: fn(&Trajectory<'_>, &Options) -> Result<Written>,
}

impl std::fmt::Debug for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Format")
            .field("name", &self.name)
            .field("folder", &self.folder)
            .finish_non_exhaustive()
    }
}

impl Format {
    /// Checks `options`, then formats `trajectory`.
    ///
    /// # Errors
    /// As [`Options::check`], and as the format's writer.
    pub fn export(&self, trajectory: &Trajectory<'_>, options: &Options) -> Result<Written> {
        options.check()?;
        (self.write)(trajectory, options)
    }
}

/// The ROS 2 message `options` asks for, as JSON or YAML.
fn message(trajectory: &Trajectory<'_>, options: &Options, json: bool) -> Written {
    let scene = trajectory.scene;
    let names: Vec<String> = scene.chain.joint_names().map(String::from).collect();
    let ros2 = options.ros2(scene);
    let text = if json {
        ros2::to_json(options.message, &names, trajectory.timed, &ros2)
    } else {
        ros2::to_yaml(options.message, &names, trajectory.timed, &ros2)
    };
    Written::File(text.into_bytes())
}

/// The registered formats, in the order help lists them.
pub const FORMATS: &[Format] = &[
    Format {
        name: "ros2-yaml",
        summary: "A ROS 2 message as YAML (what `ros2 action send_goal` and `ros2 topic pub` read)",
        folder: false,
        write: |t, o| Ok(message(t, o, false)),
    },
    Format {
        name: "ros2-json",
        summary: "The same message as JSON",
        folder: false,
        write: |t, o| Ok(message(t, o, true)),
    },
    Format {
        name: "csv",
        summary: "The timed trajectory as CSV: t, then the joints' positions, velocities and \
                  accelerations, as the search writes its joints file",
        folder: false,
        write: |t, _| Ok(Written::File(t.timed.joints.to_csv().into_bytes())),
    },
    Format {
        name: "mcap",
        summary: "An MCAP file for Foxglove: joint states, tool point, features, painted cells, \
                  targets (JSON messages, so not a bag `ros2 bag play` replays; see ros2-bag)",
        folder: false,
        write: |t, _| {
            let targets = PointTarget::from_solution(t.solution);
            mcap::to_mcap(t.scene, t.timed, &targets).map(Written::File)
        },
    },
    Format {
        name: "ros2-bag",
        summary: "A ROS 2 bag (MCAP with ros2msg schemas and CDR messages): /joint_states, \
                  /joint_trajectory, /tool_point, /features/<column>, for `ros2 bag play`",
        folder: false,
        write: |t, _| ros2bag::to_bag(t.scene, t.timed).map(Written::File),
    },
    Format {
        name: "yarp",
        summary: "A yarpdatadumper folder: data.log with the joint positions in degrees and \
                  info.log naming the port, for `yarpdataplayer`",
        folder: true,
        write: |t, o| {
            let dump = yarp::to_dump(t.timed, &o.port);
            Ok(Written::Folder(vec![
                ("data.log", dump.data.into_bytes()),
                ("info.log", dump.info.into_bytes()),
            ]))
        },
    },
];

/// The registered format called `name`.
///
/// # Errors
/// [`Error::UnknownFormat`] for a name not in [`FORMATS`].
pub fn format(name: &str) -> Result<&'static Format> {
    FORMATS
        .iter()
        .find(|f| f.name == name)
        .ok_or_else(|| Error::UnknownFormat {
            name: name.to_owned(),
            available: FORMATS
                .iter()
                .map(|f| f.name)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_are_registered_once_each_with_a_summary() {
        let mut names: Vec<&str> = FORMATS.iter().map(|f| f.name).collect();
        assert!(FORMATS.iter().all(|f| !f.summary.is_empty()));
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), FORMATS.len());
        for f in FORMATS {
            assert_eq!(format(f.name).unwrap().name, f.name);
        }
        let e = format("bag").unwrap_err();
        assert_eq!(
            e.to_string(),
            "no export format `bag`; available: ros2-yaml, ros2-json, csv, mcap, ros2-bag, yarp"
        );
    }

    #[test]
    fn options_are_checked_by_field() {
        assert!(Options::default().check().is_ok());
        let field = |o: Options| match o.check() {
            Err(Error::InvalidParameter { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let base = Options::default;
        assert_eq!(field(Options { every: 0, ..base() }), Field::Every);
        for v in [-1.0, f64::NAN, f64::INFINITY] {
            let o = Options {
                goal_tolerance_deg: v,
                ..base()
            };
            assert_eq!(field(o), Field::GoalTolerance);
            let o = Options {
                goal_time_tolerance_s: v,
                ..base()
            };
            assert_eq!(field(o), Field::GoalTimeTolerance);
        }
        let o = Options {
            goal_time_tolerance_s: f64::from(i32::MAX) + 1.0,
            ..base()
        };
        assert_eq!(field(o), Field::GoalTimeTolerance);
    }
}
