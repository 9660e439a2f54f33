//! Lower bounds on the cost of a scene problem's subtrees, for the search's
//! exact pruning ([`crate::search::Options::prune`]).
//!
//! The cost of a state for target X is ‖f − X‖₂ over all feature columns,
//! so with a lower bound `l_k` on |f_k − X_k| for each column (or on the
//! norm of a group of columns), √(Σ l_k²) bounds the cost from below. A
//! column with no bound contributes 0. The bounds below hold for every
//! state that `m` more primitives lead to, feasible or not.
//!
//! ## How far the tool point moves
//! By at most Σⱼ Lⱼ|Δⱼ| when the joints move by Δ, with Lⱼ the lever arms
//! of [`crate::robot::lever`] (derived there), computed with the joints
//! the library does not move at their initial values: they keep them in
//! every state a search reaches.
//!
//! A primitive's samples are offsets Δₖ from the configuration it starts
//! at, so its last sample is at most `end` = maxₚ Σⱼ Lⱼ|Δₚ,last,ⱼ| from where
//! it started, and any sample at most `any` = maxₚ,ₖ Σⱼ Lⱼ|Δₚ,ₖ,ⱼ|. After m
//! primitives the tool point is within m·end of where it is now, and every
//! sample on the way within (m − 1)·end + any. Both are inflated by a
//! relative 10⁻⁹ and 10⁻⁹ m per primitive, far above the kernel's rounding
//! (about 10⁻¹⁵ m).
//!
//! ## Per feature kind
//! - **position** (mm): the reported axes are a projection of the tool
//!   point, so if the reported point is now at distance D from the target's,
//!   after m primitives it is at least D − 1000·m·end·√k mm away (k the most
//!   times one axis is reported: 1 normally), or 0.
//! - **paint** (%): cells never un-paint, so the percentage never falls:
//!   with P now and target X it is at least P − X off. And a cell can only
//!   be painted by a sample closer than the radius to its centre, so only
//!   cells within radius + (m − 1)·end + any of the tool point can still
//!   be painted: with at most P_max reachable, it is at least X − P_max off.
//!   Percentages are computed the way [`crate::scene::Paint`] computes them,
//!   so these bounds hold in floating point too.
//! - other kinds (orientation): no bound. The cost is √(Σ over features of
//!   each one's squared distance, [`crate::scene::Scene::distance`]) and
//!   each bounded feature's `l_k` bounds its own distance, so a kind that
//!   contributes 0 leaves √(Σ l_k²) a lower bound of the cost.
//!
//! Joint limits are not used: an infeasible sequence has no cost, so
//! bounding the feasible ones bounds the subtree. The same holds for the
//! scene's obstacles ([`crate::scene::obstacles`]): they only make nodes
//! infeasible, never change a feasible node's cost, so the bounds stay
//! valid with them. Contact painting only adds a condition for a cell to
//! be painted (the tool point near the wall's face), so a cell it paints
//! is still within the radius of a sample: the paint bound above holds.

use crate::execute::Motions;
use crate::robot::Joint;
use crate::robot::lever::{carry, lever_arms};
use crate::scene::{AnyFeature, Cells, FeatureState, Scene, State};

/// Relative inflation of the motion bounds.
const RELATIVE: f64 = 1e-9;
/// Absolute inflation per primitive, metres.
const ABSOLUTE: f64 = 1e-9;

/// What bounds one feature's columns.
#[derive(Debug, Clone)]
enum Kind {
    /// Position columns: the axes reported and their √k (see the module
    /// docs).
    Position { axes: Vec<usize>, lipschitz: f64 },
    /// A paint wall (one column): cell centres and radius.
    Paint { centres: Vec<[f64; 3]>, radius: f64 },
    /// No bound (orientation, and the test-only kind).
    Unbounded,
}

/// A paint wall's bound (see the module docs): the percentage `now` past
/// the target `goal`, else how far `goal` is above the most that cells
/// within `radius + travel` of `point` can add to those painted.
fn paint_bound(
    cells: &Cells,
    centres: &[[f64; 3]],
    radius: f64,
    point: [f64; 3],
    travel: f64,
    now: f64,
    goal: f64,
) -> f64 {
    let over = now - goal;
    if over > 0.0 {
        return over;
    }
    let reach = radius + travel;
    let p = point;
    let mut count = cells.len();
    for (c, centre) in centres.iter().enumerate() {
        let d = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
        if !cells.contains(c) && dot(d, d) < reach * reach {
            count += 1;
        }
    }
    // As `Paint::measure` computes it.
    let most = 100.0 * count as f64 / centres.len() as f64;
    (goal - most).max(0.0)
}

