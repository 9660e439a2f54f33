//! Stage 5: timing the found path under velocity and acceleration limits,
//! on the reference's clock.
//!
//! The features depend only on the configurations a sequence visits, not
//! on when. So the search works on the path (the concatenated samples of
//! its primitives, on the robot's own clock) and this stage re-times that
//! path: every sample is passed, the features are those the search
//! measured, and the motion becomes one a position-controlled arm can
//! follow.
//!
//! ## Algorithm
//! 1. **Path** ([`Path`]): each joint through the samples by a monotone
//!    cubic Hermite spline (PCHIP) in the sample index `s`: C¹, through
//!    every sample, never outside two neighbouring samples (so within the
//!    joint limits wherever the samples are). At a junction between
//!    primitives the direction changes within a sample; the path turns
//!    there, and the time scaling slows as far as the acceleration limit
//!    requires for that turn (the path is followed, not cut).
//! 2. **Limits.** `|q'(s) ṡ| ≤ v_j` and `|q''(s) ṡ² + q'(s) s̈| ≤ a_j`,
//!    the acceleration imposed at the start, middle and end and the speed
//!    at both ends of every step of a grid with four steps per sample, as
//!    in TOPP-RA: the backward pass computes the controllable
//!    sets, the largest `ṡ` from which the rest of the path can be
//!    followed and stopped at its end.
//! 3. **Aligned to the reference.** Point k's arrival sample (the end of
//!    its primitives) must be reached at `t_k`, rounded to the output
//!    clock. Between two arrivals the forward pass accelerates as hard as
//!    allowed up to a ceiling on `ṡ`, braking as hard as needed when above
//!    it; the ceiling is found by a safeguarded secant search so that the
//!    stretch takes exactly the reference's time. A stretch the limits
//!    cannot cross in time is crossed as fast as they allow, and the point
//!    is late by the difference; an early robot is slowed, never made to
//!    wait with a jump. A point that adds no primitive is a rest: the arm
//!    stops at the previous arrival and waits there.
//!
//!    **Feasibility condition** (when every point is on time, within one
//!    output sample): for each point, the time-optimal traversal of its
//!    stretch, starting when and as fast as the previous point left it,
//!    fits within `t_k − t_{k−1}`, and the stretch is long enough to shed
//!    its entry speed if it must be slower.
//! 4. **Output** on a fixed clock, rows at exactly `r / rate`: positions,
//!    velocities `q' ṡ` and accelerations `q'' ṡ² + q' s̈` from the
//!    spline, in SI units. At an arrival row the position is the arrival
//!    sample itself, bit for bit.
//! 5. **Verified.** The written positions are differentiated at the
//!    output rate, and the written velocities and accelerations (the
//!    spline's values at the rows) are read as they are; a joint whose
//!    speed or acceleration by either measure exceeds its limit (the
//!    constraints hold at the grid points, not strictly between them: the
//!    acceleration is quadratic in `s` within a step, and where the path
//!    turns sharply, next to a sample, it bulges past the value at the
//!    step's start, middle and end) is re-planned with its limit lowered
//!    by the excess, so no written column and no difference of the
//!    positions exceeds the limits, whatever the input.
//!
//! Why not Ruckig: it makes time-optimal jerk-limited motions between
//! states, not along a given path, and the features are only those the
//! search measured if the path's every configuration is kept. Why not
//! minimum-jerk blends at the junctions: they cut the corner, and the
//! painted cells would change.
//!
//! ## References
//! - H. Pham, Q.-C. Pham, "A new approach to time-optimal path
//!   parameterization based on reachability analysis", *IEEE T-RO*
//!   34(3), 2018 (TOPP-RA).
//! - F. N. Fritsch, R. E. Carlson, "Monotone piecewise cubic
//!   interpolation", *SIAM J. Numer. Anal.* 17(2), 1980.

mod fastest;
pub mod limits;
mod path;
mod scaling;
#[cfg(test)]
mod tests;

