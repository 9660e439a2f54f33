//! Path quality between points: the *corridor error*.
//!
//! SICS scores only the K target points; between them the hand may go
//! anywhere. For the position features, point k's corridor error is the
//! largest distance, in mm over the reported axes, from a sample of the
//! hand's path over point k's primitives to the reference curve between
//! t_{k−1} and t_k (t_0 the reference's start): the piecewise-linear
//! curve through the reference's samples in that interval and its values
//! interpolated at both ends. A point whose primitives add nothing is
//! measured at the sample where the hand waits. Scenes without a position
//! feature have none.

use crate::execute::Execution;
use crate::scene::{AnyFeature, Scene};
use crate::search::Outcome;
use crate::series::TimeSeries;

use super::ScenePoints;

/// The distance from `p` to the segment a–b (any dimension).
fn to_segment(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let (mut ab2, mut ap_ab) = (0.0, 0.0);
    for k in 0..p.len() {
        ab2 += (b[k] - a[k]) * (b[k] - a[k]);
        ap_ab += (p[k] - a[k]) * (b[k] - a[k]);
    }
    let t = if ab2 > 0.0 {
        (ap_ab / ab2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (0..p.len())
        .map(|k| {
            let v = p[k] - (a[k] + t * (b[k] - a[k]));
            v * v
        })
        .sum::<f64>()
        .sqrt()
}

/// Every point's reference curve for the corridor error (see the module
/// docs), in mm over the scene's reported position axes: what
/// [`corridor_errors`] measures after a search, and what the search's
/// corridor limit checks each sample against while it executes a node.
#[derive(Debug, Clone, PartialEq)]
pub struct Corridor {
    /// The world axis (0 = x) of every reported position axis, in order.
    axes: Vec<usize>,
    /// Per point, the curve's vertices, `axes.len()` values each.
    curves: Vec<Vec<f64>>,
}

impl Corridor {
    /// The curves of `points` on `reference`, or `None` where the scene
    /// reports no position or the reference lacks its columns.
    #[must_use]
    pub fn new(scene: &Scene, reference: &TimeSeries, points: &ScenePoints) -> Option<Self> {
        // (world axis, reference column) of every reported position axis.
        let mut axes = Vec::new();
        for f in &scene.features {
            if let AnyFeature::Position(p) = f {
                for (axis, name) in p.axes.iter().zip(&f.columns()) {
                    if let Some(c) = reference.position(name) {
                        axes.push((*axis, c));
                    }
                }
            }
        }
        if axes.is_empty() {
            return None;
        }
        let times = reference.times();
        let value = |t: f64, out: &mut Vec<f64>| {
            let j = times
                .partition_point(|x| *x <= t)
                .clamp(1, times.len().max(2) - 1);
            let (a, b) = (j - 1, j.min(times.len() - 1));
            let f = if a == b {
                0.0
            } else {
                ((t - times[a]) / (times[b] - times[a])).clamp(0.0, 1.0)
            };
            out.extend(axes.iter().map(|&(_, c)| {
                let (va, vb) = (reference.row(a)[c], reference.row(b)[c]);
                va + (vb - va) * f
            }));
        };
        let mut from = times[0];
        let curves = points
            .times
            .iter()
            .map(|&to| {
                let mut curve = Vec::new();
                value(from, &mut curve);
                for (i, _) in times
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| **t > from && **t < to)
                {
                    curve.extend(axes.iter().map(|&(_, c)| reference.row(i)[c]));
                }
                value(to, &mut curve);
                from = to;
                curve
            })
            .collect();
        Some(Self {
            axes: axes.iter().map(|&(a, _)| a).collect(),
            curves,
        })
    }

    /// The tool point `point` (metres) on the reported axes, in mm.
    fn project(&self, point: [f64; 3]) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (v, &a) in p.iter_mut().zip(&self.axes) {
            *v = point[a] * 1000.0;
        }
        p
    }

    /// The distance, mm, from the tool point `point` (metres) to point
    /// `k`'s curve (0-based).
    #[must_use]
    pub fn distance(&self, k: usize, point: [f64; 3]) -> f64 {
        let d = self.axes.len();
        let p = self.project(point);
        let curve = &self.curves[k];
        if curve.len() == d {
            return to_segment(&p[..d], curve, curve);
        }
        curve
            .chunks_exact(d)
            .zip(curve.chunks_exact(d).skip(1))
            .map(|(a, b)| to_segment(&p[..d], a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether the tool point `point` (metres) is within `limit` mm of
    /// point `k`'s curve: [`distance`](Self::distance) ≤ `limit`, stopping
    /// at the first segment close enough.
    #[must_use]
    pub fn admits(&self, k: usize, point: [f64; 3], limit: f64) -> bool {
        let d = self.axes.len();
        let p = self.project(point);
        let curve = &self.curves[k];
        if curve.len() == d {
            return to_segment(&p[..d], curve, curve) <= limit;
        }
        curve
            .chunks_exact(d)
            .zip(curve.chunks_exact(d).skip(1))
            .any(|(a, b)| to_segment(&p[..d], a, b) <= limit)
    }
}

/// Per point, the corridor error in mm (see the module docs), or `None`
/// for every point where the scene reports no position or the reference
/// lacks its columns. `run` is the search's execution (`None` for an empty
/// sequence) with `steps` samples per primitive.
#[must_use]
pub fn corridor_errors(
    scene: &Scene,
    reference: &TimeSeries,
    points: &ScenePoints,
    run: Option<&Execution>,
    outcome: &Outcome,
    steps: usize,
) -> Vec<Option<f64>> {
    let Some(corridor) = Corridor::new(scene, reference, points) else {
        return vec![None; outcome.steps.len()];
    };
    let initial = scene.initial_state().point;
    let mut done = 0;
    outcome
        .steps
        .iter()
        .enumerate()
        .map(|(k, step)| {
            let first = done * steps;
            done += step.actions.len();
            let last = done * steps;
            let samples: &[[f64; 3]] = match run {
                Some(r) if last > first => &r.path[first + 1..=last],
                Some(r) => std::slice::from_ref(&r.path[first]),
                None => std::slice::from_ref(&initial),
            };
            Some(
                samples
                    .iter()
                    .map(|p| corridor.distance(k, *p))
                    .fold(0.0, f64::max),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use std::sync::OnceLock;
    use std::sync::atomic::AtomicBool;

    use super::to_segment;
    use crate::execute::Motions;
    use crate::guide::simulate;
    use crate::primitives::{library, segment, xi_for_count};
    use crate::search::{self, ENGINES, Options, Outcome, Silent};
    use crate::task::{Instance, SceneProblem, Task, corridor_errors, replay};

    #[test]
    fn distance_to_a_segment() {
        assert!((to_segment(&[0.0, 1.0], &[-1.0, 0.0], &[1.0, 0.0]) - 1.0).abs() < 1e-15);
        assert!((to_segment(&[3.0, 4.0], &[0.0, 0.0], &[0.0, 0.0]) - 5.0).abs() < 1e-15);
        assert!((to_segment(&[2.0, 0.0], &[-1.0, 0.0], &[1.0, 0.0]) - 1.0).abs() < 1e-15);
    }

    /// teo-clean with a library of 15 guided primitives.
    fn clean() -> &'static (Instance, Motions) {
        static CELL: OnceLock<(Instance, Motions)> = OnceLock::new();
        CELL.get_or_init(|| {
            let t = Task::load("teo-clean").unwrap().instance().unwrap();
            let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene)).unwrap();
            let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
            let xi = xi_for_count(&segments, 15).unwrap().xi;
            let lib = library(&segments, xi, "guided").unwrap();
            let motions = Motions::bind(&t.scene, &lib, "library").unwrap();
            (t, motions)
        })
    }

    /// `engine` on teo-clean (depth 3, the task's ε) with `corridor` mm.
    fn run(engine: &str, corridor: Option<f64>, prune: bool) -> Outcome {
        let (t, m) = clean();
        let mut problem = SceneProblem::new(&t.scene, m, &t.points);
        if let Some(limit) = corridor {
            problem = problem.with_corridor(&t.reference, limit).unwrap();
        }
        let options = Options {
            epsilon: t.task.search.epsilon,
            depth: 3,
            prune,
            ..Options::default()
        };
        search::search_named(engine, &problem, &options, &Silent, &AtomicBool::new(false)).unwrap()
    }

    /// Each point's corridor error, measured on the replayed sequence.
    fn errors(outcome: &Outcome) -> Vec<f64> {
        let (t, m) = clean();
        let (run, _) = replay(&t.scene, m, outcome).unwrap();
        corridor_errors(
            &t.scene,
            &t.reference,
            &t.points,
            run.as_ref(),
            outcome,
            m.steps,
        )
        .into_iter()
        .map(Option::unwrap)
        .collect()
    }

    #[test]
    fn a_corridor_refuses_the_points_met_off_the_reference_regression() {
        // One instance (teo-clean, 15 primitives, d = 3): a regression test.
        let free = run("incremental", None, true);
        let free_errors = errors(&free);
        // A limit below the worst error of a met point.
        let mut met: Vec<f64> = free
            .steps
            .iter()
            .zip(&free_errors)
            .filter(|(s, _)| s.met)
            .map(|(_, e)| *e)
            .collect();
        met.sort_by(f64::total_cmp);
        assert!(met.len() >= 2, "{:?}", free.steps);
        let limit = met[met.len() / 2];
        assert!(limit < met[met.len() - 1], "{met:?}");
        for engine in ENGINES {
            let kept = run(engine.name, Some(limit), true);
            let kept_errors = errors(&kept);
            // Every point met keeps to the corridor; the free search's
            // first point met outside it is not met by the same sequence.
            for (s, e) in kept.steps.iter().zip(&kept_errors) {
                assert!(!s.met || *e <= limit, "{}: {e} > {limit}", engine.name);
            }
            assert!(!kept.same_choices(&free), "{}", engine.name);
            // Exact pruning stays exact with a corridor.
            let plain = run(engine.name, Some(limit), false);
            assert!(kept.same_choices(&plain), "{}", engine.name);
        }
        let first_outside = free
            .steps
            .iter()
            .zip(&free_errors)
            .position(|(s, e)| s.met && *e > limit)
            .unwrap();
        let kept = run("incremental", Some(limit), true);
        assert!(
            kept.steps[..first_outside] == free.steps[..first_outside],
            "{first_outside} {limit} {free_errors:?}\n{:?}\n{:?}",
            kept.steps,
            free.steps
        );
        // There the free search's sequence is refused: another one is met,
        // or it is kept as the fallback, unmet.
        let (k, f) = (&kept.steps[first_outside], &free.steps[first_outside]);
        assert!(f.met && (k.actions != f.actions || !k.met), "{k:?}");
        // The naive engine, the reference, agrees node for node with the
        // unpruned incremental one.
        assert_eq!(
            run("naive", Some(limit), false),
            run("incremental", Some(limit), false)
        );
    }

    #[test]
    fn a_corridor_wider_than_any_path_changes_nothing() {
        // The worst sample over every node is far under a kilometre.
        for engine in ENGINES {
            let free = run(engine.name, None, true);
            let wide = run(engine.name, Some(1e6), true);
            assert_eq!(free, wide, "{}", engine.name);
            assert_eq!(free.work.nodes, wide.work.nodes, "{}", engine.name);
        }
    }

    #[test]
    fn a_corridor_needs_a_position_feature_and_a_positive_limit() {
        let (t, m) = clean();
        let problem = || SceneProblem::new(&t.scene, m, &t.points);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = problem().with_corridor(&t.reference, bad).unwrap_err();
            assert!(e.to_string().contains("positive"), "{e}");
        }
        // The same robot: the clean library binds to the paint scene.
        let paint = Task::load("teo-paint").unwrap().instance().unwrap();
        let e = SceneProblem::new(&paint.scene, m, &paint.points)
            .with_corridor(&paint.reference, 40.0)
            .unwrap_err();
        assert!(e.to_string().contains("no position feature"), "{e}");
    }
}
