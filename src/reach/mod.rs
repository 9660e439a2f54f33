//! What a library can reach before any search: a breadth-first walk of its
//! primitives from the start pose, within the search's budget.
//!
//! A search of K points at depth d appends at most d primitives per point,
//! so point k (1-based) is met, if at all, by a sequence of at most d·k
//! primitives, and a paint cell by one of at most d·K. The walk executes
//! every feasible primitive (joint limits, obstacles: the search's own
//! execution, [`advance`]) from every configuration it has reached, level
//! by level, up to the largest of those budgets. It asks, per target:
//!
//! - a **cell** of a paint wall: does some primitive, from some reached
//!   configuration, paint it? Painting is judged on that primitive alone
//!   (the configuration's painted set is cleared first): what a cell needs
//!   is a sample in its zone, whatever was painted before;
//! - a **point** (for scenes whose features keep no state of the path:
//!   positions, orientations): does some configuration reached within the
//!   point's budget measure within ε of it?
//!
//! Configurations are merged when they fall in the same bin of
//! `bin_deg` degrees on every joint (the walk keeps the first one reached),
//! so that the walk stays finite. Every target it calls reachable is
//! reached by a real sequence it gives ([`TargetReach::witness`]), executed
//! as the search executes it: the walk never calls an unreachable target
//! reachable. A target it does not reach may still be reachable through a
//! configuration a merge dropped: "unreachable" is an estimate at the
//! bin's resolution, and its false alarms are counted over a sweep in the
//! README ("What a library can reach"). The walk also stops at
//! `max_configurations`; [`Check::stopped`] says why it stopped.
//!
//! Per target it records how near the reached set came: for a cell, the
//! least distance from a reached configuration's tool point to the cell's
//! paint zone (within `radius` of its centre and, with contact painting,
//! within `contact` of the face), mm; for a point, the least feature
//! distance ([`Scene::distance`], the feature's units). For a target it
//! does not reach, damped-least-squares IK ([`ik::solve`]) from the start,
//! moving the library's joints, gives a configuration that would.
//!
//! ## References
//! The walk is the one of the README's "Why paint misses" study
//! (`examples/paint_reach.rs`), with a witness per target and the
//! search's budget as its depth.

use std::collections::HashSet;

use serde::Serialize;

use crate::error::{Error, Field, Result};
use crate::execute::{Motions, Scratch, advance};
use crate::robot::ik;
use crate::scene::{AnyFeature, Cells, FeatureState, MAX_JOINTS, Paint, Scene, State};
use crate::task::ScenePoints;

/// The default bin, degrees: twice the 3° of the README's study, which
/// walked 1.4 M configurations by 10 primitives on seed 1; at 6° the same
/// walk paints the same 15 cells by the same 7 primitives from 0.1 M.
pub const DEFAULT_BIN_DEG: f64 = 6.0;

/// The default cap on the configurations walked: a few seconds of one
/// core at about a microsecond per primitive executed.
pub const DEFAULT_MAX_CONFIGURATIONS: usize = 200_000;

/// The walk `cgda search` warns with before searching: 10° bins and at
/// most 50,000 configurations. On seed 1's paint library (20 primitives
/// and their reversed copies) it holds 19,978 configurations against
/// 146,754 at [`DEFAULT_BIN_DEG`], an eighth of the time, with the same
/// verdicts; the README ("What a library can reach") compares the two over
/// the 80 runs of `sweeps/library-check.toml`.
pub const QUICK: Options = Options {
    bin_deg: 10.0,
    max_configurations: 50_000,
};

/// IK's starts for a target not reached ([`configuration`]): eight times
/// the solver's default.
pub const IK_STARTS: usize = 64;

/// How finely and how far to walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Configurations closer than this on every joint are merged, degrees.
    pub bin_deg: f64,
    /// The walk stops once it holds this many configurations.
    pub max_configurations: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            bin_deg: DEFAULT_BIN_DEG,
            max_configurations: DEFAULT_MAX_CONFIGURATIONS,
        }
    }
}

