//! Covers: a capsule about two of the arm's joint-origin points (or the
//! tool point) that holds a fitted capsule, so the fast check tests it
//! on points it computes anyway.
//!
//! A fitted capsule's ends are points fixed in its link's frame; computing
//! them per sample is a pass of forward kinematics each, 16 for TEO's 8
//! capsules. The arm's joint origins (the radii model's points) are fixed
//! in some links' frames too: a joint's origin in the link after it and
//! the one before, and any point on a revolute joint's axis in both links
//! that joint connects (TEO's shoulder lies on the humerus' axis, its
//! elbow on the forearm's). For each capsule, of the points fixed in its
//! link, the segment between two (or one point) with the smallest radius
//! that holds the capsule is its *cover*: the distance of each capsule end
//! from that segment plus the capsule's radius, plus [`COVER_SLACK`].
//!
//! A signed distance to a convex solid moves no faster than the point, so
//! a cover's clearance is at most the capsule's: where the cover does not
//! penetrate (by more than the margin), the capsule does not either. The
//! fast check runs every stage (screening, the far ends' settling, the
//! branch-free pre-pass, the exact test) on the cover, and only at a
//! sample where the cover's exact test says it might penetrate computes
//! the capsule's own ends, by the very arithmetic the batched kinematics
//! uses, and tests them: the same answer, bit for bit, as testing the
//! capsule at every sample (the brute-force property tests check it).

use super::{Body, Point, cross, dot, sub};
use crate::robot::{Chain, JointKind, Transform, kinematics};

/// What a cover's radius adds for rounding, metres: the kernel's points
/// agree with exact kinematics to about 10⁻¹⁵ m.
pub(super) const COVER_SLACK: f64 = 1e-9;

/// How far from a joint's axis a point still counts as on it, metres.
const ON_AXIS: f64 = 1e-12;

/// A capsule about two of the body's points, holding a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cover {
    /// Its ends' indices in the body's points, the far one second.
    pub ends: (usize, usize),
    /// Its radius, metres.
    pub radius: f64,
    /// Half its axis' length, metres.
    pub half_length: f64,
}

/// `p` (in a transform's child frame) from its parent frame.
fn inverse(t: &Transform, p: [f64; 3]) -> [f64; 3] {
    let d = sub(p, t.translation);
    match &t.rotation {
        None => d,
        Some(r) => [0, 1, 2].map(|j| r[0][j] * d[0] + r[1][j] * d[1] + r[2][j] * d[2]),
    }
}

/// Per link frame (0: the frame the first joint's origin is given in; k:
/// the link after joint k − 1), the arm's points (`points`, the tool
/// point among them) fixed in it, with their coordinates there. Points
/// fixed in a link's frame at a capsule's end (`Point::Prefix` with
/// `local`) are left out.
pub(super) fn fixed_points(chain: &Chain, points: &[Point]) -> Vec<Vec<(usize, [f64; 3])>> {
    let joints = chain.joints();
    let dof = joints.len();
    let mut out = vec![Vec::new(); dof + 1];
    if dof == 0 {
        return out;
    }
    let on_axis = |k: usize, p: [f64; 3]| {
        let j = &joints[k];
        if j.kind() == JointKind::Prismatic {
            return false;
        }
        let c = cross(j.axis().vector(), p);
        dot(c, c).sqrt() <= ON_AXIS
    };
    for (i, point) in points.iter().enumerate() {
        let (m, p) = match point {
            Point::Fixed(_) => (0, joints[0].origin().translation),
            Point::Prefix {
                joints: m,
                local: false,
                ..
            } => {
                if *m < dof {
                    (*m, joints[*m].origin().translation)
                } else {
                    (dof, chain.tip_offset().translation)
                }
            }
            Point::Prefix { local: true, .. } => continue,
            Point::Tool => (dof, chain.tip_offset().apply(chain.tool())),
        };
        out[m].push((i, p));
        // Towards the tip: through joint j's origin into its frame, and
        // into the next link while on its axis.
        let mut at = p;
        for j in m..dof {
            at = inverse(joints[j].origin(), at);
            if !on_axis(j, at) {
                break;
            }
            out[j + 1].push((i, at));
        }
        // Towards the base: off joint j's axis, the link before moves it.
        let mut at = p;
        for j in (0..m).rev() {
            if !on_axis(j, at) {
                break;
            }
            at = joints[j].origin().apply(at);
            out[j].push((i, at));
        }
    }
    out
}

