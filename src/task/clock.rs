//! Time in the search: what a node carries of time, and the check of a
//! candidate against its point's time.
//!
//! A node carries two bounds on when the timing stage ([`crate::timing`])
//! reaches it:
//! - a **lower bound**, `L`, summed primitive by primitive (the `arrival`
//!   module's docs, in the source `src/task/arrival.rs`, with its proof):
//!   a node with `L > t_k + tolerance` cannot be on time, and is refused
//!   without more work;
//! - an **estimate from above**, checked only for a node that passes the
//!   lower bound and meets ε: the timing stage's own time-optimal plan of
//!   the point's stretch of path (the samples of its primitives, with the
//!   sample before them so that the slope where they start is the timed
//!   path's, and after them their last-but-one again, so that every joint
//!   reverses at the end, the most curved end PCHIP can give the stretch
//!   whatever follows), entered at rest and stopped at its end, under the
//!   timing limits less [`CHECK_SHARE`]. Entering with speed, and passing
//!   the end without stopping, can only be faster in the timing stage's
//!   plan; its
//!   verification may re-plan a joint a little below its limit (by the
//!   excess it measured, at most about 1 % on the timing's own tests),
//!   which the share covers. So `U_k = max(t̂_k, ⌈U_{k−1} + T_k⌉)` (`t̂`
//!   and `⌈⌉` on the output clock, the timing stage's arrival rule) is
//!   expected to bound the timed arrival from above, and a node is
//!   accepted only when `U_k ≤ t_k + tolerance`. That it does is checked,
//!   not proven: the tests time every accepted point of a population of
//!   searches (`accepted_on_time_is_on_time_when_timed`).
//!
//! A node refused for time is not accepted under ε but stays a fallback
//! candidate, ranked by its cost alone, as a node refused for the
//! corridor: the exact pruning stays exact (refusing only makes acceptance
//! stricter), and a point that cannot be met on time keeps the paper's
//! fallback, the lowest cost seen, late or not. Its lateness then carries
//! over: the next point's bounds start from its arrival.
//!
//! ## The time budget
//! Beyond that, and off by default ([`SceneProblem::with_time_budget`],
//! `[search] time_budget` in a task): the depth of a point's search follows
//! its time budget. A node whose lower bound `L` is past `t_k` plus the
//! tolerance, and so every node below it (`L` only grows), is *over the
//! budget*: it ranks as a fallback after every node within the budget
//! (its rank plus [`OVER_BUDGET`]), and the search's exact pruning skips
//! its subtree as soon as a node within the budget is the fallback (its
//! lower bound is at least [`OVER_BUDGET`]). So a point that cannot be met
//! on time takes the lowest-cost sequence that can still arrive by `t_k`
//! rather than one under ε that arrives late, and its lateness does not
//! carry over to the next point; only when every sequence is over the
//! budget does the least late one (under ε first) stay the fallback.
//! Acceptance is unchanged: the budget changes the fallback, and the
//! nodes walked.
//!
//! [`SceneProblem::with_time_budget`]: super::SceneProblem::with_time_budget

use crate::execute::Motions;
use crate::search::MAX_DEPTH;
use crate::timing::{self, Limits, Path};

use super::arrival::Arrivals;

/// The share of the timing limits the check from above plans with: the
/// timing stage's verification re-plans a joint below its limit by the
/// excess it measured (about 1 % at most, `timing::STEPS_PER_SEGMENT`'s
/// docs); 3 % covers that with room.
pub const CHECK_SHARE: f64 = 0.97;

/// What the time budget adds to the fallback rank of a node over it
/// (the module docs, "The time budget"): above any cost a task's features
/// give (mm, %, weighted degrees), so that every node within the budget
/// ranks first, and small enough that the ranks it is added to stay apart
/// (to about 10⁻⁷).
pub const OVER_BUDGET: f64 = 1e9;

/// No primitive (the path's start).
const NONE: u16 = u16::MAX;

/// Most primitives time in the search can tell apart.
pub const MAX_TIMED_PRIMITIVES: usize = NONE as usize;

/// What a node carries of time (all zero and `NONE` without time in the
/// search, so that the paper's states compare as before).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Time {
    /// `L`: the lower bound on this node's timed arrival, seconds.
    lower: f64,
    /// `U_{k−1}`: the bound from above on the previous point's arrival.
    upper: f64,
    /// The last primitive applied.
    last: u16,
    /// The primitive before this point's first.
    anchor: u16,
    /// This point's primitives so far.
    seq: [u16; MAX_DEPTH],
    len: u8,
}

