//! Solid obstacles, and the robot's body checked against them.
//!
//! ## What is checked
//! The scene's `[[obstacles]]` are half-spaces (a floor), boxes (a table, a
//! wall slab; any orientation) and capsules (the robot's own torso). Every
//! sample the search executes is checked: the tool point, and every link
//! of the arm, a segment between consecutive distinct joint origins (then
//! the tip frame's origin and the tool point), as a capsule of the declared
//! `link_radius` (the last segment, the one ending at the tool point, of
//! `hand_radius`, 0 by default, so that a brush's tip can touch a wall). A
//! part *penetrates* an obstacle when its signed distance to it (the
//! distance between the capsule and the solid, negative inside) is below
//! −`margin`: the sample, and so the primitive and every sequence that
//! extends it, is infeasible, exactly like a sample outside the joint
//! limits.
//!
//! ```toml
//! [collision]                 # optional; these are the defaults
//! margin = 0.005              # m: how deep a part may go into a solid (≤ 0.01 advised)
//! link_radius = 0.0           # m: the arm's capsules
//! hand_radius = 0.0           # m: the last segment, to the tool point
//! [[obstacles]]
//! kind = "half_space"         # the solid is where (x − point)·normal < 0
//! name = "floor"
//! point = [0.0, 0.0, 0.0]
//! normal = [0.0, 0.0, 1.0]    # towards the free side
//! [[obstacles]]
//! kind = "box"
//! name = "table"
//! center = [0.5, -0.35, 0.15]
//! size = [0.6, 0.8, 0.3]      # full edge lengths along x_axis, y, z_axis
//! # x_axis = [1.0, 0.0, 0.0]  # optional orientation; y = z_axis × x_axis
//! # z_axis = [0.0, 0.0, 1.0]
//! [[obstacles]]
//! kind = "capsule"
//! name = "torso"
//! a = [0.0, 0.0, 0.3]
//! b = [0.0, 0.0, 0.8]
//! radius = 0.15
//! ```
//!
//! ## The robot's own body
//! Where the robot's description has collision geometry (a preset's body,
//! a URDF's `<collision>` elements; `[collision] body = "robot"`, the
//! default), the links are not the radii's capsules but capsules fitted to
//! that geometry, every vertex inside ([`crate::robot::collision`]), each
//! between two points fixed in its link's frame ([`Body::with_capsules`]);
//! the tool point and the held object (the last segment, of `hand_radius`)
//! stay. Everything below applies to them alike. `body = "radii"` keeps
//! the radii model; a robot without geometry falls back to it, and
//! [`Body::source`] says so.
//!
//! ## Our interpretation
//! Samples are checked, not the motion between them: at the guided
//! recordings' 50 Hz a hand at 0.3 m/s moves 6 mm between samples, about
//! the default margin. A paint wall with a numeric `contact` is a solid
//! too: a box over its cells' area, `thickness` deep behind its front face
//! (see [`super::features::paint`]).
//!
//! ## The fast check
//! Everything that does not depend on the configuration is done once per
//! scene ([`Body::new`]): the parts, and which (part, obstacle) pairs can
//! touch at all. Every point of the arm beyond the first joint's origin
//! `o` (fixed: no joint moves it) lies within the sum of the joint offsets'
//! lengths up to it from `o`, whatever the joint values, so a part lies in
//! a ball about `o`; a pair whose ball cannot penetrate the obstacle is
//! never checked (with a prismatic joint nothing is skipped). The joint
//! origins the remaining pairs need come from the batched forward
//! kinematics of the chain's prefixes, on the sines and cosines the step
//! kernel already has. Each test is a closed form: a dot product for a
//! half-space, a slab clip (and, near an edge, the exact segment–box
//! distance as a piecewise quadratic) for a box, the closest points of two
//! segments for a capsule. Skipping a far pair and the slab shortcuts are
//! exact: the fast check says what checking every part against every
//! obstacle with [`Shape::clearance`] says (a property test).
//!
//! A fitted capsule (the robot's own body) is checked through its
//! *cover* (in `obstacles::cover`): a capsule about two of the joint-origin points (or
//! the tool point) fixed in the same link that holds it. Every stage below
//! runs on the cover, on points the check computes anyway; only where the
//! cover might penetrate at some sample are the capsule's own ends
//! computed (with the chain's unmoved last joints applied once,
//! [`Body::tail_points`]) and tested from there: the same answer, bit for
//! bit. Between the two, a capsule fixed in the link the unmoved joints
//! hang from (the forearm's, the wrist's and the hand's) is first placed
//! from that link's frame, which three points the check computes anyway
//! fix: a few products per end and sample, and the capsule so placed,
//! 10⁻⁹ m larger, holds the capsule (its ends agree with the kinematics'
//! to about 10⁻¹⁴ m), so only where it might penetrate are its own ends
//! computed.
//!
//! ## Screening a primitive
//! Most primitives run nowhere near an obstacle, so before its samples the
//! kernel screens each pair once ([`Body::screen`]): with the parts' ends
//! where the primitive starts ([`Body::locate`], scalar kinematics) and a
//! bound D on how far each end can move over the primitive's samples (from
//! the chain's lever arms, [`crate::robot::lever`], computed when the
//! library is bound), every point of a part's segment moves by at most the
//! larger of its ends' D, and a signed distance moves no faster than the
//! point, so a pair whose clearance at the start (a cheap lower bound of
//! it, [`Shape::clearance_bound`]) exceeds D − margin (plus 10⁻⁹ m for
//! rounding) cannot penetrate at any sample. The clearances depend on the
//! start alone ([`Body::stand`], once for all the primitives run from one
//! state), and so does a pair clear for the library's greatest D of its
//! ends: the test is monotonic in D, so such a pair is dropped for every
//! primitive without testing it again. Only the pairs left are
//! checked per sample, and only the joint origins they need are computed:
//! the same answer, sample and pair as checking every pair. Per sample, a
//! branch-free pass over all samples first runs each test's cheap stage
//! (the half-space test whole, a box's slab clip), so that the exact test
//! runs only where that stage cannot decide. The tool point lies on the
//! last segment (the one ending at it), whose radius is no smaller, so
//! the tool point's pair with an obstacle is screened as that segment's
//! pair is, and scanned with it: it is tested only at the samples that
//! segment's cheap stage does not clear (where it does, the same
//! comparisons clear the tool point), and a hit on it still comes first
//! at its sample, as the tool point is the first part. And a link's near
//! end needs kinematics per sample only when its far end's points do not
//! settle the pair ([`Body::settle`]): screening also finds the faces'
//! planes that the near end stays beyond throughout (its start less its
//! motion bound), and where the far end too is beyond one of them at
//! every sample, both ends of the segment are, and the pair (with the
//! tool point's, for the last segment) is dropped. The far ends' points
//! come first: the tool points, which the features need anyway, then the
//! joint origins from the tip towards the base, each computed only while
//! a pair still needs it. Hands held above a table, or in front of a
//! wall, settle the last segment (the wrist needs no kinematics), and a
//! forearm above a table settles on the wrist (the elbow needs none).
//!
//! ## References
//! - C. Ericson, *Real-Time Collision Detection*, Morgan Kaufmann 2005:
//!   §5.1.9 (closest points of two segments), §5.3.3 (segment against a
//!   box by slabs).

