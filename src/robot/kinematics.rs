//! Forward kinematics: pure functions of the joint vector.
//!
//! The tool point is computed from the tip back to the base: start from the
//! tool offset, then for each joint, last to first, apply its motion (a
//! rotation about, or translation along, its axis) and then its constant
//! origin. Moving a *point* through the chain costs a few products per
//! joint, where composing 4×4 transforms base-first would cost a matrix
//! product each. Axis-aligned axes and identity origins (all of TEO's)
//! take the cheap paths.
//!
//! [`tool_points`] is the batched form for the search: configurations come
//! joint-major (structure of arrays), and each joint is applied to a chunk
//! of samples in a tight loop the compiler vectorizes. [`tool_point`] runs
//! the very same per-sample arithmetic, so the two agree bit for bit.
//!
//! On x86-64 CPUs with AVX2 the batched kernel runs a copy compiled for
//! AVX2, chosen at run time; the results are the same bits (IEEE
//! arithmetic, no fused multiply-add).
//!
//! Sines and cosines come from [`sin_cos`], a branch-free fdlibm-style
//! polynomial that vectorizes, unlike the platform's `sin`. It is accurate
//! to about one ulp for |x| < 10⁵ rad, and deterministic across platforms.
//! Its reduction breaks down past about 10¹⁵ rad, so joint values of 10⁵
//! rad or more (only a continuous joint or an unchecked configuration has
//! them) take the platform's `sin_cos` instead, value by value: the
//! kinematics stays exact, and terminates, for every finite input.
//!
//! [`Pose::quaternion`] extracts the orientation in closed form
//! (Shepperd's method), with no iteration to converge.
//!
//! [`pose`] composes full transforms base-first to also give the tool
//! orientation; its position agrees with [`tool_point`] to rounding.
//!
//! ## References
//! - R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, ch. 2.
//! - Sun Microsystems fdlibm, `k_sin.c` and `k_cos.c`: the polynomial
//!   coefficients of [`sin_cos`].

// The kernel is inlined whole into its AVX2 copy, on purpose.
#![allow(clippy::inline_always)]

use super::joint::Direction;
use super::{Chain, JointKind};

/// Samples per chunk in [`tool_points`]: the working set stays in L1.
const CHUNK: usize = 64;

/// Below this magnitude (rad) [`sin_cos`] is accurate to about an ulp;
/// from it on, the platform's `sin_cos` is used.
const FAST_TRIG_LIMIT: f64 = 1e5;

/// `(sin x, cos x)` for any `x`: [`sin_cos`] where it is accurate, the
/// platform's beyond.
#[inline]
fn sin_cos_any(x: f64) -> (f64, f64) {
    if x.abs() < FAST_TRIG_LIMIT {
        sin_cos(x)
    } else {
        x.sin_cos()
    }
}

/// `(sin x, cos x)`, branch-free so that loops over it vectorize.
///
/// Cody–Waite reduction by π/2 with a three-part constant, then fdlibm's
/// minimax kernels on [−π/4, π/4]. Accurate to about 1 ulp for
/// |x| < 10⁵; beyond that the reduction loses precision gradually.
#[inline(always)]
#[must_use]
// The constants are fdlibm's, digit for digit, so they can be checked.
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
    // Adding 1.5·2⁵² rounds to an integer held in the low mantissa bits.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
    const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
    const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
    const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;

    let shifted = x * FRAC_2_PI + ROUND;
    let quadrant = shifted.to_bits();
    let k = shifted - ROUND;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;

    let z = r * r;
    let sin_poly = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    let sin_r = r + z * r * (S1 + z * sin_poly);
    let cos_poly = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos_r = w + (((1.0 - w) - hz) + z * cos_poly);

    // Quadrant q = k mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    let swap = (quadrant & 1).wrapping_neg();
    let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
    let sin_bits = (cb & swap) | (sb & !swap);
    let cos_bits = (sb & swap) | (cb & !swap);
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(sin_bits ^ sin_sign),
        f64::from_bits(cos_bits ^ cos_sign),
    )
}

/// Joint values `start + Δ` with their sines and cosines by angle
/// addition from the start's (`s0`, `c0`) and each offset's (`sin_d`,
/// `cos_d`): a few products per value instead of a polynomial. Writes
/// `q`, `sin` and `cos`, one per offset. The same bits on every CPU, as
/// [`tool_points`] (the AVX2 copy has no fused multiply-add either).
///
/// # Panics
/// If the slices' lengths differ.
pub fn add_angles(
    start: f64,
    (s0, c0): (f64, f64),
    [deltas, sin_d, cos_d]: [&[f64]; 3],
    [q, sin, cos]: [&mut [f64]; 3],
) {
    let n = deltas.len();
    // Each length on its own: comparing them as arrays calls `memcmp`.
    assert!(
        sin_d.len() == n && cos_d.len() == n && q.len() == n && sin.len() == n && cos.len() == n,
        "add_angles: one value, sine and cosine per offset"
    );
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, as checked on the line above.
        #[allow(unsafe_code)]
        unsafe {
            add_angles_avx2(start, s0, c0, deltas, sin_d, cos_d, q, sin, cos);
        }
        return;
    }
    add_angles_in(start, s0, c0, [deltas, sin_d, cos_d], [q, sin, cos]);
}

