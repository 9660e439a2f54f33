//! Time scaling of a [`Path`] on a grid in `s`: the reachability analysis
//! of TOPP-RA, then a forward pass that follows a speed ceiling.
//!
//! The grid has `M` steps per path segment, `s_g = g / M`. The unknowns
//! are `x_g = ṡ²` at each grid point and a constant `u_g = s̈` on each
//! step, so `x_{g+1} = x_g + 2 Δ u_g`. Joint `j` then moves at
//! `q'(s) ṡ` and accelerates at `q''(s) ṡ² + q'(s) s̈`; the acceleration
//! limit is imposed at the start, middle and end of every step and the
//! speed limit at both ends (`ṡ²` is linear in `s` within a step), which
//! makes each step's feasible `(x_g, u_g)` a convex polygon. The backward pass computes, for every
//! grid point, the largest `x` from which the rest of the path can still
//! be followed and stopped at its end (the controllable set `[0, k_g]`);
//! `max_x` finds it exactly by Newton's method on the concave,
//! piecewise-linear width of the admissible `u` interval. The forward
//! pass accelerates as hard as the limits and `k` allow, up to a ceiling
//! `ṡ² ≤ C`, and brakes as hard as needed when it enters above it: every
//! step stays admissible whatever `C`, and `C` slows a stretch of path
//! down to the duration the reference asks for.

use super::path::Path;

/// Grid steps per path segment. Each step is constrained at its start,
/// middle and end. Measured over 300 random primitive paths (the property
/// tests' generator), the finite-difference acceleration exceeded its
/// limit by at most 1 % before verification with this grid; with 4 steps
/// constrained at their ends only it was 10 %, with 8 such steps 0.8 %.
pub const STEPS_PER_SEGMENT: usize = 4;

/// Largest `ṡ²` considered, (samples/s)²: where no limit binds (a
/// stretch of path that does not move) the path is crossed at 10⁶
/// samples per second.
const X_MAX: f64 = 1e12;

/// A bound `u ≤ g − a x` (upper) or `u ≥ g − a x` (lower) of a step: a
/// constraint `α x + β u ≤ γ` divided by `β`, once, so that the passes
/// need no division.
#[derive(Debug, Clone, Copy)]
struct Line {
    a: f64,
    g: f64,
}

impl Line {
    /// The bound on `u` at `x`.
    #[inline]
    fn u_at(self, x: f64) -> f64 {
        self.g - self.a * x
    }
}

/// The constraints of every step, and the controllable sets.
#[derive(Debug, Clone)]
pub struct Grid {
    delta: f64,
    /// Per step, the bounds above `u` (`β > 0`) and below it (`β < 0`).
    upper: Vec<Line>,
    upper_at: Vec<usize>,
    lower: Vec<Line>,
    lower_at: Vec<usize>,
    /// Bound on `x_g` from the constraints without `u` (velocity at the
    /// step's start, acceleration where the path does not move).
    x_cap: Vec<f64>,
    /// Upper ends of the controllable sets, one per grid point.
    k: Vec<f64>,
}

/// The admissible `u` at `x`, with the lines that bound it.
#[derive(Debug, Clone, Copy)]
struct Window {
    lo: f64,
    hi: f64,
    lo_line: Line,
    hi_line: Line,
}

