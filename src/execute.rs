//! Stage 3: executing primitive sequences in a scene.
//!
//! ## Semantics
//! - A sequence of primitive ids runs from the scene's initial state.
//! - Primitive p's samples are relative offsets `Δ_p[0..m]` (`Δ_p[0] = 0`).
//!   They are added to the configuration at which the previous primitive
//!   ended; sample 0 is that end itself, so it is not repeated. The joint
//!   trajectory is continuous by construction, and joints the library does
//!   not move stay where they are.
//! - Features see the tool point at every sample; "the features after a
//!   sequence" are those of its last sample.
//! - If any sample leaves the joint limits the sequence is infeasible: the
//!   error says which primitive, which joint and which sample.
//! - So is a sample at which the tool point or a link of the arm goes
//!   into one of the scene's obstacles deeper than its margin (see
//!   [`crate::scene::obstacles`]): the error names the part, the obstacle
//!   and the depth. The check runs after the joint limits and before the
//!   features see any sample of the primitive.
//! - The [`State`] after a sequence alone determines everything that
//!   follows: executing P and then C from the state after P gives, bit for
//!   bit, what executing P+C from the start gives. The search relies on it.
//!
//! [`step`] runs one primitive from one state, with the batched forward
//! kinematics of [`crate::robot::kinematics`] over the primitive's samples,
//! no allocation. The samples' sines and cosines come by angle addition
//! from the start configuration's and the offsets' (precomputed when the
//! library is bound): the tool points agree with
//! [`kinematics::tool_point`] to about 1e-15 m, not bit for bit. Joints
//! at the chain's end that the library does not move (TEO's two wrist
//! joints) hold the scene's initial values in every state a search
//! reaches: they are applied to the tool point once, when the library is
//! bound ([`kinematics::tail_point`]), and per sample only the joints
//! before them, with the same bits as the whole chain per sample.
//!
//! ## Screening: the samples that cannot matter
//! Before a primitive's samples, the kernel bounds what they can do. When
//! the library is bound, each primitive gets, per joint, its least and
//! greatest offset, and, per point of the arm (the tool point and the
//! joint origins the obstacle check uses), how far the point can move over
//! the primitive: max over samples of Σⱼ Lⱼ|Δⱼ|, with the lever arms Lⱼ
//! of [`crate::robot::lever`], inflated by 10⁻⁹ relative and 10⁻⁹ m. From
//! a state:
//! - no sample leaves the limits when start + least and start + greatest
//!   are within them (rounding is monotonic), and the per-sample check is
//!   skipped;
//! - an obstacle pair whose clearance at the start exceeds the motion
//!   bound less the margin cannot be penetrated and is not checked
//!   ([`crate::scene::obstacles`]);
//! - a feature that says no tool point that near can change it
//!   ([`crate::scene::Feature::unaffected`]: a position always, a paint
//!   wall when the contact zone or every unpainted cell is farther) is not
//!   shown the samples.
//!
//! What screening needs of the start state alone (its joints' sines and
//! cosines, the body's points and each pair's clearance there) does not
//! depend on the primitive: the [`Scratch`] keeps it, keyed by the state's
//! bits, for the next primitive run from the same state, as a search runs
//! a node's children one after another.
//!
//! When all three hold, [`advance`], the search's kernel, computes the
//! primitive's last sample alone: the state after it is the same, bit for
//! bit, as [`step`]'s (a property test on both embedded tasks, the
//! paper's paint scene and the UR5 examples). The lever arms assume the
//! joints the library does not move at the scene's initial values, as in
//! every state a search reaches; a state with them elsewhere is not
//! screened.
//!
//! One primitive's samples go through the kinematics at a time, though a
//! call costs about as much before its first sample as 25 samples do on
//! TEO. Laying 16 siblings' samples side by side for one call was tried:
//! 3 % fewer instructions on the full trees, but 8–13 % more time: the
//! rows (57 KB for 16) no longer stay in the first-level data cache
//! between the kinematics and the obstacle check (3 times the misses, in
//! `valgrind --tool=cachegrind`).

use crate::error::{Error, Field, Result};
use crate::primitives::Library;
use crate::robot::kinematics;
use crate::scene::{MAX_JOINTS, Scene, Standing, State};
use crate::series::TimeSeries;

/// Relative inflation of the reaches (see [`Motions::bind`]).
const REACH_RELATIVE: f64 = 1e-9;
/// Absolute inflation of the reaches, metres.
const REACH_ABSOLUTE: f64 = 1e-9;