use serde::Deserialize;

use crate::robot::{Chain, JointKind, kinematics, lever};

mod cover;
mod links;
mod scan;
pub mod self_collision;
mod shape;

pub use shape::Shape;

/// The fitted capsules a body can be built from ([`Body::with_capsules`]).
pub use crate::robot::collision::Capsule;
pub(crate) use shape::unit;
use shape::{clear_dispatch, cross, dot, sub};

/// Default penetration allowed, metres.
pub const DEFAULT_MARGIN: f64 = 0.005;

/// Samples per chunk of [`Body::first_hit`]'s branch-free pre-pass.
const CLEAR_CHUNK: usize = 32;

/// What [`Body::screen`] adds for rounding, metres: the kernel's points
/// agree with scalar kinematics to about 10⁻¹⁵ m.
const SCREEN_SLACK: f64 = 1e-9;

/// The `[collision]` table.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionSpec {
    /// How deep a part may go into a solid, metres [default 0.005].
    pub margin: Option<f64>,
    /// The arm's capsule radius, metres [default 0].
    pub link_radius: Option<f64>,
    /// The last segment's radius (to the tool point), metres [default 0].
    pub hand_radius: Option<f64>,
    /// Which body is checked [default: the robot's own, where its
    /// description has collision geometry].
    pub body: Option<BodyModel>,
    /// Whether the arm is checked against the robot's fixed body
    /// ([`self_collision`]) [default: false, until the reference results
    /// are re-measured with it].
    pub self_collision: Option<bool>,
}

