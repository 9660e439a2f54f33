//! Time scaling of a [`Path`] on a grid in `s`: the reachability analysis
//! of TOPP-RA, then a forward pass that follows a speed ceiling.
//!
//! The grid has `M` steps per path segment, `s_g = g / M`. The unknowns
//! are `x_g = ṡ²` at each grid point and a constant `u_g = s̈` on each
//! step, so `x_{g+1} = x_g + 2 Δ u_g`. Joint `j` then moves at
//! `q'(s) ṡ` and accelerates at `q''(s) ṡ² + q'(s) s̈`; both limits are
//! imposed at the start, middle and end of every step (`ṡ²` is linear in
//! `s` within a step), which makes each step's feasible
//! `(x_g, u_g)` a convex polygon. The backward pass computes, for every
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

/// One constraint `α x + β u ≤ γ` of a step.
#[derive(Debug, Clone, Copy)]
struct Row {
    alpha: f64,
    beta: f64,
    gamma: f64,
}

impl Row {
    /// The bound on `u` at `x` (`β ≠ 0`).
    fn u_at(self, x: f64) -> f64 {
        (self.gamma - self.alpha * x) / self.beta
    }
}

/// The constraints of every step, and the controllable sets.
#[derive(Debug, Clone)]
pub struct Grid {
    delta: f64,
    rows: Vec<Row>,
    offsets: Vec<usize>,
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
    lo_row: Row,
    hi_row: Row,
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
        let mut rows = Vec::with_capacity(steps * 4 * path.dof());
        let mut offsets = Vec::with_capacity(steps + 1);
        let mut x_cap = vec![X_MAX; steps];
        for (g, cap) in x_cap.iter_mut().enumerate() {
            offsets.push(rows.len());
            let (segment, sub) = (g / m, g % m);
            let (u0, u1) = (sub as f64 / m as f64, (sub + 1) as f64 / m as f64);
            let um = 0.5 * (u0 + u1);
            for j in 0..path.dof() {
                let (start, end) = (path.jet(segment, u0, j), path.jet(segment, u1, j));
                let mid = path.jet(segment, um, j);
                let (v, a) = (velocity[j], acceleration[j]);
                let mut push = |alpha: f64, beta: f64, gamma: f64| {
                    if beta == 0.0 {
                        if alpha > 0.0 {
                            *cap = cap.min(gamma / alpha);
                        }
                    } else {
                        rows.push(Row { alpha, beta, gamma });
                    }
                };
                // At fraction f of the step, x(f) = x + 2 f Δ u.
                let points = [(0.0, start), (0.5, mid), (1.0, end)];
                for (f, jet) in points {
                    let reach = 2.0 * f * delta;
                    if v.is_finite() {
                        let w = jet.dq * jet.dq;
                        push(w, reach * w, v * v);
                    }
                    let (alpha, beta) = (jet.ddq, reach * jet.ddq + jet.dq);
                    for sign in [1.0, -1.0] {
                        push(sign * alpha, sign * beta, a);
                    }
                }
            }
        }
        offsets.push(rows.len());
        let mut grid = Self {
            delta,
            rows,
            offsets,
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
    /// must land in `[0, k_next]`.
    fn window(&self, g: usize, x: f64, k_next: f64) -> Window {
        let two_delta = 2.0 * self.delta;
        let floor = Row {
            alpha: -1.0,
            beta: -two_delta,
            gamma: 0.0,
        };
        let ceiling = Row {
            alpha: 1.0,
            beta: two_delta,
            gamma: k_next,
        };
        let mut w = Window {
            lo: floor.u_at(x),
            hi: ceiling.u_at(x),
            lo_row: floor,
            hi_row: ceiling,
        };
        for &row in &self.rows[self.offsets[g]..self.offsets[g + 1]] {
            let u = row.u_at(x);
            if row.beta > 0.0 {
                if u < w.hi {
                    w.hi = u;
                    w.hi_row = row;
                }
            } else if u > w.lo {
                w.lo = u;
                w.lo_row = row;
            }
        }
        w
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
            let (h, l) = (w.hi_row, w.lo_row);
            let slope = h.alpha / h.beta - l.alpha / l.beta;
            let root = (h.gamma / h.beta - l.gamma / l.beta) / slope;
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
        let w = self.window(g, x, k_next);
        let two_delta = 2.0 * self.delta;
        let fastest = x + two_delta * w.hi;
        let slowest = (x + two_delta * w.lo).max(0.0);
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

    /// The largest `k` over grid points `from..=to`: a ceiling at or above
    /// it never binds.
    pub fn k_max(&self, from: usize, to: usize) -> f64 {
        self.k[from..=to].iter().copied().fold(0.0, f64::max)
    }
}
