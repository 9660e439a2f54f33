//! Stage 3's world: a robot, its initial configuration, and the object
//! features it is measured by.
//!
//! A scene is a TOML file with a `format` version:
//!
//! ```toml
//! format = 1
//! name = "my-scene"
//! [robot]
//! preset = "teo"           # an embedded robot; or model = "arm.urdf", a
//!                          # URDF path relative to the scene file
//! base = "world"           # optional: link names and the tool point (m)
//! tip = "right_wrist_frontal_link"
//! tool = [0.0, 0.00892, -0.2672]
//! packages = ["../share"]  # optional: folders for `package://` meshes
//! limits = "drives"        # optional: a preset's joint-limit set (teo:
//!                          # "drives", the default, or "bullet_hard")
//! [initial_deg]            # or [initial_rad]; joints not named are 0
//! FrontalRightElbow = -40.0
//! [[features]]
//! kind = "position"        # the tool point in mm; `axes` picks some
//! axes = ["x", "z"]
//! [[features]]
//! kind = "orientation"     # the tool frame's rotation vector, degrees
//! form = "rotation_vector" # (rx_deg, ry_deg, rz_deg), or "quaternion"
//! weight = 1.0             # cost of 1° in mm; reference = [x, y, z, w]
//! [[features]]
//! kind = "paint"           # a wall of cells, percentage painted
//! center = [0.6, -0.5, 0.62]
//! normal = [-1.0, 0.0, 0.0]
//! up = [0.0, 0.0, 1.0]
//! rows = 4
//! columns = 4
//! cell = 0.2
//! radius = 0.12
//! contact = 0.03           # paint by contact within 3 cm of the face (the
//!                          # default; the wall is then a solid slab), or
//!                          # "none": the paper's distance-only rule
//! [collision]              # optional: margin and capsule radii, m
//! body = "robot"           # the robot's own collision geometry, fitted
//!                          # (the default; "radii": link_radius' capsules)
//! link_radius = 0.04       # the fallback for a robot without geometry
//! self_collision = true    # the arm against the robot's fixed body (off by default)
//! [[obstacles]]            # optional: half_space, box, capsule
//! kind = "half_space"
//! point = [0.0, 0.0, 0.0]
//! normal = [0.0, 0.0, 1.0]
//! [limits]                 # optional: see `timing::limits`
//! acceleration_deg_s2 = 100.0
//! [[reach]]                # optional targets for `cgda scene check`
//! kind = "circle"          # or kind = "point", point = [x, y, z]
//! center = [0.5, -0.35, 0.35]
//! radius = 0.15
//! normal = [0.0, 0.0, 1.0]
//! points = 36
//! tolerance = 0.005
//! ```
//!
//! The embedded scenes `teo-clean` and `teo-paint` are `scenes/*.toml`.
//! Both have a floor and TEO's own body (capsules fitted to its meshes),
//! `teo-clean` its table (its top 10 cm under the circle, for the real
//! hand's fingers), and
//! `teo-paint` paints by contact (0.03 m) on a solid wall; the paper's
//! semantics (distance only, no solids) are `contact = "none"` and no
//! `[[obstacles]]`. Obstacles: [`obstacles`]; the start pose's check:
//! [`Scene::start`].
//! A [`State`] is everything that determines what follows: the joint
//! configuration, the last tool point and each feature's own state (the
//! painted set). It is `Copy`, so search branches copy it instead of
//! sharing. The feature kinds and how to add one: [`features`]. The
//! orientation kind ([`features::orientation`]) is compared by the angle
//! between frames rather than by its columns' difference
//! ([`Scene::distance`]).

pub mod features;
pub mod obstacles;
mod start;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use features::{
    AnyFeature, Cells, Feature, FeatureSpec, FeatureState, Marker, Paint, Position, Target,
};
pub use features::{Orientation, Sample};

pub use obstacles::{Body, BodyModel, CollisionSpec, Obstacle, ObstacleSpec, Shape, Standing};
pub use start::Start;

use crate::error::{Error, Result};
use crate::robot::{self, Chain, Preset, RobotSource, ik, kinematics};
use crate::timing::limits::LimitSpec;

/// Scene file format version.
pub const FORMAT: u32 = 1;
/// Most joints a scene's chain may have (the state is fixed-size).
pub const MAX_JOINTS: usize = 16;
/// Most features a scene may have (the state is fixed-size).
pub const MAX_FEATURES: usize = 4;
/// Most `[[reach]]` targets a scene may have in all, counting each point
/// of a circle (each is an IK problem).
pub const MAX_REACH_POINTS: usize = 3600;

/// The embedded clean scene.
pub const TEO_CLEAN: &str = include_str!("../../scenes/teo-clean.toml");
/// The embedded paint scene.
pub const TEO_PAINT: &str = include_str!("../../scenes/teo-paint.toml");
/// The paint scene before obstacles and contact (tests only).
#[cfg(test)]
pub(crate) const TEO_PAINT_PAPER: &str = include_str!("../../tests/fixtures/teo-paint-paper.toml");
/// The embedded scenes: (name, TOML).
pub const EMBEDDED: [(&str, &str); 2] = [("teo-clean", TEO_CLEAN), ("teo-paint", TEO_PAINT)];