pub use fastest::fastest;
pub use path::{Jet, Path};
// The search's arrival bound uses the very slopes the timing stage does.
pub(crate) use path::{end_slope, interior_slope};
pub use scaling::STEPS_PER_SEGMENT;

use std::sync::atomic::{AtomicBool, Ordering};

use scaling::Grid;

use crate::error::{Error, Field, Result};
use crate::series::TimeSeries;

/// Most rows a timed trajectory may have (a day at 100 Hz is 8.6 M).
pub const MAX_ROWS: usize = 10_000_000;

/// The share of the acceleration limits the first plan uses.
pub const PLANNING_MARGIN: f64 = 0.99;
/// The share of the speed limits the first plan uses.
pub const SPEED_PLANNING_MARGIN: f64 = 0.999;

/// Most verification rounds before the limits are declared unattainable.
const MAX_ROUNDS: usize = 24;

/// Rounds that lower an over-limit joint's planning limit by just its
/// overshoot (and 0.1 %). Past them, each round lowers it by 1 % more
/// than the last: where an arrival snapped to the output clock adds an
/// overshoot that does not shrink with the limit, lowering by the
/// overshoot alone never ends (a proptest case of ten primitives failed
/// all eight rounds). Paths timed within these rounds are unchanged.
const PLAIN_ROUNDS: usize = 8;

/// Velocity and acceleration limits, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
}

impl Limits {
    /// Limits from speeds (rad/s or m/s; infinite for none) and
    /// accelerations (rad/s² or m/s², finite), one per joint.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for lengths that differ, a speed that
    /// is not positive, or an acceleration that is not positive and
    /// finite.
    pub fn new(velocity: Vec<f64>, acceleration: Vec<f64>) -> Result<Self> {
        if velocity.len() != acceleration.len() || velocity.is_empty() {
            return Err(Error::InvalidParameter {
                field: Field::Acceleration,
                message: format!(
                    "{} acceleration limits for {} joints; give one per joint",
                    acceleration.len(),
                    velocity.len()
                ),
            });
        }
        if let Some(v) = velocity.iter().find(|v| v.is_nan() || **v <= 0.0) {
            return Err(Error::InvalidParameter {
                field: Field::Velocity,
                message: format!("{v} is not a speed limit; it must be positive"),
            });
        }
        if let Some(a) = acceleration.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
            return Err(Error::InvalidParameter {
                field: Field::Acceleration,
                message: format!(
                    "{a} is not an acceleration limit; it must be positive and finite"
                ),
            });
        }
        Ok(Self {
            velocity,
            acceleration,
        })
    }

    /// Speed limits, per joint.
    #[must_use]
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// Acceleration limits, per joint.
    #[must_use]
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }
}

/// A path sample that must be reached at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// The sample (path index).
    pub sample: usize,
    /// When, seconds from the start.
    pub time_s: f64,
}

/// When a waypoint was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrival {
    /// The waypoint's sample.
    pub sample: usize,
    /// The time asked for, seconds.
    pub target_s: f64,
    /// The time reached, seconds (on the output clock unless the stretch
    /// was too short to slow down).
    pub time_s: f64,
    /// The output row at or nearest that time.
    pub row: usize,
}

impl Arrival {
    /// `time_s − target_s`: positive when late, negative when early.
    #[must_use]
    pub fn lateness_s(&self) -> f64 {
        self.time_s - self.target_s
    }
}

/// A timed joint trajectory on a fixed clock.
#[derive(Debug, Clone, PartialEq)]
pub struct Timed {
    rate_hz: f64,
    dof: usize,
    positions: Vec<f64>,
    velocities: Vec<f64>,
    accelerations: Vec<f64>,
    progress: Vec<f64>,
    arrivals: Vec<Arrival>,
}

impl Timed {
    /// The path parameter `s` of row `r`: where along the samples it is.
    #[must_use]
    pub fn progress(&self, r: usize) -> f64 {
        self.progress[r]
    }

    /// Rows per second.
    #[must_use]
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Number of rows (the first at t = 0).
    #[must_use]
    pub fn len(&self) -> usize {
        self.positions.len() / self.dof
    }

