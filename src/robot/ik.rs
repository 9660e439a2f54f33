//! Position-only inverse kinematics by damped least squares, to check that
//! a scene's targets are reachable within the joint limits.
//!
//! Each iteration solves Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e for the position error
//! e, with J the tool point's 3×n Jacobian by central differences, then
//! clamps q to the limits. The step is capped to keep the linearization
//! honest. Several deterministic restarts (the seed, then spread over the
//! limits) guard against local minima near the limits; the closest result
//! wins.
//!
//! [`reach`] is the general form `cgda robot ik` uses: a position and
//! optionally an orientation (the error then has three more rows, the
//! rotation vector of R_target Rᵀ weighted by [`Goal::weight`] metres per
//! radian), restarts drawn from a seed the caller gives, and a report of
//! the joints left at a limit.
//!
//! ## References
//! - S. R. Buss, "Introduction to inverse kinematics with Jacobian
//!   transpose, pseudoinverse and damped least squares methods", 2004.

use nalgebra::{Matrix3, Vector3};

use super::Chain;
use super::kinematics::tool_point;
use crate::rng::Rng;

/// Result of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The configuration, within the joint limits.
    pub q: Vec<f64>,
    /// Distance from the tool point to the target, metres.
    pub error: f64,
}

/// Options of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Damping λ, metres.
    pub damping: f64,
    /// Iterations per start.
    pub iterations: usize,
    /// Starts: the seed first, then pseudo-random ones.
    pub starts: usize,
    /// Stop once the error is below this, metres.
    pub tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            damping: 0.02,
            iterations: 200,
            starts: 8,
            tolerance: 1e-5,
        }
    }
}

fn clamp(chain: &Chain, q: &mut [f64]) {
    for (v, j) in q.iter_mut().zip(chain.joints()) {
        let (lo, hi) = if j.lower().is_finite() {
            (j.lower(), j.upper())
        } else {
            (-10.0, 10.0)
        };
        *v = v.clamp(lo, hi);
    }
}

