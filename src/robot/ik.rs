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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot;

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