/// A library bound to a scene's chain: offsets laid out for the kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct Motions {
    /// Chain index of each library joint.
    pub joints: Vec<usize>,
    /// Samples after sample 0, per primitive (m − 1).
    pub steps: usize,
    /// Sampling rate, Hz.
    pub rate: f64,
    /// Offsets `[primitive][step][library joint]`, steps 1..m.
    deltas: Vec<f64>,
    /// The same offsets with their sines and cosines, for the
    /// angle-addition formulas, `[primitive][library joint][step]`: the
    /// kernel's loops over one joint's samples read them contiguously,
    /// and vectorize.
    by_joint: [Vec<f64>; 3],
    count: usize,
    /// Per primitive and library joint, the least and the greatest offset
    /// over its samples.
    extremes: Vec<[f64; 2]>,
    /// Per primitive and body point ([`crate::scene::Body::locate`]), how
    /// far the point can move over the primitive's samples, metres
    /// (inflated for rounding; ∞ if unbounded).
    reach: Vec<f64>,
    /// Per body point, the greatest of its reaches over the primitives:
    /// a pair clear for it is clear for every primitive from that start.
    most_reach: Vec<f64>,
    /// Chain joints the library does not move: the reaches hold while
    /// they keep the scene's initial values.
    fixed: Vec<usize>,
    /// The last samples' offsets, sines and cosines, library-joint-major
    /// (`[joint][primitive]`), for loops over the primitives.
    last_by_joint: [Vec<f64>; 3],
    /// When the chain's last joints are ones the library does not move:
    /// how many joints come before them, and the tool point in the frame
    /// the first of them is attached to, with them at the scene's initial
    /// values ([`kinematics::tail_point`]).
    tail: Option<(usize, [f64; 3])>,
    /// With `tail`, the body's points in that frame
    /// ([`crate::scene::Body::tail_points`]).
    body_tail: Vec<[f64; 3]>,
}

impl Motions {
    /// Binds `library` to `scene`'s robot. A [`Library`] is checked when
    /// built: it has primitives, all of one length.
    ///
    /// # Errors
    /// [`Error::NotInChain`] when the library moves a joint the chain
    /// lacks.
    pub fn bind(scene: &Scene, library: &Library, source_name: &str) -> Result<Self> {
        let context =
            format!("{source_name} (a library for other joints than the scene's robot has?)");
        let joints = library
            .joints()
            .iter()
            .map(|n| scene.chain.file_joint_index(n, &context))
            .collect::<Result<Vec<_>>>()?;
        let m = library.samples();
        let deltas: Vec<f64> = library
            .primitives()
            .iter()
            .flat_map(|p| p.samples[1..].iter().flatten().copied())
            .collect();
        let width = joints.len();
        let steps = m - 1;
        let offsets: Vec<f64> = (0..library.len() * width * steps)
            .map(|i| {
                let (id, c, k) = (i / (width * steps), i / steps % width, i % steps);
                deltas[(id * steps + k) * width + c]
            })
            .collect();
        let (sines, cosines) = offsets.iter().map(|d| kinematics::sin_cos(*d)).unzip();
        let by_joint = [offsets, sines, cosines];
        let extremes = library
            .primitives()
            .iter()
            .flat_map(|p| {
                (0..width).map(move |c| {
                    p.samples[1..]
                        .iter()
                        .fold([f64::INFINITY, f64::NEG_INFINITY], |e, s| {
                            [e[0].min(s[c]), e[1].max(s[c])]
                        })
                })
            })
            .collect();
        let dof = scene.chain.dof();
        let mut moving = vec![false; dof];
        for &j in &joints {
            moving[j] = true;
        }
        let fixed = (0..dof).filter(|j| !moving[*j]).collect();
        let arms = scene.body.lever_arms(&scene.chain, &scene.initial, &moving);
        let reach: Vec<f64> = library
            .primitives()
            .iter()
            .flat_map(|p| {
                arms.iter().map(|arms| {
                    let far = p.samples[1..]
                        .iter()
                        .map(|s| {
                            s.iter()
                                .zip(&joints)
                                .filter(|(d, _)| **d != 0.0)
                                .map(|(d, &j)| arms[j] * d.abs())
                                .sum::<f64>()
                        })
                        .fold(0.0, f64::max);
                    if far.is_finite() {
                        far * (1.0 + REACH_RELATIVE) + REACH_ABSOLUTE
                    } else {
                        f64::INFINITY
                    }
                })
            })
            .collect();
        let points = arms.len();
        let most_reach = (0..points)
            .map(|i| {
                reach
                    .iter()
                    .skip(i)
                    .step_by(points)
                    .fold(0.0, |m: f64, r: &f64| m.max(*r))
            })
            .collect();
        let tail = unmoved_tail(scene, &joints);
        let count = library.len();
        let last_by_joint = by_joint.each_ref().map(|values| {
            (0..width)
                .flat_map(|c| (0..count).map(move |id| values[(id * width + c + 1) * steps - 1]))
                .collect()
        });
        Ok(Self {
            joints,
            steps,
            rate: library.rate_hz(),
            deltas,
            by_joint,
            count,
            extremes,
            reach,
            most_reach,
            fixed,
            last_by_joint,
            body_tail: tail.map_or_else(Vec::new, |(head, _)| {
                scene.body.tail_points(head, &scene.initial)
            }),
            tail,
        })
    }