/// The bounds of one scene and library (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct Bounds {
    /// Per feature: its first column, its column count and its bound.
    features: Vec<(usize, usize, Kind)>,
    /// Per primitive, `end` and `any` of its own, metres.
    primitives: Vec<(f64, f64)>,
    /// How far a primitive's last sample can be from its start, metres.
    end: f64,
    /// How far any of its samples can be from its start, metres.
    any: f64,
    /// The chain up to the last joint the library moves.
    joints: Vec<Joint>,
    /// The tool point in that joint's frame (before its motion): the
    /// joints beyond it are fixed.
    tail: [f64; 3],
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[cfg(test)]
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

impl Bounds {
    /// The bounds of `scene` with `motions`: the lever arms and each
    /// primitive's offsets give `end` and `any` (see the module docs).
    pub(crate) fn new(scene: &Scene, motions: &Motions) -> Self {
        let dof = scene.chain.dof();
        let mut moving = vec![false; dof];
        for &j in &motions.joints {
            moving[j] = true;
        }
        let arms = lever_arms(&scene.chain, &scene.initial, &moving);
        let width = motions.joints.len();
        let inflate = |d: f64| {
            if d.is_finite() {
                d * (1.0 + RELATIVE) + ABSOLUTE
            } else {
                f64::INFINITY
            }
        };
        let primitives: Vec<(f64, f64)> = (0..motions.len())
            .map(|id| {
                let (mut end, mut any) = (0.0, 0.0f64);
                for sample in motions.deltas(id).chunks_exact(width) {
                    // An infinite arm (a prismatic joint without limits
                    // beyond) makes ∞: no bound then.
                    end = sample
                        .iter()
                        .zip(&motions.joints)
                        .filter(|(d, _)| **d != 0.0)
                        .map(|(d, &j)| arms[j] * d.abs())
                        .sum::<f64>();
                    any = any.max(end);
                }
                (inflate(end), inflate(any))
            })
            .collect();
        let worst = |pick: fn(&(f64, f64)) -> f64| {
            primitives
                .iter()
                .map(pick)
                .fold(0.0, |a: f64, b| if b > a { b } else { a })
        };
        let (end, any) = (worst(|p| p.0), worst(|p| p.1));
        let joints = scene.chain.joints();
        let last = motions.joints.iter().copied().max().unwrap_or(0);
        let mut tail = scene.chain.tip_offset().apply(scene.chain.tool());
        for j in (last + 1..dof).rev() {
            tail = carry(&joints[j], scene.initial[j], tail);
        }
        let mut column = 0;
        let features = scene
            .features
            .iter()
            .map(|f| {
                let width = f.columns().len();
                let kind = match f {
                    AnyFeature::Position(p) => {
                        let most = (0..3)
                            .map(|a| p.axes.iter().filter(|x| **x == a).count())
                            .max()
                            .unwrap_or(1);
                        Kind::Position {
                            axes: p.axes.clone(),
                            lipschitz: (most as f64).sqrt(),
                        }
                    }
                    AnyFeature::Paint(p) => Kind::Paint {
                        centres: p.centres.clone(),
                        radius: p.radius,
                    },
                    // A new kind is listed here with its bound, or with
                    // none.
                    AnyFeature::Orientation(_) => Kind::Unbounded,
                    #[cfg(test)]
                    AnyFeature::Tally(_) => Kind::Unbounded,
                };
                let entry = (column, width, kind);
                column += width;
                entry
            })
            .collect();
        Self {
            features,
            primitives,
            end,
            any,
            joints: joints[..=last].to_vec(),
            tail,
        }
    }

    /// The tool point at joint values `q` (the chain's), for the action
    /// bound: the scalar forward kinematics from the last moving joint,
    /// with [`kinematics::sin_cos`]. It agrees with the kernel's to
    /// rounding, which the bound's margin covers.
    pub(crate) fn tool_point(&self, q: &[f64]) -> [f64; 3] {
        let mut v = self.tail;
        for (joint, &value) in self.joints.iter().zip(q).rev() {
            v = carry(joint, value, v);
        }
        v
    }