/// [`add_angles`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
// Each slice its own argument: the compiler knows they do not overlap
// (it does not for slices in an array), and the loop vectorizes.
#[allow(clippy::too_many_arguments)]
fn add_angles_avx2(
    start: f64,
    s0: f64,
    c0: f64,
    deltas: &[f64],
    sin_d: &[f64],
    cos_d: &[f64],
    q: &mut [f64],
    sin: &mut [f64],
    cos: &mut [f64],
) {
    add_angles_in(start, s0, c0, [deltas, sin_d, cos_d], [q, sin, cos]);
}

#[inline(always)]
fn add_angles_in(
    start: f64,
    s0: f64,
    c0: f64,
    [deltas, sin_d, cos_d]: [&[f64]; 3],
    [q, sin, cos]: [&mut [f64]; 3],
) {
    // Equal lengths, seen by the compiler: no bounds checks, and the
    // loop vectorizes.
    let n = deltas.len();
    let (sin_d, cos_d, q, sin, cos) = (
        &sin_d[..n],
        &cos_d[..n],
        &mut q[..n],
        &mut sin[..n],
        &mut cos[..n],
    );
    for k in 0..n {
        q[k] = start + deltas[k];
        sin[k] = s0 * cos_d[k] + c0 * sin_d[k];
        cos[k] = c0 * cos_d[k] - s0 * sin_d[k];
    }
}

#[inline(always)]
fn rotate_x(c: f64, s: f64, [x, y, z]: [f64; 3]) -> [f64; 3] {
    [x, c * y - s * z, s * y + c * z]
}

#[inline(always)]
fn rotate_y(c: f64, s: f64, [x, y, z]: [f64; 3]) -> [f64; 3] {
    [c * x + s * z, y, c * z - s * x]
}

#[inline(always)]
fn rotate_z(c: f64, s: f64, [x, y, z]: [f64; 3]) -> [f64; 3] {
    [c * x - s * y, s * x + c * y, z]
}

/// Rodrigues: p c + (a × p) s + a (a·p)(1 − c).
#[inline(always)]
fn rotate_about(a: [f64; 3], c: f64, s: f64, p: [f64; 3]) -> [f64; 3] {
    let cross = [
        a[1] * p[2] - a[2] * p[1],
        a[2] * p[0] - a[0] * p[2],
        a[0] * p[1] - a[1] * p[0],
    ];
    let k = (a[0] * p[0] + a[1] * p[1] + a[2] * p[2]) * (1.0 - c);
    [
        p[0] * c + cross[0] * s + a[0] * k,
        p[1] * c + cross[1] * s + a[1] * k,
        p[2] * c + cross[2] * s + a[2] * k,
    ]
}

/// The tool point in the world (base) frame, metres.
///
/// # Panics
/// If `q.len()` differs from the chain's number of joints.
#[must_use]
pub fn tool_point(chain: &Chain, q: &[f64]) -> [f64; 3] {
    let (mut x, mut y, mut z) = ([0.0], [0.0], [0.0]);
    tool_points(chain, q, &mut x, &mut y, &mut z);
    [x[0], y[0], z[0]]
}

/// Tool points of `n = x.len()` configurations at once.
///
/// `q` is joint-major: joint `j` of sample `i` is `q[j * n + i]`. The
/// results go to `x`, `y`, `z` (world frame, metres). No allocation.
///
/// # Panics
/// If `q.len() != chain.dof() * n` or the output slices differ in length.
pub fn tool_points(chain: &Chain, q: &[f64], x: &mut [f64], y: &mut [f64], z: &mut [f64]) {
    assert!(
        q.len() == chain.dof() * x.len(),
        "tool_points: q must hold dof × n values"
    );
    dispatch(chain, Span::whole(chain), q, None, x, y, z);
}

/// [`tool_points`] with the joints' sines and cosines given, joint-major
/// like `q` (`sin[j * n + i]`): for callers that get them cheaper than
/// [`sin_cos`], such as a primitive's samples by angle addition. Entries of
/// prismatic joints are ignored.
///
/// # Panics
/// If any slice has the wrong length.
pub fn tool_points_with_trig(
    chain: &Chain,
    q: &[f64],
    sin: &[f64],
    cos: &[f64],
    x: &mut [f64],
    y: &mut [f64],
    z: &mut [f64],
) {
    assert!(
        sin.len() == q.len() && cos.len() == q.len() && q.len() == chain.dof() * x.len(),
        "one sine and cosine per joint value, dof × n of each"
    );
    dispatch(chain, Span::whole(chain), q, Some((sin, cos)), x, y, z);
}

/// The tool point in the frame of the link that joint `joints` (0-based)
/// hangs from: where the chain's joints from `joints` on (their origins
/// and motions), at the values `q` with their sines and cosines `sin`,
/// `cos` (one each per chain joint), put it. For
/// [`head_points_with_trig`]: when those joints keep their values over
/// many configurations, the two give, bit for bit, what
/// [`tool_points_with_trig`] gives with every joint per configuration.
///
/// # Panics
/// If `joints` exceeds the chain's joints or a slice is shorter than them.
#[must_use]
pub fn tail_point(chain: &Chain, joints: usize, q: &[f64], sin: &[f64], cos: &[f64]) -> [f64; 3] {
    let dof = chain.dof();
    let (mut x, mut y, mut z) = ([0.0], [0.0], [0.0]);
    let span = Span {
        joints: joints..dof,
        from: chain.tip_offset().apply(chain.tool()),
    };
    dispatch(
        chain,
        span,
        &q[..dof],
        Some((&sin[..dof], &cos[..dof])),
        &mut x,
        &mut y,
        &mut z,
    );
    [x[0], y[0], z[0]]
}