/// Everything that determines what follows in a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Joint configuration; entries past the chain's joints are 0.
    pub q: [f64; MAX_JOINTS],
    /// The tool point at the last sample, metres.
    pub point: [f64; 3],
    /// Each feature's state, in feature order; slots past the scene's
    /// features are [`FeatureState::Unused`].
    pub features: [FeatureState; MAX_FEATURES],
}

/// A robot, where it starts, and what is measured.
#[derive(Debug)]
pub struct Scene {
    /// The scene's name.
    pub name: String,
    /// The robot's chain.
    pub chain: Chain,
    /// The embedded robot the chain comes from, if any.
    pub preset: Option<&'static Preset>,
    /// Initial configuration, one value per chain joint.
    pub initial: Vec<f64>,
    /// The features, in column order.
    pub features: Vec<AnyFeature>,
    /// Number of values of each feature.
    widths: Vec<usize>,
    /// All feature columns, in order.
    column_names: Vec<String>,
    /// Whether every feature's distance is the Euclidean one over its
    /// columns (see [`Scene::distance`]).
    euclidean: bool,
    /// Extra reachability targets from `[[reach]]`.
    pub reach: Vec<Target>,
    /// Declared joint limits (`[limits]`), for timing.
    pub limits: LimitSpec,
    /// The obstacles (`[[obstacles]]` and contact paint walls) and the
    /// arm's parts checked against them (see [`obstacles`]).
    pub body: Body,
    /// The files the scene was read from (see [`Scene::inputs`]).
    inputs: Vec<PathBuf>,
    /// Where the chain's joint limits come from, in words.
    pub limit_set: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    format: u32,
    name: Option<String>,
    robot: RobotSection,
    initial_deg: Option<BTreeMap<String, f64>>,
    initial_rad: Option<BTreeMap<String, f64>>,
    features: Vec<FeatureSpec>,
    #[serde(default)]
    reach: Vec<ReachSpec>,
    #[serde(default)]
    limits: LimitSpec,
    #[serde(default)]
    collision: CollisionSpec,
    #[serde(default)]
    obstacles: Vec<ObstacleSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
    preset: Option<String>,
    model: Option<String>,
    base: Option<String>,
    tip: Option<String>,
    tool: Option<[f64; 3]>,
    /// Folders to look for a URDF's `package://` meshes in, relative to
    /// the scene file.
    #[serde(default)]
    packages: Vec<String>,
    /// The joint-limit set (a preset's named sets, `robot::limit_sets`;
    /// `"urdf"`: the URDF's own limits, the default for a URDF robot).
    limits: Option<String>,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum ReachSpec {
    Point {
        point: [f64; 3],
        tolerance: f64,
    },
    Circle {
        center: [f64; 3],
        radius: f64,
        normal: [f64; 3],
        points: usize,
        tolerance: f64,
    },
}

/// Whether `name` is an embedded scene rather than a path.
#[must_use]
pub fn is_embedded(name: &str) -> bool {
    EMBEDDED.iter().any(|(n, _)| *n == name)
}

impl Scene {
    /// Loads `teo-clean`, `teo-paint` or a scene file.
    ///
    /// # Errors
    /// [`Error::NotFileNorEmbedded`], [`Error::Io`], or [`Error::InvalidValue`] naming the file and the
    /// field at fault, or the robot model's errors.
    pub fn load(spec: &str) -> Result<Self> {
        let (text, name, dir) = crate::format::embedded_or_file(spec, &EMBEDDED)?;
        let mut scene = Self::parse(&text, name, dir)?;
        if dir.is_some() {
            scene.inputs.insert(0, PathBuf::from(spec));
        }
        Ok(scene)
    }

    /// Every file the scene was read from: the scene file itself (when
    /// loaded from one), the robot's URDF and the meshes its
    /// `<collision>` elements name (where the body is fitted to them). A
    /// command must not write over any of them.
    #[must_use]
    pub fn inputs(&self) -> &[PathBuf] {
        &self.inputs
    }