/// Which shapes stand for the arm ([`CollisionSpec::body`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyModel {
    /// The capsules fitted to the robot's collision geometry (a preset's
    /// body, a URDF's `<collision>` elements); the scene's radii where the
    /// robot has none.
    Robot,
    /// Capsules of `link_radius` about the segments between the joint
    /// origins, and of `hand_radius` to the tool point.
    Radii,
}

/// An `[[obstacles]]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleSpec {
    /// A half-space: the solid is where (x − point)·normal < 0.
    HalfSpace {
        /// Its name in messages [default: `obstacles[i]`].
        name: Option<String>,
        /// A point on its face, metres.
        point: [f64; 3],
        /// Its face's normal, towards the free side.
        normal: [f64; 3],
    },
    /// A box, any orientation.
    Box {
        /// Its name in messages.
        name: Option<String>,
        /// Its centre, metres.
        center: [f64; 3],
        /// Full edge lengths along its x, y and z axes, metres.
        size: [f64; 3],
        /// Its x axis [default: the world's].
        x_axis: Option<[f64; 3]>,
        /// Its z axis, made orthogonal to x [default: the world's].
        z_axis: Option<[f64; 3]>,
    },
    /// A capsule: the points within `radius` of the segment a–b.
    Capsule {
        /// Its name in messages.
        name: Option<String>,
        /// One end of its axis, metres.
        a: [f64; 3],
        /// The other end, metres.
        b: [f64; 3],
        /// Its radius, metres.
        radius: f64,
    },
}

/// A named solid.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name in messages.
    pub name: String,
    /// Its shape.
    pub shape: Shape,
}

fn finite(field: &str, v: &[f64]) -> Result<(), String> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(format!("{field} {v:?} must be finite numbers"))
    }
}

impl Obstacle {
    /// The obstacle an `[[obstacles]]` table describes; `index` names it
    /// when the table does not.
    ///
    /// # Errors
    /// A message naming the field: a non-finite number, a zero normal or
    /// axis, a non-positive size or radius.
    pub fn from_spec(spec: &ObstacleSpec, index: usize) -> Result<Self, String> {
        let default = || format!("obstacles[{index}]");
        match spec {
            ObstacleSpec::HalfSpace {
                name,
                point,
                normal,
            } => {
                finite("point", point)?;
                finite("normal", normal)?;
                let n = unit(*normal).ok_or("normal must be a non-zero vector")?;
                Ok(Self {
                    name: name.clone().unwrap_or_else(default),
                    shape: Shape::HalfSpace {
                        normal: n,
                        offset: dot(n, *point),
                    },
                })
            }
            ObstacleSpec::Box {
                name,
                center,
                size,
                x_axis,
                z_axis,
            } => {
                finite("center", center)?;
                finite("size", size)?;
                if size.iter().any(|s| *s <= 0.0) {
                    return Err(format!("size {size:?} must be positive metres"));
                }
                let x = x_axis.unwrap_or([1.0, 0.0, 0.0]);
                let z = z_axis.unwrap_or([0.0, 0.0, 1.0]);
                finite("x_axis", &x)?;
                finite("z_axis", &z)?;
                let x = unit(x).ok_or("x_axis must be a non-zero vector")?;
                let along = dot(z, x);
                let z = unit([0, 1, 2].map(|k| z[k] - along * x[k]))
                    .ok_or("z_axis must not be parallel to x_axis")?;
                Ok(Self {
                    name: name.clone().unwrap_or_else(default),
                    shape: Shape::Box {
                        center: *center,
                        axes: [x, cross(z, x), z],
                        half: size.map(|s| s / 2.0),
                    },
                })
            }
            ObstacleSpec::Capsule { name, a, b, radius } => {
                finite("a", a)?;
                finite("b", b)?;
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(format!("radius {radius} must be positive metres"));
                }
                Ok(Self {
                    name: name.clone().unwrap_or_else(default),
                    shape: Shape::Capsule {
                        a: *a,
                        b: *b,
                        radius: *radius,
                    },
                })
            }
        }
    }
}

/// A (part, obstacle) pair the fast check tests.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pair {
    part: usize,
    obstacle: usize,
    /// The points the fast check tests: the part's ends, or its cover's.
    ends: (usize, usize),
    /// The radius it tests them with: the part's, or its cover's.
    radius: f64,
    /// That radius less the margin.
    c: f64,
    /// For a covered part, its own radius less the margin: where the cover
    /// might penetrate, the part's own ends are computed and tested with
    /// it ([`Body::first_hit`]).
    exact: Option<f64>,
    /// The obstacle's centre, and the squared distance from it beyond
    /// which the part's midpoint is too far to penetrate (∞: no test).
    centre: [f64; 3],
    reject2: f64,
    /// The same distance, not squared (∞: no test).
    reject: f64,
}

