//! What a solution records of its run: the resolved request, typed, and
//! the inputs it read, each with a content digest.
//!
//! `solution.json`'s `parameters` are a [`Parameters`]: the values the
//! search ran with after the overrides met the task
//! ([`crate::pipeline::Request::resolve`]), and [`Inputs`]: for the task,
//! the scene, the library and the reference, the name it was given by,
//! the file's absolute path (none for an embedded or an in-memory one) and
//! the FNV-1a digest of its bytes; and the files the scene reads beside
//! its TOML (the robot's URDF and its collision meshes), each with its
//! digest. `retime`, `export` and `replay` re-open exactly those files and
//! refuse one whose digest changed ([`crate::Error::InputChanged`],
//! naming the file).
//!
//! Format 1 solutions kept their parameters as untyped JSON without the
//! inputs; [`Parameters::from_format_1`] reads them (missing values take
//! the defaults of their day: the paper's search, time ignored).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::format::check_number;
use crate::scene::Scene;

/// Where an input came from, and what it held.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Source {
    /// The name it was given by: an embedded name, a path as given, or
    /// what an in-memory value is (`"reference"`).
    pub name: String,
    /// The file it was read from, absolute; `None` for an embedded or an
    /// in-memory input.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<PathBuf>,
    /// `fnv1a64:` and the 64-bit FNV-1a digest of its bytes, in hex.
    pub digest: String,
}

impl Source {
    /// The source of `bytes` called `name`, read from `path` (made
    /// absolute when it can be).
    #[must_use]
    pub fn of(name: &str, path: Option<&Path>, bytes: &[u8]) -> Self {
        Self {
            name: name.to_owned(),
            path: path.map(|p| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())),
            digest: digest(bytes),
        }
    }

    /// Checks that `bytes`, read again, are what this source held.
    ///
    /// # Errors
    /// [`Error::InputChanged`] naming `what` and the file.
    pub fn check(&self, what: &str, bytes: &[u8]) -> Result<()> {
        self.same_as(what, &Self::of(&self.name, None, bytes))
    }

    /// Checks that `now` (the same input, read again) holds what this
    /// source held.
    ///
    /// # Errors
    /// [`Error::InputChanged`] naming `what` and the file.
    pub fn same_as(&self, what: &str, now: &Self) -> Result<()> {
        if now.digest == self.digest {
            return Ok(());
        }
        Err(Error::InputChanged {
            what: what.to_owned(),
            name: self
                .path
                .as_ref()
                .map_or_else(|| self.name.clone(), |p| p.display().to_string()),
            recorded: self.digest.clone(),
            now: now.digest.clone(),
        })
    }
}

/// The digest [`Source`] records: FNV-1a, 64 bits (a check that a file is
/// the one read, not a cryptographic hash).
#[must_use]
pub fn digest(bytes: &[u8]) -> String {
    format!("fnv1a64:{:016x}", crate::sweep::fnv1a(bytes))
}

/// The inputs of a run.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Inputs {
    /// The task, if one was given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<Source>,
    /// The scene.
    pub scene: Source,
    /// The primitive library.
    pub library: Source,
    /// The reference feature trajectory.
    pub reference: Source,
    /// The files the scene reads beside its own: the robot's URDF and the
    /// meshes its `<collision>` elements name ([`Scene::inputs`]), by
    /// absolute path (none for an embedded robot).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scene_files: Vec<Source>,
}

impl Inputs {
    /// The files `scene` reads beside the scene file `scene_file` (if it
    /// came from one), each read again for its digest.
    ///
    /// # Errors
    /// [`Error::Io`] naming a file that cannot be read.
    pub fn scene_files(scene: &Scene, scene_file: Option<&Path>) -> Result<Vec<Source>> {
        let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let own = scene_file.map(absolute);
        scene
            .inputs()
            .iter()
            .filter(|p| own.as_deref() != Some(absolute(p).as_path()))
            .map(|p| {
                let bytes = std::fs::read(p).map_err(|source| Error::Io {
                    path: p.clone(),
                    source,
                })?;
                Ok(Source::of(&p.display().to_string(), Some(p), &bytes))
            })
            .collect()
    }

    /// Checks that every file the scene read when the solution was
    /// written ([`Inputs::scene_files`]) holds what it held then.
    ///
    /// # Errors
    /// [`Error::InputChanged`] naming the first that changed (the scene's
    /// URDF or one of its meshes); [`Error::Io`] naming one that cannot be
    /// read any more.
    pub fn check_scene_files(&self) -> Result<()> {
        for file in &self.scene_files {
            let Some(path) = &file.path else { continue };
            let bytes = std::fs::read(path).map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })?;
            let urdf = path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
            let what = if urdf { "scene's URDF" } else { "scene's mesh" };
            file.check(what, &bytes)?;
        }
        Ok(())
    }
}

/// Whether time was in the search: `"on"` or `"off"` in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Switch {
    /// Time in the search.
    On,
    /// The paper's search, points only.
    Off,
}

impl From<bool> for Switch {
    fn from(on: bool) -> Self {
        if on { Self::On } else { Self::Off }
    }
}

