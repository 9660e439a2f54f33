//! Time in the search: a lower bound on when the timing stage
//! ([`crate::timing`]) can reach each point, so that a sequence that cannot
//! arrive by `t_k` (plus a tolerance) is never accepted.
//!
//! ## The bound
//! When the library is bound ([`Arrivals::new`]), every primitive gets a
//! lower bound on the seconds the timing stage takes to cross its samples,
//! under the same speed and acceleration limits, whatever comes before
//! and after it. A node's arrival bound is then computed point by point:
//!
//! `L_k = max(L_{k−1}, t̂_{k−1}) + Σ_{p in point k's primitives} B(p)`,
//!
//! with `L_0 = 0` and `t̂_k` = `t_k` rounded to the output clock (what the
//! timing stage aims at). A node of point k is acceptable only if
//! `L_k ≤ t_k + tolerance`.
//!
//! **Slack and the clock.** The timing stage never arrives early: an arm
//! that could be early is slowed so that it reaches point k at `t̂_k`
//! (the module docs of [`crate::timing`], step 3). So the slack of an
//! early point does not carry over to the next in the timed motion, and
//! the bound does not let it: it restarts each point from the later of its
//! own previous value and `t̂_{k−1}`. Slack carries over only as lateness
//! does: a point reached late (by the bound) delays the next. A bound that
//! summed the primitives from the start alone would be a lower bound too,
//! but a looser one, accepting sequences the timing stage then makes late.
//!
//! ## Proof that it is a lower bound
//! The timing stage (module [`crate::timing::scaling`] in the source)
//! crosses the path on a grid of `M = 4` steps per sample with
//! `x_g = ṡ²` at grid point `g` and constant `s̈` within a step, so a
//! step takes `2Δ / (√x_g + √x_{g+1})`, `Δ = 1/M`. Every `x_g` it
//! produces lies in the grid's admissible set, where, for every joint `j`
//! that moves:
//! 1. `q'_j(s_g)² x_g ≤ v'_j²` (the speed constraint at both ends of every
//!    step), with `v'_j ≤ 0.999 v_j` (the planning margin; verification
//!    only lowers it);
//! 2. where `q'_j(s_g) = 0` exactly (a joint reversing at a sample:
//!    PCHIP's slope is 0.0 there), `|q''_j(s_g⁺)| x_g ≤ a'_j` (the
//!    acceleration constraint at the start of the step, which then holds
//!    no `s̈`), `a'_j ≤ 0.99 a_j`;
//! 3. at the path's start the arm is at rest, `x_0 = 0`, and
//!    `|q'_j(s_0) s̈| ≤ a'_j` on the first step, so
//!    `x_1 ≤ 2Δ a'_j / |q'_j(s_0)|`.
//!
//! So `√x_g ≤ c_g`, the least of `v_j / |q'_j(s_g)|`, of
//! `√(a_j / |q''_j(s_g⁺)|)` where 2. applies, and of 3.'s bound at `g = 1`
//! (`c_0 = 0` at the path's start), and each step takes at least
//! `2Δ / (c_g + c_{g+1})`. Summing over a primitive's steps gives `B(p)`.
//!
//! The slopes `q'` are PCHIP's, from the samples. At a primitive's
//! interior samples they depend on its own offsets only. At its first
//! sample the slope depends on the previous primitive's last secant (or,
//! at the path's start, on the three-point end condition), both known
//! when the primitive is applied: the bound of a primitive's first sample
//! interval is tabulated per predecessor. At its last sample the slope
//! depends on what follows, unknown then: PCHIP's slope there lies between
//! 0 and 3 times the last secant (the harmonic mean of two secants of one
//! sign is below twice the smaller; the end condition is limited to three
//! times the secant), and since `q'` is linear in the two end slopes of
//! an interval, the least `|q'|` over that range is taken at each grid
//! point of the last interval (an interval whose end slopes may give
//! `q'` of either sign there gives 0). A smaller `|q'|` only lowers the
//! bound, so it holds for any successor.
//!
//! Between the slopes computed here from the offsets and those the timing
//! stage computes from the absolute samples, rounding differs by far less
//! than `10⁻¹²` rad per sample; every `|q'|` and `|q''|` is lowered by
//! that before use, and the limits used are the true ones, above the
//! planning's by 0.1 % and 1 %. The timing stage's own roundings (an
//! arrival landed on the clock within `10⁻⁹` of its target) are covered
//! by the same margins. Every other constraint of the timing stage (the
//! acceleration elsewhere, the controllable sets, the rests, the ceiling
//! that slows a stretch to the reference's pace, the re-planning after
//! verification) only slows the motion: the bound stays below.
//!
//! Between points the recursion holds because the timing stage reaches
//! point k at `max(t̂_k, a_{k−1} + fastest)`, never earlier than
//! `t̂_k` ([`crate::timing`], step 3), and `fastest` is at least the sum of
//! the step bounds over the stretch.
//!
//! ## What it does not see
//! The acceleration needed to turn where the direction changes without a
//! joint reversing exactly at a sample, to slow down before a reversal,
//! and to shed an entry speed: the timing stage may take longer than the
//! bound there. The bound's looseness over a population is measured in the
//! tests (`accepted_on_time_is_on_time_when_timed_and_the_bound_is_below_over_seeds`
//! over guided seeds 1-4; the ignored `bound_over_seeds_1_to_40` over
//! seeds 1-40) and reported in the README ("On the reference's clock").