    /// Whether there are none (never).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Time of the last row, seconds.
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        (self.len() - 1) as f64 / self.rate_hz
    }

    /// Positions of row `r`.
    #[must_use]
    pub fn position(&self, r: usize) -> &[f64] {
        &self.positions[r * self.dof..(r + 1) * self.dof]
    }

    /// Velocities of row `r`, from the spline.
    #[must_use]
    pub fn velocity(&self, r: usize) -> &[f64] {
        &self.velocities[r * self.dof..(r + 1) * self.dof]
    }

    /// Accelerations of row `r`, from the spline.
    #[must_use]
    pub fn acceleration(&self, r: usize) -> &[f64] {
        &self.accelerations[r * self.dof..(r + 1) * self.dof]
    }

    /// When each waypoint was reached.
    #[must_use]
    pub fn arrivals(&self) -> &[Arrival] {
        &self.arrivals
    }

    /// Per joint, the largest speed and acceleration measured by finite
    /// differences of the positions at the output rate (what a controller
    /// fed these rows would see).
    #[must_use]
    pub fn measured_peaks(&self) -> (Vec<f64>, Vec<f64>) {
        let mut speed = vec![0.0; self.dof];
        let mut accel = vec![0.0; self.dof];
        peaks(
            &self.positions,
            self.dof,
            self.rate_hz,
            &mut speed,
            &mut accel,
        );
        (speed, accel)
    }

    /// Per joint, the largest speed and acceleration written in the rows
    /// (the spline's `q' ṡ` and `q'' ṡ² + q' s̈`, the `_vel` and `_acc`
    /// columns), in absolute value.
    #[must_use]
    pub fn written_peaks(&self) -> (Vec<f64>, Vec<f64>) {
        let mut speed = vec![0.0_f64; self.dof];
        let mut accel = vec![0.0_f64; self.dof];
        for (v, a) in self
            .velocities
            .chunks_exact(self.dof)
            .zip(self.accelerations.chunks_exact(self.dof))
        {
            for j in 0..self.dof {
                speed[j] = speed[j].max(v[j].abs());
                accel[j] = accel[j].max(a[j].abs());
            }
        }
        (speed, accel)
    }

    /// Per joint, the largest speed and acceleration in the rows by any
    /// measure: the written columns ([`Self::written_peaks`]) and the
    /// differences of the written positions ([`Self::measured_peaks`]).
    /// [`retime`] keeps these within the limits.
    #[must_use]
    pub fn peaks(&self) -> (Vec<f64>, Vec<f64>) {
        let (mut speed, mut accel) = self.measured_peaks();
        let (v, a) = self.written_peaks();
        for j in 0..self.dof {
            speed[j] = speed[j].max(v[j]);
            accel[j] = accel[j].max(a[j]);
        }
        (speed, accel)
    }

    /// The trajectory as a series: `t`, then each joint (rad), each
    /// `<joint>_vel` (rad/s) and each `<joint>_acc` (rad/s²).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] when `names` is not one per joint.
    pub fn to_series(&self, names: &[String]) -> Result<TimeSeries> {
        if names.len() != self.dof {
            return Err(Error::LengthMismatch {
                what: "joint names of a timed trajectory".into(),
                expected: self.dof,
                found: names.len(),
            });
        }
        let columns = names
            .iter()
            .cloned()
            .chain(names.iter().map(|n| format!("{n}_vel")))
            .chain(names.iter().map(|n| format!("{n}_acc")))
            .collect();
        let times = (0..self.len()).map(|r| r as f64 / self.rate_hz).collect();
        let mut values = Vec::with_capacity(self.len() * 3 * self.dof);
        for r in 0..self.len() {
            values.extend_from_slice(self.position(r));
            values.extend_from_slice(self.velocity(r));
            values.extend_from_slice(self.acceleration(r));
        }
        TimeSeries::new("timed trajectory", columns, times, values)
    }
}

