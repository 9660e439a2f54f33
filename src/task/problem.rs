//! The robot plugged into the generic search: states are scene states,
//! actions are primitives, the cost is the feature distance to a point.
//! Its lower bound, for the search's exact pruning, bounds how far the
//! primitives can move the tool point and what paint can still change:
//! the derivation is in the `bound` module's docs (in the source,
//! `src/task/bound.rs`).
//!
//! ## Corridor
//! With a corridor limit ([`SceneProblem::with_corridor`]), a node whose
//! hand left the corridor of its point (a sample of the point's
//! primitives farther than the limit from the reference curve between
//! t_{k−1} and t_k, the `corridor` module's error) is not acceptable: it
//! is not accepted under ε but stays a fallback candidate. The check runs
//! while the node's primitive executes, on the tool point of each sample,
//! against the current point's curve only, and stops once a sample is
//! out: the node's state carries the point and whether its path left.
//! Refusing acceptance leaves the costs, and so the lower bounds, as they
//! are: the exact pruning stays exact. Without a limit nothing is checked.

use super::arrival::Arrivals;
use super::bound::Bounds;
use super::clock::{Clock, MAX_TIMED_PRIMITIVES, OVER_BUDGET, Time};
use super::corridor::Corridor;
use crate::error::{Error, Field, Result};
use crate::execute::{Execution, Motions, Scratch, advance, execute, step};
use crate::robot::kinematics;
use crate::scene::{Scene, State};
use crate::search::{Outcome, Problem};
use crate::series::TimeSeries;
use crate::timing::Limits;

/// Most points K a reference may be cut into (each is one search).
pub const MAX_POINTS: usize = 100_000;

/// The discretized reference: K points X_k at t_k = T·k/K.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenePoints {
    /// t_k, seconds.
    pub times: Vec<f64>,
    /// X_k, one value per scene feature column.
    pub values: Vec<Vec<f64>>,
}

/// Evaluates the reference (linear interpolation between its samples) at
/// t_k = T·k/K, k = 1..K, with T its last time and K = `points` or, by
/// default, max(1, round(T)): one point per second. Its columns are matched
/// to the scene's by name.
///
/// With `snap`, a column whose feature is quantized (`Some(q)`: a paint
/// wall's 100/cells %) has its targets rounded to the nearest multiple of
/// q: the only values the scene can reach. Without it, a target between
/// two achievable values can never come within ε < q/2.
///
/// # Errors
/// [`Error::ColumnMismatch`] when the reference lacks a scene feature
/// ([`Error::UnitMismatch`] when it has it in another unit),
/// [`Error::InvalidParameter`] for K = 0 or K above [`MAX_POINTS`].
pub fn points_from_reference(
    reference: &TimeSeries,
    columns: &[String],
    points: Option<usize>,
    snap: Option<&[Option<f64>]>,
) -> Result<ScenePoints> {
    let index: Vec<usize> = columns
        .iter()
        .map(|c| {
            reference.position(c).ok_or_else(|| {
                crate::series::column_mismatch(
                    reference.source(),
                    reference.names(),
                    columns,
                    "the scene's features",
                )
            })
        })
        .collect::<Result<_>>()?;
    let times = reference.times();
    let (t0, t_end) = (times[0], times[times.len() - 1]);
    let k = points.unwrap_or_else(|| ((t_end).round() as usize).max(1));
    if k == 0 {
        return Err(Error::InvalidParameter {
            field: Field::Points,
            message: "must be at least 1".into(),
        });
    }
    // Checked before allocating one entry per point.
    if k > MAX_POINTS {
        return Err(Error::InvalidParameter {
            field: Field::Points,
            message: format!(
                "{k} points{}; at most {MAX_POINTS} are supported",
                if points.is_none() {
                    format!(" (one per second of a {t_end} s reference)")
                } else {
                    String::new()
                }
            ),
        });
    }
    let mut out = ScenePoints {
        times: Vec::with_capacity(k),
        values: Vec::with_capacity(k),
    };
    for i in 1..=k {
        let t = t_end * i as f64 / k as f64;
        let t = t.max(t0);
        let j = times
            .partition_point(|x| *x <= t)
            .clamp(1, times.len().max(2) - 1);
        let (a, b) = (j - 1, j.min(times.len() - 1));
        let f = if b == a {
            0.0
        } else {
            ((t - times[a]) / (times[b] - times[a])).clamp(0.0, 1.0)
        };
        out.times.push(t);
        out.values.push(
            index
                .iter()
                .enumerate()
                .map(|(col, &c)| {
                    let (va, vb) = (reference.row(a)[c], reference.row(b)[c]);
                    let v = va + (vb - va) * f;
                    match snap.and_then(|s| s[col]) {
                        Some(q) if q > 0.0 => (v / q).round() * q,
                        _ => v,
                    }
                })
                .collect(),
        );
    }
    Ok(out)
}