/// Start `start` of a multi-start descent: the seed first, then the seed
/// with each free joint drawn within its limits (±3.1 rad when it has
/// none); clamped to the limits.
fn start_configuration(
    chain: &Chain,
    seed: &[f64],
    free: &[bool],
    start: usize,
    rng: &mut Rng,
) -> Vec<f64> {
    let mut q = seed.to_vec();
    if start > 0 {
        for ((v, j), f) in q.iter_mut().zip(chain.joints()).zip(free) {
            if *f {
                *v = if j.lower().is_finite() {
                    rng.range(j.lower(), j.upper())
                } else {
                    rng.range(-3.1, 3.1)
                };
            }
        }
    }
    clamp(chain, &mut q);
    q
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Moves the tool point to `target` (metres, world frame) starting from
/// `seed`, within the joint limits, moving only the joints marked in `free`
/// (all of them for `None`); returns the closest configuration found.
///
/// # Panics
/// If `seed` or `free` differ in length from the chain's joints.
#[must_use]
pub fn solve(
    chain: &Chain,
    target: [f64; 3],
    seed: &[f64],
    free: Option<&[bool]>,
    options: &Options,
) -> Solution {
    assert_eq!(seed.len(), chain.dof(), "one seed value per joint");
    let all = vec![true; chain.dof()];
    let free = free.unwrap_or(&all);
    assert_eq!(free.len(), chain.dof(), "one free flag per joint");
    let mut rng = Rng::new(0x1c);
    let mut best = Solution {
        q: seed.to_vec(),
        error: distance(tool_point(chain, seed), target),
    };
    for start in 0..options.starts.max(1) {
        let q = start_configuration(chain, seed, free, start, &mut rng);
        let solution = descend(chain, target, q, free, options);
        if solution.error < best.error {
            best = solution;
        }
        if best.error < options.tolerance {
            break;
        }
    }
    best
}

fn descend(
    chain: &Chain,
    target: [f64; 3],
    mut q: Vec<f64>,
    free: &[bool],
    options: &Options,
) -> Solution {
    let n = chain.dof();
    let h = 1e-6;
    let mut p = tool_point(chain, &q);
    let mut jac = vec![[0.0; 3]; n];
    for _ in 0..options.iterations {
        let e = Vector3::new(target[0] - p[0], target[1] - p[1], target[2] - p[2]);
        if e.norm() < options.tolerance {
            break;
        }
        for (i, col) in jac.iter_mut().enumerate() {
            if !free[i] {
                *col = [0.0; 3];
                continue;
            }
            let mut plus = q.clone();
            let mut minus = q.clone();
            plus[i] += h;
            minus[i] -= h;
            let (a, b) = (tool_point(chain, &plus), tool_point(chain, &minus));
            *col = [0, 1, 2].map(|k| (a[k] - b[k]) / (2.0 * h));
        }
        let mut jjt = Matrix3::from_diagonal_element(options.damping * options.damping);
        for col in &jac {
            let c = Vector3::from(*col);
            jjt += c * c.transpose();
        }
        let Some(y) = jjt.lu().solve(&e) else { break };
        let mut dq: Vec<f64> = jac.iter().map(|c| Vector3::from(*c).dot(&y)).collect();
        let largest = dq.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if largest > 0.2 {
            for v in &mut dq {
                *v *= 0.2 / largest;
            }
        }
        for (v, d) in q.iter_mut().zip(&dq) {
            *v += d;
        }
        clamp(chain, &mut q);
        p = tool_point(chain, &q);
    }
    Solution {
        error: distance(p, target),
        q,
    }
}

/// What [`reach`] aims for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Tool point, metres, world frame.
    pub position: [f64; 3],
    /// The tip frame's rotation (row-major), if it matters.
    pub rotation: Option<[[f64; 3]; 3]>,
    /// Metres of position error one radian of orientation error weighs.
    pub weight: f64,
}

/// Result of [`reach`].
#[derive(Debug, Clone, PartialEq)]
pub struct Reached {
    /// The configuration, within the joint limits.
    pub q: Vec<f64>,
    /// Distance from the tool point to the target, metres.
    pub error: f64,
    /// Angle between the tip frame and the target orientation, radians (0
    /// without one).
    pub angle: f64,
    /// Joints (indices) at one of their limits.
    pub at_limits: Vec<usize>,
}

/// The angle between two rotations and the rotation vector taking `from`
/// to `to` (world frame).
fn rotation_error(to: &[[f64; 3]; 3], from: &[[f64; 3]; 3]) -> Vector3<f64> {
    let a = Matrix3::from_fn(|i, j| to[i][j]);
    let b = Matrix3::from_fn(|i, j| from[i][j]);
    let m = a * b.transpose();
    // Closed form (Shepperd's quaternion, w ≥ 0), no iteration.
    let [x, y, z, w] = super::kinematics::Pose {
        position: [0.0; 3],
        rotation: [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)])),
    }
    .quaternion();
    let v = Vector3::new(x, y, z);
    let s = v.norm();
    if s < 1e-300 {
        return Vector3::zeros();
    }
    v * (2.0 * s.atan2(w) / s)
}