    /// A lower bound on the cost, for target `target`, of every state that
    /// `remaining` more primitives lead to from `state`, whose features are
    /// `measured` (as [`Scene::measure`] gives them); with `action`, first
    /// primitive `id`, whose last sample's tool point is `end` (computed by
    /// [`Bounds::tool_point`]: one sample instead of the primitive's all),
    /// and `remaining` more.
    pub(crate) fn lower_bound(
        &self,
        state: &State,
        measured: &[f64],
        target: &[f64],
        action: Option<(usize, [f64; 3])>,
        remaining: usize,
    ) -> f64 {
        let m = remaining as f64;
        // `point` is at most `slack` metres from where the states bounded
        // end; every sample on the way is within `travel` of the tool point
        // now.
        let (point, slack, travel) = match action {
            None => (state.point, m * self.end, (m - 1.0) * self.end + self.any),
            // The kernel's tool points differ from `Bounds::tool_point`'s
            // by rounding (about 1e-15 m): one more margin covers it.
            Some((id, end)) => (
                end,
                m * self.end + ABSOLUTE,
                self.primitives[id].1 + m * self.end,
            ),
        };
        let mut total = 0.0;
        for (i, (first, width, kind)) in self.features.iter().enumerate() {
            let x = &target[*first..first + width];
            let low = match kind {
                Kind::Position { axes, lipschitz } => {
                    let d = axes
                        .iter()
                        .zip(x)
                        .map(|(a, b)| {
                            let v = point[*a] * 1000.0 - b;
                            v * v
                        })
                        .sum::<f64>()
                        .sqrt();
                    (d - 1000.0 * slack * lipschitz).max(0.0)
                }
                Kind::Paint { centres, radius } => {
                    let FeatureState::Paint(cells) = &state.features[i] else {
                        continue;
                    };
                    paint_bound(
                        cells,
                        centres,
                        *radius,
                        state.point,
                        travel,
                        measured[*first],
                        x[0],
                    )
                }
                Kind::Unbounded => 0.0,
            };
            total += low * low;
        }
        total.sqrt()
    }

