//! The subcommands, one module each, and the wording of library errors on
//! the command line.

pub(crate) mod collision;
pub(crate) mod demo;
pub(crate) mod export;
pub(crate) mod generalize;
pub(crate) mod library;
pub(crate) mod primitives;
pub(crate) mod recognize;
pub(crate) mod replay;
pub(crate) mod retime;
pub(crate) mod robot;
pub(crate) mod scene;
pub(crate) mod search;
pub(crate) mod search_view;
pub(crate) mod sweep;

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

use cgda::error::{Error, Field};
use cgda::output::Batch;

/// The process's Ctrl-C flag. `main` installs its handler before any
/// command runs, so that no command dies by the signal half-way through
/// its writes: searches and sweeps poll the flag, and every command's
/// outputs are committed through [`commit`], which writes nothing once it
/// is set.
pub(crate) fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    Arc::clone(FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let f = Arc::clone(&flag);
        // A handler already installed (a test harness) keeps its own.
        let _ = ctrlc::set_handler(move || f.store(true, std::sync::atomic::Ordering::Relaxed));
        flag
    }))
}

/// Commits a command's outputs, all or nothing, unless Ctrl-C came first
/// ([`Batch::commit_unless`]).
pub(crate) fn commit(outputs: Batch) -> cgda::Result<()> {
    outputs.commit_unless(&interrupt_flag())
}

/// Writes one output file as [`commit`] does.
pub(crate) fn write_file(path: &Path, bytes: impl Into<Vec<u8>>) -> cgda::Result<()> {
    let mut outputs = Batch::new();
    outputs.file(path, bytes);
    commit(outputs)
}

/// Refuses, before any work, an output that is one of the command's inputs
/// or another of its outputs. Each entry is `(role, path)`, the role being
/// the flag or argument that names the file; absent options are `None`.
pub(crate) fn check_outputs(
    outputs: &[(&str, Option<&Path>)],
    inputs: &[(&str, Option<&Path>)],
) -> anyhow::Result<()> {
    fn given<'a>(files: &[(&'a str, Option<&'a Path>)]) -> Vec<(&'a str, &'a Path)> {
        files
            .iter()
            .filter_map(|&(role, path)| path.map(|p| (role, p)))
            .collect()
    }
    Ok(cgda::output::check_distinct(
        &given(outputs),
        &given(inputs),
    )?)
}

/// Refuses an output that is a file read through the loaded inputs
/// rather than named on the command line: the task file (a solution's
/// recorded task too), the scene file the task names, the URDF the scene
/// names and the meshes the URDF's `<collision>` elements name
/// ([`cgda::scene::Scene::inputs`]). Call once the scene is loaded, before
/// any other work.
pub(crate) fn check_read_through(
    outputs: &[(&str, Option<&Path>)],
    task: Option<&cgda::task::Task>,
    scene: &cgda::scene::Scene,
) -> anyhow::Result<()> {
    let mut inputs: Vec<(&str, Option<&Path>)> = Vec::new();
    if let Some(task) = task {
        inputs.push(("the task", task_file(&task.source)));
    }
    inputs.extend(
        scene
            .inputs()
            .iter()
            .map(|p| ("a file the scene is read from", Some(p.as_path()))),
    );
    check_outputs(outputs, &inputs)
}

/// The file a scene argument names: `None` for an embedded scene.
pub(crate) fn scene_file(spec: &str) -> Option<&Path> {
    (!cgda::scene::is_embedded(spec)).then(|| Path::new(spec))
}

/// The file a task argument names: `None` for an embedded task.
pub(crate) fn task_file(spec: &str) -> Option<&Path> {
    (!cgda::task::EMBEDDED.iter().any(|(name, _)| *name == spec)).then(|| Path::new(spec))
}

