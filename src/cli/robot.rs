//! `cgda robot`: inspect a chain, forward kinematics.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};

use cgda::robot::{self, Chain, JointKind, Preset, RobotSource, kinematics};
use cgda::series::{self, ReadOptions, Table, TimeSeries};

#[derive(Subcommand)]
pub(crate) enum RobotCommand {
    /// Print the chain: joint names, types, axes, limits (degrees and
    /// radians) and speed limits.
    Info(RobotArgs),
    /// Forward kinematics of configurations read from a file.
    ///
    /// INPUT is a CSV with a header: an optional `t` column (seconds) and
    /// columns named after the chain's joints, in radians (metres for
    /// prismatic joints). Joints without a column are held at 0. A YARP
    /// log works too, with `--names` naming its value columns.
    ///
    /// OUTPUT gets `t` (when the input has it), the tool point `x,y,z` in
    /// metres in the base (world) frame, and the tip orientation as a unit
    /// quaternion `qx,qy,qz,qw` (qw ≥ 0).
    Fk(FkArgs),
    /// Inverse kinematics: joint values that put the tool point at a
    /// target (and optionally the tip frame at an orientation).
    ///
    /// Damped least squares from --from (a configuration file), else the
    /// scene's start pose, else the zero configuration clamped to the
    /// limits; then --restarts more starts drawn within the limits from
    /// --seed (deterministic). Prints the joint values (deg and rad), the
    /// residual (mm, and deg for an orientation) and the joints left at a
    /// limit. `-o q.csv` writes the configuration as `robot fk` reads it (a
    /// header of joint names, one row, radians); --toml prints it as a
    /// scene's `[initial_deg]`.
    ///
    /// Exit status 0 when the target is reached within --tolerance-mm (and
    /// --tolerance-deg); 1 when it is out of reach (the closest
    /// configuration is printed, nothing is written); 2 for bad input.
    Ik(IkArgs),
    /// The body the obstacle check tests: per link, the capsules fitted to
    /// its `<collision>` geometry (boxes, cylinders, spheres, STL and OBJ
    /// meshes), how far the geometry reaches beyond them (0: every vertex
    /// inside) and how loose they are. With --robot, fits that URDF's
    /// geometry (--write saves it as a body file); else prints the
    /// preset's body.
    Collision(super::collision::CollisionArgs),
}

#[derive(Args)]
pub(crate) struct IkArgs {
    #[command(flatten)]
    pub(crate) chain: ChainArgs,
    /// The tool point's target, metres, world frame, `x,y,z`.
    #[arg(long, value_parser = parse_xyz, allow_hyphen_values = true)]
    target: [f64; 3],
    /// The tip frame's target orientation, a quaternion `x,y,z,w`
    /// (normalized): the order `robot fk` writes (`qx,qy,qz,qw`).
    #[arg(long, value_parser = parse_quat, allow_hyphen_values = true, conflicts_with = "rpy_deg")]
    quat: Option<[f64; 4]>,
    /// The tip frame's target orientation as roll, pitch, yaw about the
    /// world's x, y, z axes, degrees (R = Rz(yaw) Ry(pitch) Rx(roll)).
    #[arg(long, value_parser = parse_xyz, allow_hyphen_values = true)]
    rpy_deg: Option<[f64; 3]>,
    /// The first start: a configuration file (`robot fk`'s input; its
    /// first row) [default: the scene's start pose, or zero].
    #[arg(long)]
    from: Option<PathBuf>,
    /// Joints IK may move, comma-separated [default: every joint].
    #[arg(long, value_delimiter = ',')]
    joints: Option<Vec<String>>,
    /// Random starts after the first.
    #[arg(long, default_value_t = 16)]
    restarts: usize,
    /// Seed of the random starts: the same seed gives the same answer.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Largest position residual that counts as reached, mm.
    #[arg(long, default_value_t = 0.1)]
    tolerance_mm: f64,
    /// Largest orientation residual that counts as reached, degrees.
    #[arg(long, default_value_t = 0.1)]
    tolerance_deg: f64,
    /// Write the configuration (CSV: joint names, radians).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also print the configuration as an `[initial_deg]` TOML table.
    #[arg(long)]
    toml: bool,
}