    /// Number of primitives.
    #[must_use]
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are none (never, once bound).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Offsets of primitive `id`, step-major.
    #[must_use]
    pub fn deltas(&self, id: usize) -> &[f64] {
        let size = self.steps * self.joints.len();
        &self.deltas[id * size..(id + 1) * size]
    }

    /// Whether the joints the library does not move are, in `q` (one value
    /// per chain joint), bit for bit where `scene` starts them, as in
    /// every state a search reaches: the reaches and the tail hold.
    #[inline]
    pub(crate) fn fixed_at_start(&self, scene: &Scene, q: &[f64]) -> bool {
        self.fixed
            .iter()
            .all(|&j| q[j].to_bits() == scene.initial[j].to_bits())
    }

    /// The tool points of `n = x.len()` samples (`q`, `sin`, `cos`
    /// joint-major over the chain's joints, as
    /// [`kinematics::tool_points_with_trig`] takes them). When
    /// `fixed_at_start` (the joints the library does not move are at the
    /// scene's initial values) and the chain ends in such joints, those
    /// are applied once, when the library was bound, not per sample: the
    /// same bits.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(crate) fn tool_points(
        &self,
        chain: &crate::robot::Chain,
        fixed_at_start: bool,
        q: &[f64],
        sin: &[f64],
        cos: &[f64],
        x: &mut [f64],
        y: &mut [f64],
        z: &mut [f64],
    ) {
        match self.tail {
            Some((head, from)) if fixed_at_start => {
                let rows = head * x.len();
                kinematics::head_points_with_trig(
                    chain,
                    head,
                    from,
                    &q[..rows],
                    &sin[..rows],
                    &cos[..rows],
                    x,
                    y,
                    z,
                );
            }
            _ => kinematics::tool_points_with_trig(chain, q, sin, cos, x, y, z),
        }
    }

    /// How far each body point ([`crate::scene::Body::locate`]'s) can move
    /// over primitive `id`'s samples, metres.
    pub(crate) fn reach(&self, id: usize) -> &[f64] {
        let points = self.most_reach.len();
        &self.reach[id * points..(id + 1) * points]
    }

    /// Per body point, the greatest of its reaches over the primitives.
    pub(crate) fn most_reach(&self) -> &[f64] {
        &self.most_reach
    }

    /// Library joint `c`'s offset at every primitive's last sample, with
    /// their sines and cosines (`[primitive]` each): where each primitive
    /// ends, relative to where it starts.
    pub(crate) fn last_of_joint(&self, c: usize) -> (&[f64], &[f64], &[f64]) {
        let range = c * self.count..(c + 1) * self.count;
        let [d, s, k] = &self.last_by_joint;
        (&d[range.clone()], &s[range.clone()], &k[range])
    }
}

/// [`Motions::tail`] for a library that moves the chain joints `joints`:
/// the joints before the chain's unmoved last ones, and the tool point
/// where those put it at the scene's initial values.
fn unmoved_tail(scene: &Scene, joints: &[usize]) -> Option<(usize, [f64; 3])> {
    let dof = scene.chain.dof();
    let head = joints.iter().max().map_or(0, |j| j + 1);
    (head < dof).then(|| {
        let (sin, cos): (Vec<f64>, Vec<f64>) = scene.initial[..dof]
            .iter()
            .map(|v| kinematics::sin_cos(*v))
            .unzip();
        (
            head,
            kinematics::tail_point(&scene.chain, head, &scene.initial, &sin, &cos),
        )
    })
}

