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
    let none = vec![None; outcome.steps.len()];
    if axes.is_empty() {
        return none;
    }
    let times = reference.times();
    let value = |t: f64| -> Vec<f64> {
        let j = times
            .partition_point(|x| *x <= t)
            .clamp(1, times.len().max(2) - 1);
        let (a, b) = (j - 1, j.min(times.len() - 1));
        let f = if a == b {
            0.0
        } else {
            ((t - times[a]) / (times[b] - times[a])).clamp(0.0, 1.0)
        };
        axes.iter()
            .map(|&(_, c)| {
                let (va, vb) = (reference.row(a)[c], reference.row(b)[c]);
                va + (vb - va) * f
            })
            .collect()
    };
    let initial = scene.initial_state().point;
    let mut done = 0;
    let mut from = times[0];
    outcome
        .steps
        .iter()
        .zip(&points.times)
        .map(|(step, &to)| {
            let first = done * steps;
            done += step.actions.len();
            let last = done * steps;
            let mut curve = vec![value(from)];
            curve.extend(
                times
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| **t > from && **t < to)
                    .map(|(i, _)| axes.iter().map(|&(_, c)| reference.row(i)[c]).collect()),
            );
            curve.push(value(to));
            from = to;
            let samples: Vec<[f64; 3]> = match run {
                Some(r) if last > first => r.path[first + 1..=last].to_vec(),
                Some(r) => vec![r.path[first]],
                None => vec![initial],
            };
            let worst = samples
                .iter()
                .map(|p| {
                    let p: Vec<f64> = axes.iter().map(|&(a, _)| p[a] * 1000.0).collect();
                    if curve.len() == 1 {
                        return to_segment(&p, &curve[0], &curve[0]);
                    }
                    curve
                        .windows(2)
                        .map(|w| to_segment(&p, &w[0], &w[1]))
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(0.0, f64::max);
            Some(worst)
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