impl Grid {
    /// The grid of `path` under `velocity` (rad/s, may be infinite) and
    /// `acceleration` (rad/s², finite) per joint; `ṡ` is in samples per
    /// second, so the limits apply as they are. `stops` lists grid points
    /// where the motion must come to rest (besides the end).
    pub fn new(path: &Path, velocity: &[f64], acceleration: &[f64], stops: &[usize]) -> Self {
        let m = STEPS_PER_SEGMENT;
        let steps = (path.len() - 1) * m;
        let delta = 1.0 / m as f64;
        let mut upper = Vec::with_capacity(steps * 4 * path.dof());
        let mut lower = Vec::with_capacity(steps * 4 * path.dof());
        let mut upper_at = Vec::with_capacity(steps + 1);
        let mut lower_at = Vec::with_capacity(steps + 1);
        let mut x_cap = vec![X_MAX; steps];
        let (mut step_upper, mut step_lower) = (Vec::new(), Vec::new());
        for (g, cap) in x_cap.iter_mut().enumerate() {
            upper_at.push(upper.len());
            lower_at.push(lower.len());
            step_upper.clear();
            step_lower.clear();
            let (segment, sub) = (g / m, g % m);
            let (u0, u1) = (sub as f64 / m as f64, (sub + 1) as f64 / m as f64);
            let um = 0.5 * (u0 + u1);
            for j in (0..path.dof()).filter(|&j| path.moves(j)) {
                let (start, end) = (path.jet(segment, u0, j), path.jet(segment, u1, j));
                let mid = path.jet(segment, um, j);
                let (v, a) = (velocity[j], acceleration[j]);
                // At fraction f of the step, x(f) = x + 2 f Δ u.
                let points = [(0.0, start, true), (0.5, mid, false), (1.0, end, true)];
                for (f, jet, at_an_end) in points {
                    let reach = 2.0 * f * delta;
                    // Speed at the ends only: between them it exceeds its
                    // limit by far less than the planning margin on speed.
                    // w (x + 2fΔu) ≤ v²: at f = 0 a bound on x alone.
                    let w = jet.dq * jet.dq;
                    if v.is_finite() && at_an_end && w > 0.0 {
                        if reach == 0.0 {
                            *cap = cap.min(v * v / w);
                        } else {
                            let inv = 1.0 / reach;
                            step_upper.push(Line {
                                a: inv,
                                g: v * v / w * inv,
                            });
                        }
                    }
                    // |α x + β u| ≤ a: one division for the pair.
                    let (alpha, beta) = (jet.ddq, reach * jet.ddq + jet.dq);
                    if beta == 0.0 {
                        if alpha != 0.0 {
                            *cap = cap.min(a / alpha.abs());
                        }
                    } else {
                        let inv = 1.0 / beta;
                        // Either sign of β: a/|β| − (α/β) x above u, and
                        // −a/|β| − (α/β) x below it.
                        let (slope, reach_u) = (alpha * inv, a * inv.abs());
                        step_upper.push(Line {
                            a: slope,
                            g: reach_u,
                        });
                        step_lower.push(Line {
                            a: slope,
                            g: -reach_u,
                        });
                    }
                }
            }
            // Only the lines that bound u somewhere in [0, x_cap] matter.
            envelope(&step_upper, *cap, 1.0, &mut upper);
            envelope(&step_lower, *cap, -1.0, &mut lower);
        }
        upper_at.push(upper.len());
        lower_at.push(lower.len());
        let mut grid = Self {
            delta,
            upper,
            upper_at,
            lower,
            lower_at,
            x_cap,
            k: vec![0.0; steps + 1],
        };
        grid.controllable(stops);
        grid
    }

    /// Grid steps.
    pub fn steps(&self) -> usize {
        self.x_cap.len()
    }

    /// The admissible `u` of step `g` from `x`, given that the next point
    /// must land in `[0, k_next]`, with the lines that bound it.
    fn window(&self, g: usize, x: f64, k_next: f64) -> Window {
        let two_delta = 2.0 * self.delta;
        // x + 2Δu ≥ 0 and x + 2Δu ≤ k_next.
        let floor = Line {
            a: 1.0 / two_delta,
            g: 0.0,
        };
        let ceiling = Line {
            a: 1.0 / two_delta,
            g: k_next / two_delta,
        };
        let mut w = Window {
            lo: floor.u_at(x),
            hi: ceiling.u_at(x),
            lo_line: floor,
            hi_line: ceiling,
        };
        for &line in &self.upper[self.upper_at[g]..self.upper_at[g + 1]] {
            let u = line.u_at(x);
            if u < w.hi {
                w.hi = u;
                w.hi_line = line;
            }
        }
        for &line in &self.lower[self.lower_at[g]..self.lower_at[g + 1]] {
            let u = line.u_at(x);
            if u > w.lo {
                w.lo = u;
                w.lo_line = line;
            }
        }
        w
    }

    /// The admissible `u` of step `g` from `x` (the bounds only: the hot
    /// loop of the forward pass).
    #[inline]
    fn bounds(&self, g: usize, x: f64, k_next: f64) -> (f64, f64) {
        let inv = 0.5 / self.delta;
        let hi = self.upper[self.upper_at[g]..self.upper_at[g + 1]]
            .iter()
            .fold((k_next - x) * inv, |m, l| m.min(l.u_at(x)));
        let lo = self.lower[self.lower_at[g]..self.lower_at[g + 1]]
            .iter()
            .fold(-x * inv, |m, l| m.max(l.u_at(x)));
        (lo, hi)
    }

    /// The largest `x` at grid point `g` from which step `g` can land in
    /// `[0, k_next]`. The width `hi(x) − lo(x)` is concave and
    /// piecewise linear, non-negative at 0 (`u = 0` is always admissible
    /// there): Newton's method from the right lands on its root exactly,
    /// each iterate the root of the active pair of lines.
    fn max_x(&self, g: usize, k_next: f64) -> f64 {
        let mut x = self.x_cap[g];
        for _ in 0..64 {
            let w = self.window(g, x, k_next);
            let scale = w.lo.abs().max(w.hi.abs()).max(1.0);
            if w.hi - w.lo >= -1e-12 * scale {
                return x;
            }
            // hi − lo = (h.g − l.g) − (h.a − l.a) x.
            let (h, l) = (w.hi_line, w.lo_line);
            let slope = h.a - l.a;
            let root = (h.g - l.g) / slope;
            if !(slope > 0.0 && root < x) {
                break;
            }
            x = root.max(0.0);
        }
        // Not reached on a well-formed grid; stay safe rather than fast.
        self.bisect_x(g, k_next, x)
    }