    /// Parses scene TOML; `dir` resolves a relative URDF path.
    ///
    /// # Errors
    /// See [`Scene::load`].
    pub fn parse(text: &str, source_name: &str, dir: Option<&Path>) -> Result<Self> {
        let bad = |message: String| Error::InvalidValue {
            name: source_name.to_owned(),
            message,
        };
        let file: SceneFile =
            toml::from_str(text).map_err(|e| bad(format!("not a valid scene: {e}")))?;
        if file.format != FORMAT {
            return Err(bad(format!(
                "format {} is not the supported {FORMAT}",
                file.format
            )));
        }
        let (chain, preset) = load_robot(&file.robot, source_name, dir)?;
        let (chain, limit_set) = select_limits(chain, preset, &file.robot, source_name)?;
        if chain.dof() > MAX_JOINTS {
            return Err(bad(format!(
                "the chain has {} joints; at most {MAX_JOINTS} are supported",
                chain.dof()
            )));
        }
        let initial = initial_configuration(&chain, &file, source_name)?;
        file.limits
            .check(&chain, &format!("{source_name}: [limits]"))?;
        if file.features.is_empty() {
            return Err(bad("no [[features]]: say what the scene measures".into()));
        }
        if file.features.len() > MAX_FEATURES {
            return Err(bad(format!(
                "the scene has {} features; at most {MAX_FEATURES} are supported",
                file.features.len()
            )));
        }
        let features = file
            .features
            .into_iter()
            .enumerate()
            .map(|(i, spec)| {
                AnyFeature::from_spec(spec).map_err(|m| bad(format!("features[{i}]: {m}")))
            })
            .collect::<Result<Vec<_>>>()?;
        let reach = reach_targets(&file.reach).map_err(bad)?;
        let mut solids = file
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                Obstacle::from_spec(spec, i).map_err(|m| bad(format!("obstacles[{i}]: {m}")))
            })
            .collect::<Result<Vec<_>>>()?;
        for (i, f) in features.iter().enumerate() {
            if let AnyFeature::Paint(p) = f {
                solids.extend(p.solid(format!("paint wall features[{i}]")));
            }
        }
        let mut inputs: Vec<PathBuf> = file
            .robot
            .model
            .as_deref()
            .map(|m| model_path(m, dir))
            .into_iter()
            .collect();
        let body = robot_body(
            (&file.robot, &file.collision),
            &chain,
            preset,
            (source_name, dir),
            solids,
            &mut inputs,
        )?;
        let widths = features.iter().map(|f| f.columns().len()).collect();
        let column_names = features.iter().flat_map(AnyFeature::columns).collect();
        let euclidean = features.iter().all(AnyFeature::is_euclidean);
        Ok(Self {
            name: file.name.unwrap_or_else(|| source_name.to_owned()),
            chain,
            preset,
            initial,
            features,
            widths,
            column_names,
            euclidean,
            reach,
            limits: file.limits,
            body,
            inputs,
            limit_set,
        })
    }

    /// Feature column names, in order.
    #[must_use]
    pub fn columns(&self) -> &[String] {
        &self.column_names
    }

    /// Per column, the step between achievable values of a quantized
    /// feature (paint), or `None`.
    #[must_use]
    pub fn quanta(&self) -> Vec<Option<f64>> {
        self.features
            .iter()
            .zip(&self.widths)
            .flat_map(|(f, n)| std::iter::repeat_n(f.quantum(), *n))
            .collect()
    }

    /// Number of feature values.
    #[must_use]
    pub fn width(&self) -> usize {
        self.column_names.len()
    }

    /// The state at the initial configuration. The initial tool point is
    /// observed like any sample: a hand that starts inside a cell's radius
    /// has painted it.
    #[must_use]
    pub fn initial_state(&self) -> State {
        let mut q = [0.0; MAX_JOINTS];
        q[..self.initial.len()].copy_from_slice(&self.initial);
        let point = kinematics::tool_point(&self.chain, &self.initial);
        let mut features = [FeatureState::Unused; MAX_FEATURES];
        for (s, f) in features.iter_mut().zip(&self.features) {
            *s = f.initial_state();
        }
        let mut state = State { q, point, features };
        self.observe(point, &mut state.features);
        state
    }

    /// Lets every feature see a tool point.
    ///
    /// # Panics
    /// If `states` were not made by this scene (a feature of one kind
    /// given another kind's state).
    #[inline]
    pub fn observe(&self, point: [f64; 3], states: &mut [FeatureState; MAX_FEATURES]) {
        for (f, s) in self.features.iter().zip(states) {
            f.observe(point, s);
        }
    }

    /// Lets every feature see the tool points of several samples, in
    /// order: as [`Scene::observe`] on each.
    ///
    /// # Panics
    /// As [`Scene::observe`].
    #[inline]
    pub fn observe_samples(&self, points: [&[f64]; 3], states: &mut [FeatureState; MAX_FEATURES]) {
        for (f, s) in self.features.iter().zip(states) {
            f.observe_samples(points, s);
        }
    }

    /// The feature values of a state, into `out` (one per column).
    ///
    /// # Panics
    /// As [`Scene::observe`].
    pub fn measure(&self, state: &State, out: &mut [f64]) {
        self.measure_at(&state.q[..self.chain.dof()], state, out);
    }

    /// As [`Scene::measure`], the chain being at `q` rather than at
    /// `state.q`: for a sample inside a primitive, whose state keeps the
    /// configuration the primitive started from until its end.
    ///
    /// # Panics
    /// As [`Scene::observe`], or if `q` is not one value per chain joint
    /// when a feature needs the pose.
    pub fn measure_at(&self, q: &[f64], state: &State, out: &mut [f64]) {
        let sample = Sample::new(state.point, &self.chain, q);
        let mut at = 0;
        for ((f, s), n) in self.features.iter().zip(&state.features).zip(&self.widths) {
            f.measure(&sample, s, &mut out[at..at + n]);
            at += n;
        }
    }

    /// The distance between measured feature values and a target's (one
    /// value per column each): √(Σ over features of each one's squared
    /// distance, [`Feature::distance_squared`]), which is the Euclidean
    /// norm over all columns when every feature's is
    /// ([`Feature::is_euclidean`]: position, paint), summed in column order.
    #[must_use]
    #[inline]
    pub fn distance(&self, measured: &[f64], target: &[f64]) -> f64 {
        if self.euclidean {
            return features::squared_distance(measured, target).sqrt();
        }
        let mut at = 0;
        let mut total = 0.0;
        for (f, n) in self.features.iter().zip(&self.widths) {
            total += f.distance_squared(&measured[at..at + n], &target[at..at + n]);
            at += n;
        }
        total.sqrt()
    }

    /// Refuses a target (one value per column) that a feature cannot be
    /// compared with, such as a quaternion of nearly zero norm.
    ///
    /// # Errors
    /// A message naming the feature (`features[i] (kind)`) and its reason.
    pub fn check_target(&self, target: &[f64]) -> std::result::Result<(), String> {
        let mut at = 0;
        for (i, (f, n)) in self.features.iter().zip(&self.widths).enumerate() {
            f.check_target(&target[at..at + n])
                .map_err(|m| format!("features[{i}] ({}): {m}", f.columns().join(",")))?;
            at += n;
        }
        Ok(())
    }

    /// Every target the task needs reached: the features' (paint cells)
    /// and the scene's `[[reach]]` entries.
    #[must_use]
    pub fn targets(&self) -> Vec<Target> {
        self.features
            .iter()
            .flat_map(AnyFeature::targets)
            .chain(self.reach.iter().cloned())
            .collect()
    }

    /// Checks every target with damped-least-squares IK from the initial
    /// configuration, moving only the joints in `free` (all for `None`).
    #[must_use]
    pub fn check(&self, free: Option<&[bool]>) -> Vec<Reach> {
        self.targets()
            .into_iter()
            .map(|target| {
                let s = ik::solve(
                    &self.chain,
                    target.point,
                    &self.initial,
                    free,
                    &ik::Options::default(),
                );
                Reach {
                    reachable: s.error < target.tolerance,
                    error: s.error,
                    q: s.q,
                    target,
                }
            })
            .collect()
    }
}

