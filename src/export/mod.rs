//! Writers over the timed trajectory: ROS 2 messages, MCAP files and an
//! animated HTML replay; the export formats are registered once, in
//! [`FORMATS`].
//!
//! Each writer takes a scene and a [`TimedSolution`] (the solution's path
//! re-timed on the reference's clock by [`crate::timing`]) and formats it;
//! none of them times, searches or measures anything of its own, so the
//! positions they write are the rows of `cgda search --joints` bit for bit.
//!
//! - [`ros2`]: a `trajectory_msgs/msg/JointTrajectory`, or the
//!   `control_msgs/action/FollowJointTrajectory` goal that carries it, as
//!   YAML (what `ros2 action send_goal` and `ros2 topic pub` read) or JSON.
//! - [`ros2bag`]: a ROS 2 bag (MCAP, `ros2msg` schemas, CDR messages
//!   from [`cdr`]) of the joint states, the tool point, the features and
//!   the trajectory, for `ros2 bag play`.
//! - [`mcap`]: an MCAP file with the joint states, the tool point, the
//!   features and the targets, as JSON messages with JSON schemas.
//! - [`yarp`]: a `yarpdatadumper` folder of the joint positions in
//!   degrees, for `yarpdataplayer`.
//! - [`replay`]: a self-contained HTML page animating the arm, the wall and
//!   the hand's trail.
//!
//! ## Clock
//! Row `r` of a trajectory at `rate` rows per second is at exactly
//! `r / rate` seconds. The writers compute every time from the row index
//! and the rate ([`row_time`]), never by adding steps, so there is no
//! drift: with an integer rate the nanoseconds are exact integers.
//!
//! ## What the scene shows along the trajectory
//! [`Track`] runs the scene's features over the timed rows exactly as
//! [`crate::task::time_solution`] measures them (the first row is the
//! initial configuration, observed like any sample), and records when each
//! wall cell was first painted, so a writer can show any frame's cells.

pub mod cdr;
mod formats;
pub mod mcap;
pub mod replay;
pub mod ros2;
pub mod ros2bag;
#[cfg(test)]
mod rosidl;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_ros2;
#[cfg(test)]
mod tests_ros2bag;
pub mod yarp;

pub use formats::{FORMATS, Format, Options, Trajectory, Written, format};

use crate::robot::kinematics;
use crate::scene::{AnyFeature, FeatureState, Scene};
use crate::task::{Solution, TimedSolution};

/// Nanoseconds in a second.
const NANOS: u128 = 1_000_000_000;

/// The time of row `row` at `rate_hz` rows per second, as whole seconds
/// and nanoseconds (`nanosec < 1e9`), the shape of ROS 2's
/// `builtin_interfaces/Duration` and `Time`.
///
/// An integer rate is exact integer arithmetic: `row · 1e9 / rate`
/// rounded to the nearest nanosecond. Another rate is `row / rate` in
/// floating point, rounded to the nearest nanosecond.
#[must_use]
pub fn row_time(row: usize, rate_hz: f64) -> (u64, u32) {
    let nanos = if rate_hz.fract() == 0.0 && (1.0..1e15).contains(&rate_hz) {
        let rate = rate_hz as u128;
        (row as u128 * NANOS + rate / 2) / rate
    } else {
        (row as f64 / rate_hz * 1e9).round() as u128
    };
    ((nanos / NANOS) as u64, (nanos % NANOS) as u32)
}

/// `s` seconds (not negative) as whole seconds and nanoseconds, rounded to
/// the nearest nanosecond.
#[must_use]
pub fn seconds(s: f64) -> (u64, u32) {
    let nanos = (s.max(0.0) * 1e9).round() as u128;
    ((nanos / NANOS) as u64, (nanos % NANOS) as u32)
}

/// A point of the reference: when it should be reached and the feature
/// values wanted there.
#[derive(Debug, Clone, PartialEq)]
pub struct PointTarget {
    /// t_k, seconds.
    pub time_s: f64,
    /// The features wanted, in the scene's columns and units.
    pub values: Vec<f64>,
}