/// The resolved request of a search, as `solution.json` records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    /// The task as given (an embedded name or a path), if any.
    pub task: Option<String>,
    /// The scene as given, or the task's.
    pub scene: String,
    /// The library's name.
    pub library: String,
    /// The reference's name.
    pub reference: String,
    /// Acceptance threshold ε.
    pub epsilon: f64,
    /// Maximum primitives per point, d.
    pub depth: usize,
    /// Number of points K.
    pub points: usize,
    /// Whether quantized targets were snapped.
    pub snap: bool,
    /// The engine.
    pub engine: String,
    /// Worker threads.
    pub threads: usize,
    /// The node budget per point.
    pub max_nodes: u64,
    /// The time limit per point, seconds.
    pub time_limit_s: Option<f64>,
    /// Whether subtrees were pruned.
    pub prune: bool,
    /// The look-ahead engines' candidates, M.
    pub candidates: usize,
    /// The beam engine's width, W.
    pub width: usize,
    /// Whether the result is the same on any machine: false only when a
    /// time limit cut a point short.
    pub deterministic: bool,
    /// Whether time was in the search.
    pub timing: Switch,
    /// The late tolerance, seconds.
    pub late_tolerance_s: f64,
    /// `on` when the depth of a point's search followed its time budget
    /// (written only then).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_budget: Option<Switch>,
    /// The corridor, mm, when one was asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corridor_mm: Option<f64>,
    /// The timed trajectory's rate as asked for, Hz (`None`: the
    /// library's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// Every joint's acceleration limit as asked for, deg/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_deg_s2: Option<f64>,
    /// Every joint's speed limit as asked for, deg/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_deg_s: Option<f64>,
    /// What was read (`None` in format 1 files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Inputs>,
}

/// Format 1's parameters: every key optional.
#[derive(Deserialize, Default)]
#[serde(default)]
struct FormatOne {
    task: Option<String>,
    scene: Option<String>,
    library: Option<String>,
    reference: Option<String>,
    epsilon: Option<f64>,
    depth: Option<usize>,
    points: Option<usize>,
    snap: Option<bool>,
    engine: Option<String>,
    threads: Option<usize>,
    max_nodes: Option<u64>,
    time_limit_s: Option<f64>,
    prune: Option<bool>,
    candidates: Option<usize>,
    width: Option<usize>,
    deterministic: Option<bool>,
    timing: Option<Switch>,
    late_tolerance_s: Option<f64>,
    corridor_mm: Option<f64>,
}

impl Parameters {
    /// A format 1 file's `parameters`: the keys it has, the defaults of
    /// format 1's day for the others (time ignored, no corridor, no
    /// inputs recorded).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] naming `source_name` for a key of the wrong
    /// type.
    pub fn from_format_1(value: &serde_json::Value, source_name: &str) -> Result<Self> {
        let old: FormatOne = serde_json::from_value(value.clone()).map_err(|e| {
            crate::format::invalid(source_name, format!("parameters are not valid: {e}"))
        })?;
        let defaults = crate::search::Options::default();
        Ok(Self {
            task: old.task,
            scene: old.scene.unwrap_or_default(),
            library: old.library.unwrap_or_default(),
            reference: old.reference.unwrap_or_default(),
            epsilon: old.epsilon.unwrap_or(defaults.epsilon),
            depth: old.depth.unwrap_or(defaults.depth),
            points: old.points.unwrap_or(0),
            snap: old.snap.unwrap_or(false),
            engine: old
                .engine
                .unwrap_or_else(|| crate::search::DEFAULT_ENGINE.into()),
            threads: old.threads.unwrap_or(1),
            max_nodes: old.max_nodes.unwrap_or(defaults.max_nodes),
            time_limit_s: old.time_limit_s,
            prune: old.prune.unwrap_or(defaults.prune),
            candidates: old.candidates.unwrap_or(defaults.candidates),
            width: old.width.unwrap_or(defaults.width),
            deterministic: old.deterministic.unwrap_or(true),
            timing: old.timing.unwrap_or(Switch::Off),
            late_tolerance_s: old.late_tolerance_s.unwrap_or(0.0),
            time_budget: None,
            corridor_mm: old.corridor_mm,
            rate_hz: None,
            acceleration_deg_s2: None,
            velocity_deg_s: None,
            inputs: None,
        })
    }

    /// Checks that every number is finite.
    pub(crate) fn check(&self, source_name: &str) -> Result<()> {
        let field = |name: &str| format!("parameters.{name}");
        check_number(source_name, &field("epsilon"), self.epsilon)?;
        check_number(
            source_name,
            &field("late_tolerance_s"),
            self.late_tolerance_s,
        )?;
        for (name, value) in [
            ("time_limit_s", self.time_limit_s),
            ("corridor_mm", self.corridor_mm),
            ("rate_hz", self.rate_hz),
            ("acceleration_deg_s2", self.acceleration_deg_s2),
            ("velocity_deg_s", self.velocity_deg_s),
        ] {
            if let Some(v) = value {
                check_number(source_name, &field(name), v)?;
            }
        }
        Ok(())
    }
}