/// What screening needs of a pair where a motion starts ([`Body::stand`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Standing {
    /// The squared distance of the part's midpoint from the obstacle's
    /// centre, m².
    centre2: f64,
    /// A lower bound on the part's clearance from the obstacle, metres.
    clearance: f64,
    /// Whether the pair cannot penetrate even when its ends move as far
    /// as [`Body::stand`]'s `most`: then no motion within that reach can.
    clear: bool,
}

/// A point of the arm whose position is computed per sample.
#[derive(Debug, Clone)]
enum Point {
    /// Where no joint moves it (the first joint's origin).
    Fixed([f64; 3]),
    /// The end of the chain's first `joints` joints: a joint's origin or
    /// the tip frame's, or (`local`) a point fixed in the frame after
    /// them, the chain's tool point (a link capsule's end).
    Prefix {
        chain: Box<Chain>,
        joints: usize,
        local: bool,
    },
    /// The tool point.
    Tool,
}

/// A part of the arm checked against the obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// What it is, for messages: `tool point`, `link A → B`.
    pub name: String,
    /// Indices of its ends in the body's points (equal for the tool point).
    ends: (usize, usize),
    /// Capsule radius, metres.
    pub radius: f64,
    /// Half its axis' length, metres (fixed: both ends move with one link).
    half_length: f64,
    /// A capsule about two of the arm's points that holds it, which the
    /// fast check tests first ([`cover`]).
    cover: Option<cover::Cover>,
}

/// The arm as parts to check, and which (part, obstacle) pairs can touch:
/// everything about collisions that does not change with the joints.
#[derive(Debug, Clone)]
pub struct Body {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Penetration allowed, metres.
    pub margin: f64,
    /// The parts: the tool point first, then the links from the base.
    pub parts: Vec<Part>,
    points: Vec<Point>,
    /// (part, obstacle) pairs that can touch, by part.
    pairs: Vec<Pair>,
    /// Where the parts came from, in words (for reports): the robot's
    /// geometry, or the scene's radii and why.
    pub source: String,
    /// Points some pair needs, computed per sample ([`Point::Prefix`]).
    computed: Vec<usize>,
    /// Fixed points some pair needs ([`Point::Fixed`]).
    fixed: Vec<usize>,
    /// Per pair, for a tool-point pair, the pair of the last segment (the
    /// one ending at the tool point) with the same obstacle, when its
    /// pre-pass clears every sample the tool point's would: see
    /// [`Body::first_hit`].
    implied_by: Vec<Option<usize>>,
    /// The inverse: per pair, the tool-point pair it implies.
    implies: Vec<Option<usize>>,
    /// The most joints a [`Point::Prefix`] spans: how far
    /// [`Body::locate`] walks the chain.
    deepest: usize,
    /// (part, obstacle) pairs never checked ([`self_collision`]).
    spared: Vec<(usize, usize)>,
    /// The chain, tool point included, for a body of fitted capsules:
    /// [`Body::tail_points`] places their ends in the frame the unmoved
    /// last joints hang from (`obstacles::cover`'s frame coefficients).
    arm: Option<Box<Chain>>,
}

impl Body {
    /// The parts of `chain` and the pairs that can touch `obstacles`.
    ///
    /// # Errors
    /// A message for a negative or non-finite margin or radius.
    pub fn new(
        chain: &Chain,
        spec: &CollisionSpec,
        obstacles: Vec<Obstacle>,
    ) -> Result<Self, String> {
        let margin = spec.margin.unwrap_or(DEFAULT_MARGIN);
        let link = spec.link_radius.unwrap_or(0.0);
        let hand = spec.hand_radius.unwrap_or(0.0);
        check_lengths(&[
            ("margin", margin),
            ("link_radius", link),
            ("hand_radius", hand),
        ])?;
        let (points, names, reach, first) = arm_points(chain)?;
        let tool = points.len() - 1;
        let mut parts = vec![Part {
            name: "tool point".into(),
            ends: (tool, tool),
            radius: 0.0,
            half_length: 0.0,
            cover: None,
        }];
        for i in 1..points.len() {
            parts.push(Part {
                name: format!("link {} → {}", names[i - 1], names[i]),
                ends: (i - 1, i),
                radius: if i == tool { hand } else { link },
                half_length: 0.5 * (reach[i] - reach[i - 1]),
                cover: None,
            });
        }
        Ok(Self::assemble(
            obstacles, margin, parts, points, &reach, first,
        ))
    }

