//! `cgda export`: the timed trajectory for robots (ROS 2 messages, CSV,
//! MCAP).

use std::path::PathBuf;

use anyhow::Result;
use clap::builder::{PossibleValue, PossibleValuesParser};
use clap::{Args, ValueEnum};

use cgda::export::{self, Trajectory, ros2};
use cgda::scene::{AnyFeature, Scene};
use cgda::task::TimedSolution;

use super::retime::{Loaded, SolutionArgs, summary_line};

/// The largest single argument Linux passes to a program (MAX_ARG_STRLEN):
/// a goal given to `ros2 action send_goal` as `"$(cat FILE)"` must fit.
const MAX_ARGUMENT: usize = 128 * 1024;

/// The registered formats ([`export::FORMATS`]), for `--to`: names and
/// summaries.
fn formats() -> PossibleValuesParser {
    PossibleValuesParser::new(
        export::FORMATS
            .iter()
            .map(|f| PossibleValue::new(f.name).help(f.summary)),
    )
}

/// Which ROS 2 message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum MessageKind {
    /// trajectory_msgs/msg/JointTrajectory.
    Trajectory,
    /// A control_msgs/action/FollowJointTrajectory goal (the trajectory
    /// and tolerances).
    Goal,
}

/// `cgda export`'s arguments (the help text is on the subcommand).
#[derive(Args)]
pub(crate) struct ExportArgs {
    #[command(flatten)]
    input: SolutionArgs,
    /// The output format.
    #[arg(long, value_parser = formats())]
    to: String,
    /// The output file (the folder, for yarp).
    #[arg(short, long)]
    output: PathBuf,
    /// ros2-yaml/ros2-json: the goal of a FollowJointTrajectory action
    /// (for `ros2 action send_goal`) or the JointTrajectory message alone
    /// (for `ros2 topic pub`).
    #[arg(long, value_enum, default_value = "goal")]
    message: MessageKind,
    /// ros2-yaml/ros2-json: keep every N-th row of the timed trajectory as
    /// a point (and always the last); time_from_start stays exact.
    #[arg(long, value_name = "N", default_value_t = export::Options::default().every)]
    every: usize,
    /// ros2-yaml/ros2-json: the controller, for the command line printed.
    #[arg(long, default_value = "joint_trajectory_controller")]
    controller: String,
    /// ros2-yaml/ros2-json: the header's frame_id [default: the chain's
    /// base link].
    #[arg(long)]
    frame_id: Option<String>,
    /// The goal's position tolerance of every joint at the end, degrees.
    #[arg(long, value_name = "DEG", default_value_t = export::Options::default().goal_tolerance_deg)]
    goal_tolerance: f64,
    /// The goal's goal_time_tolerance: how late the end may be reached,
    /// seconds.
    #[arg(long, value_name = "S", default_value_t = export::Options::default().goal_time_tolerance_s)]
    goal_time_tolerance: f64,
    /// yarp: the port info.log names, which yarpdataplayer opens and
    /// writes the rows to [default: TEO's right arm's state port].
    #[arg(long, default_value_t = export::Options::default().port)]
    port: String,
}

impl ExportArgs {
    /// The flags as the writers' options.
    fn options(&self) -> export::Options {
        export::Options {
            message: match self.message {
                MessageKind::Trajectory => ros2::Message::Trajectory,
                MessageKind::Goal => ros2::Message::Goal,
            },
            every: self.every,
            frame_id: self.frame_id.clone(),
            goal_tolerance_deg: self.goal_tolerance,
            goal_time_tolerance_s: self.goal_time_tolerance,
            port: self.port.clone(),
        }
    }
}

pub(crate) fn run(args: &ExportArgs) -> Result<()> {
    let format = export::format(&args.to)?;
    let options = args.options();
    options.check()?;
    let Loaded {
        scene,
        solution,
        timed,
        ..
    } = args.input.load(&[("-o", Some(&args.output))])?;
    let trajectory = Trajectory {
        scene: &scene,
        solution: &solution,
        timed: &timed,
    };
    let written = format.export(&trajectory, &options)?;
    let size = written.size();
    super::commit(written.batch(&args.output))?;
    println!("{}", summary_line(&scene, &timed));
    say_how_to_use(args, &scene, &timed, size);
    Ok(())
}

/// What was written, and the command that uses it.
fn say_how_to_use(args: &ExportArgs, scene: &Scene, timed: &TimedSolution, size: usize) {
    let file = args.output.display();
    match args.to.as_str() {
        "ros2-yaml" | "ros2-json" => {
            let points = ros2::rows(timed.timed.len(), args.every).len();
            println!("{file}: {points} points, {size} bytes. To run it:");
            match args.message {
                MessageKind::Goal => println!(
                    "  ros2 action send_goal /{}/follow_joint_trajectory control_msgs/action/FollowJointTrajectory \"$(cat {file})\"",
                    args.controller
                ),
                MessageKind::Trajectory => println!(
                    "  ros2 topic pub --once /{}/joint_trajectory trajectory_msgs/msg/JointTrajectory \"$(cat {file})\"",
                    args.controller
                ),
            }
            if size > MAX_ARGUMENT {
                let every = args.every * size.div_ceil(MAX_ARGUMENT).max(2);
                eprintln!(
                    "warning: {file} is {size} bytes, more than the 128 KiB a shell passes in one argument; \
                     keep fewer points with --every {every}"
                );
            }
        }
        "csv" => println!("{file}: {} rows, {size} bytes", timed.joints.len()),
        "mcap" => println!(
            "{file}: {size} bytes; /joint_states, /tool_point, /features{} at {} Hz, /targets, /scene/targets",
            if scene
                .features
                .iter()
                .any(|f| matches!(f, AnyFeature::Paint(_)))
            {
                ", /paint/cells"
            } else {
                ""
            },
            timed.timed.rate_hz()
        ),
        "ros2-bag" => {
            if args.output.extension().is_none_or(|e| e != "mcap") {
                eprintln!(
                    "warning: {file} does not end in .mcap: rosbag2 and rosbags choose a bare bag's storage by that extension"
                );
            }
            println!(
                "{file}: {size} bytes; /joint_states, /tool_point, /features/* at {} Hz, /joint_trajectory once. To drive a controller:\n  \
             ros2 bag play {file} --topics /joint_trajectory --remap /joint_trajectory:=/{}/joint_trajectory",
                timed.timed.rate_hz(),
                args.controller
            );
        }
        "yarp" => println!(
            "{file}/data.log: {} rows at {} Hz, degrees, on {}. To replay it:\n  yarpdataplayer, File > Open the folder holding {file}",
            timed.timed.len(),
            timed.timed.rate_hz(),
            args.port
        ),
        // A format registered without its own words here.
        _ => println!("{file}: {size} bytes"),
    }
}