/// Why a primitive cannot run from a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Infeasible {
    /// The primitive.
    pub primitive: usize,
    /// Chain index of the joint that left its limits.
    pub joint: usize,
    /// The sample (1-based within the primitive).
    pub sample: usize,
    /// The value it would have had.
    pub value: f64,
    /// If the sample penetrates an obstacle rather than leaving a joint's
    /// limits: the part and the obstacle, indices into
    /// [`crate::scene::Body::parts`] and [`crate::scene::Body::obstacles`]
    /// (`joint` and `value` are then 0).
    pub collision: Option<(usize, usize)>,
}

/// Reusable buffers for [`step`]: one per thread, for the scene and the
/// library it was made for (it keeps what it computed of the last state a
/// primitive started from).
#[derive(Debug, Clone)]
pub struct Scratch {
    q: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// The arm's joint origins, for the obstacle check.
    body: Vec<f64>,
    /// The body's points where a primitive starts, for screening.
    at: Vec<[f64; 3]>,
    /// The (part, obstacle) pairs a primitive's samples must be checked
    /// against.
    active: Vec<bool>,
    /// Per pair, the faces its far end stays beyond ([`crate::scene::Body::screen`]).
    beyond: Vec<u8>,
    /// Per pair, what screening needs of the start ([`crate::scene::Body::stand`]).
    standing: Vec<Standing>,
    /// What screening computed of the last state a primitive started
    /// from, whatever the primitive: a search runs every primitive from
    /// one state in turn, so this is computed once for all of them.
    start: Start,
}

/// What screening computes of a start state alone: the trig of its
/// joints, whether its unmoved joints are where the scene starts them,
/// and (in [`Scratch::at`] and [`Scratch::standing`]) the body's points
/// and the pairs' clearances there.
#[derive(Debug, Clone, Copy)]
struct Start {
    /// The state's joint values and tool point (compared bit for bit),
    /// and whether there was one yet.
    q: [f64; MAX_JOINTS],
    point: [f64; 3],
    valid: bool,
    /// Its joints' sines and cosines, which the kernel starts the angle
    /// addition from.
    sin: [f64; MAX_JOINTS],
    cos: [f64; MAX_JOINTS],
    /// Whether its unmoved joints are where the scene starts them.
    known: bool,
}

impl Scratch {
    /// Buffers for `motions` in `scene`.
    #[must_use]
    pub fn new(scene: &Scene, motions: &Motions) -> Self {
        let n = motions.steps;
        Self {
            q: vec![0.0; scene.chain.dof() * n],
            sin: vec![0.0; scene.chain.dof() * n],
            cos: vec![0.0; scene.chain.dof() * n],
            x: vec![0.0; n],
            y: vec![0.0; n],
            z: vec![0.0; n],
            body: vec![0.0; scene.body.buffer_len(n)],
            at: vec![[0.0; 3]; scene.body.points()],
            active: vec![true; scene.body.pairs()],
            beyond: vec![0; scene.body.pairs()],
            standing: vec![Standing::default(); scene.body.pairs()],
            start: Start {
                q: [0.0; MAX_JOINTS],
                point: [0.0; 3],
                valid: false,
                sin: [0.0; MAX_JOINTS],
                cos: [0.0; MAX_JOINTS],
                known: false,
            },
        }
    }
}

/// What screening a primitive found ([`screen`]).
#[derive(Debug, Clone, Copy)]
struct Screened {
    /// Whether no sample can leave the joint limits.
    within: bool,
    /// Whether no sample can change a feature.
    unaffected: bool,
    /// Whether no sample can leave the joint limits, penetrate an
    /// obstacle or change a feature: the last sample alone says what the
    /// primitive does.
    quiet: bool,
}