/// The distance from `p` to the segment a–b.
fn to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub(b, a);
    let w = sub(p, a);
    let l2 = dot(d, d);
    let t = if l2 > 0.0 {
        (dot(w, d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let e = [0, 1, 2].map(|k| w[k] - t * d[k]);
    dot(e, e).sqrt()
}

/// The tightest cover of the capsule `a`–`b` of `radius` among the points
/// `fixed` in its link (their index and coordinates there), the farther
/// (by `reach`) end second; `None` when no point is fixed there.
pub(super) fn cover(
    fixed: &[(usize, [f64; 3])],
    reach: &[f64],
    (a, b, radius): ([f64; 3], [f64; 3], f64),
) -> Option<Cover> {
    let mut best: Option<Cover> = None;
    for (s, &(i, pi)) in fixed.iter().enumerate() {
        for &(j, pj) in &fixed[s..] {
            let r = to_segment(a, pi, pj).max(to_segment(b, pi, pj)) + radius + COVER_SLACK;
            if best.is_none_or(|c| r < c.radius) {
                let ends = if reach[i] > reach[j] { (j, i) } else { (i, j) };
                let d = sub(pj, pi);
                best = Some(Cover {
                    ends,
                    radius: r,
                    half_length: 0.5 * dot(d, d).sqrt(),
                });
            }
        }
    }
    best
}

/// Sets each of `parts`' cover, the capsules `capsules` in order, among
/// the arm's `points` fixed in its link.
pub(super) fn cover_all<'a>(
    chain: &Chain,
    points: &[Point],
    reach: &[f64],
    parts: &mut [super::Part],
    capsules: impl Iterator<Item = &'a crate::robot::collision::Capsule>,
) {
    let fixed = fixed_points(chain, points);
    for (part, capsule) in parts.iter_mut().zip(capsules) {
        part.cover = cover(
            &fixed[capsule.joints],
            reach,
            (capsule.a, capsule.b, capsule.radius),
        );
    }
}

impl Body {
    /// Per point, where the chain's joints from `head` on, at `initial`'s
    /// values (one per chain joint), put it in the frame of the link
    /// joint `head` hangs from ([`kinematics::tail_point`]), for the
    /// points that span them (those computed over more than `head`
    /// joints); 0 for the others. [`Body::first_hit`] applies only the
    /// first `head` joints to those, per sample: the same bits while the
    /// others keep these values.
    ///
    /// # Panics
    /// If `initial` is shorter than the chain.
    #[must_use]
    pub fn tail_points(&self, head: usize, initial: &[f64]) -> Vec<[f64; 3]> {
        let (sin, cos): (Vec<f64>, Vec<f64>) =
            initial.iter().map(|v| kinematics::sin_cos(*v)).unzip();
        self.points
            .iter()
            .map(|point| match point {
                Point::Prefix { chain, joints, .. } if *joints > head => {
                    let j = *joints;
                    kinematics::tail_point(chain, head, &initial[..j], &sin[..j], &cos[..j])
                }
                _ => [0.0; 3],
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::to_segment;
    use crate::robot::kinematics;
    use crate::scene::{Scene, TEO_CLEAN};

    /// Every fitted capsule of TEO's body has a cover, and at
    /// configurations spread over the joints' ranges each capsule's ends,
    /// by scalar kinematics, lie within the cover's radius (less the
    /// capsule's) of the cover's segment, its ends computed as the fast
    /// check computes them: the points chosen are fixed in the capsule's
    /// link, as the cover needs.
    #[test]
    fn every_cover_holds_its_capsule_at_any_configuration() {
        let scene = Scene::parse(TEO_CLEAN, "clean.toml", None).unwrap();
        let (body, chain) = (&scene.body, &scene.chain);
        let covered: Vec<_> = body.parts.iter().filter(|p| p.cover.is_some()).collect();
        assert_eq!(covered.len(), 8, "TEO's eight capsules are covered");
        let dof = chain.dof();
        let mut at = vec![[0.0; 3]; body.points()];
        let mut worst: f64 = f64::NEG_INFINITY;
        for s in 0..200u32 {
            // A spread of configurations: each joint over its range.
            let q: Vec<f64> = chain
                .joints()
                .iter()
                .enumerate()
                .map(|(j, joint)| {
                    let (lo, hi) = (joint.lower().max(-3.0), joint.upper().min(3.0));
                    let j = u32::try_from(j).unwrap();
                    let u = f64::from((s * (7 + 2 * j) + 3 * j) % 200) / 199.0;
                    lo + u * (hi - lo)
                })
                .collect();
            let (sin, cos): (Vec<f64>, Vec<f64>) =
                q.iter().map(|v| kinematics::sin_cos(*v)).unzip();
            let tool = kinematics::tool_point(chain, &q[..dof]);
            body.locate(chain, &q, &sin, &cos, tool, &mut at);
            let ends = body.part_ends(chain, &q);
            for (part, (a, b)) in body.parts.iter().zip(&ends) {
                let Some(cover) = part.cover else { continue };
                let (p, r) = (at[cover.ends.0], at[cover.ends.1]);
                for e in [*a, *b] {
                    let slack = to_segment(e, p, r) + part.radius - cover.radius;
                    worst = worst.max(slack);
                }
            }
        }
        assert!(
            worst <= 0.0,
            "a capsule sticks out of its cover by {worst} m"
        );
        assert!(worst > -1e-6, "some capsule touches its cover: {worst}");
    }
}
