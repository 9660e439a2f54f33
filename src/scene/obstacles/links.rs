//! The body as the robot describes it: capsules fitted to each link's
//! collision geometry ([`crate::robot::collision`]) instead of the scene's
//! radii about the joint-to-joint segments.
//!
//! A capsule's ends are points fixed in its link's frame, computed like
//! the joint origins (the chain's first joints with the end as their tool
//! point); its reach from the first joint's origin is the joint offsets'
//! lengths up to its link plus the end's distance from the link frame's
//! origin, whatever the joint values. The tool point and the held object
//! (the segment from the tip frame's origin to the tool point, of the
//! scene's `hand_radius`) stay parts, as in the radii model: a brush's tip
//! may touch a wall, the hand holding it may not.

use super::{Body, CollisionSpec, DEFAULT_MARGIN, Obstacle, Part, Point, arm_points, cover, dot};
use crate::robot::collision::Capsule;
use crate::robot::{Chain, JointKind, Transform};

impl Body {
    /// The tool point, the held object and `capsules` (each in the chain's
    /// frame after its `joints` first joints; those of the fixed body,
    /// `joints` = 0, and of joints beyond the chain are left out), and the
    /// pairs that can touch `obstacles`. `spec`'s `link_radius` is not
    /// used.
    ///
    /// # Errors
    /// A message for a negative or non-finite margin or hand radius, or a
    /// capsule with a non-finite end or radius.
    pub fn with_capsules(
        chain: &Chain,
        spec: &CollisionSpec,
        obstacles: Vec<Obstacle>,
        capsules: &[Capsule],
    ) -> Result<Self, String> {
        let margin = spec.margin.unwrap_or(DEFAULT_MARGIN);
        let hand = spec.hand_radius.unwrap_or(0.0);
        super::check_lengths(&[("margin", margin), ("hand_radius", hand)])?;
        let (mut points, names, mut reach, first) = arm_points(chain)?;
        let joints = chain.joints();
        let unbounded = joints.iter().any(|j| j.kind() == JointKind::Prismatic);
        // The tool point stays last.
        let tool_point = points.pop().unwrap_or(Point::Tool);
        let tool_reach = reach.pop().unwrap_or(0.0);
        let tip = points.len().saturating_sub(1);
        let mut parts = vec![Part {
            name: "tool point".into(),
            ends: (usize::MAX, usize::MAX),
            radius: 0.0,
            half_length: 0.0,
            cover: None,
        }];
        let mut extra = Vec::new();
        for (c, capsule) in capsules.iter().enumerate() {
            let k = capsule.joints;
            if k == 0 || k > joints.len() {
                continue;
            }
            if !(capsule.radius.is_finite()
                && capsule.radius >= 0.0
                && capsule.a.iter().chain(&capsule.b).all(|v| v.is_finite()))
            {
                return Err(format!(
                    "capsule {c} of link `{}`: ends and radius must be finite, the radius ≥ 0",
                    capsule.link
                ));
            }
            // The offsets from the first joint's origin to link k's frame.
            let offsets: f64 = joints[1..k]
                .iter()
                .map(|j| {
                    let t = j.origin().translation;
                    dot(t, t).sqrt()
                })
                .sum();
            let mut end = |p: [f64; 3]| -> Result<usize, String> {
                let local = Chain::new(
                    chain.robot(),
                    chain.base(),
                    capsule.link.as_str(),
                    joints[..k].to_vec(),
                    Transform::IDENTITY,
                    p,
                )
                .map_err(|e| e.to_string())?;
                points.push(Point::Prefix {
                    chain: Box::new(local),
                    joints: k,
                    local: true,
                });
                reach.push(if unbounded {
                    f64::INFINITY
                } else {
                    offsets + dot(p, p).sqrt()
                });
                Ok(points.len() - 1)
            };
            let (a, b) = (end(capsule.a)?, end(capsule.b)?);
            // The far end second: it settles pairs (`Body::settle`).
            let ends = if reach[a] > reach[b] { (b, a) } else { (a, b) };
            let d = [0, 1, 2].map(|j| capsule.b[j] - capsule.a[j]);
            let nth = capsules[..c]
                .iter()
                .filter(|o| o.link == capsule.link)
                .count();
            extra.push(Part {
                name: format!("link {} capsule {nth}", capsule.link),
                ends,
                radius: capsule.radius,
                half_length: 0.5 * dot(d, d).sqrt(),
                cover: None,
            });
        }
        points.push(tool_point);
        reach.push(tool_reach);
        let tool = points.len() - 1;
        parts[0].ends = (tool, tool);
        let kept = capsules
            .iter()
            .filter(|c| (1..=joints.len()).contains(&c.joints));
        cover::cover_all(chain, &points, &reach, &mut extra, kept);
        let offset = chain.tip_offset().rotate(chain.tool());
        if dot(offset, offset) > 0.0 {
            // The held object: from the last point before the tool point
            // (the tip frame's origin, or the last joint origin before it)
            // to the tool point; none when the tool point is that point.
            parts.push(Part {
                name: format!("held object {} → tool point", names[tip]),
                ends: (tip, tool),
                radius: hand,
                half_length: 0.5 * (tool_reach - reach[tip]),
                cover: None,
            });
        }
        parts.extend(extra);
        let mut body = Self::assemble(obstacles, margin, parts, points, &reach, first);
        body.arm = Some(Box::new(chain.clone()));
        Ok(body)
    }
}