/// Screens primitive `id` from `state` before its samples: marks in
/// `scratch.active` the obstacle pairs its samples must be checked against
/// and says whether it is quiet. Everything here is conservative: a
/// primitive that might do anything is not quiet, and a pair that might be
/// penetrated stays active.
#[inline]
fn screen(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    id: usize,
    scratch: &mut Scratch,
) -> Screened {
    let body = &scene.body;
    let dof = scene.chain.dof();
    let bits = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    let start = &scratch.start;
    // The chain's joints only, bit for bit, in a loop (comparing whole
    // arrays would call `memcmp` on the kernel's path).
    if !(start.valid && bits(&start.q[..dof], &state.q[..dof]) && bits(&start.point, &state.point))
    {
        let start = &mut scratch.start;
        start.valid = true;
        start.q = state.q;
        start.point = state.point;
        for j in 0..dof {
            (start.sin[j], start.cos[j]) = kinematics::sin_cos(state.q[j]);
        }
        // The reaches assume the joints the library does not move where
        // the scene starts them, as in every state a search reaches.
        start.known = motions.fixed_at_start(scene, &state.q);
        if start.known && !body.is_empty() {
            body.locate(
                &scene.chain,
                &state.q,
                &start.sin,
                &start.cos,
                state.point,
                &mut scratch.at,
            );
            body.stand(&scratch.at, motions.most_reach(), &mut scratch.standing);
        }
    }
    if !scratch.start.known {
        scratch.active.fill(true);
        scratch.beyond.fill(0);
        return Screened {
            within: false,
            unaffected: false,
            quiet: false,
        };
    }
    let reach = motions.reach(id);
    let hits = if body.is_empty() {
        0
    } else {
        body.screen(
            &scratch.at,
            &scratch.standing,
            reach,
            &mut scratch.active,
            &mut scratch.beyond,
        )
    };
    let width = motions.joints.len();
    let extremes = &motions.extremes[id * width..(id + 1) * width];
    let joints = scene.chain.joints();
    // Rounding is monotonic: start + each offset lies between start +
    // the least and start + the greatest.
    let within = motions.joints.iter().zip(extremes).all(|(&j, [lo, hi])| {
        joints[j].admits(state.q[j] + lo) && joints[j].admits(state.q[j] + hi)
    });
    let tool = reach[body.tool()];
    let unaffected = scene
        .features
        .iter()
        .zip(&state.features)
        .all(|(f, s)| f.unaffected(state.point, tool, s));
    Screened {
        within,
        unaffected,
        quiet: hits == 0 && within && unaffected,
    }
}

/// Runs primitive `id` from `state`: the next state, or why it cannot run.
/// Calls `on_sample(q, point, state)` after each sample (pass `|_, _, _| {}`
/// on hot paths: it compiles away; or call [`advance`], which may skip the
/// samples).
///
/// `state` is one [`Scene::initial_state`] or this function made: its tool
/// point is its configuration's.
///
/// # Errors
/// [`Infeasible`] when a sample leaves a joint's limits.
///
/// # Panics
/// If `id` is out of range or `scratch` was made for other motions.
#[inline]
pub fn step(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    id: usize,
    scratch: &mut Scratch,
    on_sample: impl FnMut(&[f64], [f64; 3], &State),
) -> Result<State, Infeasible> {
    let screened = screen(scene, motions, state, id, scratch);
    every_sample::<true>(scene, motions, state, id, scratch, screened, on_sample)
}

/// [`step`] without the callback: the same result, bit for bit, but a
/// primitive that screening finds quiet (no sample near a joint limit, an
/// obstacle or anything a feature would change; see the module docs) is
/// run as its last sample alone. The search's kernel.
///
/// # Errors
/// As [`step`].
///
/// # Panics
/// As [`step`].
#[inline]
pub fn advance(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    id: usize,
    scratch: &mut Scratch,
) -> Result<State, Infeasible> {
    let screened = screen(scene, motions, state, id, scratch);
    if !screened.quiet {
        return every_sample::<false>(scene, motions, state, id, scratch, screened, |_, _, _| {});
    }
    let dof = scene.chain.dof();
    let mut next = *state;
    // The start's trig, kept by screening.
    let Start { sin: s, cos: k, .. } = scratch.start;
    let (mut sin, mut cos) = (s, k);
    for (c, &j) in motions.joints.iter().enumerate() {
        let (deltas, sin_d, cos_d) = motions.last_of_joint(c);
        // As `every_sample` computes the last sample: the same bits.
        next.q[j] = state.q[j] + deltas[id];
        let (s0, c0) = (s[j], k[j]);
        sin[j] = s0 * cos_d[id] + c0 * sin_d[id];
        cos[j] = c0 * cos_d[id] - s0 * sin_d[id];
    }
    let (mut x, mut y, mut z) = ([0.0], [0.0], [0.0]);
    // Quiet: screening found the unmoved joints where the scene starts
    // them (it screens nothing otherwise).
    motions.tool_points(
        &scene.chain,
        true,
        &next.q[..dof],
        &sin[..dof],
        &cos[..dof],
        &mut x,
        &mut y,
        &mut z,
    );
    next.point = [x[0], y[0], z[0]];
    Ok(next)
}