    /// The body of `parts` over `points` (each with its reach from
    /// `anchor`, the first joint's origin), and the pairs that can touch
    /// `obstacles`.
    fn assemble(
        obstacles: Vec<Obstacle>,
        margin: f64,
        parts: Vec<Part>,
        points: Vec<Point>,
        reach: &[f64],
        anchor: [f64; 3],
    ) -> Self {
        let mut pairs = Vec::new();
        for (p, part) in parts.iter().enumerate() {
            // What the fast check tests: the part, or its cover, which
            // holds it.
            let (ends, radius, half_length) = part
                .cover
                .as_ref()
                .map_or((part.ends, part.radius, part.half_length), |c| {
                    (c.ends, c.radius, c.half_length)
                });
            let ball = reach[ends.1].max(reach[ends.0]) + radius;
            // The segment's length is fixed (one joint offset, or a
            // capsule's axis in its link), so a sphere about its midpoint
            // holds it.
            for (o, obstacle) in obstacles.iter().enumerate() {
                if !ball.is_finite() || obstacle.shape.clearance(anchor, anchor, ball) < -margin {
                    let c = radius - margin;
                    // Beyond this from the obstacle's centre, the part's
                    // sphere cannot penetrate it (c ≤ 0 only shrinks it).
                    let (centre, reject) = match obstacle.shape {
                        Shape::HalfSpace { .. } => ([0.0; 3], f64::INFINITY),
                        Shape::Box { center, half, .. } => {
                            (center, dot(half, half).sqrt() + half_length + c.max(0.0))
                        }
                        Shape::Capsule { a, b, radius } => {
                            let d = sub(b, a);
                            (
                                [0, 1, 2].map(|k| 0.5 * (a[k] + b[k])),
                                0.5 * dot(d, d).sqrt() + radius + half_length + c.max(0.0),
                            )
                        }
                    };
                    let reject2 = if reject.is_finite() {
                        reject * reject * (1.0 + 1e-12)
                    } else {
                        f64::INFINITY
                    };
                    pairs.push(Pair {
                        part: p,
                        obstacle: o,
                        ends,
                        radius,
                        c,
                        exact: part.cover.as_ref().map(|_| part.radius - margin),
                        centre,
                        reject2,
                        reject,
                    });
                }
            }
        }
        let mut body = Self {
            obstacles,
            margin,
            parts,
            points,
            pairs,
            source: "the scene's link_radius and hand_radius about the joint-to-joint segments"
                .into(),
            computed: Vec::new(),
            fixed: Vec::new(),
            implied_by: Vec::new(),
            implies: Vec::new(),
            deepest: 0,
            spared: Vec::new(),
            arm: None,
        };
        body.index();
        body
    }

    /// The points the pairs need, and which tool-point pairs the last
    /// segment's imply.
    fn index(&mut self) {
        let (points, pairs) = (&self.points, &self.pairs);
        let used = |wanted: fn(&Point) -> bool| {
            let mut used: Vec<usize> = pairs
                .iter()
                .flat_map(|pair| [pair.ends.0, pair.ends.1])
                .filter(|&i| wanted(&points[i]))
                .collect();
            used.sort_unstable();
            used.dedup();
            used
        };
        self.computed = used(|p| matches!(p, Point::Prefix { .. }));
        self.fixed = used(|p| matches!(p, Point::Fixed(_)));
        // The last segment contains the tool point, so a sample its
        // pre-pass clears (both ends beyond one face, or past a half-space's
        // plane, by its c) has the tool point beyond by c too, and the
        // tool point's pair (c no larger: radius 0) cannot penetrate there:
        // the same comparisons on the same coordinates.
        let tool = points.len() - 1;
        self.implied_by = pairs
            .iter()
            .map(|pair| {
                if pair.part != 0 {
                    return None;
                }
                pairs.iter().position(|other| {
                    other.obstacle == pair.obstacle
                        && other.ends.1 == tool
                        && other.exact.is_none()
                        && other.part != 0
                        && other.c >= pair.c
                })
            })
            .collect();
        self.implies = (0..pairs.len())
            .map(|h| self.implied_by.iter().position(|i| *i == Some(h)))
            .collect();
        self.deepest = points
            .iter()
            .map(|point| match point {
                Point::Prefix {
                    joints,
                    local: false,
                    ..
                } => *joints,
                Point::Prefix { local: true, .. } | Point::Fixed(_) | Point::Tool => 0,
            })
            .max()
            .unwrap_or(0);
    }