use crate::execute::Motions;
use crate::timing::{Limits, STEPS_PER_SEGMENT, end_slope, interior_slope};

/// What the bounds subtract from every `|q'|` and `|q''|` for rounding
/// (rad per sample, rad per sample²): see the module docs.
const ROUNDING: f64 = 1e-12;

/// A secant smaller than this is not trusted for its sign (the timing
/// stage's, from absolute samples, could differ).
const SIGN_FLOOR: f64 = 1e-12;

/// Per primitive, a lower bound on its traversal time (see the module
/// docs), split into its first sample interval (per predecessor) and the
/// rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Arrivals {
    count: usize,
    /// Seconds for the sample intervals after the first, per primitive.
    body: Vec<f64>,
    /// Seconds for the first sample interval, `[prev * count + p]`.
    after: Vec<f64>,
    /// Seconds for the first sample interval at the path's start, per
    /// primitive.
    start: Vec<f64>,
}

/// Per-joint data of one primitive.
struct Shape {
    /// Library joints.
    width: usize,
    /// Sample intervals, m.
    intervals: usize,
    /// Secants `[interval][joint]`.
    secants: Vec<f64>,
}

impl Shape {
    fn of(motions: &Motions, p: usize) -> Self {
        let width = motions.joints.len();
        let deltas = motions.deltas(p);
        let intervals = motions.steps;
        let mut secants = Vec::with_capacity(intervals * width);
        for i in 0..intervals {
            for j in 0..width {
                let after = deltas[i * width + j];
                let before = if i == 0 {
                    0.0
                } else {
                    deltas[(i - 1) * width + j]
                };
                secants.push(after - before);
            }
        }
        Self {
            width,
            intervals,
            secants,
        }
    }

    fn secant(&self, i: usize, j: usize) -> f64 {
        self.secants[i * self.width + j]
    }

    /// The range of the slope at knot `k` (0..=m), joint `j`, given the
    /// first knot's (exact, or a range) when `k = 0`.
    fn slope(&self, k: usize, j: usize, first: [f64; 2]) -> [f64; 2] {
        if k == 0 {
            first
        } else if k < self.intervals {
            let s = interior_slope(self.secant(k - 1, j), self.secant(k, j));
            [s, s]
        } else {
            range(self.secant(k - 1, j))
        }
    }
}