/// The first sample of `n` in `scratch` at which a part penetrates an
/// obstacle ([`crate::scene::Body::first_hit`]), among the pairs screening
/// left that neither the tool points nor the joint origins computed
/// settle.
#[inline]
fn first_hit(
    scene: &Scene,
    motions: &Motions,
    n: usize,
    scratch: &mut Scratch,
) -> Option<(usize, usize, usize)> {
    let tail = motions
        .tail
        .filter(|_| scratch.start.known)
        .map(|(head, _)| (head, &motions.body_tail[..]));
    scene.body.first_hit(
        n,
        &scratch.q,
        &scratch.sin,
        &scratch.cos,
        [&scratch.x, &scratch.y, &scratch.z],
        &scratch.beyond,
        &mut scratch.active,
        &mut scratch.body,
        tail,
    )
}

/// [`step`]'s work on every sample, against the pairs screening left;
/// without `RECORD` (no callback) the features see the samples in one
/// batch ([`Scene::observe_samples`]), and not at all when screening found
/// them unaffected.
#[inline]
fn every_sample<const RECORD: bool>(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    id: usize,
    scratch: &mut Scratch,
    screened: Screened,
    mut on_sample: impl FnMut(&[f64], [f64; 3], &State),
) -> Result<State, Infeasible> {
    let dof = scene.chain.dof();
    let n = motions.steps;
    let moving = motions.joints.len();
    // Joints the library does not move hold their value (and its trig)
    // over the primitive; the others are written below.
    // The start's trig, kept by screening.
    let (s, k) = (scratch.start.sin, scratch.start.cos);
    for &j in &motions.fixed {
        scratch.q[j * n..(j + 1) * n].fill(state.q[j]);
        scratch.sin[j * n..(j + 1) * n].fill(s[j]);
        scratch.cos[j * n..(j + 1) * n].fill(k[j]);
    }
    for (c, &j) in motions.joints.iter().enumerate() {
        let joint = &scene.chain.joints()[j];
        let start = state.q[j];
        let (s0, c0) = (s[j], k[j]);
        let range = (id * moving + c) * n..(id * moving + c + 1) * n;
        let [deltas, sin_d, cos_d] = motions.by_joint.each_ref().map(|v| &v[range.clone()]);
        // Screening usually shows every sample within the limits: then
        // the loop has no exit and vectorizes.
        if !screened.within {
            for (k, d) in deltas.iter().enumerate() {
                let v = start + d;
                if !joint.admits(v) {
                    return Err(Infeasible {
                        primitive: id,
                        joint: j,
                        sample: k + 1,
                        value: v,
                        collision: None,
                    });
                }
            }
        }
        let row = j * n..(j + 1) * n;
        kinematics::add_angles(
            start,
            (s0, c0),
            [deltas, sin_d, cos_d],
            [
                &mut scratch.q[row.clone()],
                &mut scratch.sin[row.clone()],
                &mut scratch.cos[row],
            ],
        );
    }
    motions.tool_points(
        &scene.chain,
        scratch.start.known,
        &scratch.q,
        &scratch.sin,
        &scratch.cos,
        &mut scratch.x,
        &mut scratch.y,
        &mut scratch.z,
    );
    if let Some((k, part, obstacle)) = first_hit(scene, motions, n, scratch) {
        return Err(Infeasible {
            primitive: id,
            joint: 0,
            sample: k + 1,
            value: 0.0,
            collision: Some((part, obstacle)),
        });
    }
    let mut next = *state;
    if !RECORD {
        if !screened.unaffected {
            scene.observe_samples([&scratch.x, &scratch.y, &scratch.z], &mut next.features);
        }
        next.point = [scratch.x[n - 1], scratch.y[n - 1], scratch.z[n - 1]];
        for j in 0..dof {
            next.q[j] = scratch.q[j * n + n - 1];
        }
        return Ok(next);
    }
    let mut q = [0.0; MAX_JOINTS];
    for k in 0..n {
        let point = [scratch.x[k], scratch.y[k], scratch.z[k]];
        scene.observe(point, &mut next.features);
        next.point = point;
        for (j, v) in q[..dof].iter_mut().enumerate() {
            *v = scratch.q[j * n + k];
        }
        on_sample(&q[..dof], point, &next);
    }
    for j in 0..dof {
        next.q[j] = scratch.q[j * n + n - 1];
    }
    Ok(next)
}

