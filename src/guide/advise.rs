//! Guidance that covers what a library misses: a short guided motion
//! through configurations that reach the given targets, as a person would
//! guide the arm there and back.
//!
//! The motion starts at the scene's start pose, visits each target's
//! configuration (IK, [`crate::reach`]) in nearest-first order (the
//! largest joint change from where the arm is), and returns to the start.
//! Each leg is one rest-to-rest minimum-jerk segment, as [`simulate`](super::simulate)'s,
//! moving every joint at once, its length the shortest that keeps every
//! joint under [`simulate`](super::simulate)'s speed caps (the options' speed fraction of
//! the URDF limit and the absolute cap; TEO: 27 deg/s), lengthened by
//! 1.15 (the middle of [`simulate`](super::simulate)'s 1.0–1.3 pace range) and at least 0.6 s
//! ([`simulate`](super::simulate)'s shortest pace). Rest-to-rest legs between
//! configurations within the joint limits stay within them (each joint
//! moves monotonically between its ends). The result is a [`Guided`]
//! recording of the joints the configurations move, at the options' rate:
//! `cgda primitives` cuts it like any other, and a leg of T seconds from
//! the start is T/τ consecutive primitives that end at the target's
//! configuration.
//!
//! Obstacles are not avoided: [`Advice::collisions`] counts the samples
//! whose arm is inside one, for the person to go round.

use super::{Guided, SimulateOptions};
use crate::error::{Error, Field, Result};
use crate::profile::{MINIMUM_JERK_PEAK_SPEED, minimum_jerk};
use crate::scene::Scene;

/// [`simulate`](super::simulate)'s pace range's middle: a leg lasts this times the
/// shortest its speed caps allow.
const PACE: f64 = 1.15;
/// [`simulate`](super::simulate)'s shortest pace, seconds.
const SHORTEST_LEG_S: f64 = 0.6;

/// One configuration the motion passes through.
#[derive(Debug, Clone, PartialEq)]
pub struct Via {
    /// The target it reaches (`start` for the start pose).
    pub name: String,
    /// The configuration, one value per chain joint, radians.
    pub q: Vec<f64>,
    /// When the motion arrives there, seconds.
    pub time_s: f64,
}

/// An advised guided motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Advice {
    /// The recording.
    pub guided: Guided,
    /// Its via-configurations, in order: the start, the targets, the start.
    pub via: Vec<Via>,
    /// Samples whose arm is inside an obstacle.
    pub collisions: usize,
}

/// A guided motion from `scene`'s start through `targets` (a name and a
/// configuration, one value per chain joint, radians, each) and back,
/// moving `joints` (chain indices) at `options`' speed caps and rate (see
/// the module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] naming [`Field::Joints`] for no joint or one
/// out of the chain, [`Field::Sequence`] for no target or a configuration
/// of the wrong length or outside the limits, and [`simulate`](super::simulate)'s option
/// errors ([`Field::Rate`]).
pub fn advise(
    scene: &Scene,
    joints: &[usize],
    targets: &[(String, Vec<f64>)],
    options: &SimulateOptions,
) -> Result<Advice> {
    let chain = &scene.chain;
    check_inputs(scene, joints, targets, options)?;
    let speed = options.speed_caps(chain, joints);
    let order = nearest_first(scene, joints, targets);
    let mut samples = Vec::new();
    let mut via = Vec::new();
    let mut t0 = 0.0;
    let mut collisions = 0;
    let mut q = scene.initial.clone();
    let push = |q: &[f64], samples: &mut Vec<f64>| {
        samples.extend(joints.iter().map(|&j| q[j]));
        let clear = scene
            .body
            .clearances(chain, q)
            .iter()
            .flatten()
            .all(|&c| c >= -scene.body.margin);
        usize::from(!clear)
    };
    collisions += push(&q, &mut samples);
    via.push(Via {
        name: order[0].0.clone(),
        q: order[0].1.clone(),
        time_s: 0.0,
    });
    let dt = 1.0 / options.rate;
    let mut n = 1usize;
    for leg in order.windows(2) {
        let (from, to) = (&leg[0].1, &leg[1].1);
        let needed = joints
            .iter()
            .zip(&speed)
            .map(|(&j, v)| MINIMUM_JERK_PEAK_SPEED * (to[j] - from[j]).abs() / v)
            .fold(0.0, f64::max);
        let length = (needed * PACE).max(SHORTEST_LEG_S);
        let end = t0 + length;
        loop {
            let t = n as f64 * dt;
            let s = minimum_jerk(((t - t0) / length).clamp(0.0, 1.0));
            for &j in joints {
                q[j] = from[j] + (to[j] - from[j]) * s;
            }
            collisions += push(&q, &mut samples);
            n += 1;
            if t >= end {
                break;
            }
        }
        t0 = end;
        via.push(Via {
            name: leg[1].0.clone(),
            q: to.clone(),
            time_s: end,
        });
    }
    let guided = Guided {
        source: "advised".into(),
        joints: joints
            .iter()
            .map(|&j| chain.joints()[j].name().to_owned())
            .collect(),
        rate: options.rate,
        samples,
    };
    Ok(Advice {
        guided,
        via,
        collisions,
    })
}