    /// Whether there is anything to check.
    #[must_use]
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Buffer length [`Body::first_hit`] needs for `n` samples: x, y, z
    /// rows per point, three more for a frame's vectors and another per
    /// point for its ends placed from that frame (`obstacles::cover`).
    #[must_use]
    pub fn buffer_len(&self, n: usize) -> usize {
        3 * n * (2 * self.points.len() + 3)
    }

    /// Number of (part, obstacle) pairs the fast check tests per sample.
    #[must_use]
    pub fn pairs(&self) -> usize {
        self.pairs.len()
    }

    /// Number of points [`Body::locate`] writes (the parts' ends).
    #[must_use]
    pub fn points(&self) -> usize {
        self.points.len()
    }

    /// The index of the tool point among them.
    #[must_use]
    pub fn tool(&self) -> usize {
        self.points.len() - 1
    }

    /// Per point (as [`Body::locate`] orders them), the lever arm of each
    /// of `chain`'s joints ([`crate::robot::lever::lever_arms`]), the
    /// joints not `moving` held at `initial`: 0 for joints that do not move
    /// the point.
    #[must_use]
    pub fn lever_arms(&self, chain: &Chain, initial: &[f64], moving: &[bool]) -> Vec<Vec<f64>> {
        let dof = chain.dof();
        self.points
            .iter()
            .map(|point| {
                let mut arms = match point {
                    Point::Fixed(_) => Vec::new(),
                    Point::Prefix { chain, joints, .. } => {
                        lever::lever_arms(chain, &initial[..*joints], &moving[..*joints])
                    }
                    Point::Tool => lever::lever_arms(chain, initial, moving),
                };
                arms.resize(dof, 0.0);
                arms
            })
            .collect()
    }

    /// The points the pairs need at one configuration, scalar: joint values
    /// `q` with their sines and cosines (one per chain joint), the tool
    /// point given. `out` holds [`Body::points`] entries.
    ///
    /// # Panics
    /// If the chain has more than [`super::MAX_JOINTS`] joints.
    pub fn locate(
        &self,
        chain: &Chain,
        q: &[f64],
        sin: &[f64],
        cos: &[f64],
        tool: [f64; 3],
        out: &mut [[f64; 3]],
    ) {
        let mut origins = [[0.0; 3]; super::MAX_JOINTS + 1];
        kinematics::frame_origins_with_trig(chain, q, sin, cos, &mut origins[..=self.deepest]);
        for (i, point) in self.points.iter().enumerate() {
            out[i] = match point {
                Point::Fixed(p) => *p,
                Point::Tool => tool,
                Point::Prefix {
                    joints,
                    local: false,
                    ..
                } => origins[*joints],
                Point::Prefix {
                    chain,
                    joints,
                    local: true,
                } => {
                    if self.computed.binary_search(&i).is_err() {
                        // A covered capsule's end: no pair needs it here.
                        continue;
                    }
                    let j = *joints;
                    let (mut x, mut y, mut z) = ([0.0], [0.0], [0.0]);
                    kinematics::tool_points_with_trig(
                        chain,
                        &q[..j],
                        &sin[..j],
                        &cos[..j],
                        &mut x,
                        &mut y,
                        &mut z,
                    );
                    [x[0], y[0], z[0]]
                }
            };
        }
    }

    /// What screening needs of each pair at the points `at` where a
    /// motion starts ([`Body::locate`]'s), whatever the motion: the
    /// squared distance of the part's midpoint from the obstacle's centre,
    /// a lower bound on the clearance, and whether the pair stays clear of
    /// penetration for any motion in which point i moves at most `most[i]`
    /// (the greatest reach of a library's primitives). Computed once per
    /// start, for every primitive run from it ([`Body::screen`]). `out`
    /// holds [`Body::pairs`] entries.
    pub fn stand(&self, at: &[[f64; 3]], most: &[f64], out: &mut [Standing]) {
        for ((pair, implied), out) in self.pairs.iter().zip(&self.implied_by).zip(out) {
            if implied.is_some() {
                // Decided by the last segment's pair ([`Body::screen`]).
                continue;
            }
            let (a, b) = pair.ends;
            let m = [0, 1, 2].map(|j| 0.5 * (at[a][j] + at[b][j]) - pair.centre[j]);
            let shape = &self.obstacles[pair.obstacle].shape;
            let mut standing = Standing {
                centre2: dot(m, m),
                clearance: shape.clearance_bound(at[a], at[b], pair.radius),
                clear: false,
            };
            standing.clear = !self.may_penetrate(pair, &standing, most[a].max(most[b]));
            *out = standing;
        }
    }