/// Refuses target points a scene's features cannot be compared with
/// ([`Scene::check_target`]: an orientation quaternion of nearly zero
/// norm), naming the reference, the point and its time.
///
/// # Errors
/// [`Error::InvalidValue`] for the first such point.
pub fn check_points(scene: &Scene, points: &ScenePoints, source_name: &str) -> Result<()> {
    for (k, (t, values)) in points.times.iter().zip(&points.values).enumerate() {
        scene
            .check_target(values)
            .map_err(|message| Error::InvalidValue {
                name: format!("{source_name}: point {} (t = {t:.3} s)", k + 1),
                message,
            })?;
    }
    Ok(())
}

/// A scene, a bound library and target points, as a search [`Problem`].
#[derive(Debug)]
pub struct SceneProblem<'a> {
    scene: &'a Scene,
    motions: &'a Motions,
    points: &'a ScenePoints,
    bounds: Bounds,
    /// The corridor's curves and its limit, mm, when one is asked for.
    corridor: Option<(Corridor, f64)>,
    /// Time in the search, when asked for.
    clock: Option<Clock>,
}

/// A node of the scene's search: the scene's state, and what the corridor
/// check tracks over the current point's primitives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// The scene's state.
    pub scene: State,
    /// The point (0-based) whose primitives are executing.
    target: usize,
    /// Whether a sample of them left the corridor.
    outside: bool,
    /// With time in the search, its bounds (the `clock` module's docs);
    /// the default without.
    time: Time,
}

impl Node {
    /// Whether a sample of the current point's primitives left the
    /// corridor (always false without a corridor limit).
    #[must_use]
    pub fn left_corridor(&self) -> bool {
        self.outside
    }

    /// With time in the search, the bound on when the timing stage reaches
    /// this node, seconds; 0 without.
    #[must_use]
    pub fn earliest_arrival_s(&self) -> f64 {
        self.time.lower()
    }
}

impl<'a> SceneProblem<'a> {
    /// The problem of reaching `points` in `scene` with `motions`; the
    /// lower bounds are derived from the library's offsets here.
    #[must_use]
    pub fn new(scene: &'a Scene, motions: &'a Motions, points: &'a ScenePoints) -> Self {
        Self {
            scene,
            motions,
            points,
            bounds: Bounds::new(scene, motions),
            corridor: None,
            clock: None,
        }
    }