#[derive(Args)]
pub(crate) struct RobotArgs {
    /// A URDF file (always a path) [default: the embedded robot of --preset].
    #[arg(long, conflicts_with = "preset")]
    pub(crate) robot: Option<PathBuf>,
    /// An embedded robot: `teo` (TEO's right arm).
    #[arg(long, default_value = "teo")]
    pub(crate) preset: String,
    /// Base link; its frame is the world. Default: the preset's (TEO:
    /// `world`), or the URDF's root link.
    #[arg(long)]
    pub(crate) base: Option<String>,
    /// Tip link. Default: the preset's (TEO: its last wrist link), or the
    /// URDF's only leaf.
    #[arg(long)]
    pub(crate) tip: Option<String>,
    /// Tool point in the tip frame, metres, as `x,y,z`. Default: the
    /// preset's (TEO: the hand-held object, 0,0.00892,-0.2672), or the tip
    /// origin for a URDF.
    #[arg(long, value_parser = parse_xyz, allow_hyphen_values = true)]
    pub(crate) tool: Option<[f64; 3]>,
}

/// The robot: a scene's or task's (its robot, chain, tool and start pose),
/// or one named by `--robot`/`--preset` with `--base`, `--tip`, `--tool`.
#[derive(Args)]
pub(crate) struct ChainArgs {
    /// A task (`teo-clean`, `teo-paint`, or a task TOML file): its scene's
    /// robot, chain, tool point and start pose, and its settings.
    #[arg(long, conflicts_with_all = ["robot", "preset", "base", "tip", "tool"])]
    pub(crate) task: Option<String>,
    /// A scene (`teo-clean`, `teo-paint`, or a scene TOML file): its
    /// robot, chain, tool point and start pose [default: the task's].
    #[arg(long, conflicts_with_all = ["robot", "preset", "base", "tip", "tool"])]
    pub(crate) scene: Option<String>,
    #[command(flatten)]
    pub(crate) robot: RobotArgs,
}

/// What [`ChainArgs`] name, loaded.
pub(crate) struct Resolved {
    /// The task, when `--task` was given.
    pub(crate) task: Option<cgda::task::Task>,
    /// The scene, when `--scene` or `--task` was given.
    pub(crate) scene: Option<cgda::scene::Scene>,
    /// The chain: the scene's, or the robot flags'.
    pub(crate) chain: Chain,
    /// The robot preset, when the chain is one's.
    pub(crate) preset: Option<&'static Preset>,
    /// Where the chain came from, for messages.
    pub(crate) origin: String,
}

impl Resolved {
    /// The scene's start pose, when there is a scene.
    pub(crate) fn start(&self) -> Option<&[f64]> {
        self.scene.as_ref().map(|s| s.initial.as_slice())
    }
}

impl ChainArgs {
    /// The scene the flags name: `--scene`, else the task's.
    pub(crate) fn scene_spec(&self, task: Option<&cgda::task::Task>) -> Option<String> {
        self.scene.clone().or_else(|| task.map(|t| t.scene.clone()))
    }

    /// The files the flags read, for [`check_outputs`](super::check_outputs).
    pub(crate) fn inputs(&self) -> Vec<(&'static str, Option<&Path>)> {
        vec![
            ("--task", self.task.as_deref().and_then(super::task_file)),
            ("--scene", self.scene.as_deref().and_then(super::scene_file)),
            ("--robot", self.robot.robot.as_deref()),
        ]
    }

    /// Loads the task, the scene and the chain.
    pub(crate) fn resolve(&self) -> Result<Resolved> {
        let task = self
            .task
            .as_deref()
            .map(cgda::task::Task::load)
            .transpose()?;
        let scene = match (&self.scene, &task) {
            (Some(spec), _) => Some(cgda::scene::Scene::load(spec)?),
            (None, Some(t)) => Some(t.load_scene()?),
            (None, None) => None,
        };
        Ok(if let Some(scene) = scene {
            let spec = self.scene_spec(task.as_ref()).unwrap_or_default();
            let origin = format!(
                "the chain of {} `{spec}`",
                if self.scene.is_some() {
                    "scene"
                } else {
                    "the task's scene"
                },
            );
            Resolved {
                chain: scene.chain.clone(),
                preset: scene.preset,
                origin,
                task,
                scene: Some(scene),
            }
        } else {
            let chain = load_chain(&self.robot)?;
            let origin = format!(
                "the chain of {}",
                self.robot.robot.as_ref().map_or_else(
                    || format!("preset `{}`", self.robot.preset),
                    |p| format!("--robot {}", p.display())
                ),
            );
            Resolved {
                preset: self.robot.preset()?,
                chain,
                origin,
                task: None,
                scene: None,
            }
        })
    }
}