/// Raises `speed` and `acceleration` (one per joint) to the largest first
/// and second differences of `positions` (row-major, `dof` per row) at
/// `rate` rows per second.
pub fn peaks(
    positions: &[f64],
    dof: usize,
    rate: f64,
    speed: &mut [f64],
    acceleration: &mut [f64],
) {
    let rows = positions.len() / dof.max(1);
    let row = |r: usize| &positions[r * dof..(r + 1) * dof];
    for r in 1..rows {
        let (a, b) = (row(r - 1), row(r));
        for j in 0..dof {
            speed[j] = speed[j].max(((b[j] - a[j]) * rate).abs());
            if r + 1 < rows {
                let c = row(r + 1)[j];
                acceleration[j] =
                    acceleration[j].max(((c - 2.0 * b[j] + a[j]) * rate * rate).abs());
            }
        }
    }
}

/// Times `path` under `limits`, reaching each waypoint at its time where
/// the limits allow, with rows at exactly `r / rate_hz`. The motion starts
/// and ends at rest; path after the last waypoint is crossed as fast as
/// the limits allow.
///
/// # Errors
/// [`Error::InvalidParameter`] for a rate that is not positive and
/// finite, waypoints out of order or past the path's end, limits for
/// another number of joints, or a trajectory longer than [`MAX_ROWS`].
pub fn retime(path: &Path, limits: &Limits, waypoints: &[Waypoint], rate_hz: f64) -> Result<Timed> {
    retime_unless(path, limits, waypoints, rate_hz, &AtomicBool::new(false))
}

/// Rows sampled between two looks at a stop flag: about a millisecond of
/// work, so that Ctrl-C stops a long timing well within a second.
pub const STOP_CHECK_ROWS: usize = 4096;

/// As [`retime`], unless `stop` is set (Ctrl-C): it is checked before
/// each verification round and every [`STOP_CHECK_ROWS`] rows sampled.
///
/// # Errors
/// As [`retime`]; [`Error::TimingInterrupted`] once `stop` is set.
pub fn retime_unless(
    path: &Path,
    limits: &Limits,
    waypoints: &[Waypoint],
    rate_hz: f64,
    stop: &AtomicBool,
) -> Result<Timed> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::Rate,
            message: format!("{rate_hz} Hz is not a sample rate; it must be positive"),
        });
    }
    if !(1.0 / rate_hz).is_finite() {
        // 5e-324 Hz once wrote the start row alone.
        return Err(Error::InvalidParameter {
            field: Field::Rate,
            message: format!(
                "{rate_hz:e} Hz puts the rows infinitely far apart; a timed trajectory needs its start and its end, so give a rate whose period is finite"
            ),
        });
    }
    if limits.velocity.len() != path.dof() {
        return Err(Error::InvalidParameter {
            field: Field::Acceleration,
            message: format!(
                "limits for {} joints, but the path has {}",
                limits.velocity.len(),
                path.dof()
            ),
        });
    }
    check_waypoints(path, waypoints)?;
    let stops = rests(waypoints);
    // Plan a little below the limits: between constraint points the
    // acceleration exceeded its limit by at most 1 % and the speed by
    // 0.002 % (see `scaling::STEPS_PER_SEGMENT`), so verification rarely
    // re-plans.
    let mut planning = limits.clone();
    for a in &mut planning.acceleration {
        *a *= PLANNING_MARGIN;
    }
    for v in &mut planning.velocity {
        *v *= SPEED_PLANNING_MARGIN;
    }
    let mut shrink = 0.999;
    for round in 0..MAX_ROUNDS {
        if round >= PLAIN_ROUNDS {
            shrink *= 0.99;
        }
        if stop.load(Ordering::Relaxed) {
            return Err(Error::TimingInterrupted);
        }
        let grid = Grid::new(path, &planning.velocity, &planning.acceleration, &stops);
        let timed = sample(path, &grid, waypoints, rate_hz, stop)?;
        // Both the positions' differences and the written columns: the
        // columns are the spline's values at the rows, which lie between
        // the grid's constraint points, where the acceleration (quadratic
        // in `s` within a step) can pass the limit that holds at them.
        let (speed, accel) = timed.peaks();
        let mut within = true;
        for j in 0..path.dof() {
            // 1e-9 relative: what rounding in the positions' last digits
            // gives at these rates, not a tolerance on the limits.
            let over_v = speed[j] / limits.velocity[j];
            let over_a = accel[j] / limits.acceleration[j];
            if over_v > 1.0 + 1e-9 {
                planning.velocity[j] *= shrink / over_v;
                within = false;
            }
            if over_a > 1.0 + 1e-9 {
                planning.acceleration[j] *= shrink / over_a;
                within = false;
            }
        }
        if within {
            return Ok(timed);
        }
    }
    Err(Error::InvalidParameter {
        field: Field::Acceleration,
        message: format!(
            "the path cannot be timed within the limits in {MAX_ROUNDS} rounds of verification"
        ),
    })
}