    /// [`Body::screen`]'s test of one pair: whether it might penetrate
    /// when its ends move at most `d` from where `standing` was taken.
    /// Monotonic in `d`: a pair clear for some `d` is clear for less.
    #[inline]
    fn may_penetrate(&self, pair: &Pair, standing: &Standing, d: f64) -> bool {
        if !d.is_finite() {
            true
        } else if pair.reject.is_finite() && {
            let far = pair.reject + d + SCREEN_SLACK;
            standing.centre2 > far * far
        } {
            false
        } else {
            standing.clearance - d < SCREEN_SLACK - self.margin
        }
    }

    /// Screens the pairs for a motion in which point i ends at most
    /// `reach[i]` metres from `at[i]` ([`Body::locate`]'s points where it
    /// starts, with [`Body::stand`]'s `standing` there): `active[p]` is set
    /// for the pairs that might penetrate, and their number returned (see
    /// the module docs). An infinite reach keeps a pair. For an active pair
    /// of a link whose far end moves, `beyond[p]` gets the faces its near
    /// end stays beyond throughout ([`Shape::faces_beyond`]), for
    /// [`Body::settle`]; 0 for the others.
    pub fn screen(
        &self,
        at: &[[f64; 3]],
        standing: &[Standing],
        reach: &[f64],
        active: &mut [bool],
        beyond: &mut [u8],
    ) -> usize {
        beyond.fill(0);
        let mut count = 0;
        for (p, (((pair, flag), implied), standing)) in self
            .pairs
            .iter()
            .zip(active.iter_mut())
            .zip(&self.implied_by)
            .zip(standing)
            .enumerate()
        {
            if implied.is_some() {
                // Decided by the last segment's pair, below.
                continue;
            }
            if standing.clear {
                // Clear for the library's greatest reach, so for this one.
                *flag = false;
                continue;
            }
            let (a, b) = pair.ends;
            let d = reach[a].max(reach[b]);
            let keep = self.may_penetrate(pair, standing, d);
            *flag = keep;
            count += usize::from(keep);
            if keep && a != b && d.is_finite() && !matches!(self.points[b], Point::Fixed(_)) {
                let shape = &self.obstacles[pair.obstacle].shape;
                beyond[p] = shape.faces_beyond(at[a], reach[a] + SCREEN_SLACK, pair.c);
            }
        }
        // The tool point lies on the last segment, whose radius is no
        // smaller: where that segment cannot penetrate, the point cannot
        // either, and where it can, [`Body::first_hit`] scans the two
        // together.
        for (p, implied) in self.implied_by.iter().enumerate() {
            if let Some(h) = *implied {
                active[p] = active[h];
                count += usize::from(active[p]);
            }
        }
        count
    }

    /// Drops from `active` the pairs of the links that end at point `end`
    /// (the tool point, or a joint origin) whose near end stays beyond a
    /// face (`beyond`, from [`Body::screen`]) that `end`, at `at` (x, y, z,
    /// one value per sample), is beyond at every sample too, with the tool
    /// point's pairs they imply: both ends beyond one face's plane, the
    /// segment cannot penetrate, and these are the comparisons
    /// [`Body::first_hit`]'s cheap stage makes on a segment's far end. So
    /// the near end's points need no kinematics for that pair.
    pub fn settle(&self, end: usize, at: [&[f64]; 3], beyond: &[u8], active: &mut [bool]) {
        for (p, &faces) in beyond.iter().enumerate() {
            let pair = &self.pairs[p];
            if faces != 0
                && active[p]
                && pair.ends.1 == end
                && self.obstacles[pair.obstacle]
                    .shape
                    .always_beyond(faces, pair.c, at)
            {
                active[p] = false;
                if let Some(t) = self.implies[p] {
                    active[t] = false;
                }
            }
        }
    }

    /// Every part's ends at configuration `q`, by scalar kinematics (for
    /// reports and checks; not the hot path).
    #[must_use]
    pub fn part_ends(&self, chain: &Chain, q: &[f64]) -> Vec<([f64; 3], [f64; 3])> {
        let tool = kinematics::tool_point(chain, q);
        let at = |i: usize| match &self.points[i] {
            Point::Fixed(p) => *p,
            Point::Tool => tool,
            Point::Prefix { chain, joints, .. } => kinematics::tool_point(chain, &q[..*joints]),
        };
        self.parts
            .iter()
            .map(|p| (at(p.ends.0), at(p.ends.1)))
            .collect()
    }