/// [`tool_points_with_trig`] over the chain's first `joints` joints only
/// (`q`, `sin`, `cos` hold their rows, joint-major), from the point `from`
/// in the frame of the link joint `joints` hangs from ([`tail_point`]'s).
///
/// # Panics
/// If `joints` exceeds the chain's joints or a slice has the wrong length.
#[allow(clippy::too_many_arguments)]
pub fn head_points_with_trig(
    chain: &Chain,
    joints: usize,
    from: [f64; 3],
    q: &[f64],
    sin: &[f64],
    cos: &[f64],
    x: &mut [f64],
    y: &mut [f64],
    z: &mut [f64],
) {
    let n = x.len();
    assert!(
        joints <= chain.dof()
            && q.len() == joints * n
            && sin.len() == q.len()
            && cos.len() == q.len(),
        "head_points_with_trig: one value, sine and cosine per head joint and sample"
    );
    let span = Span {
        joints: 0..joints,
        from,
    };
    dispatch(chain, span, q, Some((sin, cos)), x, y, z);
}

type Trig<'a> = Option<(&'a [f64], &'a [f64])>;

/// The joints a kinematics pass applies (rows `j * n` of its values, from
/// the last to the first) and the point it starts from, in the frame of
/// the last one's child link.
#[derive(Clone)]
struct Span {
    joints: std::ops::Range<usize>,
    from: [f64; 3],
}

impl Span {
    /// The whole chain, from the tool point.
    fn whole(chain: &Chain) -> Self {
        Self {
            joints: 0..chain.dof(),
            from: chain.tip_offset().apply(chain.tool()),
        }
    }
}

fn dispatch(
    chain: &Chain,
    span: Span,
    q: &[f64],
    trig: Trig<'_>,
    x: &mut [f64],
    y: &mut [f64],
    z: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, as checked on the line above.
        #[allow(unsafe_code)]
        unsafe {
            points_avx2(chain, span, q, trig, x, y, z);
        }
        return;
    }
    points_in_chunks(chain, span, q, trig, x, y, z);
}

/// The same code compiled for AVX2: twice the lanes of the SSE2 baseline.
/// IEEE arithmetic without contraction gives the same bits either way.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn points_avx2(
    chain: &Chain,
    span: Span,
    q: &[f64],
    trig: Trig<'_>,
    x: &mut [f64],
    y: &mut [f64],
    z: &mut [f64],
) {
    points_in_chunks(chain, span, q, trig, x, y, z);
}

#[inline(always)]
fn points_in_chunks(
    chain: &Chain,
    Span { joints, from }: Span,
    q: &[f64],
    trig: Trig<'_>,
    x: &mut [f64],
    y: &mut [f64],
    z: &mut [f64],
) {
    let n = x.len();
    assert!(
        y.len() == n && z.len() == n && q.len() >= joints.end * n,
        "tool_points: q must hold dof × n values and x, y, z n each"
    );
    let start = from;
    let mut sin = [0.0; CHUNK];
    let mut cos = [0.0; CHUNK];
    let mut begin = 0;
    while begin < n {
        let end = n.min(begin + CHUNK);
        let len = end - begin;
        let (px, py, pz) = (&mut x[begin..end], &mut y[begin..end], &mut z[begin..end]);
        px.fill(start[0]);
        py.fill(start[1]);
        pz.fill(start[2]);
        for (j, joint) in chain.joints()[joints.clone()]
            .iter()
            .enumerate()
            .map(|(i, joint)| (joints.start + i, joint))
            .rev()
        {
            let range = j * n + begin..j * n + end;
            let qj = &q[range.clone()];
            let (s, c) = if let Some((s, c)) = trig {
                (&s[range.clone()], &c[range])
            } else {
                if joint.kind() != JointKind::Prismatic {
                    for ((s, c), v) in sin.iter_mut().zip(cos.iter_mut()).zip(qj) {
                        (*s, *c) = sin_cos(*v);
                    }
                    // Rare, and kept out of the loop above so it vectorizes.
                    if qj.iter().any(|v| v.abs() >= FAST_TRIG_LIMIT || v.is_nan()) {
                        for ((s, c), v) in sin.iter_mut().zip(cos.iter_mut()).zip(qj) {
                            (*s, *c) = sin_cos_any(*v);
                        }
                    }
                }
                (&sin[..len], &cos[..len])
            };
            apply_joint(joint, qj, s, c, px, py, pz);
        }
        begin = end;
    }
}