fn check_waypoints(path: &Path, waypoints: &[Waypoint]) -> Result<()> {
    let last = path.len() - 1;
    let mut previous = Waypoint {
        sample: 0,
        time_s: 0.0,
    };
    for (i, w) in waypoints.iter().enumerate() {
        let problem = if w.sample > last {
            Some(format!(
                "sample {} is past the path's last, {last}",
                w.sample
            ))
        } else if w.sample < previous.sample {
            Some(format!(
                "sample {} comes before the previous one's",
                w.sample
            ))
        } else if !(w.time_s.is_finite() && w.time_s >= previous.time_s) {
            Some(format!(
                "time {} s is not finite and after the previous one's",
                w.time_s
            ))
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(Error::InvalidParameter {
                field: Field::Points,
                message: format!("waypoint {}: {problem}", i + 1),
            });
        }
        previous = *w;
    }
    Ok(())
}

/// Grid points where the arm must rest: a waypoint at the same sample as
/// the one before it (or as the start) waits there.
fn rests(waypoints: &[Waypoint]) -> Vec<usize> {
    let mut previous = 0;
    let mut stops = Vec::new();
    for w in waypoints {
        if w.sample == previous {
            stops.push(w.sample * STEPS_PER_SEGMENT);
        }
        previous = w.sample;
    }
    stops
}

/// The schedule: when each grid point is entered and left, and `ṡ²` there.
struct Schedule {
    xs: Vec<f64>,
    enter: Vec<f64>,
    leave: Vec<f64>,
    arrivals: Vec<Arrival>,
}

