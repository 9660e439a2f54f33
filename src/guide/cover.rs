//! Covering guidance: a simulated person who guides the arm through the
//! task's region, visiting the configurations that reach its targets,
//! beside [`simulate`](super::simulate)'s random guidance.
//!
//! Random guidance explores a box of joint space; a library cut from it
//! may not offer the motions a target far from the start needs (the
//! README's "Why paint misses": one corner cell of the paint wall is
//! painted by 0.007 % of the shoulder-and-elbow grid, 79.7° from the start
//! on one joint). A person who knows the task guides the arm where the
//! task is done instead.
//!
//! ## How via-points are chosen
//! 1. **Target configurations.** For each target point (the caller passes
//!    a scene's targets: a paint wall's cell centres, a `[[reach]]`
//!    entry's points), the position IK of [`crate::robot::ik::solve`]
//!    with its default options, from the start pose, moving only the
//!    guided joints: the closest configuration it finds within the joint
//!    limits (used even where it stays beyond the target's tolerance: it is
//!    then as close as the arm gets).
//! 2. **Order.** The motion starts at the start pose and visits the
//!    targets in an order drawn from the seed (a uniformly random
//!    permutation, Fisher–Yates); once every target has been visited, a
//!    new order is drawn, until the recording's duration is filled.
//! 3. **Jitter.** Each via-point is its target's configuration plus,
//!    per guided joint, an offset drawn uniformly within
//!    ±[`COVER_JITTER_DEG`], clipped to the joint's limits: a person does
//!    not put the arm twice in the same pose, and the motions between two
//!    visits of the same pair of targets then differ.
//! 4. **Motion.** Between via-points the arm moves as in the random guide
//!    (the same function): rest-to-rest minimum-jerk segments, each joint's
//!    peak speed under the same caps ([`SimulateOptions::speed_fraction`]
//!    of the URDF limit and at most [`SimulateOptions::max_speed`]), at
//!    the same irregular pace.
//!
//! The options' ranges, spread and centre are not used: the via-points
//! come from the targets, and the motion starts at the start pose. As with
//! the random guide, the motion between via-points is not checked for
//! collisions (the search checks every sequence it builds).

use super::{Guided, SimulateOptions, clamp_to_limits, through_via_points};
use crate::error::{Error, Field, Result};
use crate::rng::Rng;
use crate::robot::{Chain, ik};

/// Half-width of the jitter added to each target configuration, degrees
/// per guided joint: a few centimetres of the hand at TEO's reach (3° at
/// 0.55 m is 2.9 cm), well inside a paint cell's 12 cm radius. A choice,
/// not tuned on the sweeps' results.
pub const COVER_JITTER_DEG: f64 = 3.0;

/// The guided joints of `options` as chain indices, with their names.
fn guided_joints(chain: &Chain, options: &SimulateOptions) -> Result<(Vec<String>, Vec<usize>)> {
    let names: Vec<String> = match &options.joints {
        Some(j) => j.clone(),
        None => chain.joint_names().map(String::from).collect(),
    };
    let index = names
        .iter()
        .map(|n| chain.joint_index(n, "the guided joints"))
        .collect::<Result<_>>()?;
    Ok((names, index))
}

/// Each target's configuration of the guided joints (step 1 of the module
/// docs), in the targets' order: IK from `start` (a full configuration)
/// moving only the guided joints.
///
/// # Errors
/// As [`cover`], but for the duration and rate.
pub fn target_configurations(
    chain: &Chain,
    options: &SimulateOptions,
    start: &[f64],
    targets: &[[f64; 3]],
) -> Result<Vec<Vec<f64>>> {
    let (_, index) = guided_joints(chain, options)?;
    check_start(chain, start)?;
    let mut free = vec![false; chain.dof()];
    for &j in &index {
        free[j] = true;
    }
    Ok(targets
        .iter()
        .map(|&point| {
            let s = ik::solve(chain, point, start, Some(&free), &ik::Options::default());
            index.iter().map(|&j| s.q[j]).collect()
        })
        .collect())
}