/// The flag that sets `field`, for messages.
pub(crate) fn flag(field: Field) -> &'static str {
    match field {
        Field::Epsilon => "--epsilon",
        Field::Depth => "--depth",
        Field::Points => "--points",
        Field::MaxNodes => "--max-nodes",
        Field::TimeLimit => "--time-limit",
        Field::Threads => "--threads",
        Field::Engine => "--engine",
        Field::Actions => "--library",
        Field::Tau => "--tau",
        Field::Xi => "--xi",
        Field::Count => "--count",
        Field::Interval => "--interval",
        Field::Samples => "--samples",
        Field::Duration => "--duration",
        Field::Rate => "--rate",
        Field::Steps => "--steps",
        Field::Repetitions => "--repetitions",
        Field::Noise => "--noise-mm",
        Field::Sequence => "--sequence",
        Field::Names => "--names",
        Field::Tip => "--tip",
        Field::Joints => "--joints",
        Field::Acceleration => "--acceleration",
        Field::Velocity => "--velocity",
        Field::Units => "--units",
        Field::IdleThreshold => "--trim-idle",
        Field::Corridor => "--corridor",
        Field::Window => "--window",
        Field::LateTolerance => "--late-tolerance",
        Field::Candidates => "--candidates",
        Field::Width => "--width",
        Field::Scene => "--scene",
        Field::ReachBin => "--bin",
        Field::Every => "--every",
        Field::GoalTolerance => "--goal-tolerance",
        Field::GoalTimeTolerance => "--goal-time-tolerance",
        // `Field` is non-exhaustive; a new field needs its flag above (the
        // test below fails until then).
        _ => "an option",
    }
}

/// A library error in the command line's words: parameters by their flag.
pub(crate) fn describe(error: &Error) -> String {
    match error {
        Error::InvalidParameter { field, message } => format!("{}: {message}", flag(*field)),
        Error::BudgetExceeded { .. } => {
            format!("{error} (--depth sets the depth, --max-nodes the budget)")
        }
        Error::EmptyInterval { .. } => format!("{error} (--interval sets it)"),
        Error::InputChanged { .. } => {
            format!("{error} (--task, --scene and --library name the files to use)")
        }
        Error::ReferenceColumns { expected, .. } => format!(
            "{error}: rerun `cgda generalize` with `--names {expected}` (or give the reference's CSV with those columns)"
        ),
        Error::UnitMismatch { unit, .. } => format!("{error}: pass --units {unit}"),
        Error::BeyondLimits { .. } => format!(
            "{error} (--degrees reads a log in degrees; --allow-out-of-limits accepts the values with a warning)"
        ),
        Error::NotInChain { .. } => format!(
            "{error} (the chain is the --scene's or --task's robot, or --robot/--preset with --base and --tip: give the one the file was made for)"
        ),
        _ => error.to_string(),
    }
}

/// An error chain as `{:#}` prints it, with the library's errors in the
/// command line's words. The chain ends at the first library error: its
/// message already includes its source (an [`Error::Io`] says what the
/// operating system said), which would otherwise be printed twice.
pub(crate) fn report(error: &anyhow::Error) -> String {
    let mut parts = Vec::new();
    for cause in error.chain() {
        if let Some(e) = cause.downcast_ref::<Error>() {
            parts.push(describe(e));
            break;
        }
        parts.push(cause.to_string());
    }
    parts.join(": ")
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    /// Every long flag of every subcommand.
    fn flags(command: &clap::Command, out: &mut Vec<String>) {
        out.extend(
            command
                .get_arguments()
                .filter_map(|a| a.get_long().map(|l| format!("--{l}"))),
        );
        for sub in command.get_subcommands() {
            flags(sub, out);
        }
    }

    #[test]
    fn every_field_maps_to_a_flag_the_cli_has() {
        let mut all = Vec::new();
        flags(&crate::Cli::command(), &mut all);
        for &field in Field::ALL {
            let flag = flag(field);
            assert!(all.iter().any(|f| f == flag), "{field:?} → {flag}");
        }
    }

    #[test]
    fn parameters_are_named_by_their_flag() {
        let e = Error::InvalidParameter {
            field: Field::Epsilon,
            message: "must be positive, got 0".into(),
        };
        assert_eq!(e.to_string(), "epsilon (ε): must be positive, got 0");
        assert_eq!(describe(&e), "--epsilon: must be positive, got 0");
        let chained = anyhow::Error::from(e).context("searching");
        assert_eq!(
            report(&chained),
            "searching: --epsilon: must be positive, got 0"
        );
        let io = Error::Io {
            path: "nodir/p.svg".into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such directory"),
        };
        let text = report(&anyhow::Error::from(io).context("writing"));
        assert_eq!(text, "writing: nodir/p.svg: no such directory");
        let e = Error::BudgetExceeded {
            nodes: 11_110,
            primitives: 10,
            depth: 4,
            max_nodes: 1000,
            seconds: 1.0,
        };
        assert!(!e.to_string().contains("--"), "{e}");
        let text = describe(&e);
        assert!(
            text.contains("--depth") && text.contains("--max-nodes"),
            "{text}"
        );
    }
}