/// Fits each stretch between waypoints to its time.
fn schedule(grid: &Grid, waypoints: &[Waypoint], rate: f64) -> Result<Schedule> {
    let steps = grid.steps();
    let mut xs = vec![0.0; steps + 1];
    let mut enter = vec![0.0; steps + 1];
    let mut leave = vec![0.0; steps + 1];
    let mut arrivals = Vec::with_capacity(waypoints.len());
    let (mut g, mut clock) = (0, 0.0_f64);
    let mut buffer = Vec::new();
    let end = Waypoint {
        sample: steps / STEPS_PER_SEGMENT,
        time_s: 0.0,
    };
    let last_is_end = waypoints.last().is_some_and(|w| w.sample == end.sample);
    let all = waypoints
        .iter()
        .copied()
        .chain((!last_is_end).then_some(end));
    for (i, w) in all.enumerate() {
        let b = w.sample * STEPS_PER_SEGMENT;
        let wanted = (w.time_s * rate).round() / rate;
        let arrive = if b == g {
            // A rest (the arm is stopped here): wait for the time.
            let arrive = clock.max(wanted);
            leave[g] = arrive;
            arrive
        } else {
            let x = xs[g];
            let fastest = grid.forward(g, b, x, f64::INFINITY, None);
            let earliest = clock + fastest;
            let target = if wanted > earliest {
                wanted
            } else {
                (earliest * rate - 1e-9).ceil() / rate
            };
            let mut target = target;
            let mut t = clock;
            // The stretch's duration is not continuous in the ceiling
            // everywhere (where lowered limits make a step's speed switch
            // constraints), so the fit can miss a tick; the next ticks
            // after it are tried, so that the arrival stays on the clock.
            for _ in 0..MAX_TICK_TRIES {
                let (ceiling, _) = fit(grid, g, b, x, target - clock);
                grid.forward(g, b, x, ceiling, Some(&mut buffer));
                t = clock;
                for (k, pair) in buffer.windows(2).enumerate() {
                    t += grid.step_time(pair[0], pair[1]);
                    let at = g + k + 1;
                    xs[at] = pair[1];
                    enter[at] = t;
                    leave[at] = t;
                }
                if !t.is_finite() || (t - target).abs() <= 1e-9 * target.max(1.0) {
                    break;
                }
                target = ((t * rate - 1e-9).ceil() / rate).max(target + 1.0 / rate);
            }
            if !t.is_finite() {
                return Err(Error::InvalidParameter {
                    field: Field::Acceleration,
                    message: format!(
                        "the motion stalls before sample {}: no admissible speed",
                        w.sample
                    ),
                });
            }
            // Within 1e-9 of the time asked for (the fit stops at 1e-10):
            // land it on the clock.
            let arrive = if (t - target).abs() <= 1e-9 * target.max(1.0) {
                target
            } else {
                t
            };
            enter[b] = arrive;
            leave[b] = arrive;
            arrive
        };
        if i < waypoints.len() {
            arrivals.push(Arrival {
                sample: w.sample,
                target_s: w.time_s,
                time_s: arrive,
                row: (arrive * rate).round() as usize,
            });
        }
        g = b;
        clock = arrive;
        if (clock * rate).ceil() > MAX_ROWS as f64 {
            return Err(too_long(rate));
        }
    }
    Ok(Schedule {
        xs,
        enter,
        leave,
        arrivals,
    })
}

fn too_long(rate: f64) -> Error {
    Error::InvalidParameter {
        field: Field::Rate,
        message: format!(
            "the timed trajectory would have more than {MAX_ROWS} rows at {rate} Hz; \
             use a lower rate"
        ),
    }
}

