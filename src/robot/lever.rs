//! How far a point carried by a chain can move when its joints move: the
//! lever arms behind the search's pruning bounds ([`crate::task`]'s
//! `bound` module) and the execution kernel's skipping of samples that
//! provably change nothing ([`crate::execute`]).
//!
//! Write the point as p(q) = O₁ M₁(q₁) O₂ M₂(q₂) ⋯ Oₙ Mₙ(qₙ) T t, with Oⱼ
//! joint j's constant origin, Mⱼ its motion, T the tip offset and t the
//! tool point, and bⱼ = Oⱼ₊₁ Mⱼ₊₁ ⋯ T t the point in joint j's frame
//! (before its motion). Changing q_j alone by δ rotates bⱼ about an axis
//! through that frame's origin and then maps it by a rigid transform, so
//! the point moves along a chord of length 2ρ sin(|δ|/2) ≤ ρ|δ|, ρ being
//! bⱼ's distance from the axis; a prismatic joint moves it by |δ|. Going
//! from q to q + Δ one joint at a time, the triangle inequality gives
//!
//! ‖p(q + Δ) − p(q)‖ ≤ Σⱼ Lⱼ |Δⱼ|,
//!
//! for any Lⱼ ≥ ρⱼ over every configuration (a *lever arm*).
//! [`lever_arms`] computes them with the joints the library does not move
//! held at known values, which tightens them: tip to base, bⱼ is known
//! exactly while only fixed joints lie beyond joint j; past the last
//! moving joint only its length is bounded (by the exact maximum of |O b|
//! over a full turn of a revolute joint about a known b, then by the
//! triangle inequality, adding the largest |q| of a prismatic joint's
//! range).

use super::{Chain, Joint, JointKind, Transform, kinematics};

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Joint `joint`'s motion by `q` and then its origin, applied to `v`.
/// Written out (no `map` over the axes): it is the action bound's inner
/// loop.
#[inline]
pub(crate) fn carry(joint: &Joint, q: f64, v: [f64; 3]) -> [f64; 3] {
    let a = joint.axis().vector();
    let moved = if joint.kind() == JointKind::Prismatic {
        [v[0] + q * a[0], v[1] + q * a[1], v[2] + q * a[2]]
    } else {
        rotate(a, q, v)
    };
    joint.origin().apply(moved)
}

/// Rotates `p` by `angle` about the unit axis `a` (Rodrigues).
#[inline]
fn rotate(a: [f64; 3], angle: f64, p: [f64; 3]) -> [f64; 3] {
    let (s, c) = kinematics::sin_cos(angle);
    let cross = [
        a[1] * p[2] - a[2] * p[1],
        a[2] * p[0] - a[0] * p[2],
        a[0] * p[1] - a[1] * p[0],
    ];
    let k = dot(a, p) * (1.0 - c);
    [
        p[0] * c + cross[0] * s + a[0] * k,
        p[1] * c + cross[1] * s + a[1] * k,
        p[2] * c + cross[2] * s + a[2] * k,
    ]
}

/// `v`'s distance from the line through the origin along unit `a`.
fn off_axis(a: [f64; 3], v: [f64; 3]) -> f64 {
    let along = dot(a, v);
    norm([0, 1, 2].map(|i| v[i] - along * a[i])).max(0.0)
}

/// The largest |O(R(θ) b)| over all θ, with R(θ) the rotation about the
/// unit axis `a`: b's component along the axis stays, its perpendicular
/// part turns on a circle of radius ρ, and the translation's parts add.
fn farthest_turn(origin: &Transform, a: [f64; 3], b: [f64; 3]) -> f64 {
    // |O v| = |R_O v + t| = |v + R_Oᵀ t|.
    let t = origin.translation;
    let w = match origin.rotation {
        None => t,
        Some(r) => [0, 1, 2].map(|j| r[0][j] * t[0] + r[1][j] * t[1] + r[2][j] * t[2]),
    };
    let along = dot(a, b) + dot(a, w);
    let (rho, w_perp) = (off_axis(a, b), off_axis(a, w));
    (along * along + (rho + w_perp) * (rho + w_perp)).sqrt()
}

/// Per chain joint, a lever arm Lⱼ (see the module docs): `moving[j]` for
/// the joints the library moves, the others held at `initial`. A lever arm
/// is ∞ where nothing bounds it.
///
/// # Panics
/// If `initial` or `moving` is shorter than the chain.
#[must_use]
pub fn lever_arms(chain: &Chain, initial: &[f64], moving: &[bool]) -> Vec<f64> {
    let joints = chain.joints();
    let mut arms = vec![0.0; joints.len()];
    // The tool point in the current joint's frame, while it is known
    // exactly, and a bound on its length (its length while known).
    let mut exact = Some(chain.tip_offset().apply(chain.tool()));
    let mut length = exact.map_or(0.0, norm);
    for (j, joint) in joints.iter().enumerate().rev() {
        let a = joint.axis().vector();
        let prismatic = joint.kind() == JointKind::Prismatic;
        arms[j] = if prismatic {
            1.0
        } else {
            exact.map_or(length, |b| off_axis(a, b))
        };
        // Into the parent frame: b ← O (M(q) b).
        let origin = joint.origin();
        let t = norm(origin.translation);
        (exact, length) = match (exact, moving[j], prismatic) {
            (Some(b), false, _) => {
                let v = carry(joint, initial[j], b);
                (Some(v), norm(v))
            }
            (Some(b), true, false) => (None, farthest_turn(origin, a, b)),
            // |O (b + q a)| ≤ |t| + |b| + |q|.
            (_, true, true) => (
                None,
                t + length + joint.lower().abs().max(joint.upper().abs()),
            ),
            (None, false, true) => (None, t + length + initial[j].abs()),
            // A rotation keeps the length.
            (None, _, false) => (None, t + length),
        };
    }
    arms
}