impl Default for Time {
    fn default() -> Self {
        Self {
            lower: 0.0,
            upper: 0.0,
            last: NONE,
            anchor: NONE,
            seq: [0; MAX_DEPTH],
            len: 0,
        }
    }
}

impl Time {
    /// `L`, seconds.
    pub(super) fn lower(&self) -> f64 {
        self.lower
    }
}

/// Time in the search: the primitives' lower bounds, the timing limits,
/// the output clock and the lateness tolerated.
#[derive(Debug, Clone, PartialEq)]
pub struct Clock {
    arrivals: Arrivals,
    limits: Limits,
    rate_hz: f64,
    tolerance_s: f64,
    /// The time budget (the module docs, "The time budget").
    budget: bool,
}

impl Clock {
    pub(super) fn new(arrivals: Arrivals, limits: Limits, rate_hz: f64, tolerance_s: f64) -> Self {
        Self {
            arrivals,
            limits,
            rate_hz,
            tolerance_s,
            budget: false,
        }
    }

    /// The same clock with the time budget on or off (the module docs,
    /// "The time budget").
    pub(super) fn with_budget(self, budget: bool) -> Self {
        Self { budget, ..self }
    }

    /// Whether the time budget is on.
    #[must_use]
    pub fn budget(&self) -> bool {
        self.budget
    }

    /// The latest arrival point `target` tolerates, seconds.
    fn latest(&self, target: usize, times: &[f64]) -> f64 {
        times[target] + self.tolerance_s * (1.0 + 1e-9)
    }

    /// With the time budget, [`OVER_BUDGET`] for a node whose lower bound
    /// `lower` is past point `target`'s latest arrival (it and every node
    /// below it are over the budget), else 0: what the budget adds to a
    /// lower bound on the rank of the nodes below.
    fn budget_floor(&self, lower: f64, target: usize, times: &[f64]) -> f64 {
        if self.budget && lower > self.latest(target, times) {
            OVER_BUDGET
        } else {
            0.0
        }
    }

    /// The budget's floor (see [`Self::budget_floor`]) for the node `time`
    /// and every node below it.
    pub(super) fn floor(&self, time: &Time, target: usize, times: &[f64]) -> f64 {
        self.budget_floor(time.lower, target, times)
    }

    /// The budget's floor for the node `action` leads to from `time`, and
    /// every node below it: without executing the action.
    pub(super) fn floor_after(
        &self,
        time: &Time,
        action: usize,
        target: usize,
        times: &[f64],
    ) -> f64 {
        if !self.budget {
            return 0.0;
        }
        let previous = (time.last != NONE).then_some(usize::from(time.last));
        self.budget_floor(
            time.lower + self.arrivals.of(previous, action),
            target,
            times,
        )
    }

    /// The lateness tolerated, seconds.
    #[must_use]
    pub fn tolerance_s(&self) -> f64 {
        self.tolerance_s
    }

    /// The primitives' lower bounds.
    #[must_use]
    pub fn arrivals(&self) -> &Arrivals {
        &self.arrivals
    }

    /// The lower bound on when `sequence` (all points' primitives, from
    /// the start) reaches the end of each point's primitives, seconds:
    /// `lengths` says how many primitives each point added, `times` its
    /// t_k.
    #[must_use]
    pub fn earliest(&self, lengths: &[usize], times: &[f64], sequence: &[usize]) -> Vec<f64> {
        let mut out = Vec::with_capacity(lengths.len());
        let (mut arrival, mut done) = (0.0_f64, 0);
        let mut previous = None;
        for (k, &n) in lengths.iter().enumerate() {
            if k > 0 {
                arrival = arrival.max(self.aimed(times[k - 1]));
            }
            for &p in &sequence[done..done + n] {
                arrival += self.arrivals.of(previous, p);
                previous = Some(p);
            }
            done += n;
            out.push(arrival);
        }
        out
    }

    /// `t` on the output clock, as the timing stage aims at it.
    fn aimed(&self, t: f64) -> f64 {
        (t * self.rate_hz).round() / self.rate_hz
    }