    /// Every part's clearance to every obstacle at `q`: `[part][obstacle]`,
    /// metres (negative: penetration depth). Checks every pair, skipping
    /// none but the spared ones (∞, [`self_collision`]): the brute force
    /// the fast check must agree with.
    #[must_use]
    pub fn clearances(&self, chain: &Chain, q: &[f64]) -> Vec<Vec<f64>> {
        self.part_ends(chain, q)
            .iter()
            .zip(&self.parts)
            .enumerate()
            .map(|(p, ((a, b), part))| {
                self.obstacles
                    .iter()
                    .enumerate()
                    .map(|(o, obstacle)| {
                        if self.is_spared(p, o) {
                            f64::INFINITY
                        } else {
                            obstacle.shape.clearance(*a, *b, part.radius)
                        }
                    })
                    .collect()
            })
            .collect()
    }
}

/// A message for the first `[collision]` length that is negative or not
/// finite.
fn check_lengths(fields: &[(&str, f64)]) -> Result<(), String> {
    for &(field, v) in fields {
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!(
                "[collision] {field} = {v}: must be a finite, non-negative number of metres"
            ));
        }
    }
    Ok(())
}

/// The distinct points along the arm, base first, ending with the tool
/// point: each with a name and its reach from the first joint's origin
/// (the fourth value), whatever the joint values (see the module docs).
#[allow(clippy::type_complexity)]
fn arm_points(chain: &Chain) -> Result<(Vec<Point>, Vec<String>, Vec<f64>, [f64; 3]), String> {
    let joints = chain.joints();
    // Distinct points along the arm, with their reach from the first
    // joint's origin and a name.
    let first = joints
        .first()
        .map_or(chain.tip_offset().translation, |j| j.origin().translation);
    let mut points = vec![Point::Fixed(first)];
    let mut names = vec![joints.first().map_or("tip", |j| j.name()).to_owned()];
    let mut reach = vec![0.0];
    let mut total = 0.0;
    let unbounded = joints.iter().any(|j| j.kind() == JointKind::Prismatic);
    let mut add = |offset: [f64; 3], point: Point, name: String, points: &mut Vec<Point>| {
        let length = dot(offset, offset).sqrt();
        total += length;
        if length > 0.0 {
            points.push(point);
            names.push(name);
            reach.push(if unbounded { f64::INFINITY } else { total });
        }
    };
    for k in 1..joints.len() {
        let prefix = Chain::new(
            chain.robot(),
            chain.base(),
            joints[k].name(),
            joints[..k].to_vec(),
            *joints[k].origin(),
            [0.0; 3],
        )
        .map_err(|e| e.to_string())?;
        add(
            joints[k].origin().translation,
            Point::Prefix {
                chain: Box::new(prefix),
                joints: k,
                local: false,
            },
            joints[k].name().to_owned(),
            &mut points,
        );
    }
    if !joints.is_empty() {
        let tip = Chain::new(
            chain.robot(),
            chain.base(),
            chain.tip(),
            joints.to_vec(),
            *chain.tip_offset(),
            [0.0; 3],
        )
        .map_err(|e| e.to_string())?;
        add(
            chain.tip_offset().translation,
            Point::Prefix {
                chain: Box::new(tip),
                joints: joints.len(),
                local: false,
            },
            chain.tip().to_owned(),
            &mut points,
        );
    }
    let tool_offset = chain.tool();
    let rotated = chain.tip_offset().rotate(tool_offset);
    add(rotated, Point::Tool, "tool point".into(), &mut points);
    if let Some(last) = points.last_mut().filter(|p| !matches!(p, Point::Tool)) {
        // A tool point at the tip frame's origin: the last point is it.
        *last = Point::Tool;
    }
    Ok((points, names, reach, first))
}

/// The wall slab of a paint wall: `thickness` deep behind the front face
/// through `center` (normal towards the robot), over `width × height`.
#[must_use]
pub fn slab(
    name: String,
    center: [f64; 3],
    axes: [[f64; 3]; 3],
    (width, height): (f64, f64),
    thickness: f64,
) -> Obstacle {
    let [n, right, up] = axes;
    Obstacle {
        name,
        shape: Shape::Box {
            center: [0, 1, 2].map(|k| center[k] - n[k] * thickness / 2.0),
            axes: [n, right, up],
            half: [thickness / 2.0, width / 2.0, height / 2.0],
        },
    }
}

#[cfg(test)]
mod tests;
