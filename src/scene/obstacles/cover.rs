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
//!
//! ## Placed from the frame
//! While the chain's last joints keep their values (the search's wrist),
//! every point beyond them is fixed in the frame of the link they hang
//! from, and three points the check computes anyway fix that frame: its
//! origin o (the elbow), joint `head`'s origin (the wrist) and the tool
//! point, with u and v leading to the last two from o. A capsule end p in
//! that frame is o + α u + β v + γ (u × v), the coefficients computed once
//! per bind ([`Body::tail_points`]). Where a cover might penetrate, the
//! capsule so placed, [`FRAME_SLACK`] larger, is scanned before the
//! capsule's own ends are computed: it holds the capsule, since the
//! placed ends agree with the kinematics' to about 10⁻¹⁴ m (a test checks
//! 10⁻¹² m), so the answer stays the same bit for bit.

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

/// What the capsule ends placed from the frame of the link the unmoved
/// joints hang from ([`Body::tail_points`]) add to their radius, metres:
/// the ends agree with the kinematics' own to about 10⁻¹⁴ m (their
/// coefficients amplify the points' rounding at most [`MAX_AMPLIFICATION`]
/// times), so the capsule so placed, this much larger, holds the capsule.
pub(super) const FRAME_SLACK: f64 = COVER_SLACK;

/// The most a frame's coefficients may amplify its points' rounding
/// (about 10⁻¹⁵ m), for the ends to be placed from it: beyond it, a
/// capsule is checked from its cover as without a frame.
const MAX_AMPLIFICATION: f64 = 1e3;