/// Applies one joint's motion, then its origin, to a chunk of points.
///
/// Every (axis, origin) combination gets its own monomorphized loop, so
/// the inner loop has no branch and vectorizes.
#[inline(always)]
fn apply_joint(
    joint: &super::Joint,
    q: &[f64],
    sin: &[f64],
    cos: &[f64],
    px: &mut [f64],
    py: &mut [f64],
    pz: &mut [f64],
) {
    let t = joint.origin().translation;
    let points = Points {
        q,
        sin,
        cos,
        px,
        py,
        pz,
    };
    match joint.origin().rotation {
        None => move_points(joint, points, |[x, y, z]| [x + t[0], y + t[1], z + t[2]]),
        Some(r) => move_points(joint, points, |p| {
            [
                r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2] + t[0],
                r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2] + t[1],
                r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + t[2],
            ]
        }),
    }
}

/// A chunk of samples: joint values, their trig, and the points moved.
struct Points<'a> {
    q: &'a [f64],
    sin: &'a [f64],
    cos: &'a [f64],
    px: &'a mut [f64],
    py: &'a mut [f64],
    pz: &'a mut [f64],
}

#[inline(always)]
fn move_points(joint: &super::Joint, points: Points<'_>, origin: impl Fn([f64; 3]) -> [f64; 3]) {
    match (joint.kind(), joint.axis().direction()) {
        (JointKind::Prismatic, _) => {
            let a = joint.axis().vector();
            sweep(points, |v, _, _, p| {
                origin([p[0] + a[0] * v, p[1] + a[1] * v, p[2] + a[2] * v])
            });
        }
        (_, Direction::X { sign }) => sweep(points, |_, s, c, p| origin(rotate_x(c, sign * s, p))),
        (_, Direction::Y { sign }) => sweep(points, |_, s, c, p| origin(rotate_y(c, sign * s, p))),
        (_, Direction::Z { sign }) => sweep(points, |_, s, c, p| origin(rotate_z(c, sign * s, p))),
        (_, Direction::General(a)) => sweep(points, |_, s, c, p| origin(rotate_about(a, c, s, p))),
    }
}

#[inline(always)]
fn sweep(points: Points<'_>, f: impl Fn(f64, f64, f64, [f64; 3]) -> [f64; 3]) {
    let Points {
        q,
        sin,
        cos,
        px,
        py,
        pz,
    } = points;
    // Indexed, every slice cut to one length first: the loop has no
    // bounds checks and vectorizes (a zip of six iterators did not).
    let n = px.len();
    let (q, sin, cos, py, pz) = (&q[..n], &sin[..n], &cos[..n], &mut py[..n], &mut pz[..n]);
    for k in 0..n {
        [px[k], py[k], pz[k]] = f(q[k], sin[k], cos[k], [px[k], py[k], pz[k]]);
    }
}

/// A tool pose: position (metres) and rotation matrix, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Tool point, metres.
    pub position: [f64; 3],
    /// Row-major rotation of the tip frame.
    pub rotation: [[f64; 3]; 3],
}

impl Pose {
    /// The rotation as a unit quaternion `[qx, qy, qz, qw]`, with `qw ≥ 0`.
    ///
    /// Closed form (Shepperd's method): of 4w², 4x², 4y², 4z², each a
    /// linear function of the diagonal, the largest is square-rooted and
    /// the other components follow from sums and differences of the
    /// off-diagonal entries divided by it, which is never small. Rounding
    /// in the matrix is absorbed by normalizing. No iteration, so it
    /// terminates for any input (a non-finite matrix gives NaN).
    ///
    /// ## References
    /// - S. W. Shepperd, "Quaternion from rotation matrix", *Journal of
    ///   Guidance and Control* 1(3), 1978.
    #[must_use]
    pub fn quaternion(&self) -> [f64; 4] {
        let r = &self.rotation;
        let trace = r[0][0] + r[1][1] + r[2][2];
        // 4w², 4x², 4y², 4z².
        let squares = [
            1.0 + trace,
            1.0 + 2.0 * r[0][0] - trace,
            1.0 + 2.0 * r[1][1] - trace,
            1.0 + 2.0 * r[2][2] - trace,
        ];
        let largest = (1..4).fold(
            0,
            |best, k| {
                if squares[k] > squares[best] { k } else { best }
            },
        );
        let s = 2.0 * squares[largest].sqrt();
        let [x, y, z, w] = match largest {
            0 => [
                (r[2][1] - r[1][2]) / s,
                (r[0][2] - r[2][0]) / s,
                (r[1][0] - r[0][1]) / s,
                s / 4.0,
            ],
            1 => [
                s / 4.0,
                (r[0][1] + r[1][0]) / s,
                (r[0][2] + r[2][0]) / s,
                (r[2][1] - r[1][2]) / s,
            ],
            2 => [
                (r[0][1] + r[1][0]) / s,
                s / 4.0,
                (r[1][2] + r[2][1]) / s,
                (r[0][2] - r[2][0]) / s,
            ],
            _ => [
                (r[0][2] + r[2][0]) / s,
                (r[1][2] + r[2][1]) / s,
                s / 4.0,
                (r[1][0] - r[0][1]) / s,
            ],
        };
        let norm = (x * x + y * y + z * z + w * w).sqrt();
        let sign = if w < 0.0 { -1.0 } else { 1.0 };
        [x, y, z, w].map(|v| sign * v / norm)
    }
}