fn check_start(chain: &Chain, start: &[f64]) -> Result<()> {
    if start.len() != chain.dof() || !start.iter().all(|v| v.is_finite()) {
        return Err(Error::InvalidValue {
            name: "cover start pose".into(),
            message: format!(
                "needs one finite value per joint of the chain ({}), got {}",
                chain.dof(),
                start.len()
            ),
        });
    }
    Ok(())
}

/// A stand-in for a person guiding the arm through the configurations
/// that reach `targets` (points, metres, world frame), from `start` (a
/// full configuration: the scene's start pose); see the module docs.
///
/// # Errors
/// As [`simulate`](super::simulate) for the options;
/// [`Error::InvalidValue`] for no targets, or a start pose that is not one
/// finite value per joint of the chain.
pub fn cover(
    chain: &Chain,
    options: &SimulateOptions,
    start: &[f64],
    targets: &[[f64; 3]],
) -> Result<Guided> {
    options.check(chain)?;
    if targets.is_empty() {
        return Err(Error::InvalidValue {
            name: "cover targets".into(),
            message: "no target to guide the arm to: covering guidance needs a scene with targets (a paint wall's cells or `[[reach]]` entries)".into(),
        });
    }
    let configurations = target_configurations(chain, options, start, targets)?;
    let (names, index) = guided_joints(chain, options)?;
    let speed = options.speed_caps(chain, &index);
    let n = crate::series::sample_count(options.duration, options.rate, Field::Duration)?;
    let mut rng = Rng::new(options.seed);
    let from: Vec<f64> = index
        .iter()
        .map(|&j| clamp_to_limits(chain, j, start[j]))
        .collect();
    let jitter = COVER_JITTER_DEG.to_radians();
    let mut order: Vec<usize> = Vec::new();
    let samples = through_via_points(n, options.rate, from, &speed, &mut rng, |rng, to| {
        if order.is_empty() {
            order = (0..configurations.len()).collect();
            // Fisher–Yates, drawn last to first; visited from the back.
            for i in (1..order.len()).rev() {
                let k = ((rng.uniform() * (i + 1) as f64) as usize).min(i);
                order.swap(i, k);
            }
        }
        // Refilled above: never empty here.
        let target = order.pop().unwrap_or_default();
        for ((v, &q), &j) in to.iter_mut().zip(&configurations[target]).zip(&index) {
            *v = clamp_to_limits(chain, j, q + rng.range(-jitter, jitter));
        }
    });
    Ok(Guided {
        source: "simulated covering guidance".into(),
        joints: names,
        rate: options.rate,
        samples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guide::simulate;
    use crate::task::Task;

    /// The embedded tasks' covering guidance, several seeds: within the
    /// limits and the random guide's speed caps, starting at the start
    /// pose, and passing every target's configuration within the jitter
    /// (at rest there: minimum jerk stops at each via-point) over a long
    /// enough recording; deterministic per seed, and unlike the random
    /// guide's recording.
    #[test]
    fn covering_guidance_visits_every_target_within_the_limits() {
        for task in Task::embedded() {
            let scene = task.load_scene().unwrap();
            let chain = &scene.chain;
            let points: Vec<[f64; 3]> = scene.targets().iter().map(|t| t.point).collect();
            assert!(points.len() >= 16, "{}", task.name);
            for seed in [1, 2, 3] {
                let options = SimulateOptions {
                    seed,
                    duration: 240.0,
                    ..task.guide_options(&scene)
                };
                let g = cover(chain, &options, &scene.initial, &points).unwrap();
                let configs =
                    target_configurations(chain, &options, &scene.initial, &points).unwrap();
                let (_, index) = guided_joints(chain, &options).unwrap();
                let d = index.len();
                for (k, &j) in index.iter().enumerate() {
                    let joint = &chain.joints()[j];
                    let cap = (options.speed_fraction * joint.velocity()).min(options.max_speed);
                    assert!((g.sample(0)[k] - scene.initial[j]).abs() < 1e-12);
                    for i in 0..g.len() {
                        assert!(joint.admits(g.sample(i)[k]), "{}", joint.name());
                    }
                    for i in 1..g.len() {
                        let v = (g.sample(i)[k] - g.sample(i - 1)[k]).abs() * g.rate;
                        assert!(v <= cap + 1e-12, "{}: {v} over {cap}", joint.name());
                    }
                }
                // Rest points: the samples where the speed is least
                // (minimum jerk slows to rest at each via-point only).
                let speed = |i: usize| {
                    (0..d)
                        .map(|k| (g.sample(i + 1)[k] - g.sample(i)[k]).powi(2))
                        .sum::<f64>()
                };
                let rests: Vec<&[f64]> = (1..g.len() - 2)
                    .filter(|&i| speed(i) < speed(i - 1) && speed(i) <= speed(i + 1))
                    .map(|i| g.sample(i))
                    .collect();
                assert!(rests.len() > points.len(), "{} rest points", rests.len());
                // Within one sample of the via-point: 1e-3 rad more.
                let jitter = COVER_JITTER_DEG.to_radians() + 1e-3;
                let near =
                    |r: &[f64], c: &[f64]| r.iter().zip(c).all(|(a, b)| (a - b).abs() <= jitter);
                for r in &rests {
                    assert!(
                        configs.iter().any(|c| near(r, c)),
                        "{} seed {seed}: a rest point far from every target configuration",
                        task.name
                    );
                }
                for (t, c) in configs.iter().enumerate() {
                    assert!(
                        rests.iter().any(|r| near(r, c)),
                        "{} seed {seed}: target {t} never visited in 240 s",
                        task.name
                    );
                }
                assert_eq!(cover(chain, &options, &scene.initial, &points).unwrap(), g);
                assert_ne!(simulate(chain, &options).unwrap().samples, g.samples);
            }
        }
    }

    /// The IK configurations reach the paint cells (the tool point within
    /// each cell's radius of its centre): the via-points are the task's.
    #[test]
    fn target_configurations_reach_the_paint_cells() {
        let task = Task::embedded()
            .into_iter()
            .find(|t| t.name == "teo-paint")
            .unwrap();
        let scene = task.load_scene().unwrap();
        let targets = scene.targets();
        let points: Vec<[f64; 3]> = targets.iter().map(|t| t.point).collect();
        let options = task.guide_options(&scene);
        let configs =
            target_configurations(&scene.chain, &options, &scene.initial, &points).unwrap();
        let (_, index) = guided_joints(&scene.chain, &options).unwrap();
        let mut reached = 0;
        for (c, t) in configs.iter().zip(&targets) {
            let mut q = scene.initial.clone();
            for (v, &j) in c.iter().zip(&index) {
                q[j] = *v;
            }
            let p = crate::robot::kinematics::tool_point(&scene.chain, &q);
            let e = (0..3)
                .map(|k| (p[k] - t.point[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            reached += usize::from(e < t.tolerance);
        }
        assert_eq!(
            reached,
            targets.len(),
            "every cell's IK configuration paints it"
        );
    }

    #[test]
    fn no_targets_or_a_bad_start_is_refused() {
        let task = Task::embedded().into_iter().next().unwrap();
        let scene = task.load_scene().unwrap();
        let options = task.guide_options(&scene);
        let e = cover(&scene.chain, &options, &scene.initial, &[]).unwrap_err();
        assert!(e.to_string().contains("no target"), "{e}");
        let e = cover(&scene.chain, &options, &[0.0], &[[0.5, -0.5, 0.6]]).unwrap_err();
        assert!(e.to_string().contains("one finite value per joint"), "{e}");
    }
}
