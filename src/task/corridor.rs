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
    use super::to_segment;

    #[test]
    fn distance_to_a_segment() {
        assert!((to_segment(&[0.0, 1.0], &[-1.0, 0.0], &[1.0, 0.0]) - 1.0).abs() < 1e-15);
        assert!((to_segment(&[3.0, 4.0], &[0.0, 0.0], &[0.0, 0.0]) - 5.0).abs() < 1e-15);
        assert!((to_segment(&[2.0, 0.0], &[-1.0, 0.0], &[1.0, 0.0]) - 1.0).abs() < 1e-15);
    }
}