/// What a target is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Cell `cell` (row-major from the bottom row) of the paint wall that
    /// is feature `feature`.
    Cell {
        /// The feature's index.
        feature: usize,
        /// The cell's index.
        cell: usize,
    },
    /// Reference point `index` (0-based).
    Point {
        /// The point's index.
        index: usize,
    },
}

/// How the walk did on one target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetReach {
    /// What it is, e.g. `cell row 0 column 3`, `point 5`.
    pub name: String,
    /// Which target.
    pub kind: Kind,
    /// Where the tool point must go, metres (a cell's paint zone, a
    /// position point's XYZ); `None` when the features say no place.
    pub position_m: Option<[f64; 3]>,
    /// The most primitives a search may use to reach it (d·k, d·K).
    pub budget: usize,
    /// The fewest primitives the walk reached it with; `None`: not within
    /// the budget.
    pub level: Option<usize>,
    /// The sequence (primitive indices) that reaches it.
    pub witness: Option<Vec<usize>>,
    /// How near the reached configurations came, in `unit`.
    pub distance: f64,
    /// `mm` for a cell; the feature's units for a point.
    pub unit: String,
    /// For a target not reached: a configuration that reaches it (IK from
    /// the start, moving the library's joints), degrees per chain joint.
    pub ik_q_deg: Option<Vec<f64>>,
    /// That configuration's tool point's distance from `position_m`, mm.
    pub ik_error_mm: Option<f64>,
    /// Whether that configuration is clear of every obstacle.
    pub ik_clear: Option<bool>,
}

impl TargetReach {
    /// Whether the walk reached it within its budget.
    #[must_use]
    pub fn reachable(&self) -> bool {
        self.level.is_some()
    }
}

/// Why the walk stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stopped {
    /// Every target was reached.
    AllReached,
    /// No configuration was left to walk from: every bin reachable from
    /// the start was walked, at any depth.
    Exhausted,
    /// It walked as deep as the largest budget.
    Budget,
    /// It held `max_configurations` configurations.
    Cap,
}

/// A library's reach over a task's targets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// Per target, in order: cells (per paint feature), then points.
    pub targets: Vec<TargetReach>,
    /// The primitives walked with.
    pub primitives: usize,
    /// The search's depth d.
    pub depth: usize,
    /// The bin, degrees.
    pub bin_deg: f64,
    /// Levels walked (primitives in the longest sequence tried).
    pub levels: usize,
    /// Configurations held (the start's included).
    pub configurations: usize,
    /// Why it stopped.
    pub stopped: Stopped,
}

impl Check {
    /// The targets the walk did not reach.
    pub fn unreachable(&self) -> impl Iterator<Item = &TargetReach> {
        self.targets.iter().filter(|t| !t.reachable())
    }
}

/// One configuration of the walk: where it came from.
#[derive(Clone, Copy)]
struct Link {
    parent: u32,
    action: u32,
}

/// A target's running record: its budget, where the walk first reached
/// it (the level, the node it was reached from and the primitive, `None`
/// for the start itself) and the least distance so far.
struct Track {
    budget: usize,
    found: Option<(usize, usize, Option<usize>)>,
    distance: f64,
}

/// The targets and what the walk has seen of them.
struct Targets<'a> {
    scene: &'a Scene,
    points: &'a ScenePoints,
    epsilon: f64,
    kinds: Vec<Kind>,
    tracks: Vec<Track>,
    stateless: bool,
    measured: Vec<f64>,
}

