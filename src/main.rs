//! The `cgda` command line: a thin layer of clap and anyhow over the library.

mod app;
mod cli;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

use cli::demo::DemoArgs;
use cli::export::ExportArgs;
use cli::generalize::{DemosCommand, GeneralizeArgs};
use cli::library::LibraryCommand;
use cli::primitives::{GuideCommand, PrimitivesArgs};
use cli::recognize::RecognizeArgs;
use cli::replay::ReplayArgs;
use cli::retime::RetimeArgs;
use cli::robot::RobotCommand;
use cli::scene::{ExecuteArgs, SceneCommand};
use cli::search::SearchArgs;
use cli::sweep::SweepArgs;

/// Continuous Goal-Directed Actions: teach a robot a task by what a
/// person's actions do to objects, then find its own motions (guided motor
/// primitives searched with SICS) that reproduce those effects.
///
/// Units: metres and radians inside and in robot files; features in the
/// task's units (mm, %), stated in column names. Time series are CSV with
/// a header `t,...` (t in seconds) or YARP dataDumper logs.
///
/// Outputs are all or nothing: a command that writes several files writes
/// them all or, on any error, creates and changes none of them; an output
/// that is one of the command's inputs is refused.
///
/// Exit status: 0 success; 1 when `search --require-all` leaves a point
/// unmet; 2 bad input (the message names the file, line, field or flag at
/// fault), including usage errors; 130 interrupted by Ctrl-C (nothing is
/// written). `robot ik` exits 1 too when its target is out of reach.
#[derive(Parser)]
#[command(name = "cgda", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the main job on embedded defaults (both reference experiments).
    #[command(long_about = None)]
    Demo(DemoArgs),
    /// Inspect a robot model and compute forward kinematics.
    #[command(subcommand)]
    Robot(RobotCommand),
    /// Generalize demonstrations into one feature trajectory.
    ///
    /// Each DEMO is one repetition of the action: a CSV with `t` (seconds)
    /// and feature columns (units in their names, e.g. `x_mm`), or a YARP
    /// dataDumper log. Times are rescaled to [0, 1] per repetition, samples
    /// pooled into temporal intervals (1 s of the mean duration D by
    /// default), averaged, and joined by a linear radial basis function
    /// (SciPy's Rbf(function='linear')).
    ///
    /// Writes OUTPUT (`t` plus the features, sampled over [0, D]) and a
    /// sidecar `<OUTPUT stem>.json` with the interval averages, node times,
    /// weights, N and D, from which the trajectory can be re-evaluated.
    ///
    /// Real recordings: --units converts columns by their name's suffix
    /// (`--units mm` reads `x_m` as `x_mm`, × 1000); --trim-idle drops each
    /// repetition's idle lead-in and tail. Warnings (stderr, not errors):
    /// repetitions with the same samples, durations more than 1.5× from the
    /// median, time steps over 10× the median step. On absolute clocks (YARP
    /// logs, times from 10⁶ s): repetitions recorded at the same time, or
    /// more than 10 median durations from every other one. Orientation
    /// columns: rotation vectors within 10° of 180° (where they flip) and
    /// quaternion sign changes.
    Generalize(GeneralizeArgs),
    /// Synthesize demonstrations of a task (the reference experiments'
    /// recordings are not public).
    #[command(subcommand)]
    Demos(DemosCommand),
    /// Guided joint trajectories (a person moving the arm at random).
    #[command(subcommand)]
    Guide(GuideCommand),
    /// Extract guided motor primitives from a guided joint trajectory.
    #[command(long_about = None, allow_negative_numbers = true)]
    Primitives(Box<PrimitivesArgs>),
    /// Draw or check a scene (robot, initial configuration, features).
    #[command(subcommand)]
    Scene(SceneCommand),
    /// Check a primitive library against a task: which targets it can
    /// reach within the search's budget.
    #[command(subcommand)]
    Library(LibraryCommand),
    /// Run a primitive sequence in a scene and measure its features.
    #[command(long_about = None)]
    Execute(ExecuteArgs),
    /// Find primitive sequences whose effects follow a reference (SICS).
    ///
    /// The reference (from `cgda generalize`, or any CSV with `t` and the
    /// scene's feature columns) is cut into K points X_k at t_k = T·k/K. For
    /// each point in turn, every sequence of 1..d primitives is tried in
    /// lexicographic order, appended to the sequence chosen so far; the first
    /// whose features come within ε of X_k (Euclidean, in the features' units)
    /// is kept. If none does, the closest one is kept and the point is unmet.
    /// An orientation feature counts the angle between the hand's frame and
    /// the target's, in degrees times its `weight`, instead of its columns'
    /// difference.
    ///
    /// The result is a function of the inputs and flags alone, whatever
    /// --threads or the machine, with one exception: --time-limit, the one
    /// option whose results depend on timing. A point it cuts short keeps the
    /// best sequence found by then, which depends on the machine's speed, its
    /// load and the thread count; such points have `"time_limited": true` and
    /// the solution's parameters `"deterministic": false`.
    ///
    /// --joints writes the found path timed on the reference's clock within
    /// the joints' speed and acceleration limits (see `cgda retime --help`);
    /// --joints-raw the paper's plain concatenation of primitives.
    ///
    /// Exit status 0 even with unmet points (1 with --require-all); 2 for bad
    /// input; 130 when interrupted (Ctrl-C), writing nothing.
    #[command(allow_negative_numbers = true)]
    Search(Box<SearchArgs>),
    /// Re-time a solution's path within the joints' speed and acceleration
    /// limits, on the reference's clock.
    ///
    /// The features depend only on the configurations the path visits, so
    /// the path the search found is kept (a monotone cubic through every
    /// sample) and only its timing changes: point k's configuration is
    /// reached at the reference's time t_k where the limits allow, and as
    /// soon as they allow otherwise (its lateness is reported). Speed limits
    /// come from the URDF; acceleration limits from --acceleration, the
    /// task's or the scene's `[limits]`, the robot preset, or the guided
    /// recording's own largest.
    ///
    /// OUTPUT has `t` (s, rows at exactly k/rate), each joint (rad), each
    /// `<joint>_vel` (rad/s) and each `<joint>_acc` (rad/s²).
    #[command(allow_negative_numbers = true)]
    Retime(Box<RetimeArgs>),
    /// Export a solution's timed trajectory for robots: a ROS 2
    /// FollowJointTrajectory goal or JointTrajectory (YAML, JSON), CSV, or
    /// MCAP.
    ///
    /// The trajectory is the one `cgda retime` writes for the same inputs
    /// and flags (rows at exactly k/rate seconds, radians, rad/s, rad/s²);
    /// `--to csv` is that file byte for byte. `--to ros2-yaml` writes the
    /// goal by default (`--message trajectory` for the message alone) and
    /// prints the `ros2 action send_goal` command line that sends it; each
    /// row is a point, time_from_start in exact integer nanoseconds
    /// (`--every N` keeps every N-th). `--to mcap` writes /joint_states
    /// (sensor_msgs/msg/JointState), /tool_point
    /// (geometry_msgs/msg/PointStamped), /features, /paint/cells,
    /// /targets and /scene/targets as JSON messages with JSON schemas,
    /// logged on the trajectory's clock from 0.
    #[command(allow_negative_numbers = true)]
    Export(Box<ExportArgs>),
    /// Write an animated replay of a solution's timed trajectory: one
    /// self-contained HTML page.
    ///
    /// Front and side views of the arm moving, the wall cells turning red
    /// as they are painted, the hand's trail and the targets, with a time
    /// slider and play/pause; the time is on the reference's clock. Open
    /// it at a time with `replay.html#t=12.5`.
    #[command(allow_negative_numbers = true)]
    Replay(Box<ReplayArgs>),
    /// Run a grid of searches (guided seeds or files × τ × library sizes ×
    /// engines × tasks × depths) and tabulate how often each meets every
    /// point.
    ///
    /// Writes one CSV row per run as it finishes: the inputs, points met,
    /// every-point-met, nodes, and last `applied` (actions applied) and
    /// `seconds`, the two columns that depend on the machine and the
    /// thread count. Rows already in the output
    /// are skipped, so running the same command again resumes; a partial
    /// last row (a killed run) is dropped. When every run is in, the file
    /// is rewritten in run order. `--shard I/N` runs one of N disjoint
    /// parts; `cgda sweep merge` joins them into the file one run writes.
    ///
    /// Exit status 0; 2 for bad input (the grid's file, line and key); 130
    /// when interrupted (Ctrl-C), keeping the rows written.
    Sweep(Box<SweepArgs>),
    /// Recognize which action a demonstration is: DTW against generalized
    /// actions.
    ///
    /// Each QUERY and each action's trajectory is rescaled to [0, 1] in
    /// time and resampled (--samples); the query is compared with every
    /// action whose feature columns it has, on those columns, by DTW with a
    /// Euclidean per-sample distance. Features are first put on comparable
    /// scales (--scaling): by default the columns sharing a unit (`x_mm`,
    /// `y_mm`, `z_mm`) share one scale, their spread over every action's
    /// trajectory. The score is the DTW distance / (samples × √features):
    /// lower is closer; the best match is the lowest.
    ///
    /// --leave-one-out DIR... instead evaluates recognition: each DIR holds
    /// the repetitions of one action; each repetition in turn is left out,
    /// its action generalized without it (the other actions with all of
    /// theirs), and it is recognized among them. Prints the confusion
    /// matrix.
    ///
    /// Exit status 0; 2 for bad input (the message names the file, column
    /// or flag).
    #[command(allow_negative_numbers = true)]
    Recognize(Box<RecognizeArgs>),
}