/// The indices of the points that fix the frame of the link joint `head`
/// hangs from (link `head`, 1-based): joint `head − 1`'s origin (the
/// frame's origin, on that joint's axis), joint `head`'s origin, and the
/// tool point; `None` when one of them is not a point of its own.
pub(super) fn frame_points(
    chain: &Chain,
    points: &[Point],
    head: usize,
) -> Option<(usize, usize, usize)> {
    // Joint k's origin: its own point, or where a zero offset puts it,
    // joint k − 1's (on that joint's axis, so its motion keeps it). An
    // exact zero: a point was left out only for one.
    #[allow(clippy::float_cmp)]
    let origin_of = |mut k: usize| loop {
        let found = points.iter().position(|p| match p {
            Point::Fixed(_) => k == 0,
            Point::Prefix {
                joints,
                local: false,
                ..
            } => *joints == k,
            Point::Prefix { local: true, .. } | Point::Tool => false,
        });
        if found.is_some() {
            return found;
        }
        let zero = k > 0
            && k < chain.dof()
            && chain.joints()[k].origin().translation == [0.0; 3]
            && chain.joints()[k - 1].kind() != JointKind::Prismatic;
        if !zero {
            return None;
        }
        k -= 1;
    };
    let tool = points.len().checked_sub(1)?;
    let (o, w) = (origin_of(head.checked_sub(1)?)?, origin_of(head)?);
    (o != w && w != tool && matches!(points[tool], Point::Tool)).then_some((o, w, tool))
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
    /// Then, for a body of fitted capsules, per point again, its
    /// coefficients in that frame: for a capsule's end fixed in it (its
    /// link `head` or beyond, the joints from `head` on unmoved), the
    /// (α, β, γ) with p = o + α u + β v + γ (u × v), where o is the
    /// frame's origin and u, v lead from it to joint `head`'s origin and
    /// the tool point (points the check computes anyway,
    /// `obstacles::cover::frame_points`); NaN for the others, and for all when those
    /// points do not fix the frame well. [`Body::first_hit`] places those
    /// ends from them per sample, a few products each, and runs the
    /// kinematics for the ends themselves only where the capsule so placed
    /// might penetrate.
    ///
    /// # Panics
    /// If `initial` is shorter than the chain.
    #[must_use]
    pub fn tail_points(&self, head: usize, initial: &[f64]) -> Vec<[f64; 3]> {
        let (sin, cos): (Vec<f64>, Vec<f64>) =
            initial.iter().map(|v| kinematics::sin_cos(*v)).unzip();
        let mut out: Vec<[f64; 3]> = self
            .points
            .iter()
            .map(|point| match point {
                Point::Prefix { chain, joints, .. } if *joints > head => {
                    let j = *joints;
                    kinematics::tail_point(chain, head, &initial[..j], &sin[..j], &cos[..j])
                }
                _ => [0.0; 3],
            })
            .collect();
        if let Some(arm) = &self.arm {
            out.extend(self.frame_coefficients(arm, head, initial, (&sin, &cos)));
        }
        out
    }

    /// [`Body::tail_points`]' coefficients, one per point.
    fn frame_coefficients(
        &self,
        arm: &Chain,
        head: usize,
        initial: &[f64],
        (sin, cos): (&[f64], &[f64]),
    ) -> Vec<[f64; 3]> {
        let none = vec![[f64::NAN; 3]; self.points.len()];
        let dof = arm.dof();
        if head >= dof || frame_points(arm, &self.points, head).is_none() {
            return none;
        }
        // In the frame: o is its origin, u joint `head`'s origin, v the
        // tool point where the unmoved joints hold it.
        let u = arm.joints()[head].origin().translation;
        let v = kinematics::tail_point(arm, head, &initial[..dof], &sin[..dof], &cos[..dof]);
        let w = cross(u, v);
        let det = dot(w, w);
        if !(det.is_normal() && det > 0.0) {
            return none;
        }
        let (vw, wu) = (cross(v, w), cross(w, u));
        let (lu, lv) = (dot(u, u).sqrt(), dot(v, v).sqrt());
        let covered: Vec<usize> = self
            .parts
            .iter()
            .filter(|p| p.cover.is_some())
            .flat_map(|p| [p.ends.0, p.ends.1])
            .collect();
        self.points
            .iter()
            .enumerate()
            .map(|(i, point)| match point {
                Point::Prefix {
                    chain,
                    joints,
                    local: true,
                } if *joints >= head && covered.contains(&i) => {
                    let j = *joints;
                    let p =
                        kinematics::tail_point(chain, head, &initial[..j], &sin[..j], &cos[..j]);
                    let c = [dot(p, vw) / det, dot(p, wu) / det, dot(p, w) / det];
                    // Each point's rounding ε reaches the end as at most
                    // ε (1 + 2|α| + 2|β| + 2|γ| (|u| + |v|)).
                    let amplification =
                        1.0 + 2.0 * (c[0].abs() + c[1].abs() + c[2].abs() * (lu + lv));
                    if amplification <= MAX_AMPLIFICATION {
                        c
                    } else {
                        [f64::NAN; 3]
                    }
                }
                _ => [f64::NAN; 3],
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::{FRAME_SLACK, Point, frame_points, to_segment};
    use crate::robot::kinematics;
    use crate::scene::obstacles::scan::{affine, vectors};
    use crate::scene::{Scene, TEO_CLEAN, TEO_PAINT};

    /// On TEO's body, with the wrist at each scene's start and the
    /// shoulder and elbow spread over their ranges, the capsule ends
    /// placed from the frame (by the kernel's own arithmetic) agree with
    /// the kinematics' ends to within a thousandth of the slack the check
    /// adds for them; the forearm's, the wrist's and the hand's five
    /// capsules are placed.
    fn slices(p: &[Vec<f64>; 3]) -> [&[f64]; 3] {
        [&p[0][..], &p[1][..], &p[2][..]]
    }

    #[test]
    fn ends_placed_from_the_frame_agree_with_the_kinematics() {
        for text in [TEO_CLEAN, TEO_PAINT] {
            let scene = Scene::parse(text, "s.toml", None).unwrap();
            let (body, chain) = (&scene.body, &scene.chain);
            let head = 4;
            let tail = body.tail_points(head, &scene.initial);
            let count = body.points();
            assert_eq!(tail.len(), 2 * count);
            let placed: Vec<usize> = (0..count)
                .filter(|i| tail[count + i][0].is_finite())
                .collect();
            assert_eq!(placed.len(), 10, "five capsules' ends");
            let (o, w, t) = frame_points(chain, &body.points, head).unwrap();
            let at = |q: &[f64], i: usize| match &body.points[i] {
                Point::Fixed(p) => *p,
                Point::Prefix { chain, joints, .. } => kinematics::tool_point(chain, &q[..*joints]),
                Point::Tool => kinematics::tool_point(chain, q),
            };
            let mut worst: f64 = 0.0;
            for s in 0..200u32 {
                let mut q = scene.initial[..chain.dof()].to_vec();
                for (j, joint) in chain.joints()[..head].iter().enumerate() {
                    let j32 = u32::try_from(j).unwrap();
                    let u = f64::from((s * (7 + 2 * j32) + 3 * j32) % 200) / 199.0;
                    q[j] = joint.lower() + u * (joint.upper() - joint.lower());
                }
                let rows = |p: [f64; 3]| p.map(|v| vec![v]);
                let (po, pw, pt) = (rows(at(&q, o)), rows(at(&q, w)), rows(at(&q, t)));
                let mut frame = [0.0; 9];
                vectors([slices(&po), slices(&pw), slices(&pt)], &mut frame);
                for &i in &placed {
                    let mut p = [0.0; 3];
                    affine(slices(&po), &frame, tail[count + i], &mut p);
                    let e = at(&q, i);
                    let d = [0, 1, 2].map(|k| p[k] - e[k]);
                    worst = worst.max((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
                }
            }
            assert!(
                worst < FRAME_SLACK * 1e-3,
                "a placed end is {worst} m from the kinematics' end"
            );
        }
    }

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
