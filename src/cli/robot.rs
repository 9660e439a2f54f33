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

pub(crate) fn parse_xyz(text: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{v}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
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
    cgda::output::write_atomic(&args.output, text.as_bytes())?;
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
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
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