/// Exit status of a `search --require-all` with an unmet point.
const UNMET: u8 = 1;
/// Exit status of bad input, as clap's usage errors.
const BAD_INPUT: u8 = 2;
/// Exit status after Ctrl-C: 128 + SIGINT, the shells' convention.
const INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Before any work: no command dies by Ctrl-C (see cli::interrupt_flag).
    cli::interrupt_flag();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", cli::report(&e));
            // Every library error is bad input, except an interruption.
            let interrupted = e.chain().any(|c| {
                matches!(
                    c.downcast_ref(),
                    Some(
                        cgda::Error::Interrupted { .. }
                            | cgda::Error::WriteInterrupted { .. }
                            | cgda::Error::TimingInterrupted
                    )
                )
            });
            ExitCode::from(if interrupted { INTERRUPTED } else { BAD_INPUT })
        }
    }
}

fn run(cli: Cli) -> Result<ExitCode> {
    let ran = match cli.command {
        Command::Demo(args) => cli::demo::demo(&args),
        Command::Robot(RobotCommand::Info(args)) => cli::robot::info(&args),
        Command::Robot(RobotCommand::Fk(args)) => cli::robot::fk(&args),
        Command::Robot(RobotCommand::Collision(args)) => cli::collision::collision(&args),
        Command::Robot(RobotCommand::Ik(args)) => {
            if !cli::robot::ik(&args)? {
                return Ok(ExitCode::from(UNMET));
            }
            Ok(())
        }
        Command::Scene(SceneCommand::Show(args)) => cli::scene::show(&args),
        Command::Scene(SceneCommand::Check(args)) => cli::scene::check(&args),
        Command::Execute(args) => cli::scene::run(&args),
        Command::Search(args) => {
            if cli::search::run(&args)? {
                return Ok(ExitCode::from(UNMET));
            }
            Ok(())
        }
        Command::Retime(args) => cli::retime::run(&args),
        Command::Export(args) => cli::export::run(&args),
        Command::Replay(args) => cli::replay::run(&args),
        Command::Sweep(args) => {
            if cli::sweep::run(&args)? {
                return Ok(ExitCode::from(INTERRUPTED));
            }
            Ok(())
        }
        Command::Recognize(args) => cli::recognize::run(&args),
        Command::Guide(GuideCommand::Simulate(args)) => cli::primitives::simulate(&args),
        Command::Primitives(args) => cli::primitives::run(&args),
        Command::Generalize(args) => cli::generalize::generalize(&args),
        Command::Demos(DemosCommand::Clean(args)) => cli::generalize::demos("teo-clean", &args),
        Command::Demos(DemosCommand::Paint(args)) => cli::generalize::demos("teo-paint", &args),
        Command::Demos(DemosCommand::Task { task, args }) => cli::generalize::demos(&task, &args),
        Command::Library(LibraryCommand::Check(args)) => cli::library::check(&args),
        Command::Guide(GuideCommand::Advise(args)) => cli::library::advise(&args),
    };
    ran.map(|()| ExitCode::SUCCESS)
}