impl Targets<'_> {
    /// Sees `state`, reached at `level` from node `from` by primitive
    /// `action` (`None`: the start).
    fn see(&mut self, state: &State, level: usize, from: usize, action: Option<usize>) {
        if self.stateless {
            self.scene.measure(state, &mut self.measured);
        }
        for (track, kind) in self.tracks.iter_mut().zip(&self.kinds) {
            if track.found.is_some() || level > track.budget {
                continue;
            }
            match *kind {
                Kind::Cell { feature, cell } => {
                    let (AnyFeature::Paint(paint), FeatureState::Paint(cells)) =
                        (&self.scene.features[feature], &state.features[feature])
                    else {
                        continue;
                    };
                    if cells.contains(cell) {
                        track.found = Some((level, from, action));
                        track.distance = 0.0;
                    } else {
                        track.distance =
                            track.distance.min(zone_distance(paint, cell, state.point));
                    }
                }
                Kind::Point { index } => {
                    let d = self
                        .scene
                        .distance(&self.measured, &self.points.values[index]);
                    track.distance = track.distance.min(d);
                    if d <= self.epsilon {
                        track.found = Some((level, from, action));
                    }
                }
            }
        }
    }

    fn all_found(&self) -> bool {
        self.tracks.iter().all(|t| t.found.is_some())
    }
}

impl<'a> Targets<'a> {
    /// Each paint wall's cells, then the points when no feature keeps a
    /// state of the path, with their budgets.
    fn new(scene: &'a Scene, points: &'a ScenePoints, budget: Budget) -> Self {
        let k = points.values.len();
        let mut kinds = Vec::new();
        for (f, feature) in scene.features.iter().enumerate() {
            if let AnyFeature::Paint(p) = feature {
                kinds.extend((0..p.centres.len()).map(|cell| Kind::Cell { feature: f, cell }));
            }
        }
        let stateless = kinds.is_empty();
        if stateless {
            kinds.extend((0..k).map(|index| Kind::Point { index }));
        }
        let tracks = kinds
            .iter()
            .map(|kind| Track {
                budget: match kind {
                    Kind::Cell { .. } => budget.depth * k,
                    Kind::Point { index } => budget.depth * (index + 1),
                },
                found: None,
                distance: f64::INFINITY,
            })
            .collect::<Vec<_>>();
        Targets {
            scene,
            points,
            epsilon: budget.epsilon,
            kinds,
            tracks,
            stateless,
            measured: vec![0.0; scene.width()],
        }
    }
}

/// A bin's key: each joint's angle in bins.
fn key(q: &[f64; MAX_JOINTS], bin: f64) -> [i32; MAX_JOINTS] {
    // Joint angles are within their limits (finite), so the casts hold.
    #[allow(clippy::cast_possible_truncation)]
    q.map(|x| (x / bin).floor() as i32)
}

/// The state with no cell painted.
fn unpainted(mut state: State) -> State {
    for f in &mut state.features {
        if let FeatureState::Paint(cells) = f {
            *cells = Cells::default();
        }
    }
    state
}

/// Distance from `p` to a cell's paint zone, metres.
fn zone_distance(paint: &Paint, cell: usize, p: [f64; 3]) -> f64 {
    let c = paint.centres[cell];
    let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
    let radial = ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - paint.radius).max(0.0);
    let slab = paint.contact.map_or(0.0, |(n, offset, contact)| {
        ((n[0] * p[0] + n[1] * p[1] + n[2] * p[2] - offset).abs() - contact).max(0.0)
    });
    radial.hypot(slab)
}

/// The search a library is checked for: its depth d and its ε.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Primitives per point, d.
    pub depth: usize,
    /// How close a point must be met, the features' units.
    pub epsilon: f64,
}

