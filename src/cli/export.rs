//! `cgda export`: the timed trajectory for robots (ROS 2 messages, CSV,
//! MCAP).

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};

use cgda::export::{self, PointTarget, ros2};
use cgda::output::Batch;
use cgda::scene::{AnyFeature, Scene};
use cgda::task::TimedSolution;

use super::retime::{Loaded, SolutionArgs, summary_line};

/// The largest single argument Linux passes to a program (MAX_ARG_STRLEN):
/// a goal given to `ros2 action send_goal` as `"$(cat FILE)"` must fit.
const MAX_ARGUMENT: usize = 128 * 1024;

/// The output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
    /// A ROS 2 message as YAML (what `ros2 action send_goal` and
    /// `ros2 topic pub` read).
    #[value(name = "ros2-yaml")]
    Ros2Yaml,
    /// The same message as JSON.
    #[value(name = "ros2-json")]
    Ros2Json,
    /// The timed trajectory as CSV, as `cgda search --joints` writes it.
    Csv,
    /// An MCAP file for Foxglove: joint states, tool point, features,
    /// painted cells, targets (JSON messages, so not a bag `ros2 bag play`
    /// replays; see ros2-bag).
    Mcap,
    /// A ROS 2 bag (MCAP with ros2msg schemas and CDR messages):
    /// /joint_states, /joint_trajectory, /tool_point, /features/<column>,
    /// for `ros2 bag play`.
    #[value(name = "ros2-bag")]
    Ros2Bag,
    /// A yarpdatadumper folder (-o names it): data.log with the joint
    /// positions in degrees and info.log naming --port, for
    /// `yarpdataplayer`.
    Yarp,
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
    #[arg(long, value_enum)]
    to: Format,
    /// The output file.
    #[arg(short, long)]
    output: PathBuf,
    /// ros2-yaml/ros2-json: the goal of a FollowJointTrajectory action
    /// (for `ros2 action send_goal`) or the JointTrajectory message alone
    /// (for `ros2 topic pub`).
    #[arg(long, value_enum, default_value = "goal")]
    message: MessageKind,
    /// ros2-yaml/ros2-json: keep every N-th row of the timed trajectory as
    /// a point (and always the last); time_from_start stays exact.
    #[arg(long, value_name = "N", default_value_t = 1)]
    every: usize,
    /// ros2-yaml/ros2-json: the controller, for the command line printed.
    #[arg(long, default_value = "joint_trajectory_controller")]
    controller: String,
    /// ros2-yaml/ros2-json: the header's frame_id [default: the chain's
    /// base link].
    #[arg(long)]
    frame_id: Option<String>,
    /// The goal's position tolerance of every joint at the end, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 1.0)]
    goal_tolerance: f64,
    /// The goal's goal_time_tolerance: how late the end may be reached,
    /// seconds.
    #[arg(long, value_name = "S", default_value_t = 0.5)]
    goal_time_tolerance: f64,
    /// yarp: the port info.log names, which yarpdataplayer opens and
    /// writes the rows to [default: TEO's right arm's state port].
    #[arg(long, default_value = export::yarp::TEO_RIGHT_ARM_STATE)]
    port: String,
}

pub(crate) fn run(args: &ExportArgs) -> Result<()> {
    if args.every == 0 {
        anyhow::bail!("--every: 0 keeps no point; give 1 to keep every row, or more");
    }
    for (flag, v) in [
        ("--goal-tolerance", args.goal_tolerance),
        ("--goal-time-tolerance", args.goal_time_tolerance),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            anyhow::bail!("{flag}: {v} is not a tolerance; give a number, 0 or more");
        }
    }
    // builtin_interfaces/Duration's `sec` is an int32.
    if args.goal_time_tolerance > f64::from(i32::MAX) {
        anyhow::bail!(
            "--goal-time-tolerance: {} s does not fit a ROS 2 Duration, whose sec is an int32 (at most {} s)",
            args.goal_time_tolerance,
            i32::MAX
        );
    }
    let Loaded {
        scene,
        solution,
        timed,
        ..
    } = args.input.load(&[("-o", Some(&args.output))])?;
    let names: Vec<String> = scene.chain.joint_names().map(String::from).collect();
    let options = ros2::Options {
        frame_id: args
            .frame_id
            .clone()
            .unwrap_or_else(|| scene.chain.base().to_owned()),
        every: args.every,
        goal_tolerance: args.goal_tolerance.to_radians(),
        goal_time_tolerance_s: args.goal_time_tolerance,
    };
    let kind = match args.message {
        MessageKind::Trajectory => ros2::Message::Trajectory,
        MessageKind::Goal => ros2::Message::Goal,
    };
    let bytes = match args.to {
        Format::Ros2Yaml => ros2::to_yaml(kind, &names, &timed, &options).into_bytes(),
        Format::Ros2Json => ros2::to_json(kind, &names, &timed, &options).into_bytes(),
        Format::Csv => timed.joints.to_csv().into_bytes(),
        Format::Mcap => {
            export::mcap::to_mcap(&scene, &timed, &PointTarget::from_solution(&solution))?
        }
        Format::Ros2Bag => export::ros2bag::to_bag(&scene, &timed)?,
        Format::Yarp => Vec::new(),
    };
    let size = bytes.len();
    let mut outputs = Batch::new();
    if args.to == Format::Yarp {
        let dump = export::yarp::to_dump(&timed, &args.port);
        outputs
            .dir(&args.output)
            .file(args.output.join("data.log"), dump.data)
            .file(args.output.join("info.log"), dump.info);
    } else {
        outputs.file(&args.output, bytes);
    }
    super::commit(outputs)?;
    println!("{}", summary_line(&scene, &timed));
    say_how_to_use(args, &scene, &timed, size);
    Ok(())
}

/// What was written, and the command that uses it.
fn say_how_to_use(args: &ExportArgs, scene: &Scene, timed: &TimedSolution, size: usize) {
    let file = args.output.display();
    match args.to {
        Format::Ros2Yaml | Format::Ros2Json => {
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
        Format::Csv => println!("{file}: {} rows, {size} bytes", timed.joints.len()),
        Format::Mcap => println!(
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
        Format::Ros2Bag => {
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
        Format::Yarp => println!(
            "{file}/data.log: {} rows at {} Hz, degrees, on {}. To replay it:\n  yarpdataplayer, File > Open the folder holding {file}",
            timed.timed.len(),
            timed.timed.rate_hz(),
            args.port
        ),
    }
}