    /// The same problem with time in the search: a node whose bound on its
    /// arrival (see the `arrival` module's docs, `src/task/arrival.rs`) is
    /// later than its point's t_k plus `tolerance_s` is not acceptable: it
    /// is not accepted under ε but stays a fallback candidate. `limits`
    /// are the timing stage's (one per chain joint), `rate_hz` its output
    /// rate; `tolerance_s` defaults to one output sample.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a rate that is not positive and
    /// finite, a tolerance that is negative or not finite, or limits for
    /// another number of joints than the scene's chain.
    pub fn with_timing(
        mut self,
        limits: &Limits,
        rate_hz: f64,
        tolerance_s: Option<f64>,
    ) -> Result<Self> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(Error::InvalidParameter {
                field: Field::Rate,
                message: format!("{rate_hz} Hz is not a sample rate; it must be positive"),
            });
        }
        let tolerance_s = tolerance_s.unwrap_or(1.0 / rate_hz);
        if !(tolerance_s.is_finite() && tolerance_s >= 0.0) {
            return Err(Error::InvalidParameter {
                field: Field::LateTolerance,
                message: format!("must be a number of seconds, 0 or more, got {tolerance_s}"),
            });
        }
        if self.motions.len() > MAX_TIMED_PRIMITIVES {
            return Err(Error::InvalidParameter {
                field: Field::Actions,
                message: format!(
                    "{} primitives; time in the search tells at most {MAX_TIMED_PRIMITIVES} apart",
                    self.motions.len()
                ),
            });
        }
        if limits.velocity().len() != self.scene.chain.dof() {
            return Err(Error::InvalidParameter {
                field: Field::Acceleration,
                message: format!(
                    "limits for {} joints, but the chain has {}",
                    limits.velocity().len(),
                    self.scene.chain.dof()
                ),
            });
        }
        self.clock = Some(Clock::new(
            Arrivals::new(self.motions, limits),
            limits.clone(),
            rate_hz,
            tolerance_s,
        ));
        Ok(self)
    }

    /// The same problem with the time budget on or off (the `clock`
    /// module's docs, "The time budget", `src/task/clock.rs`): with time in
    /// the search, a node whose lower bound on its arrival is past its
    /// point's t_k plus the tolerance ranks as a fallback after every node
    /// that is not, and its subtree is pruned once one of those is the
    /// fallback. Without time in the search ([`with_timing`]) it changes
    /// nothing.
    ///
    /// [`with_timing`]: SceneProblem::with_timing
    #[must_use]
    pub fn with_time_budget(mut self, budget: bool) -> Self {
        self.clock = self.clock.map(|c| c.with_budget(budget));
        self
    }

    /// The time budget's floor on the rank of `node` and the nodes below
    /// it, with `action` applied first when given (0 without a budget).
    #[inline]
    fn budget_floor(&self, node: &Node, action: Option<usize>, target: usize) -> f64 {
        match (&self.clock, action) {
            (Some(c), None) if c.budget() => c.floor(&node.time, target, &self.points.times),
            (Some(c), Some(a)) if c.budget() => {
                c.floor_after(&node.time, a, target, &self.points.times)
            }
            _ => 0.0,
        }
    }

    /// Time in the search, if it was asked for ([`with_timing`]).
    ///
    /// [`with_timing`]: SceneProblem::with_timing
    #[must_use]
    pub fn clock(&self) -> Option<&Clock> {
        self.clock.as_ref()
    }

    /// `node` after `action`: its arrival bound advanced, with time in the
    /// search.
    #[inline]
    fn timed(&self, mut node: Node, action: usize) -> Node {
        if let Some(clock) = &self.clock {
            node.time = clock.advance(node.time, action);
        }
        node
    }

    /// The same problem where a node whose hand leaves its point's
    /// corridor, farther than `limit_mm` from `reference` between the
    /// previous point and this one, is not acceptable (see the module
    /// docs). `reference` is the one `points` were cut from.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a limit that is not a positive
    /// number, or a scene without a position feature in `reference` (there
    /// is no corridor to measure).
    pub fn with_corridor(mut self, reference: &TimeSeries, limit_mm: f64) -> Result<Self> {
        if !(limit_mm.is_finite() && limit_mm > 0.0) {
            return Err(Error::InvalidParameter {
                field: Field::Corridor,
                message: format!("must be a positive number of mm, got {limit_mm}"),
            });
        }
        let corridor = Corridor::new(self.scene, reference, self.points).ok_or_else(|| {
            Error::InvalidParameter {
                field: Field::Corridor,
                message: format!(
                    "the scene `{}` has no position feature in the reference `{}`, so there is no corridor to keep to; leave the corridor out",
                    self.scene.name,
                    reference.source()
                ),
            }
        })?;
        self.corridor = Some((corridor, limit_mm));
        Ok(self)
    }
}

/// Buffers for the action bounds of every primitive at once: one sample
/// per primitive (its last), joint-major, for the batched kinematics.
#[derive(Debug, Clone)]
pub struct Ends {
    q: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

impl Ends {
    fn new(scene: &Scene, motions: &Motions) -> Self {
        let (dof, n) = (scene.chain.dof(), motions.len());
        Self {
            q: vec![0.0; dof * n],
            sin: vec![0.0; dof * n],
            cos: vec![0.0; dof * n],
            x: vec![0.0; n],
            y: vec![0.0; n],
            z: vec![0.0; n],
        }
    }
}

impl SceneProblem<'_> {
    /// The tool point at every primitive's last sample from `state`, into
    /// `ends.x/y/z`, by the batched kinematics (joint limits are not
    /// checked: an infeasible primitive's bound is never used). The trig
    /// of each end comes by angle addition, as in [`step`].
    fn end_points(&self, state: &State, ends: &mut Ends) {
        let (dof, n) = (self.scene.chain.dof(), self.motions.len());
        for j in 0..dof {
            let (s0, c0) = kinematics::sin_cos(state.q[j]);
            ends.q[j * n..(j + 1) * n].fill(state.q[j]);
            ends.sin[j * n..(j + 1) * n].fill(s0);
            ends.cos[j * n..(j + 1) * n].fill(c0);
        }
        for (c, &j) in self.motions.joints.iter().enumerate() {
            let (s0, c0) = (ends.sin[j * n], ends.cos[j * n]);
            let (deltas, sin_d, cos_d) = self.motions.last_of_joint(c);
            let range = j * n..(j + 1) * n;
            kinematics::add_angles(
                state.q[j],
                (s0, c0),
                [deltas, sin_d, cos_d],
                [
                    &mut ends.q[range.clone()],
                    &mut ends.sin[range.clone()],
                    &mut ends.cos[range],
                ],
            );
        }
        self.motions.tool_points(
            &self.scene.chain,
            self.motions.fixed_at_start(self.scene, &state.q),
            &ends.q,
            &ends.sin,
            &ends.cos,
            &mut ends.x,
            &mut ends.y,
            &mut ends.z,
        );
    }
}