/// The slope PCHIP may give at a knot whose one known secant is `secant`:
/// between 0 and three times it.
fn range(secant: f64) -> [f64; 2] {
    let far = 3.0 * secant;
    [far.min(0.0), far.max(0.0)]
}

/// Whether the slope between secants `before` and `after` is 0.0 in the
/// timing stage for sure: signs strictly opposite, both clear of rounding.
fn surely_reverses(before: f64, after: f64) -> bool {
    before.abs() > SIGN_FLOOR && after.abs() > SIGN_FLOOR && before.signum() != after.signum()
}

/// The least `|f|` of a function linear in two variables over a box,
/// from its values at the four corners: 0 where they differ in sign.
fn least_abs(corners: [f64; 4]) -> f64 {
    let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if lo <= 0.0 && hi >= 0.0 {
        0.0
    } else {
        lo.abs().min(hi.abs())
    }
}

/// The least `|q'(u)|` on an interval of secant `d` whose end slopes lie
/// in `m0` and `m1`.
fn least_speed(d: f64, m0: [f64; 2], m1: [f64; 2], u: f64) -> f64 {
    let (a, b, c) = (
        6.0 * u * (1.0 - u),
        1.0 - 4.0 * u + 3.0 * u * u,
        3.0 * u * u - 2.0 * u,
    );
    let at = |x: f64, y: f64| d * a + x * b + y * c;
    least_abs([
        at(m0[0], m1[0]),
        at(m0[0], m1[1]),
        at(m0[1], m1[0]),
        at(m0[1], m1[1]),
    ])
}

/// The limits of the library's joints, SI units.
struct JointLimits {
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
}

impl Arrivals {
    /// The bounds of `motions`' primitives under `limits` (one per chain
    /// joint, as the timing stage takes them).
    ///
    /// # Panics
    /// If `limits` has fewer joints than the chain joints `motions` moves.
    #[must_use]
    pub fn new(motions: &Motions, limits: &Limits) -> Self {
        let joints = JointLimits {
            velocity: motions
                .joints
                .iter()
                .map(|&j| limits.velocity()[j])
                .collect(),
            acceleration: motions
                .joints
                .iter()
                .map(|&j| limits.acceleration()[j])
                .collect(),
        };
        let count = motions.len();
        let shapes: Vec<Shape> = (0..count).map(|p| Shape::of(motions, p)).collect();
        let mut body = Vec::with_capacity(count);
        let mut start = Vec::with_capacity(count);
        let mut after = vec![0.0; count * count];
        let mut firsts = vec![[0.0; 2]; shapes.first().map_or(0, |s| s.width)];
        for (p, shape) in shapes.iter().enumerate() {
            body.push(bound(
                shape,
                &joints,
                &firsts,
                false,
                1..shape.intervals,
                &[],
            ));
            // At the path's start: the end condition, exact when the
            // primitive has two intervals or more.
            for (j, f) in firsts.iter_mut().enumerate() {
                *f = if shape.intervals >= 2 {
                    let s = end_slope(shape.secant(0, j), shape.secant(1, j));
                    [s, s]
                } else {
                    range(shape.secant(0, j))
                };
            }
            start.push(bound(shape, &joints, &firsts, true, 0..1, &[]));
            for (q, previous) in shapes.iter().enumerate() {
                let reverses: Vec<bool> = (0..shape.width)
                    .map(|j| {
                        surely_reverses(
                            previous.secant(previous.intervals - 1, j),
                            shape.secant(0, j),
                        )
                    })
                    .collect();
                for (j, f) in firsts.iter_mut().enumerate() {
                    let s = interior_slope(
                        previous.secant(previous.intervals - 1, j),
                        shape.secant(0, j),
                    );
                    *f = if reverses[j] { [0.0, 0.0] } else { [s, s] };
                }
                after[q * count + p] = bound(shape, &joints, &firsts, false, 0..1, &reverses);
            }
        }
        Self {
            count,
            body,
            after,
            start,
        }
    }