/// A sequence's joint and feature trajectories, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Execution {
    /// Joint trajectory: `t` plus one column per chain joint, radians.
    pub joints: TimeSeries,
    /// Feature trajectory: `t` plus the scene's feature columns.
    pub features: TimeSeries,
    /// Tool points, metres, per sample.
    pub path: Vec<[f64; 3]>,
    /// The state after the sequence.
    pub state: State,
}

/// Runs `sequence` from the scene's initial state, recording every sample
/// (the initial one included, at t = 0).
///
/// # Errors
/// [`Error::InvalidParameter`] for an empty sequence or an id out of range;
/// [`Error::Infeasible`] naming the primitive, the joint and the sample
/// that left the limits.
pub fn execute(scene: &Scene, motions: &Motions, sequence: &[usize]) -> Result<Execution> {
    if sequence.is_empty() {
        return Err(Error::InvalidParameter {
            field: Field::Sequence,
            message: "is empty; give primitive ids such as 3,1,4".into(),
        });
    }
    if let Some(id) = sequence.iter().find(|id| **id >= motions.len()) {
        return Err(Error::InvalidParameter {
            field: Field::Sequence,
            message: format!(
                "primitive id {id} is out of range: the library has ids 0..{}",
                motions.len() - 1
            ),
        });
    }
    let width = scene.width();
    let dof = scene.chain.dof();
    let mut state = scene.initial_state();
    let mut joints = state.q[..dof].to_vec();
    let mut features = vec![0.0; width];
    scene.measure(&state, &mut features);
    let mut path = vec![state.point];
    let mut scratch = Scratch::new(scene, motions);
    let mut row = vec![0.0; width];
    for (position, &id) in sequence.iter().enumerate() {
        state = step(scene, motions, &state, id, &mut scratch, |q, point, s| {
            joints.extend_from_slice(q);
            scene.measure_at(q, s, &mut row);
            features.extend_from_slice(&row);
            path.push(point);
        })
        .map_err(|e| {
            if let Some((part, obstacle)) = e.collision {
                return collision_error(scene, motions, &state, position, &e, part, obstacle);
            }
            let joint = &scene.chain.joints()[e.joint];
            Error::Infeasible {
                position,
                primitive: e.primitive,
                joint: joint.name().to_owned(),
                sample: e.sample,
                value: e.value,
                lower: joint.lower(),
                upper: joint.upper(),
            }
        })?;
    }
    let times: Vec<f64> = (0..path.len()).map(|i| i as f64 / motions.rate).collect();
    let names = scene.chain.joint_names().map(String::from).collect();
    Ok(Execution {
        joints: TimeSeries::new("joints", names, times.clone(), joints)?,
        features: TimeSeries::new("features", scene.columns().to_vec(), times, features)?,
        path,
        state,
    })
}

/// The error for primitive `e.primitive` from `state` hitting an
/// obstacle: the sample's configuration again, by scalar kinematics, for
/// the depth.
#[cold]
fn collision_error(
    scene: &Scene,
    motions: &Motions,
    state: &State,
    position: usize,
    e: &Infeasible,
    part: usize,
    obstacle: usize,
) -> Error {
    let dof = scene.chain.dof();
    let mut q = state.q[..dof].to_vec();
    let width = motions.joints.len();
    let row = &motions.deltas(e.primitive)[(e.sample - 1) * width..e.sample * width];
    for (d, &j) in row.iter().zip(&motions.joints) {
        q[j] += d;
    }
    let body = &scene.body;
    let depth = -body.clearances(&scene.chain, &q)[part][obstacle];
    Error::Collision {
        position,
        primitive: e.primitive,
        sample: e.sample,
        part: body.parts[part].name.clone(),
        obstacle: body.obstacles[obstacle].name.clone(),
        depth,
        margin: body.margin,
    }
}

/// Parses a sequence such as `3,1,4`.
///
/// # Errors
/// [`Error::InvalidParameter`] for a token that is not a whole number.
pub fn parse_sequence(text: &str) -> Result<Vec<usize>> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse().map_err(|_| Error::InvalidParameter {
                field: Field::Sequence,
                message: format!("`{s}` is not a primitive id (a whole number)"),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests;
