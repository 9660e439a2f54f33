//! Self-collision: the arm against the robot's own fixed body.
//!
//! A body's capsules carried by no joint (`joints = 0` in a body file, or
//! a URDF link fixed to the chain's base) are the robot's fixed body: for
//! TEO, its torso, head, legs and left arm at their zero pose, which no
//! joint of the right arm's chain moves. They are not parts of the arm but
//! solids in the base frame, so [`fixed_body`] makes each an obstacle (a
//! capsule), and the arm's parts are checked against them as against any
//! other obstacle, with the scene's margin and the same fast check.
//!
//! ## Which pairs are not checked
//! A robot's zero pose is the one its description is drawn in: there its
//! links are where their makers put them, so a pair of a moving part and a
//! fixed-body capsule that already touch there (clearance below 0) touch
//! by construction, or by the fits' looseness, not by a motion. Those
//! pairs are spared ([`Body::spare`]), as MoveIt's setup assistant
//! disables the pairs in collision at the default pose: the fast check
//! drops them, and [`Body::clearances`] reports them as infinitely clear.
//! For TEO they are the three shoulder links' capsules (the shoulder
//! housings and the upper arm, carried by the first one to three joints)
//! against the torso's: the torso's fitted capsule reaches 46-91 mm into
//! them at the zero pose and at both reference start poses, beside the
//! torso mesh (its large triangles keep the fit from splitting it more).
//! So the upper arm is not checked against the torso; the forearm, the
//! wrist, the hand, the held object and the tool point are checked
//! against the whole fixed body, and the shoulder links against the rest
//! of it (head, legs, the left arm).

use super::{Body, Capsule, Obstacle, Shape};
use crate::robot::Chain;

/// What every fixed-body obstacle's name starts with.
pub const PREFIX: &str = "own body: ";

/// The obstacles of the fixed body: one capsule per capsule of `capsules`
/// carried by no joint (its ends in the base frame), named
/// `own body: LINK capsule N`.
#[must_use]
pub fn fixed_body(capsules: &[Capsule]) -> Vec<Obstacle> {
    let fixed: Vec<&Capsule> = capsules
        .iter()
        .filter(|c| c.joints == 0 && c.radius > 0.0)
        .collect();
    fixed
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let nth = fixed[..i].iter().filter(|o| o.link == c.link).count();
            Obstacle {
                name: format!("{PREFIX}{} capsule {nth}", c.link),
                shape: Shape::Capsule {
                    a: c.a,
                    b: c.b,
                    radius: c.radius,
                },
            }
        })
        .collect()
}

/// Whether `obstacle` is part of the robot's own fixed body.
#[must_use]
pub fn is_fixed_body(obstacle: &Obstacle) -> bool {
    obstacle.name.starts_with(PREFIX)
}

impl Body {
    /// Spares the pairs of a part with a fixed-body obstacle that touch
    /// (clearance below 0) at the zero pose of `chain` (see the module
    /// docs). Returns the spared pairs' names (part, obstacle).
    pub fn spare(&mut self, chain: &Chain) -> Vec<(String, String)> {
        let zero = vec![0.0; chain.dof()];
        let clear = self.clearances(chain, &zero);
        let mut spared = Vec::new();
        for (p, row) in clear.iter().enumerate() {
            for (o, obstacle) in self.obstacles.iter().enumerate() {
                if is_fixed_body(obstacle) && row[o] < 0.0 {
                    spared.push((p, o));
                }
            }
        }
        if spared.is_empty() {
            return Vec::new();
        }
        self.pairs
            .retain(|pair| !spared.contains(&(pair.part, pair.obstacle)));
        self.index();
        let names = spared
            .iter()
            .map(|&(p, o)| (self.parts[p].name.clone(), self.obstacles[o].name.clone()))
            .collect();
        self.spared = spared;
        names
    }

    /// Whether the pair (part `p`, obstacle `o`) is spared ([`Body::spare`]).
    #[must_use]
    pub fn is_spared(&self, p: usize, o: usize) -> bool {
        self.spared.contains(&(p, o))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_capsules_become_named_obstacles_and_moving_ones_do_not() {
        let c = |link: &str, joints| Capsule {
            link: link.into(),
            joints,
            a: [0.0; 3],
            b: [0.0, 0.0, 1.0],
            radius: 0.1,
        };
        let o = fixed_body(&[c("torso", 0), c("arm", 1), c("torso", 0), c("head", 0)]);
        let names: Vec<&str> = o.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "own body: torso capsule 0",
                "own body: torso capsule 1",
                "own body: head capsule 0"
            ]
        );
        assert!(o.iter().all(is_fixed_body));
    }
}