impl Problem for SceneProblem<'_> {
    type State = Node;
    type Scratch = (Scratch, Vec<f64>, Ends);

    fn initial(&self) -> Node {
        Node {
            scene: self.scene.initial_state(),
            target: 0,
            outside: false,
            time: Time::default(),
        }
    }

    fn actions(&self) -> usize {
        self.motions.len()
    }

    fn scratch(&self) -> Self::Scratch {
        (
            Scratch::new(self.scene, self.motions),
            vec![0.0; self.scene.width()],
            Ends::new(self.scene, self.motions),
        )
    }

    #[inline]
    fn apply(&self, state: &Node, action: usize, scratch: &mut Self::Scratch) -> Option<Node> {
        let Some((corridor, limit)) = &self.corridor else {
            let scene = advance(
                self.scene,
                self.motions,
                &state.scene,
                action,
                &mut scratch.0,
            )
            .ok()?;
            return Some(self.timed(Node { scene, ..*state }, action));
        };
        let mut outside = state.outside;
        let scene = step(
            self.scene,
            self.motions,
            &state.scene,
            action,
            &mut scratch.0,
            |_, point, _| {
                outside = outside || !corridor.admits(state.target, point, *limit);
            },
        )
        .ok()?;
        Some(self.timed(
            Node {
                scene,
                outside,
                ..*state
            },
            action,
        ))
    }

    #[inline]
    fn cost(&self, state: &Node, target: usize, scratch: &mut Self::Scratch) -> f64 {
        self.scene.measure(&state.scene, &mut scratch.1);
        self.scene.distance(&scratch.1, &self.points.values[target])
    }

    /// The point's own corridor: nothing of the path before it counts.
    /// With time in the search, the arrival bound restarts from t_{k−1} on
    /// the output clock where it is earlier (the timing stage never
    /// arrives early).
    fn begin(&self, state: &Node, target: usize) -> Node {
        let time = self.clock.as_ref().map_or(state.time, |clock| {
            clock.begin(
                self.motions,
                state.time,
                &state.scene.q,
                target,
                &self.points.times,
            )
        });
        Node {
            target,
            outside: false,
            time,
            ..*state
        }
    }

    /// Refuses a node whose hand left the corridor, or, with time in the
    /// search, that cannot arrive by t_k plus the tolerance (see the
    /// module docs).
    fn is_acceptable(&self, state: &Node, target: usize) -> bool {
        debug_assert!(
            self.corridor.is_none() || state.target == target,
            "the node was begun for another point"
        );
        !state.outside
            && self.clock.as_ref().is_none_or(|clock| {
                clock.on_time(
                    self.motions,
                    &state.time,
                    &state.scene.q,
                    target,
                    &self.points.times,
                )
            })
    }

    fn targets(&self) -> usize {
        self.points.values.len()
    }

    /// With time in the search, a node under ε refused for time ranks by
    /// how late the check from above says it is (the least late first,
    /// all before any node at or above ε): the `clock` module's docs. A
    /// node refused for the corridor ranks by its cost. With the time
    /// budget, a node over it (its lower bound past t_k plus the tolerance,
    /// or under ε and refused for time) ranks after every node within it,
    /// at [`OVER_BUDGET`] plus that rank.
    fn fallback_rank(&self, state: &Node, target: usize, cost: f64, epsilon: f64) -> f64 {
        let Some(clock) = &self.clock else {
            return cost;
        };
        if cost >= epsilon {
            return self.budget_floor(state, None, target) + cost;
        }
        if state.outside {
            return self.budget_floor(state, None, target) + cost;
        }
        let late = (clock.upper(
            self.motions,
            &state.time,
            &state.scene.q,
            target,
            &self.points.times,
        ) - self.points.times[target])
            .max(0.0);
        // In [0, ε), increasing with the lateness.
        let rank = epsilon * (late / (1.0 + late));
        if clock.budget() {
            OVER_BUDGET + rank
        } else {
            rank
        }
    }

    /// Forward-kinematics samples per primitive.
    fn samples_per_action(&self) -> u64 {
        self.motions.steps as u64
    }

    /// From how far the primitives can move the tool point and what paint
    /// can still change (see the module docs).
    fn lower_bound(
        &self,
        state: &Node,
        target: usize,
        remaining: usize,
        scratch: &mut Self::Scratch,
    ) -> f64 {
        self.scene.measure(&state.scene, &mut scratch.1);
        let bound = self.bounds.lower_bound(
            &state.scene,
            &scratch.1,
            &self.points.values[target],
            None,
            remaining,
        );
        with_floor(bound, self.budget_floor(state, None, target))
    }

    /// As [`lower_bound`](Problem::lower_bound), with the primitive's last
    /// sample computed by one scalar forward-kinematics evaluation: for
    /// position features and no more primitives, this is the node's own
    /// cost, less a margin for rounding.
    fn action_lower_bound(
        &self,
        state: &Node,
        action: usize,
        target: usize,
        remaining: usize,
        scratch: &mut Self::Scratch,
    ) -> f64 {
        let width = self.motions.joints.len();
        let deltas = self.motions.deltas(action);
        let last = &deltas[deltas.len() - width..];
        let mut q = state.scene.q;
        for (d, &j) in last.iter().zip(&self.motions.joints) {
            q[j] += d;
        }
        let end = self.bounds.tool_point(&q);
        self.scene.measure(&state.scene, &mut scratch.1);
        let bound = self.bounds.lower_bound(
            &state.scene,
            &scratch.1,
            &self.points.values[target],
            Some((action, end)),
            remaining,
        );
        with_floor(bound, self.budget_floor(state, Some(action), target))
    }

    /// As [`action_lower_bound`](Problem::action_lower_bound) for every
    /// primitive, with their last samples' tool points in one batched
    /// kinematics call instead of one scalar evaluation each.
    fn action_lower_bounds(
        &self,
        state: &Node,
        target: usize,
        remaining: usize,
        out: &mut [f64],
        scratch: &mut Self::Scratch,
    ) {
        let (_, measured, ends) = scratch;
        self.end_points(&state.scene, ends);
        self.scene.measure(&state.scene, measured);
        self.bounds.lower_bounds(
            &state.scene,
            measured,
            &self.points.values[target],
            [&ends.x, &ends.y, &ends.z],
            remaining,
            out,
        );
        if self.clock.as_ref().is_some_and(Clock::budget) {
            for (action, bound) in out.iter_mut().enumerate() {
                let floor = self.budget_floor(state, Some(action), target);
                *bound = with_floor(*bound, floor);
            }
        }
    }
}