    /// `t` rounded up to the output clock, as the timing stage lands a
    /// late arrival.
    fn landed(&self, t: f64) -> f64 {
        (t * self.rate_hz - 1e-9).ceil() / self.rate_hz
    }

    /// `time` after `action`.
    pub(super) fn advance(&self, mut time: Time, action: usize) -> Time {
        let previous = (time.last != NONE).then_some(usize::from(time.last));
        time.lower += self.arrivals.of(previous, action);
        time.last = action as u16;
        if usize::from(time.len) < MAX_DEPTH {
            time.seq[usize::from(time.len)] = action as u16;
            time.len += 1;
        }
        time
    }

    /// `time` at the start of point `target`, for a node at `q` (the
    /// configuration after the previous point's primitives): both bounds
    /// move on past the previous point.
    pub(super) fn begin(
        &self,
        motions: &Motions,
        time: Time,
        q: &[f64],
        target: usize,
        times: &[f64],
    ) -> Time {
        if target == 0 {
            return time;
        }
        let aimed = self.aimed(times[target - 1]);
        let stretch = self.stretch(motions, &time, q);
        Time {
            lower: time.lower.max(aimed),
            upper: aimed.max(self.landed(time.upper + stretch)),
            anchor: time.last,
            len: 0,
            ..time
        }
    }

    /// Whether a node at `q` with `time` can be on time at point `target`:
    /// its lower bound first, then the check from above (module docs).
    pub(super) fn on_time(
        &self,
        motions: &Motions,
        time: &Time,
        q: &[f64],
        target: usize,
        times: &[f64],
    ) -> bool {
        let latest = self.latest(target, times);
        time.lower <= latest && self.upper(motions, time, q, target, times) <= latest
    }

    /// `U_k`, the check's arrival from above at point `target`, seconds.
    pub(super) fn upper(
        &self,
        motions: &Motions,
        time: &Time,
        q: &[f64],
        target: usize,
        times: &[f64],
    ) -> f64 {
        self.aimed(times[target])
            .max(self.landed(time.upper + self.stretch(motions, time, q)))
    }

    /// The check's crossing time of the point's stretch that ends at `q`
    /// (seconds; 0 for none).
    fn stretch(&self, motions: &Motions, time: &Time, q: &[f64]) -> f64 {
        let len = usize::from(time.len);
        if len == 0 {
            return 0.0;
        }
        let dof = self.limits.velocity().len();
        let width = motions.joints.len();
        let last = |p: u16| {
            let d = motions.deltas(usize::from(p));
            &d[d.len() - width..]
        };
        // The stretch's start: back from its end by the primitives' last
        // offsets.
        let mut start = q[..dof].to_vec();
        for &p in &time.seq[..len] {
            for (d, &j) in last(p).iter().zip(&motions.joints) {
                start[j] -= d;
            }
        }
        let mut samples = Vec::with_capacity((2 + len * motions.steps) * dof);
        if time.anchor != NONE {
            let d = motions.deltas(usize::from(time.anchor));
            let mut before = start.clone();
            for (c, &j) in motions.joints.iter().enumerate() {
                let end = d[d.len() - width + c];
                let previous = if motions.steps >= 2 {
                    d[d.len() - 2 * width + c]
                } else {
                    0.0
                };
                before[j] -= end - previous;
            }
            samples.extend_from_slice(&before);
        }
        let from = usize::from(time.anchor != NONE);
        samples.extend_from_slice(&start);
        let mut base = start;
        for &p in &time.seq[..len] {
            let d = motions.deltas(usize::from(p));
            for step in d.chunks(width) {
                let mut row = base.clone();
                for (o, &j) in step.iter().zip(&motions.joints) {
                    row[j] += o;
                }
                samples.extend_from_slice(&row);
            }
            for (o, &j) in last(p).iter().zip(&motions.joints) {
                base[j] += o;
            }
        }
        // What follows is unknown: a sample back where the stretch came
        // from makes every moving joint reverse at its end, the most
        // curved last interval PCHIP can give it (slope 0 at its end).
        let rows = samples.len() / dof;
        let back = samples[(rows - 2) * dof..(rows - 1) * dof].to_vec();
        samples.extend_from_slice(&back);
        Path::new(dof, samples).map_or(f64::INFINITY, |path| {
            timing::fastest(&path, &self.limits, from, rows - 1, CHECK_SHARE)
        })
    }
}