/// How closely a target can be reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// The target.
    pub target: Target,
    /// Whether the tool point gets within the tolerance.
    pub reachable: bool,
    /// The closest distance found, metres.
    pub error: f64,
    /// The configuration that gets there.
    pub q: Vec<f64>,
}

/// A `[robot]` model's path, resolved against the scene file's directory.
fn model_path(model: &str, dir: Option<&Path>) -> PathBuf {
    dir.map_or_else(|| PathBuf::from(model), |d| d.join(model))
}

/// The chain of a `[robot]` table: a preset by name, or a URDF path
/// resolved against the scene file's directory.
fn load_robot(
    r: &RobotSection,
    source_name: &str,
    dir: Option<&Path>,
) -> Result<(Chain, Option<&'static Preset>)> {
    let (base, tip) = (r.base.as_deref(), r.tip.as_deref());
    match (&r.preset, &r.model) {
        (Some(name), None) => {
            let preset = Preset::named(name)?;
            Ok((preset.chain(base, tip, r.tool)?, Some(preset)))
        }
        (None, Some(model)) => {
            let path = model_path(model, dir);
            let chain = robot::load(&RobotSource::Urdf(&path), base, tip, r.tool).map_err(|e| {
                match (&e, Preset::named(model)) {
                    // `model = "teo"` was how scenes named TEO before presets.
                    (Error::Io { .. }, Ok(p)) => Error::InvalidValue {
                        name: format!("{source_name}: [robot] model"),
                        message: format!(
                            "{e}; for the embedded robot write `preset = \"{}\"`",
                            p.name
                        ),
                    },
                    _ => e,
                }
            })?;
            Ok((chain, None))
        }
        (Some(_), Some(_)) => Err(Error::InvalidValue {
            name: format!("{source_name}: [robot]"),
            message: "give `preset` (an embedded robot) or `model` (a URDF path), not both".into(),
        }),
        (None, None) => Err(Error::InvalidValue {
            name: format!("{source_name}: [robot]"),
            message: format!(
                "no robot: give `preset` ({}) or `model` (a URDF path)",
                robot::PRESETS
                    .iter()
                    .map(|p| p.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }),
    }
}

/// The chain with the joint-limit set `[robot] limits` names (a preset's
/// default set is its URDF's limits; a URDF robot has only `"urdf"`), and
/// that set's name and source in words.
fn select_limits(
    chain: Chain,
    preset: Option<&'static Preset>,
    r: &RobotSection,
    source_name: &str,
) -> Result<(Chain, String)> {
    let key = format!("{source_name}: [robot] limits");
    match (
        preset.and_then(|p| p.limits.map(|l| (p, l))),
        r.limits.as_deref(),
    ) {
        (Some((_, (file, _, default))), None) => {
            Ok((chain, format!("`{default}` of {file} (the default)")))
        }
        (Some((p, (file, text, _))), Some(name)) => {
            let sets = robot::limit_sets::LimitSets::parse(text, file)?;
            let all = p.chain(None, None, None)?;
            let all: Vec<&str> = all.joint_names().collect();
            let chain = sets.apply(chain, name, (file, &key), &all)?;
            Ok((chain, format!("`{name}` of {file}")))
        }
        (None, None | Some("urdf")) => Ok((chain, "the URDF's own".into())),
        (None, Some(name)) => Err(Error::UnknownLimitSet {
            file: r
                .model
                .clone()
                .unwrap_or_else(|| format!("robot `{}`", chain.robot())),
            key,
            name: name.to_owned(),
            available: "urdf (the URDF's own limits; only a preset has named sets)".into(),
        }),
    }
}

/// The body the `[collision]` table asks for: the robot's own capsules (a
/// preset's body, or fitted to a URDF's `<collision>` geometry), else the
/// scene's radii, saying why in [`Body::source`]. The mesh files read are
/// added to `inputs`.
fn robot_body(
    (robot, spec): (&RobotSection, &CollisionSpec),
    chain: &Chain,
    preset: Option<&'static Preset>,
    (source_name, dir): (&str, Option<&Path>),
    solids: Vec<Obstacle>,
    inputs: &mut Vec<PathBuf>,
) -> Result<Body> {
    use crate::robot::collision::{self, FitOptions, PackagePath};
    let bad = |message: String| Error::InvalidValue {
        name: source_name.to_owned(),
        message,
    };
    if spec.body == Some(BodyModel::Radii) {
        return Body::new(chain, spec, solids).map_err(bad);
    }
    let (capsules, origin) = if let Some(p) = preset {
        (p.capsules(chain)?, format!("preset `{}`'s body", p.name))
    } else if let Some(model) = &robot.model {
        let path = dir.map_or_else(|| Path::new(model).to_path_buf(), |d| d.join(model));
        let text = crate::input::read_text(&path)?;
        let packages = PackagePath(
            robot
                .packages
                .iter()
                .map(|p| dir.map_or_else(|| Path::new(p).to_path_buf(), |d| d.join(p)))
                .collect(),
        );
        let (_, links) = collision::read(
            &text,
            &path.display().to_string(),
            robot.base.as_deref(),
            robot.tip.as_deref(),
            path.parent(),
            &packages,
        )?;
        for element in links.iter().flat_map(|l| &l.elements) {
            if let collision::Geometry::Mesh { path, .. } = &element.geometry
                && !inputs.contains(path)
            {
                inputs.push(path.clone());
            }
        }
        let fits = collision::fit::fit(&links, &FitOptions::default());
        (
            fits.into_iter().flat_map(|f| f.capsules).collect(),
            format!("{}'s <collision> geometry", path.display()),
        )
    } else {
        (Vec::new(), String::new())
    };
    let moving: Vec<&collision::Capsule> = capsules
        .iter()
        .filter(|c| c.joints > 0 && c.joints <= chain.dof())
        .collect();
    if moving.is_empty() {
        let mut body = Body::new(chain, spec, solids).map_err(bad)?;
        body.source = format!(
            "warning: the robot has no collision geometry on the arm's links, so the arm is the scene's capsules: link_radius = {} m about the joint-to-joint segments, hand_radius = {} m to the tool point",
            spec.link_radius.unwrap_or(0.0),
            spec.hand_radius.unwrap_or(0.0)
        );
        return Ok(body);
    }
    // Issue 28: the fixed body (capsules no joint carries) as obstacles.
    let mut solids = solids;
    if spec.self_collision == Some(true) {
        solids.extend(obstacles::self_collision::fixed_body(&capsules));
    }
    let mut body = Body::with_capsules(chain, spec, solids, &capsules).map_err(bad)?;
    body.spare(chain);
    body.source = format!(
        "{} capsules fitted to {origin}{}",
        moving.len(),
        if spec.link_radius.is_some() {
            " (link_radius is not used; body = \"radii\" uses it)"
        } else {
            ""
        }
    );
    Ok(body)
}

fn initial_configuration(chain: &Chain, file: &SceneFile, source_name: &str) -> Result<Vec<f64>> {
    let (table, scale) = match (&file.initial_deg, &file.initial_rad) {
        (Some(_), Some(_)) => {
            return Err(Error::InvalidValue {
                name: source_name.to_owned(),
                message: "give [initial_deg] or [initial_rad], not both".into(),
            });
        }
        (Some(t), None) => (Some(t), 1f64.to_radians()),
        (None, t) => (t.as_ref(), 1.0),
    };
    let mut q = vec![0.0; chain.dof()];
    for (name, value) in table.into_iter().flatten() {
        let context = format!("{source_name}: [initial_deg]/[initial_rad]");
        let j = chain.joint_index(name, &context)?;
        q[j] = value * scale;
    }
    chain.check_limits(&q).map_err(|e| Error::InvalidValue {
        name: format!("{source_name}: initial configuration"),
        message: e.to_string(),
    })?;
    Ok(q)
}

/// Refuses a `[[reach]]` entry with a NaN or infinite number, or a
/// tolerance or radius that is not positive, naming it.
fn check_reach_numbers(i: usize, spec: &ReachSpec) -> std::result::Result<(), String> {
    let fields: &[(&str, &[f64])] = match spec {
        ReachSpec::Point { point, tolerance } => &[
            ("point", point),
            ("tolerance", std::slice::from_ref(tolerance)),
        ],
        ReachSpec::Circle {
            center,
            radius,
            normal,
            tolerance,
            ..
        } => &[
            ("center", center),
            ("radius", std::slice::from_ref(radius)),
            ("normal", normal),
            ("tolerance", std::slice::from_ref(tolerance)),
        ],
    };
    if let Some((field, values)) = fields
        .iter()
        .find(|(_, values)| values.iter().any(|v| !v.is_finite()))
    {
        return Err(format!(
            "reach[{i}]: {field} {values:?} must be finite numbers"
        ));
    }
    let (ReachSpec::Point { tolerance, .. } | ReachSpec::Circle { tolerance, .. }) = spec;
    // A tolerance of 0 or less makes every target unreachable.
    if *tolerance <= 0.0 {
        return Err(format!(
            "reach[{i}]: tolerance {tolerance} must be a positive distance in metres"
        ));
    }
    if let ReachSpec::Circle { radius, .. } = spec
        && *radius <= 0.0
    {
        return Err(format!(
            "reach[{i}]: radius {radius} must be a positive distance in metres"
        ));
    }
    Ok(())
}

fn reach_targets(specs: &[ReachSpec]) -> std::result::Result<Vec<Target>, String> {
    let mut out = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        check_reach_numbers(i, spec)?;
        let adds = match spec {
            ReachSpec::Point { .. } => 1,
            ReachSpec::Circle { points, .. } => *points,
        };
        if adds > MAX_REACH_POINTS - out.len() {
            return Err(format!(
                "reach[{i}]: {adds} more target(s) after the {} before; at most {MAX_REACH_POINTS} in all",
                out.len()
            ));
        }
        match *spec {
            ReachSpec::Point { point, tolerance } => out.push(Target {
                name: format!("point {i}"),
                point,
                tolerance,
            }),
            ReachSpec::Circle {
                center,
                radius,
                normal,
                points,
                tolerance,
            } => {
                // Two unit vectors spanning the circle's plane.
                let n = normal;
                let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                if norm == 0.0 || points == 0 || radius <= 0.0 {
                    return Err(format!(
                        "reach[{i}]: a circle needs a non-zero normal, a positive radius and points"
                    ));
                }
                let (u, v) = crate::synthetic::plane_axes(n.map(|v| v / norm));
                for k in 0..points {
                    let a = std::f64::consts::TAU * k as f64 / points as f64;
                    out.push(Target {
                        name: format!("circle {i} at {:.0}°", a.to_degrees()),
                        point: [0, 1, 2]
                            .map(|c| center[c] + radius * (a.cos() * u[c] + a.sin() * v[c])),
                        tolerance,
                    });
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guided_joints(scene: &Scene) -> Vec<bool> {
        let guided = scene.preset.expect("a TEO scene").guided;
        scene
            .chain
            .joint_names()
            .map(|n| guided.contains(&n))
            .collect()
    }

    #[test]
    fn every_paint_cell_is_reachable_with_the_guided_joints() {
        let scene = Scene::load("teo-paint").unwrap();
        assert_eq!(scene.columns(), ["painted_pct"]);
        let reach = scene.check(Some(&guided_joints(&scene)));
        assert_eq!(reach.len(), 16);
        for r in &reach {
            assert!(r.reachable, "{}: {:.3} m", r.target.name, r.error);
            assert!(scene.chain.check_limits(&r.q).is_ok());
        }
    }

    #[test]
    fn the_whole_clean_circle_is_reachable_within_5_mm() {
        let scene = Scene::load("teo-clean").unwrap();
        assert_eq!(scene.columns(), ["x_mm", "y_mm", "z_mm"]);
        let reach = scene.check(Some(&guided_joints(&scene)));
        assert_eq!(reach.len(), 36);
        for r in &reach {
            assert!(r.error < 0.005, "{}: {:.4} m", r.target.name, r.error);
        }
        // The start is the circle's near side.
        let p = scene.initial_state().point;
        assert!(
            (p[0] - 0.35).abs() < 0.01 && (p[1] + 0.35).abs() < 0.01 && (p[2] - 0.35).abs() < 0.01,
            "{p:?}"
        );
    }

    fn bad(text: &str) -> String {
        Scene::parse(text, "bad.toml", None)
            .unwrap_err()
            .to_string()
    }

    const HEAD: &str = "format = 1\n[robot]\npreset = \"teo\"\n";

    #[test]
    fn bad_scene_files_name_the_problem() {
        let e = bad(&format!("{HEAD}[[features]]\nkind = \"colour\"\n"));
        assert!(
            e.contains("bad.toml") && e.contains("colour") && e.contains("position"),
            "{e}"
        );
        let e = bad(&format!(
            "{HEAD}[[features]]\nkind = \"paint\"\ncenter = [0.6, -0.5, 0.6]\nnormal = [-1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nrows = 4\ncolumns = 4\ncell = 0.2\n"
        ));
        assert!(e.contains("radius"), "{e}");
        let e = bad(&format!(
            "{HEAD}[[features]]\nkind = \"paint\"\ncenter = [0.6, -0.5, 0.6]\nnormal = [-1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nrows = 0\ncolumns = 4\ncell = 0.2\nradius = 0.1\n"
        ));
        assert!(e.contains("at least one cell"), "{e}");
        let e = bad(&format!(
            "{HEAD}[initial_deg]\nKnee = 3.0\n[[features]]\nkind = \"position\"\n"
        ));
        assert!(e.contains("Knee") && e.contains("FrontalRightElbow"), "{e}");
        let e = bad(&format!(
            "{HEAD}[initial_deg]\nFrontalRightElbow = -150.0\n[[features]]\nkind = \"position\"\n"
        ));
        assert!(e.contains("outside its limits"), "{e}");
        let e = bad(&format!(
            "{HEAD}[[features]]\nkind = \"position\"\naxes = [\"w\"]\n"
        ));
        assert!(e.contains("`w`"), "{e}");
        assert!(bad("format = 2\nfeatures = []\n[robot]\npreset = \"teo\"\n").contains("format 2"));
        assert!(
            bad("format = 1\nfeatures = []\n[robot]\npreset = \"teo\"\n")
                .contains("no [[features]]")
        );
        let e = bad(&format!(
            "{HEAD}[[features]]\nkind = \"position\"\n[[reach]]\nkind = \"circle\"\ncenter = [0.5, -0.35, 0.35]\nradius = 0.15\nnormal = [0.0, 0.0, 1.0]\npoints = 1000000000000\ntolerance = 0.005\n"
        ));
        assert!(e.contains("reach[0]") && e.contains("at most 3600"), "{e}");
        // In all, not per circle: a long file of small circles is refused too.
        let circle = "[[reach]]\nkind = \"circle\"\ncenter = [0.5, -0.35, 0.35]\nradius = 0.15\nnormal = [0.0, 0.0, 1.0]\npoints = 1000\ntolerance = 0.005\n";
        let e = bad(&format!(
            "{HEAD}[[features]]\nkind = \"position\"\n{}",
            circle.repeat(4)
        ));
        assert!(
            e.contains("reach[3]") && e.contains("after the 3000"),
            "{e}"
        );
    }

    #[test]
    fn non_finite_scene_numbers_are_refused_naming_the_field() {
        let paint = "[[features]]\nkind = \"paint\"\ncenter = [0.6, -0.5, 0.62]\nnormal = [-1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nrows = 4\ncolumns = 4\ncell = 0.2\nradius = 0.12\n";
        let reach = "[[features]]\nkind = \"position\"\n[[reach]]\nkind = \"circle\"\ncenter = [0.5, -0.35, 0.35]\nradius = 0.15\nnormal = [0.0, 0.0, 1.0]\npoints = 36\ntolerance = 0.005\n[[reach]]\nkind = \"point\"\npoint = [0.5, -0.35, 0.35]\ntolerance = 0.01\n";
        for (body, from, to, says) in [
            (
                paint,
                "center = [0.6,",
                "center = [inf,",
                "features[0]: center [inf",
            ),
            (
                paint,
                "normal = [-1.0,",
                "normal = [nan,",
                "features[0]: normal [NaN",
            ),
            (
                paint,
                "up = [0.0, 0.0, 1.0]",
                "up = [0.0, 0.0, -inf]",
                "features[0]: up",
            ),
            (
                paint,
                "cell = 0.2",
                "cell = 1e308",
                "beyond finite coordinates",
            ),
            (
                reach,
                "center = [0.5,",
                "center = [nan,",
                "reach[0]: center [NaN",
            ),
            (
                reach,
                "radius = 0.15",
                "radius = inf",
                "reach[0]: radius [inf]",
            ),
            (
                reach,
                "tolerance = 0.005",
                "tolerance = nan",
                "reach[0]: tolerance",
            ),
            (
                reach,
                "point = [0.5,",
                "point = [-inf,",
                "reach[1]: point [-inf",
            ),
            // Once accepted: every target unreachable.
            (
                reach,
                "tolerance = 0.01",
                "tolerance = -1",
                "reach[1]: tolerance -1 must be a positive distance",
            ),
            (
                reach,
                "radius = 0.15",
                "radius = 0",
                "reach[0]: radius 0 must be a positive distance",
            ),
        ] {
            let text = format!("{HEAD}{}", body.replacen(from, to, 1));
            assert!(!text.contains(body), "{from}");
            let e = bad(&text);
            assert!(e.contains(says), "{e} (wanted {says})");
        }
        // No joint admits an infinite value, even an unlimited one.
        let e = bad(&format!(
            "{HEAD}[initial_deg]\nFrontalRightElbow = inf\n{paint}"
        ));
        assert!(e.contains("initial configuration"), "{e}");
    }

    #[test]
    fn each_feature_keeps_its_own_state_up_to_the_limit() {
        let wall = |rows: usize| {
            format!(
                "[[features]]\nkind = \"paint\"\ncenter = [0.6, -0.5, 0.62]\nnormal = [-1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nrows = {rows}\ncolumns = 16\ncell = 0.05\nradius = 0.12\n"
            )
        };
        // 256 + 64 cells: each wall keeps its own cells, none are shared.
        let scene = Scene::parse(
            &format!(
                "{HEAD}{}{}[[features]]\nkind = \"position\"\n",
                wall(16),
                wall(4)
            ),
            "walls.toml",
            None,
        )
        .unwrap();
        let state = scene.initial_state();
        assert!(matches!(state.features[0], FeatureState::Paint(_)));
        assert!(matches!(state.features[1], FeatureState::Paint(_)));
        assert_eq!(state.features[2], FeatureState::Position(()));
        assert_eq!(state.features[3], FeatureState::Unused);
        assert_eq!(
            scene.quanta(),
            [Some(100.0 / 256.0), Some(100.0 / 64.0), None, None, None]
        );
        let position = "[[features]]\nkind = \"position\"\n";
        let e = bad(&format!("{HEAD}{}", position.repeat(MAX_FEATURES + 1)));
        assert!(e.contains("5 features; at most 4"), "{e}");
    }

    #[test]
    fn the_distance_sums_each_features_own_and_is_euclidean_without_orientation() {
        let position = Scene::load("teo-clean").unwrap();
        let (a, b) = ([1.0, 2.0, 3.0], [4.0, 6.0, 3.0]);
        assert_eq!(position.distance(&a, &b), 5.0);
        let text = format!("{TEO_CLEAN}\n[[features]]\nkind = \"orientation\"\nweight = 2.0\n");
        let both = Scene::parse(&text, "both.toml", None).unwrap();
        assert_eq!(
            both.columns(),
            ["x_mm", "y_mm", "z_mm", "rx_deg", "ry_deg", "rz_deg"]
        );
        // 3-4-5 mm, and 179° against −179° about z: 2° apart, weighted 4.
        let d = both.distance(
            &[1.0, 2.0, 3.0, 0.0, 0.0, 179.0],
            &[4.0, 6.0, 3.0, 0.0, 0.0, -179.0],
        );
        assert!((d - (25.0f64 + 16.0).sqrt()).abs() < 1e-9, "{d}");
        // The orientation columns of the start are its FK's.
        let mut out = [0.0; 6];
        both.measure(&both.initial_state(), &mut out);
        let q = kinematics::pose(&both.chain, &both.initial).quaternion();
        let r = features::orientation::rotation_vector(q);
        assert_eq!(out[3..], r);
        assert!(both.check_target(&out).is_ok());
    }

    #[test]
    fn the_paper_scene_starts_with_one_cell_painted() {
        let scene = Scene::parse(TEO_PAINT_PAPER, "teo-paint-paper.toml", None).unwrap();
        assert!(scene.body.obstacles.is_empty());
        let state = scene.initial_state();
        let mut out = [0.0];
        scene.measure(&state, &mut out);
        // (-40, -20, 0, -40)° puts the hand 6 cm from one cell.
        assert_eq!(out[0], 6.25);
    }

    #[test]
    fn the_teo_paint_start_paints_nothing_and_touches_nothing() {
        let scene = Scene::load("teo-paint").unwrap();
        let mut out = [0.0];
        scene.measure(&scene.initial_state(), &mut out);
        assert_eq!(out[0], 0.0);
        let clear = scene.body.clearances(&scene.chain, &scene.initial);
        let least = clear
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert!(least > 0.05, "{least}");
        // The start is the IK solution for the point its comment gives,
        // from the earlier start, rounded to 0.1°.
        let old = Scene::parse(TEO_PAINT_PAPER, "teo-paint-paper.toml", None).unwrap();
        let free = guided_joints(&scene);
        let s = ik::solve(
            &scene.chain,
            [0.5, -0.5, 0.62],
            &old.initial,
            Some(&free),
            &ik::Options::default(),
        );
        assert!(s.error < 1e-4, "{}", s.error);
        for (a, b) in s.q.iter().zip(&scene.initial) {
            assert!((a - b).abs() <= 0.05f64.to_radians() + 1e-12, "{a} {b}");
        }
        let p = scene.initial_state().point;
        assert!(
            (0..3).all(|k| (p[k] - [0.5, -0.5, 0.62][k]).abs() < 0.002),
            "{p:?}"
        );
    }
}