/// Walks `motions` from `scene`'s start over `points` within `budget`
/// (see the module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] naming [`Field::ReachBin`] for a bin that is
/// not a positive number of degrees, [`Field::Depth`] for depth 0.
///
/// # Panics
/// If `points` were not cut for this scene (another number of columns).
pub fn check(
    scene: &Scene,
    motions: &Motions,
    points: &ScenePoints,
    budget: Budget,
    options: &Options,
) -> Result<Check> {
    if !(options.bin_deg.is_finite() && options.bin_deg > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::ReachBin,
            message: format!(
                "{} is not a bin; give a positive number of degrees",
                options.bin_deg
            ),
        });
    }
    let depth = budget.depth;
    if depth == 0 {
        return Err(Error::InvalidParameter {
            field: Field::Depth,
            message: "0 primitives per point reach nothing; give at least 1".into(),
        });
    }
    let bin = options.bin_deg.to_radians();
    let mut targets = Targets::new(scene, points, budget);
    let deepest = targets.tracks.iter().map(|t| t.budget).max().unwrap_or(0);
    let start = scene.initial_state();
    let mut links = vec![Link {
        parent: u32::MAX,
        action: u32::MAX,
    }];
    targets.see(&start, 0, 0, None);
    let mut seen: HashSet<[i32; MAX_JOINTS]> = HashSet::from([key(&start.q, bin)]);
    let mut frontier = vec![(0usize, unpainted(start))];
    let mut scratch = Scratch::new(scene, motions);
    let mut level = 0;
    let stopped = loop {
        if targets.all_found() {
            break Stopped::AllReached;
        }
        if frontier.is_empty() {
            break Stopped::Exhausted;
        }
        if level >= deepest {
            break Stopped::Budget;
        }
        if links.len() >= options.max_configurations {
            break Stopped::Cap;
        }
        level += 1;
        let mut next = Vec::new();
        for &(node, state) in &frontier {
            for action in 0..motions.len() {
                let Ok(after) = advance(scene, motions, &state, action, &mut scratch) else {
                    continue;
                };
                targets.see(&after, level, node, Some(action));
                if links.len() < options.max_configurations && seen.insert(key(&after.q, bin)) {
                    links.push(Link {
                        parent: u32::try_from(node).unwrap_or(u32::MAX),
                        action: u32::try_from(action).unwrap_or(u32::MAX),
                    });
                    next.push((links.len() - 1, unpainted(after)));
                }
            }
        }
        frontier = next;
    };
    let reports = targets
        .kinds
        .iter()
        .zip(&targets.tracks)
        .map(|(kind, track)| report(scene, motions, points, &links, *kind, track))
        .collect();
    Ok(Check {
        targets: reports,
        primitives: motions.len(),
        depth,
        bin_deg: options.bin_deg,
        levels: level,
        configurations: links.len(),
        stopped,
    })
}

/// The primitives from the start to `node`.
fn path(links: &[Link], mut node: usize) -> Vec<usize> {
    let mut out = Vec::new();
    while node != 0 {
        let link = links[node];
        out.push(link.action as usize);
        node = link.parent as usize;
    }
    out.reverse();
    out
}

/// Where a target is, metres: a cell's zone (with contact painting, half
/// the contact distance in front of its centre), a point's XYZ when the
/// scene's columns hold `x_mm`, `y_mm` and `z_mm`.
fn position(scene: &Scene, points: &ScenePoints, kind: Kind) -> Option<[f64; 3]> {
    match kind {
        Kind::Cell { feature, cell } => {
            let AnyFeature::Paint(paint) = &scene.features[feature] else {
                return None;
            };
            let c = paint.centres[cell];
            Some(paint.contact.map_or(c, |(n, _, contact)| {
                [0, 1, 2].map(|i| c[i] + n[i] * contact / 2.0)
            }))
        }
        Kind::Point { index } => {
            let column = |name: &str| scene.columns().iter().position(|c| c == name);
            let (x, y, z) = (column("x_mm")?, column("y_mm")?, column("z_mm")?);
            let v = &points.values[index];
            Some([v[x] / 1000.0, v[y] / 1000.0, v[z] / 1000.0])
        }
    }
}