/// A lower bound on the fallback ranks below a node, from `bound` on
/// their costs and the time budget's `floor` (0, or [`OVER_BUDGET`] when
/// they are all over the budget: they then rank at [`OVER_BUDGET`] or
/// above).
fn with_floor(bound: f64, floor: f64) -> f64 {
    bound.max(floor)
}

/// Executes a search's sequence: the trajectories (`None` for an empty
/// sequence) and the features after each point's primitives (the initial
/// features for points that added none before any did).
///
/// # Errors
/// As [`execute`]; never for an outcome of a search in the same scene.
pub fn replay(
    scene: &Scene,
    motions: &Motions,
    outcome: &Outcome,
) -> Result<(Option<Execution>, Vec<Vec<f64>>)> {
    let mut initial = vec![0.0; scene.width()];
    scene.measure(&scene.initial_state(), &mut initial);
    let run = if outcome.sequence.is_empty() {
        None
    } else {
        Some(execute(scene, motions, &outcome.sequence)?)
    };
    let mut done = 0;
    let achieved = outcome
        .steps
        .iter()
        .map(|step| {
            done += step.actions.len();
            match &run {
                Some(r) if done > 0 => r.features.row(done * motions.steps).to_vec(),
                _ => initial.clone(),
            }
        })
        .collect();
    Ok((run, achieved))
}