impl PointTarget {
    /// The targets a solution records.
    #[must_use]
    pub fn from_solution(solution: &Solution) -> Vec<Self> {
        solution
            .points
            .iter()
            .map(|p| Self {
                time_s: p.time_s,
                values: p.target.clone(),
            })
            .collect()
    }
}

/// A paint feature's wall along a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct WallTrack {
    /// Which of the scene's features it is.
    pub feature: usize,
    /// Rows and columns of cells.
    pub shape: (usize, usize),
    /// Each cell's corners, metres, world frame (row-major cells).
    pub corners: Vec<[[f64; 3]; 4]>,
    /// Per cell, the first row at which it is painted (`None`: never).
    pub painted_row: Vec<Option<usize>>,
}

impl WallTrack {
    /// Whether cell `cell` is painted at row `row`.
    #[must_use]
    pub fn painted_at(&self, cell: usize, row: usize) -> bool {
        self.painted_row[cell].is_some_and(|r| r <= row)
    }

    /// The cells painted at row `row`, in order.
    #[must_use]
    pub fn painted(&self, row: usize) -> Vec<usize> {
        (0..self.corners.len())
            .filter(|&c| self.painted_at(c, row))
            .collect()
    }
}

/// What the scene shows along a timed trajectory, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Rows per second.
    pub rate_hz: f64,
    /// The tool point at each row, metres, world frame.
    pub tool: Vec<[f64; 3]>,
    /// Every paint feature's wall.
    pub walls: Vec<WallTrack>,
}

impl Track {
    /// Runs `scene`'s features over `timed`'s rows.
    #[must_use]
    pub fn new(scene: &Scene, timed: &TimedSolution) -> Self {
        let rows = timed.timed.len();
        let tool: Vec<[f64; 3]> = (0..rows)
            .map(|r| kinematics::tool_point(&scene.chain, timed.timed.position(r)))
            .collect();
        let mut walls: Vec<WallTrack> = scene
            .features
            .iter()
            .enumerate()
            .filter_map(|(i, f)| {
                let AnyFeature::Paint(p) = f else {
                    return None;
                };
                let corners: Vec<[[f64; 3]; 4]> = f
                    .markers(&f.initial_state())
                    .iter()
                    .map(|m| m.corners)
                    .collect();
                Some(WallTrack {
                    feature: i,
                    shape: (p.cells() / p.columns.max(1), p.columns),
                    painted_row: vec![None; corners.len()],
                    corners,
                })
            })
            .collect();
        let mut state = scene.initial_state();
        for (r, point) in tool.iter().enumerate() {
            if r > 0 {
                scene.observe(*point, &mut state.features);
            }
            for wall in &mut walls {
                if let FeatureState::Paint(cells) = state.features[wall.feature] {
                    for (c, row) in wall.painted_row.iter_mut().enumerate() {
                        if row.is_none() && cells.contains(c) {
                            *row = Some(r);
                        }
                    }
                }
            }
        }
        Self {
            rate_hz: timed.timed.rate_hz(),
            tool,
            walls,
        }
    }
}

/// Formats a finite `f64` so that YAML 1.1 (PyYAML, which the ROS 2
/// command-line tools use), YAML 1.2 and JSON all read it as a float: it
/// round-trips, always has a decimal point (`0.0`, not `0`, which
/// `rosidl` refuses for a `float64` field) and a signed exponent
/// (`1.0e-7`, not `1e-7`, which YAML 1.1 reads as a string).
#[must_use]
pub fn float(v: f64) -> String {
    let text = format!("{v:?}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => {
            let mantissa = if mantissa.contains('.') {
                mantissa.to_owned()
            } else {
                format!("{mantissa}.0")
            };
            let exponent = if exponent.starts_with('-') {
                exponent.to_owned()
            } else {
                format!("+{exponent}")
            };
            format!("{mantissa}e{exponent}")
        }
        None if text.contains('.') || !v.is_finite() => text,
        None => format!("{text}.0"),
    }
}