/// The full tool pose, composing transforms from the base outwards.
///
/// # Panics
/// If `q.len()` differs from the chain's number of joints.
#[must_use]
pub fn pose(chain: &Chain, q: &[f64]) -> Pose {
    assert_eq!(q.len(), chain.dof(), "pose: one value per joint");
    let mut acc = super::Transform {
        rotation: Some(IDENTITY),
        translation: [0.0; 3],
    };
    for (joint, &v) in chain.joints().iter().zip(q) {
        acc = acc.compose(joint.origin());
        let motion = if joint.kind() == JointKind::Prismatic {
            super::Transform {
                rotation: None,
                translation: joint.axis().vector().map(|a| a * v),
            }
        } else {
            let (s, c) = sin_cos_any(v);
            let a = joint.axis().vector();
            // Row i holds R e_i, the i-th column of R: transpose after.
            let columns = IDENTITY.map(|e| rotate_about(a, c, s, e));
            super::Transform {
                rotation: Some(transpose(columns)),
                translation: [0.0; 3],
            }
        };
        acc = acc.compose(&motion);
    }
    acc = acc.compose(chain.tip_offset());
    Pose {
        position: acc.apply(chain.tool()),
        rotation: acc.rotation.unwrap_or(IDENTITY),
    }
}

/// The world origins of every joint's frame (`out[k]` for joint k, before
/// its own motion) and of the tip frame (`out[dof]`) at one
/// configuration, composing transforms from the base outwards, with the
/// joints' sines and cosines given (one per joint, as `q`; ignored for
/// prismatic joints). Scalar, no allocation; agrees with the tip-to-base
/// kernel to rounding, not bit for bit. An `out` of m ≤ dof entries gets
/// the first m joints' origins only, and the walk stops there.
///
/// # Panics
/// If `out` is empty, or `q`, `sin` or `cos` is shorter than the joints
/// walked.
pub fn frame_origins_with_trig(
    chain: &Chain,
    q: &[f64],
    sin: &[f64],
    cos: &[f64],
    out: &mut [[f64; 3]],
) {
    // The frame so far: rotation as columns (the frame's axes in the
    // world) and origin.
    let mut axes = IDENTITY;
    let mut origin = [0.0; 3];
    let carry = |axes: &[[f64; 3]; 3], v: [f64; 3]| {
        [0, 1, 2].map(|i| axes[0][i] * v[0] + axes[1][i] * v[1] + axes[2][i] * v[2])
    };
    for (k, joint) in chain.joints().iter().enumerate() {
        let o = joint.origin();
        let t = carry(&axes, o.translation);
        origin = [origin[0] + t[0], origin[1] + t[1], origin[2] + t[2]];
        if let Some(r) = o.rotation {
            // Column j of R·r is R (column j of r).
            axes = [0, 1, 2].map(|j| carry(&axes, [r[0][j], r[1][j], r[2][j]]));
        }
        out[k] = origin;
        if k + 1 == out.len() {
            return;
        }
        if joint.kind() == JointKind::Prismatic {
            let t = carry(&axes, joint.axis().vector().map(|a| a * q[k]));
            origin = [origin[0] + t[0], origin[1] + t[1], origin[2] + t[2]];
            continue;
        }
        let (c, s) = (cos[k], sin[k]);
        // A rotation about a frame axis turns the other two columns.
        let turn = |u: [f64; 3], w: [f64; 3], s: f64| {
            (
                [0, 1, 2].map(|i| c * u[i] + s * w[i]),
                [0, 1, 2].map(|i| c * w[i] - s * u[i]),
            )
        };
        match joint.axis().direction() {
            Direction::X { sign } => (axes[1], axes[2]) = turn(axes[1], axes[2], sign * s),
            Direction::Y { sign } => (axes[2], axes[0]) = turn(axes[2], axes[0], sign * s),
            Direction::Z { sign } => (axes[0], axes[1]) = turn(axes[0], axes[1], sign * s),
            Direction::General(a) => {
                let m = IDENTITY.map(|e| rotate_about(a, c, s, e));
                axes = m.map(|col| carry(&axes, col));
            }
        }
    }
    out[chain.dof()] = {
        let t = carry(&axes, chain.tip_offset().translation);
        [origin[0] + t[0], origin[1] + t[1], origin[2] + t[2]]
    };
}