fn report(
    scene: &Scene,
    motions: &Motions,
    points: &ScenePoints,
    links: &[Link],
    kind: Kind,
    track: &Track,
) -> TargetReach {
    let position_m = position(scene, points, kind);
    let (name, unit) = match kind {
        Kind::Cell { feature, cell } => {
            let AnyFeature::Paint(paint) = &scene.features[feature] else {
                unreachable!("a cell target is a paint feature's")
            };
            (
                format!(
                    "cell row {} column {}",
                    cell / paint.columns,
                    cell % paint.columns
                ),
                "mm".to_owned(),
            )
        }
        Kind::Point { index } => (
            format!("point {}", index + 1),
            feature_unit(scene).to_owned(),
        ),
    };
    let scale = if matches!(kind, Kind::Cell { .. }) {
        1000.0
    } else {
        1.0
    };
    let mut ik_q_deg = None;
    let mut ik_error_mm = None;
    let mut ik_clear = None;
    if track.found.is_none()
        && let Some(p) = position_m
    {
        let (q, error, clear) = configuration(scene, &motions.joints, p);
        ik_clear = Some(clear);
        ik_error_mm = Some(error * 1000.0);
        ik_q_deg = Some(q.iter().map(|v| v.to_degrees()).collect());
    }
    TargetReach {
        name,
        kind,
        position_m,
        budget: track.budget,
        level: track.found.map(|(level, ..)| level),
        witness: track.found.map(|(_, from, action)| {
            let mut w = path(links, from);
            w.extend(action);
            w
        }),
        distance: track.distance * scale,
        unit,
        ik_q_deg,
        ik_error_mm,
        ik_clear,
    }
}

/// A configuration that puts the tool point at `p` (metres): IK from the
/// start moving only `joints` (chain indices), with its tool point's
/// distance from `p` (metres) and whether it is clear of every obstacle.
#[must_use]
pub fn configuration(scene: &Scene, joints: &[usize], p: [f64; 3]) -> (Vec<f64>, f64, bool) {
    let free: Vec<bool> = (0..scene.chain.dof())
        .map(|j| joints.contains(&j))
        .collect();
    // More starts than the default's 8: a target a library misses is
    // often in a corner of the workspace, far from the start.
    let options = ik::Options {
        starts: IK_STARTS,
        ..ik::Options::default()
    };
    let s = ik::solve(&scene.chain, p, &scene.initial, Some(&free), &options);
    let clear = scene
        .body
        .clearances(&scene.chain, &s.q)
        .iter()
        .flatten()
        .all(|&c| c >= -scene.body.margin);
    (s.q, s.error, clear)
}

/// A configuration that reaches target `t` along its witness: for a cell,
/// the first sample of the witness, executed from the start, whose tool
/// point is in the cell's paint zone; for a point, the witness's last
/// configuration. `None` for a target without a witness.
///
/// # Errors
/// The execution's, for a witness of another library.
pub fn witness_configuration(
    scene: &Scene,
    motions: &Motions,
    t: &TargetReach,
) -> Result<Option<Vec<f64>>> {
    let Some(witness) = &t.witness else {
        return Ok(None);
    };
    if witness.is_empty() {
        return Ok(Some(scene.initial.clone()));
    }
    let run = crate::execute::execute(scene, motions, witness)?;
    let last = run.joints.len() - 1;
    let sample = match t.kind {
        Kind::Cell { feature, cell } => {
            let AnyFeature::Paint(paint) = &scene.features[feature] else {
                return Ok(None);
            };
            run.path
                .iter()
                .position(|p| zone_distance(paint, cell, *p) == 0.0)
                .unwrap_or(last)
        }
        Kind::Point { .. } => last,
    };
    Ok(Some(run.joints.row(sample).to_vec()))
}

/// The unit of the scene's feature columns when they share one (`mm`),
/// else `feature units`.
fn feature_unit(scene: &Scene) -> &'static str {
    let columns = scene.columns();
    if columns.iter().all(|c| c.ends_with("_mm")) {
        "mm"
    } else if columns.iter().all(|c| c.ends_with("_deg")) {
        "°"
    } else {
        "feature units"
    }
}

#[cfg(test)]
mod tests;
