//! The fastest crossing of a stretch of path from rest to rest, as the
//! timing stage plans it: what time in the search (the `task` module)
//! checks a candidate point against.

use super::scaling::Grid;
use super::{Limits, PLANNING_MARGIN, Path, SPEED_PLANNING_MARGIN, STEPS_PER_SEGMENT};

/// Seconds to cross `path` from sample `from` to sample `to`, at rest at both,
/// as fast as `limits` scaled by `share` (in `(0, 1]`) allow, with the
/// planning margins of [`super::retime`] and its grid, its controllable
/// sets and its forward pass: the time-optimal crossing the timing stage
/// would plan for that stretch entered at rest. Infinite if the motion
/// stalls.
#[must_use]
pub fn fastest(path: &Path, limits: &Limits, from: usize, to: usize, share: f64) -> f64 {
    let to = to.min(path.len() - 1);
    if from >= to {
        return 0.0;
    }
    let velocity: Vec<f64> = limits
        .velocity()
        .iter()
        .map(|v| v * SPEED_PLANNING_MARGIN * share)
        .collect();
    let acceleration: Vec<f64> = limits
        .acceleration()
        .iter()
        .map(|a| a * PLANNING_MARGIN * share)
        .collect();
    let (start, end) = (from * STEPS_PER_SEGMENT, to * STEPS_PER_SEGMENT);
    let grid = Grid::new(path, &velocity, &acceleration, &[start, end]);
    grid.forward(start, end, 0.0, f64::INFINITY, None)
}