    /// The bound, seconds, of primitive `p` after primitive `previous`
    /// (`None` at the path's start).
    #[must_use]
    pub fn of(&self, previous: Option<usize>, p: usize) -> f64 {
        self.body[p]
            + match previous {
                None => self.start[p],
                Some(q) => self.after[q * self.count + p],
            }
    }

    /// The bound of a whole sequence from the path's start, seconds.
    #[must_use]
    pub fn of_sequence(&self, sequence: &[usize]) -> f64 {
        let mut previous = None;
        let mut total = 0.0;
        for &p in sequence {
            total += self.of(previous, p);
            previous = Some(p);
        }
        total
    }
}

/// Σ over the steps of the sample intervals `intervals` of
/// `2Δ / (c_g + c_{g+1})` (see the module docs), at the path's start when
/// `start`. `reverses[j]`: joint j's slope at knot 0 is 0.0 for sure.
fn bound(
    shape: &Shape,
    joints: &JointLimits,
    firsts: &[[f64; 2]],
    start: bool,
    intervals: std::ops::Range<usize>,
    reverses: &[bool],
) -> f64 {
    let m = STEPS_PER_SEGMENT;
    let delta = 1.0 / m as f64;
    // c at grid point `g` of interval `i` (`sub` 0..=m).
    let ceiling = |i: usize, sub: usize| -> f64 {
        // A knot between two intervals: the right one's (its acceleration
        // bound included).
        let (i, sub) = if sub == m && i + 1 < shape.intervals {
            (i + 1, 0)
        } else {
            (i, sub)
        };
        let u = sub as f64 / m as f64;
        let mut c = f64::INFINITY;
        for (j, &first) in firsts.iter().enumerate().take(shape.width) {
            let d = shape.secant(i, j);
            let m0 = shape.slope(i, j, first);
            let m1 = shape.slope(i + 1, j, first);
            let speed = (least_speed(d, m0, m1, u) - ROUNDING).max(0.0);
            if speed > 0.0 {
                c = c.min(joints.velocity[j] / speed);
            }
            if sub == 0 {
                // A joint whose slope is 0.0 here: the acceleration holds
                // x alone, |q''(0⁺)| x ≤ a.
                let zero = if i == 0 {
                    reverses.get(j).copied().unwrap_or(false)
                } else {
                    surely_reverses(shape.secant(i - 1, j), d)
                };
                if zero {
                    // q''(0) = 2 (3d − 2 m0 − m1) with m0 = 0.
                    let curve = least_abs([
                        2.0 * (3.0 * d - m1[0]),
                        2.0 * (3.0 * d - m1[1]),
                        2.0 * (3.0 * d - m1[0]),
                        2.0 * (3.0 * d - m1[1]),
                    ]) - ROUNDING;
                    if curve > 0.0 {
                        c = c.min((joints.acceleration[j] / curve).sqrt());
                    }
                }
            }
            if start && i == 0 && sub == 1 {
                // From rest: x_1 ≤ 2Δ a / |q'(0)|.
                let slope = (m0[0].abs().min(m0[1].abs()) - ROUNDING).max(0.0);
                if m0[0].signum() == m0[1].signum() && slope > 0.0 {
                    c = c.min((2.0 * delta * joints.acceleration[j] / slope).sqrt());
                }
            }
        }
        if start && i == 0 && sub == 0 {
            c = 0.0;
        }
        c
    };
    let mut total = 0.0;
    for i in intervals {
        let mut previous = ceiling(i, 0);
        for sub in 1..=m {
            let next = ceiling(i, sub);
            let sum = previous + next;
            if sum.is_finite() && sum > 0.0 {
                total += 2.0 * delta / sum;
            }
            previous = next;
        }
    }
    total
}