/// The angle between two rotations, radians.
#[must_use]
pub fn angle_between(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> f64 {
    rotation_error(a, b).norm()
}

/// Moves the tool to `goal` from `seed`, then from `restarts` more starts
/// drawn uniformly within the limits by a generator seeded with
/// `rng_seed` (deterministic), moving only the joints marked in `free`;
/// returns the closest result (position error plus weighted angle).
///
/// # Panics
/// If `seed` or `free` differ in length from the chain's joints.
#[must_use]
pub fn reach(
    chain: &Chain,
    goal: &Goal,
    seed: &[f64],
    free: Option<&[bool]>,
    options: &Options,
    rng_seed: u64,
) -> Reached {
    assert_eq!(seed.len(), chain.dof(), "one seed value per joint");
    let all = vec![true; chain.dof()];
    let free = free.unwrap_or(&all);
    assert_eq!(free.len(), chain.dof(), "one free flag per joint");
    let mut rng = Rng::new(rng_seed);
    let mut best: Option<Reached> = None;
    let cost = |r: &Reached| r.error + goal.weight * r.angle;
    for start in 0..=options.starts {
        let q = start_configuration(chain, seed, free, start, &mut rng);
        let r = descend_pose(chain, goal, q, free, options);
        let done = r.error < options.tolerance && r.angle * goal.weight < options.tolerance;
        if best.as_ref().is_none_or(|b| cost(&r) < cost(b)) {
            best = Some(r);
        }
        if done {
            break;
        }
    }
    let mut best = best.expect("at least one start");
    best.at_limits = chain
        .joints()
        .iter()
        .zip(&best.q)
        .enumerate()
        .filter(|(_, (j, v))| j.lower().is_finite() && (**v <= j.lower() || **v >= j.upper()))
        .map(|(i, _)| i)
        .collect();
    best
}

fn measure(chain: &Chain, goal: &Goal, q: &[f64]) -> (Vec<f64>, f64, f64) {
    let pose = super::kinematics::pose(chain, q);
    let mut e: Vec<f64> = (0..3)
        .map(|k| goal.position[k] - pose.position[k])
        .collect();
    let distance = e.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut angle = 0.0;
    if let Some(r) = &goal.rotation {
        let w = rotation_error(r, &pose.rotation);
        angle = w.norm();
        e.extend(w.iter().map(|v| v * goal.weight));
    }
    (e, distance, angle)
}

fn descend_pose(
    chain: &Chain,
    goal: &Goal,
    mut q: Vec<f64>,
    free: &[bool],
    options: &Options,
) -> Reached {
    let n = chain.dof();
    let h = 1e-6;
    let (mut e, mut distance, mut angle) = measure(chain, goal, &q);
    let rows = e.len();
    for _ in 0..options.iterations {
        if distance < options.tolerance && angle * goal.weight < options.tolerance {
            break;
        }
        let mut jac = nalgebra::DMatrix::<f64>::zeros(rows, n);
        for i in (0..n).filter(|&i| free[i]) {
            let mut plus = q.clone();
            let mut minus = q.clone();
            plus[i] += h;
            minus[i] -= h;
            let a = super::kinematics::pose(chain, &plus);
            let b = super::kinematics::pose(chain, &minus);
            for k in 0..3 {
                jac[(k, i)] = (a.position[k] - b.position[k]) / (2.0 * h);
            }
            if rows == 6 {
                let w = rotation_error(&a.rotation, &b.rotation) * (goal.weight / (2.0 * h));
                for k in 0..3 {
                    jac[(3 + k, i)] = w[k];
                }
            }
        }
        let jjt = &jac * jac.transpose()
            + nalgebra::DMatrix::<f64>::identity(rows, rows) * options.damping.powi(2);
        let Some(y) = jjt.lu().solve(&nalgebra::DVector::from_vec(e.clone())) else {
            break;
        };
        let mut dq: Vec<f64> = (jac.transpose() * y).iter().copied().collect();
        let largest = dq.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if largest > 0.2 {
            for v in &mut dq {
                *v *= 0.2 / largest;
            }
        }
        for (v, d) in q.iter_mut().zip(&dq) {
            *v += d;
        }
        clamp(chain, &mut q);
        (e, distance, angle) = measure(chain, goal, &q);
    }
    Reached {
        q,
        error: distance,
        angle,
        at_limits: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot;

    /// 100 targets that are reachable by construction (FK of random
    /// configurations within the limits), from the zero configuration
    /// clamped to the limits.
    fn reaches_random_reachable_targets(chain: &Chain) {
        let mut rng = Rng::new(2024);
        let mut seed = vec![0.0; chain.dof()];
        clamp(chain, &mut seed);
        let options = Options {
            starts: 16,
            ..Options::default()
        };
        let mut worst = 0.0f64;
        for k in 0..100 {
            let q: Vec<f64> = chain
                .joints()
                .iter()
                .map(|j| rng.range(j.lower().max(-3.1), j.upper().min(3.1)))
                .collect();
            let goal = Goal {
                position: tool_point(chain, &q),
                rotation: None,
                weight: 0.1,
            };
            let r = reach(chain, &goal, &seed, None, &options, 7);
            assert!(
                chain.check_limits(&r.q).is_ok(),
                "target {k}: within limits"
            );
            let fk = tool_point(chain, &r.q);
            assert!((distance(fk, goal.position) - r.error).abs() < 1e-12);
            worst = worst.max(r.error);
        }
        assert!(
            worst < 1e-4,
            "{}: worst residual {:.4} mm",
            chain.robot(),
            worst * 1e3
        );
    }

    #[test]
    fn reaches_100_random_reachable_targets_on_teo() {
        reaches_random_reachable_targets(&robot::teo());
    }

    #[test]
    fn reaches_100_random_reachable_targets_on_the_example_robot() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ur5/ur5.urdf");
        let text = std::fs::read_to_string(path).unwrap();
        let chain = robot::parse_chain(&text, path, None, Some("tool0")).unwrap();
        reaches_random_reachable_targets(&chain);
    }

    #[test]
    fn orientation_goals_are_met_and_the_same_seed_gives_the_same_answer() {
        let chain = robot::teo();
        let q_true = [-0.6, -0.3, 0.2, -1.0, 0.3, -0.2];
        let pose = crate::robot::kinematics::pose(&chain, &q_true);
        let goal = Goal {
            position: pose.position,
            rotation: Some(pose.rotation),
            weight: 0.1,
        };
        let options = Options {
            starts: 16,
            ..Options::default()
        };
        let r = reach(&chain, &goal, &[0.0; 6], None, &options, 3);
        assert!(r.error < 1e-4, "{}", r.error);
        assert!(r.angle.to_degrees() < 0.01, "{}", r.angle.to_degrees());
        let again = reach(&chain, &goal, &[0.0; 6], None, &options, 3);
        assert_eq!(r, again);
        let far = Goal {
            position: [3.0, 0.0, 0.8],
            ..goal
        };
        let r = reach(&chain, &far, &[0.0; 6], None, &options, 3);
        assert!(r.error > 2.0, "{}", r.error);
    }

    #[test]
    fn reaches_a_point_it_came_from() {
        let chain = robot::teo();
        let q_true = [-0.6, -0.3, 0.2, -1.0, 0.3, -0.2];
        let target = tool_point(&chain, &q_true);
        let s = solve(&chain, target, &[0.0; 6], None, &Options::default());
        assert!(s.error < 1e-5, "{}", s.error);
        assert!(chain.check_limits(&s.q).is_ok());
    }

    #[test]
    fn fixed_joints_stay_where_they_are() {
        let chain = robot::teo();
        let free = [true, true, true, true, false, false];
        let seed = [0.0, 0.0, 0.0, 0.0, 0.4, -0.3];
        let target = tool_point(&chain, &[-0.5, -0.2, 0.1, -0.8, 0.4, -0.3]);
        let s = solve(&chain, target, &seed, Some(&free), &Options::default());
        assert!(s.error < 1e-5, "{}", s.error);
        assert_eq!(&s.q[4..], &seed[4..]);
    }

    #[test]
    fn out_of_reach_reports_the_remaining_distance() {
        let chain = robot::teo();
        let s = solve(
            &chain,
            [3.0, 0.0, 0.8],
            &[0.0; 6],
            None,
            &Options::default(),
        );
        assert!(s.error > 2.0, "{}", s.error);
        assert!(chain.check_limits(&s.q).is_ok());
    }
}