    /// [`Bounds::lower_bound`] for every action at once: `out[a]` for first
    /// primitive `a`, whose last sample's tool point is `(x[a], y[a],
    /// z[a])`. The same values bit for bit (the same operations in the same
    /// order), in loops over the actions that vectorize; `total` holds one
    /// value per action.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn lower_bounds(
        &self,
        state: &State,
        measured: &[f64],
        target: &[f64],
        ends: [&[f64]; 3],
        remaining: usize,
        out: &mut [f64],
    ) {
        let m = remaining as f64;
        let slack = m * self.end + ABSOLUTE;
        out.fill(0.0);
        for (i, (first, width, kind)) in self.features.iter().enumerate() {
            let x = &target[*first..first + width];
            match kind {
                Kind::Position { axes, lipschitz } => {
                    let allowance = 1000.0 * slack * lipschitz;
                    for (a, total) in out.iter_mut().enumerate() {
                        let mut d2 = 0.0;
                        for (axis, b) in axes.iter().zip(x) {
                            let v = ends[*axis][a] * 1000.0 - b;
                            d2 += v * v;
                        }
                        let low = (d2.sqrt() - allowance).max(0.0);
                        *total += low * low;
                    }
                }
                Kind::Paint { centres, radius } => {
                    let FeatureState::Paint(cells) = &state.features[i] else {
                        continue;
                    };
                    for (a, total) in out.iter_mut().enumerate() {
                        let travel = self.primitives[a].1 + m * self.end;
                        let low = paint_bound(
                            cells,
                            centres,
                            *radius,
                            state.point,
                            travel,
                            measured[*first],
                            x[0],
                        );
                        *total += low * low;
                    }
                }
                Kind::Unbounded => {}
            }
        }
        for total in out.iter_mut() {
            *total = total.sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::OnceLock;
    use std::sync::atomic::AtomicBool;

    use proptest::prelude::*;

    use super::*;
    use crate::guide::simulate;
    use crate::primitives::{library, segment, xi_for_count};
    use crate::robot::kinematics::tool_point;
    use crate::search::{self, Incremental, Naive, Options, Problem, Silent};
    use crate::task::{Instance, SceneProblem, Task};

    /// An embedded task's instance and its library of `count` primitives.
    fn setup(name: &str, count: usize) -> (Instance, Motions) {
        let t = Task::load(name).unwrap().instance().unwrap();
        let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene)).unwrap();
        let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
        let xi = xi_for_count(&segments, count).unwrap().xi;
        let lib = library(&segments, xi, "guided").unwrap();
        let motions = Motions::bind(&t.scene, &lib, "library").unwrap();
        (t, motions)
    }

    fn clean() -> &'static (Instance, Motions) {
        static CELL: OnceLock<(Instance, Motions)> = OnceLock::new();
        CELL.get_or_init(|| setup("teo-clean", 8))
    }

    fn paint() -> &'static (Instance, Motions) {
        static CELL: OnceLock<(Instance, Motions)> = OnceLock::new();
        CELL.get_or_init(|| setup("teo-paint", 8))
    }

    fn moving(t: &Instance, m: &Motions) -> Vec<bool> {
        let mut moving = vec![false; t.scene.chain.dof()];
        for &j in &m.joints {
            moving[j] = true;
        }
        moving
    }

    #[test]
    fn the_bounds_tool_point_agrees_with_the_kinematics() {
        let (t, m) = clean();
        let b = Bounds::new(&t.scene, m);
        let mut q = t.scene.initial.clone();
        for (k, &j) in m.joints.iter().enumerate() {
            q[j] += 0.1 * (k as f64 + 1.0);
        }
        let (a, e) = (b.tool_point(&q), tool_point(&t.scene.chain, &q));
        assert!(
            norm([0, 1, 2].map(|k| a[k] - e[k])) < 1e-14,
            "{a:?} vs {e:?}"
        );
    }

    #[test]
    fn lever_arms_of_teo_hold_the_fixed_wrist_exactly() {
        let (t, m) = clean();
        let arms = lever_arms(&t.scene.chain, &t.scene.initial, &moving(t, m));
        // Beyond the elbow only the (fixed) wrist: the elbow's arm is the
        // tool point's exact distance from its axis, no more than the
        // shoulder's, which bound it through longer chains.
        assert!(arms.iter().all(|a| a.is_finite() && *a >= 0.0), "{arms:?}");
        assert!(arms[3] <= arms[2] && arms[2] <= arms[1] && arms[1] <= arms[0]);
    }

    /// Soundness: the tool point moves no more than Σ Lⱼ|Δⱼ| between any
    /// two configurations that differ in the library's joints.
    fn check_arms(
        t: &Instance,
        m: &Motions,
        from: &[f64],
        to: &[f64],
    ) -> Result<(), TestCaseError> {
        let chain = &t.scene.chain;
        let arms = lever_arms(chain, &t.scene.initial, &moving(t, m));
        let mut q0 = t.scene.initial.clone();
        let mut q1 = t.scene.initial.clone();
        for ((&j, a), b) in m.joints.iter().zip(from).zip(to) {
            q0[j] = *a;
            q1[j] = *b;
        }
        let (p0, p1) = (tool_point(chain, &q0), tool_point(chain, &q1));
        let moved = norm([0, 1, 2].map(|k| p1[k] - p0[k]));
        let bound: f64 = m
            .joints
            .iter()
            .map(|&j| arms[j] * (q1[j] - q0[j]).abs())
            .sum();
        prop_assert!(moved <= bound * (1.0 + 1e-12) + 1e-15, "{moved} > {bound}");
        Ok(())
    }

    /// `count` primitive ids, any order.
    fn sequence(count: usize) -> impl Strategy<Value = Vec<usize>> {
        prop::collection::vec(0..8usize, count)
    }

    /// Checks that the state and action bounds of the states along
    /// `sequence` (the feasible part) never exceed the costs that follow.
    fn check_bounds(t: &Instance, m: &Motions, sequence: &[usize]) -> Result<(), TestCaseError> {
        let problem = SceneProblem::new(&t.scene, m, &t.points);
        let mut scratch = problem.scratch();
        let mut states = vec![problem.initial()];
        for &a in sequence {
            match problem.apply(states.last().unwrap(), a, &mut scratch) {
                Some(s) => states.push(s),
                None => break,
            }
        }
        // The batched action bounds are the single ones, bit for bit,
        // given the same end points.
        let bounds = Bounds::new(&t.scene, m);
        let mut measured = vec![0.0; t.scene.width()];
        let mut batched = vec![0.0; m.len()];
        for s in &states {
            t.scene.measure(&s.scene, &mut measured);
            let ends: Vec<[f64; 3]> = (0..m.len())
                .map(|a| {
                    let mut q = s.scene.q[..t.scene.chain.dof()].to_vec();
                    for (c, &j) in m.joints.iter().enumerate() {
                        q[j] += m.last_of_joint(c).0[a];
                    }
                    tool_point(&t.scene.chain, &q)
                })
                .collect();
            let [x, y, z] = [0, 1, 2].map(|k| ends.iter().map(|e| e[k]).collect::<Vec<_>>());
            for target in 0..problem.targets() {
                for remaining in 0..3 {
                    let goal = &t.points.values[target];
                    bounds.lower_bounds(
                        &s.scene,
                        &measured,
                        goal,
                        [&x, &y, &z],
                        remaining,
                        &mut batched,
                    );
                    for (a, b) in batched.iter().enumerate() {
                        let one = bounds.lower_bound(
                            &s.scene,
                            &measured,
                            goal,
                            Some((a, ends[a])),
                            remaining,
                        );
                        prop_assert_eq!(b.to_bits(), one.to_bits(), "action {}", a);
                    }
                }
            }
        }
        for target in 0..problem.targets() {
            for (i, s) in states.iter().enumerate() {
                for (k, later) in states.iter().enumerate().skip(i + 1) {
                    let cost = problem.cost(later, target, &mut scratch);
                    let low = problem.lower_bound(s, target, k - i, &mut scratch);
                    prop_assert!(low <= cost, "state bound {low} > cost {cost}");
                    let low =
                        problem.action_lower_bound(s, sequence[i], target, k - i - 1, &mut scratch);
                    prop_assert!(low <= cost, "action bound {low} > cost {cost}");
                }
            }
        }
        Ok(())
    }

    fn same_search(
        t: &Instance,
        m: &Motions,
        epsilon: f64,
        depth: usize,
    ) -> Result<(), TestCaseError> {
        let problem = SceneProblem::new(&t.scene, m, &t.points);
        let stop = AtomicBool::new(false);
        let options = Options {
            epsilon,
            depth,
            ..Options::default()
        };
        let pruned = search::search(&Incremental, &problem, &options, &Silent, &stop).unwrap();
        let plain = Options {
            prune: false,
            ..options
        };
        let unpruned = search::search(&Incremental, &problem, &plain, &Silent, &stop).unwrap();
        let naive = search::search(&Naive, &problem, &plain, &Silent, &stop).unwrap();
        prop_assert_eq!(&unpruned, &naive);
        prop_assert!(
            pruned.same_choices(&unpruned),
            "pruned {:?}\nunpruned {:?}",
            pruned.steps,
            unpruned.steps
        );
        prop_assert!(pruned.work.nodes <= unpruned.work.nodes);
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn lever_arms_bound_the_tool_point_motion(
            from in prop::collection::vec(-1.5f64..1.5, 4),
            to in prop::collection::vec(-1.5f64..1.5, 4),
        ) {
            let (t, m) = clean();
            check_arms(t, m, &from, &to)?;
        }

        #[test]
        fn bounds_never_exceed_the_costs_that_follow_clean(s in sequence(5)) {
            let (t, m) = clean();
            check_bounds(t, m, &s)?;
        }

        #[test]
        fn bounds_never_exceed_the_costs_that_follow_paint(s in sequence(5)) {
            let (t, m) = paint();
            check_bounds(t, m, &s)?;
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]

        /// ε from "nothing is met" (every point a fallback) to loose.
        #[test]
        fn pruning_changes_nothing_but_the_nodes_clean(
            epsilon in prop_oneof![Just(1e-9), 1e-3f64..80.0],
            depth in 1usize..=4,
        ) {
            let (t, m) = clean();
            same_search(t, m, epsilon, depth)?;
        }

        #[test]
        fn pruning_changes_nothing_but_the_nodes_paint(
            epsilon in prop_oneof![Just(1e-9), 1e-3f64..20.0],
            depth in 1usize..=4,
        ) {
            let (t, m) = paint();
            same_search(t, m, epsilon, depth)?;
        }
    }
}