/// Refuses what [`advise`] cannot use (see its errors).
fn check_inputs(
    scene: &Scene,
    joints: &[usize],
    targets: &[(String, Vec<f64>)],
    options: &SimulateOptions,
) -> Result<()> {
    let chain = &scene.chain;
    let dof = chain.dof();
    if joints.is_empty() || joints.iter().any(|&j| j >= dof) {
        return Err(Error::InvalidParameter {
            field: Field::Joints,
            message: format!("{joints:?}: give at least one joint of the {dof}-joint chain"),
        });
    }
    if targets.is_empty() {
        return Err(Error::InvalidParameter {
            field: Field::Sequence,
            message: "no target to guide the arm to".into(),
        });
    }
    for (name, q) in targets {
        if q.len() != dof {
            return Err(Error::InvalidParameter {
                field: Field::Sequence,
                message: format!("{name}: {} values for a {dof}-joint chain", q.len()),
            });
        }
        chain.check_limits(q).map_err(|e| Error::InvalidParameter {
            field: Field::Sequence,
            message: format!("{name}: {e}"),
        })?;
    }
    if !(options.rate.is_finite() && options.rate > 0.0) {
        return Err(Error::InvalidParameter {
            field: Field::Rate,
            message: format!("must be positive, got {}", options.rate),
        });
    }
    Ok(())
}

/// The start, the targets nearest first (the largest joint change from
/// where the arm is), and the start again.
fn nearest_first(
    scene: &Scene,
    joints: &[usize],
    targets: &[(String, Vec<f64>)],
) -> Vec<(String, Vec<f64>)> {
    // Nearest first, from wherever the arm is.
    let change = |a: &[f64], b: &[f64]| {
        joints
            .iter()
            .map(|&j| (a[j] - b[j]).abs())
            .fold(0.0, f64::max)
    };
    let mut left: Vec<&(String, Vec<f64>)> = targets.iter().collect();
    let mut order = vec![("start".to_owned(), scene.initial.clone())];
    while !left.is_empty() {
        let here = &order[order.len() - 1].1;
        let (i, _) = left
            .iter()
            .enumerate()
            .map(|(i, t)| (i, change(here, &t.1)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        let t = left.remove(i);
        order.push(t.clone());
    }
    order.push(("start".to_owned(), scene.initial.clone()));
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::ik;

    #[test]
    fn the_advised_motion_reaches_each_target_within_the_limits_and_speed_caps() {
        let scene = Scene::load("teo-paint").unwrap();
        let chain = &scene.chain;
        let guided: Vec<usize> = scene
            .preset
            .unwrap()
            .guided
            .iter()
            .map(|n| chain.joint_index(n, "test").unwrap())
            .collect();
        let free: Vec<bool> = (0..chain.dof()).map(|j| guided.contains(&j)).collect();
        let targets: Vec<(String, Vec<f64>)> = [[0.55, -0.5, 0.62], [0.5, -0.35, 0.72]]
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let s = ik::solve(
                    chain,
                    *p,
                    &scene.initial,
                    Some(&free),
                    &ik::Options::default(),
                );
                // Near or not, IK's configuration is within the limits:
                // all the motion needs.
                (format!("target {i}"), s.q)
            })
            .collect();
        let options = SimulateOptions::for_robot(scene.preset, Some(&scene.initial));
        let advice = advise(&scene, &guided, &targets, &options).unwrap();
        let g = &advice.guided;
        assert_eq!(g.joints.len(), guided.len());
        assert_eq!(advice.via.len(), 4);
        // Every via-configuration is a sample, at its time.
        for v in &advice.via {
            let i = (v.time_s * g.rate).round() as usize;
            let i = i.min(g.len() - 1);
            for (k, &j) in guided.iter().enumerate() {
                assert!(
                    (g.sample(i)[k] - v.q[j]).abs() < 1e-3,
                    "{} joint {j}",
                    v.name
                );
            }
        }
        // Starts and ends at the start pose.
        for (k, &j) in guided.iter().enumerate() {
            assert_eq!(g.sample(0)[k], scene.initial[j]);
            assert!((g.sample(g.len() - 1)[k] - scene.initial[j]).abs() < 1e-12);
        }
        let caps = options.speed_caps(chain, &guided);
        for i in 1..g.len() {
            for (k, &j) in guided.iter().enumerate() {
                let v = (g.sample(i)[k] - g.sample(i - 1)[k]).abs() * g.rate;
                assert!(v <= caps[k] * (1.0 + 1e-6), "sample {i} joint {j}: {v}");
                assert!(chain.joints()[j].admits(g.sample(i)[k]));
            }
        }
        // No speed cap is wasted by more than the pace factor and a sample.
        let peak = (1..g.len())
            .flat_map(|i| (0..guided.len()).map(move |k| (i, k)))
            .map(|(i, k)| (g.sample(i)[k] - g.sample(i - 1)[k]).abs() * g.rate / caps[k])
            .fold(0.0, f64::max);
        assert!(peak > 0.5 / PACE, "{peak}");
        let e = advise(&scene, &guided, &[], &options).unwrap_err();
        assert!(e.to_string().contains("no target"), "{e}");
        let bad = vec![("far".to_owned(), vec![10.0; chain.dof()])];
        assert!(advise(&scene, &guided, &bad, &options).is_err());
    }
}