#[derive(Args)]
pub(crate) struct FkArgs {
    #[command(flatten)]
    pub(crate) robot: RobotArgs,
    /// Configurations, one per row (see above).
    pub(crate) input: PathBuf,
    /// Where to write the poses (CSV).
    #[arg(short, long)]
    pub(crate) output: PathBuf,
    /// Joint names for a YARP log's value columns, comma-separated.
    #[arg(long, value_delimiter = ',')]
    names: Option<Vec<String>>,
}

/// Comma-separated numbers.
fn parse_numbers(text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{v}` is not a number"))
        })
        .collect()
}

/// A quaternion given `x,y,z,w` (as `robot fk` writes it), normalized, as
/// `w,x,y,z`.
fn parse_quat(text: &str) -> Result<[f64; 4], String> {
    let values = parse_numbers(text)?;
    let norm = values.iter().map(|v| v * v).sum::<f64>().sqrt();
    match values.as_slice() {
        [x, y, z, w] if norm.is_finite() && norm > 1e-9 => Ok([*w, *x, *y, *z].map(|v| v / norm)),
        _ => Err(format!(
            "expected a non-zero quaternion `x,y,z,w` (the order `robot fk` writes) of four finite numbers, got `{text}`"
        )),
    }
}

/// A row-major rotation matrix from a unit quaternion `w,x,y,z`.
fn quat_matrix([w, x, y, z]: [f64; 4]) -> [[f64; 3]; 3] {
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// A row-major rotation matrix Rz(yaw) Ry(pitch) Rx(roll), degrees.
fn rpy_matrix([roll, pitch, yaw]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = roll.to_radians().sin_cos();
    let (sp, cp) = pitch.to_radians().sin_cos();
    let (sy, cy) = yaw.to_radians().sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The joints (deg, rad, at a limit), the residual, and with `toml` the
/// `[initial_deg]` table.
fn print_solution(chain: &Chain, r: &robot::ik::Reached, oriented: bool, toml: bool) {
    println!("{:<24} {:>12} {:>12}  limit", "joint", "deg", "rad");
    for (i, (j, v)) in chain.joints().iter().zip(&r.q).enumerate() {
        println!(
            "{:<24} {:>12.4} {:>12.6}  {}",
            j.name(),
            v.to_degrees(),
            v,
            if r.at_limits.contains(&i) {
                "AT LIMIT"
            } else {
                ""
            }
        );
    }
    let angle = if oriented {
        format!(", orientation {:.4} deg", r.angle.to_degrees())
    } else {
        String::new()
    };
    println!(
        "residual: position {:.4} mm{angle}; {} joints at a limit{}",
        r.error * 1e3,
        r.at_limits.len(),
        if r.at_limits.is_empty() {
            String::new()
        } else {
            format!(
                " ({})",
                r.at_limits
                    .iter()
                    .map(|&i| chain.joints()[i].name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    if toml {
        println!("[initial_deg]");
        for (j, v) in chain.joints().iter().zip(&r.q) {
            println!("{} = {:.3}", j.name(), v.to_degrees());
        }
    }
}

/// Runs `robot ik`; `Ok(false)` when the target is out of reach.
pub(crate) fn ik(args: &IkArgs) -> Result<bool> {
    let mut inputs = args.chain.inputs();
    inputs.push(("--from", args.from.as_deref()));
    super::check_outputs(&[("-o", args.output.as_deref())], &inputs)?;
    for (flag, v) in [
        ("--tolerance-mm", args.tolerance_mm),
        ("--tolerance-deg", args.tolerance_deg),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag}: must be a positive number, got {v}");
        }
    }
    let resolved = args.chain.resolve()?;
    let chain = &resolved.chain;
    let mut seed = match (&args.from, resolved.start()) {
        (Some(path), _) => read_configurations(chain, path, None)?
            .1
            .into_iter()
            .next()
            .with_context(|| format!("{}: no configuration in the file", path.display()))?,
        (None, Some(start)) => start.to_vec(),
        (None, None) => vec![0.0; chain.dof()],
    };
    for (v, j) in seed.iter_mut().zip(chain.joints()) {
        if j.lower().is_finite() {
            *v = v.clamp(j.lower(), j.upper());
        }
    }
    let free = match &args.joints {
        Some(names) => {
            let mut free = vec![false; chain.dof()];
            for n in names {
                free[chain.joint_index(n, "--joints")?] = true;
            }
            Some(free)
        }
        None => None,
    };
    let rotation = args
        .quat
        .map(quat_matrix)
        .or_else(|| args.rpy_deg.map(rpy_matrix));
    let goal = robot::ik::Goal {
        position: args.target,
        rotation,
        weight: 0.1,
    };
    let options = robot::ik::Options {
        starts: args.restarts,
        tolerance: 1e-6,
        ..robot::ik::Options::default()
    };
    let r = robot::ik::reach(chain, &goal, &seed, free.as_deref(), &options, args.seed);
    let reached = r.error * 1e3 <= args.tolerance_mm
        && (rotation.is_none() || r.angle.to_degrees() <= args.tolerance_deg);
    println!(
        "{} target ({}, {}, {}) m{} on {}",
        if reached { "reached" } else { "OUT OF REACH:" },
        args.target[0],
        args.target[1],
        args.target[2],
        if rotation.is_some() {
            " with orientation"
        } else {
            ""
        },
        resolved.origin
    );
    print_solution(chain, &r, rotation.is_some(), args.toml);
    if !reached {
        eprintln!(
            "error: the closest configuration found leaves the tool {:.2} mm{} from the target (tolerance {} mm); nothing written. More --restarts, other --joints or another --from may help, or the target is beyond the arm's reach",
            r.error * 1e3,
            if rotation.is_some() {
                format!(" and {:.2} deg", r.angle.to_degrees())
            } else {
                String::new()
            },
            args.tolerance_mm
        );
        return Ok(false);
    }
    if let Some(path) = &args.output {
        let names = chain.joint_names().map(String::from).collect();
        let table = Table::new(path.display().to_string(), names, r.q.clone())?;
        super::write_file(path, table.to_csv())?;
        println!("configuration written to {}", path.display());
    }
    Ok(true)
}

pub(crate) fn parse_xyz(text: &str) -> Result<[f64; 3], String> {
    let values = parse_numbers(text)?;
    match values.as_slice() {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
        _ => Err(format!(
            "expected three finite numbers `x,y,z` in metres, got `{text}`"
        )),
    }
}

impl RobotArgs {
    /// The preset, when no URDF is given.
    pub(crate) fn preset(&self) -> Result<Option<&'static Preset>> {
        Ok(match &self.robot {
            Some(_) => None,
            None => Some(Preset::named(&self.preset)?),
        })
    }
}

pub(crate) fn load_chain(args: &RobotArgs) -> Result<Chain> {
    let source = match &args.robot {
        Some(path) => RobotSource::Urdf(path),
        None => RobotSource::Preset(Preset::named(&args.preset)?),
    };
    Ok(robot::load(
        &source,
        args.base.as_deref(),
        args.tip.as_deref(),
        args.tool,
    )?)
}

pub(crate) fn info(args: &RobotArgs) -> Result<()> {
    let chain = load_chain(args)?;
    println!(
        "robot `{}`: chain `{}` → `{}`, {} moving joints; tool point ({}, {}, {}) m in the tip frame",
        chain.robot(),
        chain.base(),
        chain.tip(),
        chain.dof(),
        chain.tool()[0],
        chain.tool()[1],
        chain.tool()[2]
    );
    println!(
        "{:<3} {:<24} {:<10} {:<22} {:>22} {:>22} {:>12}",
        "#", "joint", "type", "axis", "limits (deg or m)", "limits (rad or m)", "max speed"
    );
    for (i, j) in chain.joints().iter().enumerate() {
        let a = j.axis().vector();
        let (kind, scale, unit) = match j.kind() {
            JointKind::Revolute => ("revolute", 1f64.to_degrees(), "deg/s"),
            JointKind::Continuous => ("continuous", 1f64.to_degrees(), "deg/s"),
            JointKind::Prismatic => ("prismatic", 1.0, "m/s"),
        };
        let limits = |s: f64| {
            if j.lower().is_finite() {
                format!("[{:.4}, {:.4}]", j.lower() * s, j.upper() * s)
            } else {
                "unlimited".into()
            }
        };
        println!(
            "{:<3} {:<24} {:<10} {:<22} {:>22} {:>22} {:>12}",
            i,
            j.name(),
            kind,
            format!("({:.3}, {:.3}, {:.3})", a[0], a[1], a[2]),
            limits(scale),
            limits(1.0),
            if j.velocity().is_finite() {
                format!("{:.1} {unit}", j.velocity() * scale)
            } else {
                "-".into()
            }
        );
    }
    Ok(())
}

pub(crate) fn fk(args: &FkArgs) -> Result<()> {
    super::check_outputs(
        &[("-o", Some(&args.output))],
        &[
            ("the configurations", Some(&args.input)),
            ("--robot", args.robot.robot.as_deref()),
        ],
    )?;
    let chain = load_chain(&args.robot)?;
    let (times, configs) = read_configurations(&chain, &args.input, args.names.clone())?;
    let names: Vec<String> = ["x", "y", "z", "qx", "qy", "qz", "qw"]
        .map(String::from)
        .to_vec();
    let mut values = Vec::with_capacity(configs.len() * names.len());
    for q in &configs {
        let pose = kinematics::pose(&chain, q);
        values.extend(pose.position);
        values.extend(pose.quaternion());
    }
    let text = match times {
        Some(t) => TimeSeries::new(args.input.display().to_string(), names, t, values)?.to_csv(),
        None => Table::new(args.input.display().to_string(), names, values)?.to_csv(),
    };
    super::write_file(&args.output, text)?;
    println!(
        "{} poses written to {}",
        configs.len(),
        args.output.display()
    );
    Ok(())
}

pub(crate) type Configurations = (Option<Vec<f64>>, Vec<Vec<f64>>);

/// Reads configurations (rows named after joints) with optional times.
pub(crate) fn read_configurations(
    chain: &Chain,
    path: &Path,
    names: Option<Vec<String>>,
) -> Result<Configurations> {
    let text = cgda::input::read_text(path)?;
    let source = path.display().to_string();
    let first_is_header = series::has_header(&text);
    let (times, columns, rows): (Option<Vec<f64>>, Vec<String>, Vec<Vec<f64>>) = if first_is_header
    {
        let table = series::parse_table(&text, &source)?;
        let times = match table.position("t") {
            Some(0) => Some(TimeSeries::from_table(table.clone())?.times().to_vec()),
            Some(_) => bail!("{source}: the `t` column must come first"),
            None => None,
        };
        let rows = (0..table.len()).map(|i| table.row(i).to_vec()).collect();
        (times, table.names().to_vec(), rows)
    } else {
        let s = series::parse(&text, &source, &ReadOptions { names })?;
        let rows = (0..s.len()).map(|i| s.row(i).to_vec()).collect();
        (Some(s.times().to_vec()), s.names().to_vec(), rows)
    };
    let mut map = Vec::new();
    for (c, name) in columns.iter().enumerate() {
        if name == "t" && first_is_header {
            continue;
        }
        map.push((c, chain.file_joint_index(name, &source)?));
    }
    if map.is_empty() {
        bail!(
            "{source}: no column is named after a joint of the chain ({})",
            chain.joint_names().collect::<Vec<_>>().join(", ")
        );
    }
    let configs = rows
        .iter()
        .map(|row| {
            let mut q = vec![0.0; chain.dof()];
            for &(c, j) in &map {
                q[j] = row[c];
            }
            q
        })
        .collect();
    Ok((times, configs))
}
