//! Re-opening what a solution was searched with: its task, scene (with
//! the URDF and meshes it reads) and library, as recorded, refused when a
//! file's digest changed.

use std::path::Path;

use super::{Input, Opened, read_spec};
use crate::error::{Error, Field, Result};
use crate::primitives::Library;
use crate::task::{Solution, Source};

/// The spec to load `source` by again (its path, else its embedded
/// name), once its content is checked to be what it was.
fn checked(
    source: &Source,
    what: &str,
    embedded: &[(&'static str, &'static str)],
) -> Result<String> {
    let spec = source
        .path
        .as_ref()
        .map_or_else(|| source.name.clone(), |p| p.display().to_string());
    let (text, _) = read_spec(&spec, embedded)?;
    source.check(what, text.as_bytes())?;
    Ok(spec)
}

/// The task and scene of `solution`'s search: `task` and `scene` when
/// either is given (a scene alone: no task), else those it records. A
/// solution that records its inputs' digests (format 2) re-opens the very
/// files, by absolute path, and refuses one that changed (the scene's URDF
/// and meshes included, each named); a format 1
/// solution re-opens its task and scene by name.
///
/// # Errors
/// [`Error::InputChanged`] for a recorded file that changed;
/// [`Error::InvalidParameter`] naming [`Field::Scene`] for a solution
/// that records no scene; [`Opened::open`]'s errors.
pub fn reopen(solution: &Solution, task: Option<&str>, scene: Option<&str>) -> Result<Opened> {
    if task.is_some() || scene.is_some() {
        return Opened::open(task, scene);
    }
    let p = &solution.parameters;
    if let Some(inputs) = &p.inputs {
        let task = inputs
            .task
            .as_ref()
            .map(|t| checked(t, "task", &crate::task::EMBEDDED))
            .transpose()?;
        let scene = checked(&inputs.scene, "scene", &crate::scene::EMBEDDED)?;
        inputs.check_scene_files()?;
        return Opened::open(task.as_deref(), Some(&scene));
    }
    match (&p.task, p.scene.as_str()) {
        // As format 1's commands did: the task's scene, else the one recorded.
        (Some(t), _) => Opened::open(Some(t), None),
        (None, "") => Err(Error::InvalidParameter {
            field: Field::Scene,
            message: "the solution records none; name the scene it was searched in".into(),
        }),
        (None, s) => Opened::open(None, Some(s)),
    }
}

/// The library `solution` was searched with: `given` when named, else the
/// file it records, refused when it changed.
///
/// # Errors
/// [`Error::InvalidParameter`] naming [`Field::Actions`] when neither is
/// there (a format 1 solution, or a library given in memory);
/// [`Error::InputChanged`]; [`Input::read`]'s errors.
pub fn reopen_library(solution: &Solution, given: Option<&Path>) -> Result<Input<Library>> {
    if let Some(path) = given {
        return Input::<Library>::read(path);
    }
    let recorded = solution.parameters.inputs.as_ref().map(|i| &i.library);
    let Some((recorded, path)) = recorded.and_then(|l| l.path.as_deref().map(|p| (l, p))) else {
        return Err(Error::InvalidParameter {
            field: Field::Actions,
            message: "the solution records no library file; name the library it was searched with"
                .into(),
        });
    };
    let library = Input::<Library>::read(path)?;
    recorded.same_as("library", &library.source)?;
    Ok(library)
}