/// The ceiling under which the forward pass over `from..to` from `x` takes
/// `duration`, and the duration it takes; the fastest if `duration` is
/// shorter, the slowest tried if it is longer than the limits allow.
fn fit(grid: &Grid, from: usize, to: usize, x: f64, duration: f64) -> (f64, f64) {
    let fastest = grid.forward(from, to, x, f64::INFINITY, None);
    if duration <= fastest * (1.0 + 1e-13) {
        return (f64::INFINITY, fastest);
    }
    let top = grid.peak(from, to, x);
    // f(y) = ln D(e^y) − ln duration: positive when too slow, negative at
    // the unbounded peak. Brent's method on the bracket [top − 60, top].
    let goal = duration.ln();
    let f = |y: f64| {
        let d = grid.forward(from, to, x, y.exp(), None);
        (d.ln() - goal, d)
    };
    let (mut b, mut fb, mut db) = (top.ln(), fastest.ln() - goal, fastest);
    // Most stretches slow by less than half (a ceiling of e⁻² on ṡ²); the
    // rest are bracketed down to e⁻⁶⁰.
    let mut a = b - 2.0;
    let (mut fa, mut da) = f(a);
    if fa <= 0.0 {
        a = b - 60.0;
        (fa, da) = f(a);
        if fa <= 0.0 {
            return (a.exp(), da);
        }
    }
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
        db = da;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = c;
    let mut bisected = true;
    for _ in 0..200 {
        if fb.abs() <= 1e-10 || (b - a).abs() <= 1e-15 * b.abs().max(1.0) {
            break;
        }
        let distinct = |p: f64, q: f64| p.total_cmp(&q).is_ne();
        let mut y = if distinct(fa, fc) && distinct(fb, fc) {
            // Inverse quadratic interpolation.
            a * fb * fc / ((fa - fb) * (fa - fc))
                + b * fa * fc / ((fb - fa) * (fb - fc))
                + c * fa * fb / ((fc - fa) * (fc - fb))
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        let quarter = (3.0 * a + b) / 4.0;
        let outside = !((y > quarter.min(b)) && (y < quarter.max(b)));
        let slow = if bisected {
            (y - b).abs() >= (b - c).abs() / 2.0
        } else {
            (y - b).abs() >= (c - d).abs() / 2.0
        };
        bisected = outside || slow || !y.is_finite();
        if bisected {
            y = 0.5 * (a + b);
        }
        let (fy, dy) = f(y);
        d = c;
        (c, fc) = (b, fb);
        if fa * fy < 0.0 {
            (b, fb, db) = (y, fy, dy);
        } else {
            (a, fa) = (y, fy);
        }
        if fa.abs() < fb.abs() {
            // Keep b the better end; its duration is recomputed lazily.
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
            db = (fb + goal).exp();
        }
    }
    (b.exp(), db)
}

/// How many output ticks [`schedule`] tries for an arrival its fit misses.
const MAX_TICK_TRIES: usize = 4;

/// Samples the scheduled path at the output clock.
fn sample(
    path: &Path,
    grid: &Grid,
    waypoints: &[Waypoint],
    rate: f64,
    stop: &AtomicBool,
) -> Result<Timed> {
    let plan = schedule(grid, waypoints, rate)?;
    let steps = grid.steps();
    let end = plan.leave[steps];
    let rows = (end * rate - 1e-9).ceil().max(0.0) as usize + 1;
    if rows > MAX_ROWS {
        return Err(too_long(rate));
    }
    if rows < 2 && end > 0.0 {
        // 5e-324 Hz once wrote the start row alone.
        return Err(Error::InvalidParameter {
            field: Field::Rate,
            message: format!(
                "{rate} Hz gives a {end:.3} s motion one row; a timed trajectory needs its start and its end, so give at least {:.3e} Hz",
                1.0 / end
            ),
        });
    }
    let dof = path.dof();
    let mut positions = Vec::with_capacity(rows * dof);
    let mut velocities = Vec::with_capacity(rows * dof);
    let mut accelerations = Vec::with_capacity(rows * dof);
    let mut progress = Vec::with_capacity(rows);
    let delta = grid.delta();
    let mut g = 0;
    for r in 0..rows {
        if r % STOP_CHECK_ROWS == 0 && stop.load(Ordering::Relaxed) {
            return Err(Error::TimingInterrupted);
        }
        let t = r as f64 / rate;
        while g < steps && t >= plan.enter[g + 1] {
            g += 1;
        }
        // (s, ṡ, s̈) at t.
        let (s, s_dot, s_ddot) = if g == steps || t <= plan.leave[g] {
            let resting = plan.leave[g] > plan.enter[g] || g == steps;
            let x = if resting { 0.0 } else { plan.xs[g] };
            let u = if resting || g == steps {
                0.0
            } else {
                (plan.xs[g + 1] - plan.xs[g]) / (2.0 * delta)
            };
            (g as f64 * delta, x.sqrt(), u)
        } else {
            let (x0, x1) = (plan.xs[g], plan.xs[g + 1]);
            let u = (x1 - x0) / (2.0 * delta);
            let tau = t - plan.leave[g];
            let s = (g as f64 * delta + x0.sqrt() * tau + 0.5 * u * tau * tau)
                .min((g + 1) as f64 * delta);
            (s, x0.sqrt() + u * tau, u)
        };
        progress.push(s);
        let last = path.len() - 1;
        let segment = (s.floor() as usize).min(last.saturating_sub(1));
        let local = s - segment as f64;
        for j in 0..dof {
            let jet = if last == 0 {
                Jet {
                    q: path.sample(0)[j],
                    dq: 0.0,
                    ddq: 0.0,
                }
            } else {
                path.jet(segment, local, j)
            };
            positions.push(jet.q);
            velocities.push(jet.dq * s_dot);
            accelerations.push(jet.ddq * s_dot * s_dot + jet.dq * s_ddot);
        }
    }
    Ok(Timed {
        rate_hz: rate,
        dof,
        positions,
        velocities,
        accelerations,
        progress,
        arrivals: plan.arrivals,
    })
}