    fn bisect_x(&self, g: usize, k_next: f64, above: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, above);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let w = self.window(g, mid, k_next);
            if w.hi >= w.lo {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// The backward pass: `k_g` for every grid point, 0 at the end and at
    /// `stops`.
    fn controllable(&mut self, stops: &[usize]) {
        let steps = self.steps();
        let mut rest = vec![false; steps + 1];
        for &g in stops {
            rest[g.min(steps)] = true;
        }
        self.k[steps] = 0.0;
        for g in (0..steps).rev() {
            self.k[g] = if rest[g] {
                0.0
            } else {
                self.max_x(g, self.k[g + 1])
            };
        }
    }

    /// One forward step from `x` at grid point `g` under the ceiling `c`:
    /// the next `x`.
    pub fn advance(&self, g: usize, x: f64, c: f64) -> f64 {
        let k_next = self.k[g + 1];
        let (lo, hi) = self.bounds(g, x, k_next);
        let two_delta = 2.0 * self.delta;
        let fastest = x + two_delta * hi;
        let slowest = (x + two_delta * lo).max(0.0);
        fastest.min(c).max(slowest).min(k_next).max(0.0)
    }

    /// Seconds to cross step `g` from `x` to `next` (constant `s̈`).
    pub fn step_time(&self, x: f64, next: f64) -> f64 {
        2.0 * self.delta / (x.sqrt() + next.sqrt())
    }

    /// The grid spacing in `s`.
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// Runs the forward pass over steps `from..to` from `x` under the
    /// ceiling `c`: the duration, and each grid point's `x` into `xs`
    /// (`xs[0]` is `x`) when given. An infinite duration means the motion
    /// stalled (never on a grid whose stops are only where it must rest).
    pub fn forward(
        &self,
        from: usize,
        to: usize,
        x: f64,
        c: f64,
        mut xs: Option<&mut Vec<f64>>,
    ) -> f64 {
        let mut x = x;
        let mut total = 0.0;
        if let Some(xs) = xs.as_deref_mut() {
            xs.clear();
            xs.push(x);
        }
        for g in from..to {
            let next = self.advance(g, x, c);
            total += self.step_time(x, next);
            x = next;
            if let Some(xs) = xs.as_deref_mut() {
                xs.push(x);
            }
        }
        total
    }

    /// The largest `x` of the unbounded forward pass over `from..to` from
    /// `x`: a ceiling at or above it never binds, and just below it does.
    pub fn peak(&self, from: usize, to: usize, x: f64) -> f64 {
        let (mut x, mut top) = (x, x);
        for g in from..to {
            x = self.advance(g, x, f64::INFINITY);
            top = top.max(x);
        }
        top
    }
}

/// Appends to `kept` the lines of `lines` that are the tightest bound
/// somewhere on `[0, x_max]`: the lowest for `side = 1` (upper bounds on
/// `u`), the highest for `side = −1`. The passes then evaluate a few lines
/// per step instead of all of them, with the same result.
fn envelope(lines: &[Line], x_max: f64, side: f64, kept: &mut Vec<Line>) {
    // In the upper-bound orientation: the minimum of g − a x.
    let oriented = |l: &Line| (side * l.g, side * l.a);
    // One pass: the tightest line at 0 (ties: the one falling faster) and
    // the tightest value at x_max.
    let (mut current, mut at_zero, mut slope, mut at_end) =
        (usize::MAX, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
    for (i, l) in lines.iter().enumerate() {
        let (g, a) = oriented(l);
        if g < at_zero || (g.total_cmp(&at_zero).is_eq() && a > slope) {
            (current, at_zero, slope) = (i, g, a);
        }
        at_end = at_end.min(g - a * x_max);
    }
    if current == usize::MAX {
        return;
    }
    // Usually the line tightest at 0 is tightest at x_max too, hence on
    // the whole interval (the envelope is concave).
    if at_zero - slope * x_max <= at_end {
        kept.push(lines[current]);
        return;
    }
    let mut x = 0.0;
    for _ in 0..lines.len() {
        kept.push(lines[current]);
        let (g0, a0) = oriented(&lines[current]);
        // The next line to take over: the first crossing to the right, by
        // a line that falls faster.
        let mut next: Option<(f64, usize)> = None;
        for (j, l) in lines.iter().enumerate() {
            let (g, a) = oriented(l);
            if a <= a0 {
                continue;
            }
            let cross = ((g - g0) / (a - a0)).max(x);
            let better = next.is_none_or(|(c, k)| {
                cross < c || (cross.total_cmp(&c).is_eq() && a > oriented(&lines[k]).1)
            });
            if better {
                next = Some((cross, j));
            }
        }
        match next {
            Some((cross, j)) if cross < x_max => {
                x = cross;
                current = j;
            }
            _ => return,
        }
    }
}