/// The world positions of the base, each joint's frame, the tip and the
/// tool point: the arm as a polyline, for drawing.
///
/// # Panics
/// If `q.len()` differs from the chain's number of joints.
#[must_use]
pub fn joint_points(chain: &Chain, q: &[f64]) -> Vec<[f64; 3]> {
    assert_eq!(q.len(), chain.dof(), "joint_points: one value per joint");
    let mut points = vec![[0.0; 3]];
    for k in 0..chain.dof() {
        // The frame of joint k sits where the sub-chain up to it ends.
        let sub = chain.prefix(k + 1);
        let mut qk = q[..=k].to_vec();
        qk[k] = 0.0; // its own motion does not move its origin
        points.push(pose(&sub, &qk).position);
    }
    points.push(pose(&chain.without_tool(), q).position);
    points.push(pose(chain, q).position);
    points
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn transpose(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [m[0][i], m[1][i], m[2][i]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{self, parse_chain};
    use crate::series::parse_table;
    use proptest::prelude::*;

    /// Checks a Pinocchio fixture (see `tools/fk_golden.py`) to 1e-9.
    fn check_golden(chain: &Chain, fixture: &str, name: &str) {
        let table = parse_table(fixture, name).unwrap();
        assert_eq!(table.len(), 200);
        let columns: Vec<usize> = chain
            .joint_names()
            .map(|j| {
                table
                    .position(j)
                    .unwrap_or_else(|| panic!("{name}: no column {j}"))
            })
            .collect();
        let expected = |row: &[f64], col: &str| row[table.position(col).unwrap()];
        let mut worst = 0.0f64;
        for i in 0..table.len() {
            let row = table.row(i);
            let q: Vec<f64> = columns.iter().map(|&c| row[c]).collect();
            let p = tool_point(chain, &q);
            let pose = pose(chain, &q);
            let quat = pose.quaternion();
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                worst = worst.max((p[k] - expected(row, axis)).abs());
                worst = worst.max((pose.position[k] - expected(row, axis)).abs());
            }
            for (k, axis) in ["qx", "qy", "qz", "qw"].iter().enumerate() {
                worst = worst.max((quat[k] - expected(row, axis)).abs());
            }
        }
        assert!(
            worst < 1e-9,
            "{name}: worst deviation {worst:e} from Pinocchio"
        );
    }

    #[test]
    fn teo_matches_pinocchio() {
        check_golden(
            &robot::teo(),
            include_str!("../../tests/fixtures/fk_teo.csv"),
            "fk_teo.csv",
        );
    }

    #[test]
    fn ur5_with_rotated_origins_matches_pinocchio() {
        let chain = parse_chain(
            include_str!("../../tests/fixtures/ur5.urdf"),
            "ur5.urdf",
            None,
            Some("tool0"),
        )
        .unwrap()
        .with_tool([0.01, 0.02, 0.03])
        .unwrap();
        assert_eq!(chain.base(), "world");
        assert!(chain.joints().iter().any(|j| j.origin().rotation.is_some()));
        check_golden(
            &chain,
            include_str!("../../tests/fixtures/fk_ur5.csv"),
            "fk_ur5.csv",
        );
    }

    #[test]
    fn panda_matches_pinocchio() {
        let chain = parse_chain(
            include_str!("../../tests/fixtures/panda.urdf"),
            "panda.urdf",
            None,
            Some("panda_hand"),
        )
        .unwrap()
        .with_tool([0.0, 0.0, 0.1034])
        .unwrap();
        assert_eq!(chain.dof(), 7);
        check_golden(
            &chain,
            include_str!("../../tests/fixtures/fk_panda.csv"),
            "fk_panda.csv",
        );
    }

    #[test]
    fn sin_cos_matches_std_to_an_ulp_or_two() {
        let mut worst = 0.0f64;
        for i in -200_000..=200_000 {
            let x = f64::from(i) * 1e-4 + 1e-7 * f64::from(i % 7);
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 4.5e-16, "worst {worst:e}");
        for x in [
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            1e5,
        ] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() < 1e-11 && (c - x.cos()).abs() < 1e-11,
                "{x}"
            );
        }
    }

    /// The chain's last joints applied once ([`tail_point`]) and the
    /// others per sample ([`head_points_with_trig`]) give what every joint
    /// per sample gives, bit for bit, when the last ones keep their values:
    /// on TEO's arm and on the UR5 (rotated origins), at every split.
    #[test]
    fn tail_then_head_is_the_whole_chain_bit_for_bit() {
        let ur5 = parse_chain(
            include_str!("../../tests/fixtures/ur5.urdf"),
            "ur5.urdf",
            None,
            Some("tool0"),
        )
        .unwrap();
        for (name, chain) in [("teo", robot::teo()), ("ur5", ur5)] {
            let (dof, n) = (chain.dof(), 37);
            for head in 0..=dof {
                let mut q: Vec<f64> = (0..dof * n)
                    .map(|i| (f64::from(i as u32) * 0.61).sin() * 2.0)
                    .collect();
                // The tail's joints hold one value over the samples.
                for j in head..dof {
                    let v = q[j * n];
                    q[j * n..(j + 1) * n].fill(v);
                }
                let (sin, cos): (Vec<f64>, Vec<f64>) = q.iter().map(|v| sin_cos(*v)).unzip();
                let mut whole = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                tool_points_with_trig(
                    &chain,
                    &q,
                    &sin,
                    &cos,
                    &mut whole.0,
                    &mut whole.1,
                    &mut whole.2,
                );
                let at = |v: &[f64]| (0..dof).map(|j| v[j * n]).collect::<Vec<_>>();
                let from = tail_point(&chain, head, &at(&q), &at(&sin), &at(&cos));
                let rows = head * n;
                let mut split = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                head_points_with_trig(
                    &chain,
                    head,
                    from,
                    &q[..rows],
                    &sin[..rows],
                    &cos[..rows],
                    &mut split.0,
                    &mut split.1,
                    &mut split.2,
                );
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                for (a, b) in [
                    (&whole.0, &split.0),
                    (&whole.1, &split.1),
                    (&whole.2, &split.2),
                ] {
                    assert_eq!(bits(a), bits(b), "{name} split at {head}");
                }
            }
        }
    }

    #[test]
    fn dispatched_kernel_equals_baseline_kernel_bit_for_bit() {
        let chain = parse_chain(
            include_str!("../../tests/fixtures/ur5.urdf"),
            "ur5.urdf",
            None,
            Some("tool0"),
        )
        .unwrap();
        let n = 301;
        let q: Vec<f64> = (0..chain.dof() * n)
            .map(|i| (f64::from(i as u32) * 0.7).sin() * 3.0)
            .collect();
        let mut fast = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut base = fast.clone();
        tool_points(&chain, &q, &mut fast.0, &mut fast.1, &mut fast.2);
        points_in_chunks(
            &chain,
            Span::whole(&chain),
            &q,
            None,
            &mut base.0,
            &mut base.1,
            &mut base.2,
        );
        assert_eq!(fast, base);
    }

    /// The angle-addition helper: the same bits from the dispatched copy
    /// as from the baseline one, and the sines and cosines of the sums to
    /// rounding.
    #[test]
    fn added_angles_are_the_sums_with_their_trig() {
        let start = 1.3;
        let deltas: Vec<f64> = (0..37u32)
            .map(|i| (f64::from(i) * 0.37).sin() * 0.8)
            .collect();
        let n = deltas.len();
        let (sin_d, cos_d): (Vec<f64>, Vec<f64>) = deltas.iter().map(|d| sin_cos(*d)).unzip();
        let offsets = [deltas.as_slice(), &sin_d, &cos_d];
        let mut fast = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut base = fast.clone();
        let [q, s, c] = &mut fast;
        add_angles(start, sin_cos(start), offsets, [q, s, c]);
        let [q, s, c] = &mut base;
        let (s0, c0) = sin_cos(start);
        add_angles_in(start, s0, c0, offsets, [q, s, c]);
        assert_eq!(fast, base);
        for k in 0..n {
            let (sin, cos) = sin_cos(start + deltas[k]);
            assert_eq!(fast[0][k], start + deltas[k]);
            assert!((fast[1][k] - sin).abs() < 1e-15 && (fast[2][k] - cos).abs() < 1e-15);
        }
    }

    #[test]
    fn zero_configuration_of_teo_is_the_sum_of_the_origins() {
        // world→base 0.3, base→waist 0.1932, then the joint origins and the
        // hand, all without rotation.
        let p = tool_point(&robot::teo(), &[0.0; 6]);
        let expected = [
            0.0,
            -0.26292 - 0.084 + 0.00892,
            0.3 + 0.1932 + 0.305 - 0.329 - 0.202 - 0.2672,
        ];
        for k in 0..3 {
            assert!((p[k] - expected[k]).abs() < 1e-15, "{p:?} vs {expected:?}");
        }
    }

    fn pose_of(rotation: nalgebra::Rotation3<f64>) -> Pose {
        let m = rotation.matrix();
        Pose {
            position: [0.0; 3],
            rotation: [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]),
        }
    }

    #[test]
    fn quaternions_of_known_rotations() {
        use nalgebra::{Rotation3, Vector3};
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let pi = std::f64::consts::PI;
        for (rotation, expected) in [
            (Rotation3::identity(), [0.0, 0.0, 0.0, 1.0]),
            // Half turns: w = 0, each branch of the method in turn.
            (
                Rotation3::from_axis_angle(&Vector3::x_axis(), pi),
                [1.0, 0.0, 0.0, 0.0],
            ),
            (
                Rotation3::from_axis_angle(&Vector3::y_axis(), pi),
                [0.0, 1.0, 0.0, 0.0],
            ),
            (
                Rotation3::from_axis_angle(&Vector3::z_axis(), pi),
                [0.0, 0.0, 1.0, 0.0],
            ),
            (
                Rotation3::from_axis_angle(&Vector3::z_axis(), pi / 2.0),
                [0.0, 0.0, h, h],
            ),
            // -90° about x: qw ≥ 0 keeps the sign of the axis negative.
            (
                Rotation3::from_axis_angle(&Vector3::x_axis(), -pi / 2.0),
                [-h, 0.0, 0.0, h],
            ),
        ] {
            let q = pose_of(rotation).quaternion();
            for k in 0..4 {
                assert!((q[k] - expected[k]).abs() < 1e-15, "{q:?} vs {expected:?}");
            }
        }
    }

    #[test]
    fn extraction_and_kinematics_terminate_for_huge_and_non_finite_values() {
        // A joint value of 1e18 once made the iterative extraction loop
        // forever; a matrix of garbage must not either.
        let chain = robot::teo();
        for v in [1e5, 1e18, -1e300, f64::MAX] {
            let q = [v, 0.0, 0.0, 0.0, 0.0, 0.0];
            let pose = pose(&chain, &q);
            let quat = pose.quaternion();
            let norm = quat.iter().map(|x| x * x).sum::<f64>();
            assert!((norm - 1.0).abs() < 1e-12, "{v}: {quat:?}");
            // Exact trigonometry beyond the fast kernel's range, in both forms.
            let exact = pose.position;
            let batched = tool_point(&chain, &q);
            for k in 0..3 {
                assert!((exact[k] - batched[k]).abs() < 1e-14, "{v}");
                assert!(exact[k].abs() < 2.0, "{v}: {exact:?}");
            }
        }
        let garbage = Pose {
            position: [0.0; 3],
            rotation: [
                [1e22, -3e21, 7.0],
                [f64::MAX, 0.0, -1.0],
                [2.0, 5e300, 1e-300],
            ],
        };
        let q = garbage.quaternion();
        assert!(q.iter().all(|v| v.is_finite() || v.is_nan()), "{q:?}");
        let nan = Pose {
            position: [0.0; 3],
            rotation: [[f64::NAN; 3]; 3],
        };
        assert!(nan.quaternion().iter().all(|v| v.is_nan()));
    }

    fn teo_configuration() -> impl Strategy<Value = Vec<f64>> {
        let chain = robot::teo();
        chain
            .joints()
            .iter()
            .map(|j| j.lower()..=j.upper())
            .collect::<Vec<_>>()
    }

    proptest! {
        #[test]
        fn batched_equals_scalar_bit_for_bit(qs in prop::collection::vec(teo_configuration(), 1..150)) {
            let chain = robot::teo();
            let n = qs.len();
            let mut soa = vec![0.0; 6 * n];
            for (i, q) in qs.iter().enumerate() {
                for (j, v) in q.iter().enumerate() {
                    soa[j * n + i] = *v;
                }
            }
            let (mut x, mut y, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            tool_points(&chain, &soa, &mut x, &mut y, &mut z);
            for (i, q) in qs.iter().enumerate() {
                let p = tool_point(&chain, q);
                prop_assert_eq!([x[i], y[i], z[i]], p);
                let full = pose(&chain, q).position;
                for k in 0..3 {
                    prop_assert!((full[k] - p[k]).abs() < 1e-14);
                }
            }
        }

        #[test]
        fn configurations_within_limits_pass_and_beyond_fail(
            q in teo_configuration(), joint in 0usize..6, over in 1e-9f64..1.0, below in any::<bool>()
        ) {
            let chain = robot::teo();
            prop_assert!(chain.check_limits(&q).is_ok());
            let mut bad = q.clone();
            let j = &chain.joints()[joint];
            bad[joint] = if below { j.lower() - over } else { j.upper() + over };
            let rejected = matches!(chain.check_limits(&bad), Err(crate::Error::OutOfLimits { joint: ref name, .. }) if *name == j.name());
            prop_assert!(rejected);
        }

        #[test]
        fn quaternions_are_unit_and_reproduce_the_matrix(
            axis in prop::array::uniform3(-1.0f64..1.0), angle in -10.0f64..10.0
        ) {
            let axis = nalgebra::Vector3::from(axis);
            prop_assume!(axis.norm() > 1e-3);
            let rotation = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let [x, y, z, w] = pose_of(rotation).quaternion();
            prop_assert!(w >= 0.0);
            prop_assert!(((x * x + y * y + z * z + w * w) - 1.0).abs() < 1e-14);
            let back = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z))
                .to_rotation_matrix();
            for i in 0..3 {
                for j in 0..3 {
                    prop_assert!((back[(i, j)] - rotation[(i, j)]).abs() < 1e-14);
                }
            }
        }

        /// The one-pass frame origins equal the origins composed prefix
        /// by prefix ([`joint_points`]), on TEO (axis-aligned joints) and
        /// the UR5 (rotated origins).
        #[test]
        fn frame_origins_equal_the_prefixes_poses(
            q in teo_configuration(),
            extra in prop::collection::vec(-3.0f64..3.0, 6),
        ) {
            let ur5 = parse_chain(
                include_str!("../../tests/fixtures/ur5.urdf"),
                "ur5.urdf",
                None,
                Some("tool0"),
            )
            .unwrap();
            for (chain, q) in [(robot::teo(), q), (ur5, extra)] {
                let (sin, cos): (Vec<f64>, Vec<f64>) = q.iter().map(|v| sin_cos(*v)).unzip();
                let mut out = vec![[f64::NAN; 3]; chain.dof() + 1];
                frame_origins_with_trig(&chain, &q, &sin, &cos, &mut out);
                let expected = joint_points(&chain, &q);
                // joint_points: the base, each joint's frame, the tip, the tool.
                for (k, (a, b)) in out.iter().zip(&expected[1..]).enumerate() {
                    let d = (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
                    prop_assert!(d < 1e-12, "frame {}: {:?} vs {:?}", k, a, b);
                }
                // A shorter `out` stops the walk and gets the same bits.
                for m in 1..=chain.dof() {
                    let mut short = vec![[f64::NAN; 3]; m];
                    frame_origins_with_trig(&chain, &q, &sin, &cos, &mut short);
                    prop_assert_eq!(&short[..], &out[..m]);
                }
            }
        }

        #[test]
        fn the_hand_stays_within_the_arm_reach(q in teo_configuration()) {
            // Shoulder at (0, -0.34692, 0.7982); upper arm 0.329, forearm
            // 0.202 + hand 0.2672 (and its 0.00892 offset).
            let p = tool_point(&robot::teo(), &q);
            let d = ((p[0]).powi(2) + (p[1] + 0.34692).powi(2) + (p[2] - 0.7982).powi(2)).sqrt();
            prop_assert!(d <= 0.329 + (0.4692f64.powi(2) + 0.00892f64.powi(2)).sqrt() + 1e-12);
        }
    }
}
