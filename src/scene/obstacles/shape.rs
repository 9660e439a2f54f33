//! The solids' shapes and their geometry: signed distances of capsules
//! (a point is one of radius 0 and length 0) to half-spaces, boxes and
//! capsules, the penetration test the obstacle check makes, its cheap
//! branch-free stage over a primitive's samples, and the face planes that
//! screening and settling compare against (see the parent module's docs).
//!
//! The closed forms follow C. Ericson, *Real-Time Collision Detection*,
//! Morgan Kaufmann 2005: §5.1.9 (closest points of two segments), §5.3.3
//! (segment against a box by slabs).

/// Whether both ends, in a box's frame (`la`, `lb`), lie beyond one of
/// its faces' planes at `h`: the slab clip of [`Shape::penetrates`].
/// Bitwise, not lazy, so the caller's loop has no branch.
#[allow(clippy::inline_always, clippy::needless_bitwise_bool)]
#[inline(always)]
fn beyond_one_face(la: [f64; 3], lb: [f64; 3], h: [f64; 3]) -> bool {
    let mut out = false;
    for j in 0..3 {
        out |= (la[j] >= h[j]) & (lb[j] >= h[j]);
        out |= (la[j] <= -h[j]) & (lb[j] <= -h[j]);
    }
    out
}

/// The world's axes, as a box's rows.
const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// For a box whose axes are the world's, permuted and signed (a wall
/// facing −x: rows −x, −y, z), per axis j the world coordinate m and the
/// sign s with `axes[j] = s e_m`: then `axes[j]·d` is `s d[m]` (the other
/// products are zeros, for finite values), so the same comparisons decide
/// on one coordinate. `None` for any other axes. Exact comparisons: only
/// exact zeros and units give the same bits.
#[allow(clippy::float_cmp)]
fn signed_permutation(axes: &[[f64; 3]; 3]) -> Option<[(usize, f64); 3]> {
    let mut out = [(0, 0.0); 3];
    for (row, out) in axes.iter().zip(&mut out) {
        let m = row.iter().position(|v| *v != 0.0)?;
        let unit = row[m].abs() == 1.0 && row.iter().filter(|v| **v != 0.0).count() == 1;
        if !unit {
            return None;
        }
        *out = (m, row[m]);
    }
    Some(out)
}

/// [`Shape::clear_samples`], in a copy compiled for AVX2 where the CPU
/// has it (IEEE arithmetic without contraction: the same bits).
pub(super) fn clear_dispatch(
    shape: &Shape,
    c: f64,
    a: [&[f64]; 3],
    b: [&[f64]; 3],
    clear: &mut [bool],
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, as checked on the line above.
        #[allow(unsafe_code)]
        unsafe {
            clear_avx2(shape, c, a, b, clear);
        }
        return;
    }
    shape.clear_samples(c, a, b, clear);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn clear_avx2(shape: &Shape, c: f64, a: [&[f64]; 3], b: [&[f64]; 3], clear: &mut [bool]) {
    shape.clear_samples(c, a, b, clear);
}

/// A solid's shape, world frame, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// The solid is where `normal·x < offset` (`normal` a unit vector).
    HalfSpace {
        /// Unit normal, towards the free side.
        normal: [f64; 3],
        /// `normal·p` for a point p on the face.
        offset: f64,
    },
    /// A box: `|axes[k]·(x − center)| ≤ half[k]`.
    Box {
        /// Its centre.
        center: [f64; 3],
        /// Its orthonormal axes, as rows.
        axes: [[f64; 3]; 3],
        /// Half edge lengths.
        half: [f64; 3],
    },
    /// The points within `radius` of the segment a–b.
    Capsule {
        /// One end.
        a: [f64; 3],
        /// The other.
        b: [f64; 3],
        /// Radius.
        radius: f64,
    },
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(v, v).sqrt();
    (n > 0.0 && n.is_finite()).then(|| v.map(|x| x / n))
}

/// Squared distance between the segments p1–q1 and p2–q2 (Ericson §5.1.9).
fn segments_distance2(p1: [f64; 3], q1: [f64; 3], p2: [f64; 3], q2: [f64; 3]) -> f64 {
    const EPS: f64 = 1e-18;
    let d1 = sub(q1, p1);
    let d2 = sub(q2, p2);
    let r = sub(p1, p2);
    let a = dot(d1, d1);
    let e = dot(d2, d2);
    let f = dot(d2, r);
    let (s, t) = if a <= EPS && e <= EPS {
        (0.0, 0.0)
    } else if a <= EPS {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = dot(d1, r);
        if e <= EPS {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = dot(d1, d2);
            let denom = a * e - b * b;
            let mut s = if denom > EPS * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let c1 = [0, 1, 2].map(|k| p1[k] + d1[k] * s);
    let c2 = [0, 1, 2].map(|k| p2[k] + d2[k] * t);
    let d = sub(c1, c2);
    dot(d, d)
}

/// Whether the segment `a + t d`, t ∈ [0, 1], meets the open box
/// `|x_k| < h_k` (Ericson §5.3.3, by slabs).
#[inline]
fn segment_meets_box(a: [f64; 3], d: [f64; 3], h: [f64; 3]) -> bool {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for k in 0..3 {
        if h[k] <= 0.0 {
            return false;
        }
        if d[k] == 0.0 {
            if a[k].abs() >= h[k] {
                return false;
            }
        } else {
            let inv = 1.0 / d[k];
            let (t0, t1) = ((-h[k] - a[k]) * inv, (h[k] - a[k]) * inv);
            let (t0, t1) = if t0 < t1 { (t0, t1) } else { (t1, t0) };
            lo = lo.max(t0);
            hi = hi.min(t1);
            if lo >= hi {
                return false;
            }
        }
    }
    true
}

/// Squared distance from the segment `a + t d` to the box `|x_k| ≤ h_k`:
/// the squared distance is, in t, a convex piecewise quadratic whose
/// pieces end where a coordinate crosses a face's plane; each piece's
/// minimum is in closed form.
fn segment_box_distance2(a: [f64; 3], d: [f64; 3], h: [f64; 3]) -> f64 {
    let mut ts = [0.0; 8];
    let mut count = 0;
    ts[count] = 0.0;
    count += 1;
    ts[count] = 1.0;
    count += 1;
    for k in 0..3 {
        if d[k] != 0.0 {
            for face in [-h[k], h[k]] {
                let t = (face - a[k]) / d[k];
                if t > 0.0 && t < 1.0 {
                    ts[count] = t;
                    count += 1;
                }
            }
        }
    }
    let ts = &mut ts[..count];
    ts.sort_unstable_by(f64::total_cmp);
    let mut best = f64::INFINITY;
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let mid = 0.5 * (t0 + t1);
        // On this piece, coordinate k is beyond the face `bound[k]` or
        // between the faces (then it adds nothing).
        let mut bound = [None; 3];
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..3 {
            let x = a[k] + mid * d[k];
            let b = if x > h[k] {
                h[k]
            } else if x < -h[k] {
                -h[k]
            } else {
                continue;
            };
            bound[k] = Some(b);
            num += (a[k] - b) * d[k];
            den += d[k] * d[k];
        }
        let t = if den > 0.0 {
            (-num / den).clamp(t0, t1)
        } else {
            t0
        };
        let mut s = 0.0;
        for k in 0..3 {
            if let Some(b) = bound[k] {
                let v = a[k] + t * d[k] - b;
                s += v * v;
            }
        }
        best = best.min(s);
    }
    if count == 2 && best.is_infinite() {
        // A point (d = 0) gives the single piece [0, 1] above; never here.
        best = 0.0;
    }
    best
}

/// The least of max_k(|x_k(t)| − h_k) over t ∈ [0, 1]: the box's signed
/// distance where the segment is inside. Convex and piecewise linear, so
/// its minimum is at an end or where a piece changes: a coordinate
/// crosses 0, or two of the terms are equal.
fn segment_box_depth(a: [f64; 3], d: [f64; 3], h: [f64; 3]) -> f64 {
    let g = |t: f64| {
        (0..3)
            .map(|k| (a[k] + t * d[k]).abs() - h[k])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut best = g(0.0).min(g(1.0));
    let mut try_t = |t: f64| {
        if t > 0.0 && t < 1.0 {
            best = best.min(g(t));
        }
    };
    for k in 0..3 {
        if d[k] != 0.0 {
            try_t(-a[k] / d[k]);
        }
        for j in k + 1..3 {
            for (sk, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                // sk x_k − h_k = sj x_j − h_j
                let den = sk * d[k] - sj * d[j];
                if den != 0.0 {
                    try_t((h[k] - h[j] - sk * a[k] + sj * a[j]) / den);
                }
            }
        }
    }
    best
}

impl Shape {
    /// The signed distance between the capsule of radius `r` about the
    /// segment a–b and this solid, metres: positive apart, negative the
    /// depth of penetration. A point is a = b, r = 0.
    #[must_use]
    pub fn clearance(&self, a: [f64; 3], b: [f64; 3], r: f64) -> f64 {
        match *self {
            Self::HalfSpace { normal, offset } => {
                (dot(normal, a) - offset).min(dot(normal, b) - offset) - r
            }
            Self::Capsule { a: p, b: q, radius } => {
                segments_distance2(a, b, p, q).sqrt() - radius - r
            }
            Self::Box { center, axes, half } => {
                let la = axes.map(|x| dot(x, sub(a, center)));
                let lb = axes.map(|x| dot(x, sub(b, center)));
                let d = sub(lb, la);
                let depth = segment_box_depth(la, d, half);
                if depth <= 0.0 {
                    depth - r
                } else {
                    segment_box_distance2(la, d, half).sqrt() - r
                }
            }
        }
    }

    /// A lower bound on [`Shape::clearance`], cheaper: exact for a
    /// half-space and a capsule; for a box the largest signed distance
    /// to one of its faces' planes over the nearer end (the signed
    /// distance to a box is at least each face plane's, and a plane's is
    /// linear along the segment).
    #[must_use]
    pub fn clearance_bound(&self, a: [f64; 3], b: [f64; 3], r: f64) -> f64 {
        match *self {
            Self::Box { center, axes, half } => {
                let la = axes.map(|x| dot(x, sub(a, center)));
                let lb = axes.map(|x| dot(x, sub(b, center)));
                let mut bound = f64::NEG_INFINITY;
                for k in 0..3 {
                    let above = la[k].min(lb[k]) - half[k];
                    let below = (-la[k]).min(-lb[k]) - half[k];
                    bound = bound.max(above).max(below);
                }
                bound - r
            }
            _ => self.clearance(a, b, r),
        }
    }

    /// The faces' planes, moved out by `c`, that every point within `d` of
    /// `p` lies beyond, as a bit set: for a half-space bit 0 (its plane),
    /// for a box bit 2j (+ side) and 2j + 1 (− side) of its axis j; none
    /// for a capsule. `d` must hold the caller's rounding slack.
    #[must_use]
    pub fn faces_beyond(&self, p: [f64; 3], d: f64, c: f64) -> u8 {
        match *self {
            Self::HalfSpace { normal, offset } => u8::from(dot(normal, p) - offset - d >= c),
            Self::Box { center, axes, half } => {
                let l = axes.map(|x| dot(x, sub(p, center)));
                let mut faces = 0;
                for j in 0..3 {
                    let h = half[j] + c;
                    faces |= u8::from(l[j] - d >= h) << (2 * j);
                    faces |= u8::from(l[j] + d <= -h) << (2 * j + 1);
                }
                faces
            }
            Self::Capsule { .. } => 0,
        }
    }

    /// Whether every point of `p` (x, y, z, one value per sample) lies
    /// beyond one of `faces` ([`Shape::faces_beyond`]) moved out by `c`,
    /// by the comparisons the cheap stage of [`Shape::penetrates`] makes on
    /// a segment's second end. Branch-free over the samples, in a copy
    /// compiled for AVX2 where the CPU has it.
    #[must_use]
    pub fn always_beyond(&self, faces: u8, c: f64, p: [&[f64]; 3]) -> bool {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, as checked on the line above.
            #[allow(unsafe_code)]
            unsafe {
                return self.always_beyond_avx2(faces, c, p);
            }
        }
        self.always_beyond_here(faces, c, p)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn always_beyond_avx2(&self, faces: u8, c: f64, p: [&[f64]; 3]) -> bool {
        self.always_beyond_here(faces, c, p)
    }

    // Inlined whole into its AVX2 copy, on purpose.
    #[allow(clippy::inline_always, clippy::needless_bitwise_bool)]
    #[inline(always)]
    fn always_beyond_here(&self, faces: u8, c: f64, p: [&[f64]; 3]) -> bool {
        let n = p[0].len();
        let (x, y, z) = (p[0], &p[1][..n], &p[2][..n]);
        // Samples not beyond, counted: an integer sum vectorizes where a
        // boolean one does not.
        let mut not_beyond = 0usize;
        match *self {
            Self::HalfSpace { normal, offset } => {
                for k in 0..n {
                    not_beyond += usize::from(dot(normal, [x[k], y[k], z[k]]) - offset < c);
                }
            }
            Self::Box { center, axes, half } if faces.is_power_of_two() => {
                // One face, the usual case: one coordinate per sample.
                let bit = faces.trailing_zeros() as usize;
                let j = bit / 2;
                let h = half[j] + c;
                let (a, plus) = (axes[j], bit.is_multiple_of(2));
                if let Some(perm) = signed_permutation(&axes) {
                    // As the cheap stage computes it: one coordinate.
                    let (m, sign) = perm[j];
                    let coord = [x, y, z][m];
                    for &v in &coord[..n] {
                        let l = sign * (v - center[m]);
                        let beyond = if plus { l >= h } else { l <= -h };
                        not_beyond += usize::from(!beyond);
                    }
                } else {
                    for k in 0..n {
                        let l = dot(a, sub([x[k], y[k], z[k]], center));
                        let beyond = if plus { l >= h } else { l <= -h };
                        not_beyond += usize::from(!beyond);
                    }
                }
            }
            Self::Box { center, axes, half } => {
                let h = half.map(|h| h + c);
                let plus = [0, 1, 2].map(|j| faces & (1 << (2 * j)) != 0);
                let minus = [0, 1, 2].map(|j| faces & (1 << (2 * j + 1)) != 0);
                let beyond = |l: [f64; 3]| {
                    let mut out = false;
                    for j in 0..3 {
                        out |= plus[j] & (l[j] >= h[j]);
                        out |= minus[j] & (l[j] <= -h[j]);
                    }
                    out
                };
                if axes == IDENTITY {
                    // As the cheap stage: the world's axes taken directly.
                    for k in 0..n {
                        let l = [x[k] - center[0], y[k] - center[1], z[k] - center[2]];
                        not_beyond += usize::from(!beyond(l));
                    }
                } else if let Some([(m0, s0), (m1, s1), (m2, s2)]) = signed_permutation(&axes) {
                    // As the cheap stage: one coordinate per axis.
                    let p = [x, y, z];
                    let (p0, p1, p2) = (&p[m0][..n], &p[m1][..n], &p[m2][..n]);
                    let (c0, c1, c2) = (center[m0], center[m1], center[m2]);
                    for k in 0..n {
                        let l = [s0 * (p0[k] - c0), s1 * (p1[k] - c1), s2 * (p2[k] - c2)];
                        not_beyond += usize::from(!beyond(l));
                    }
                } else {
                    for k in 0..n {
                        let pb = [x[k], y[k], z[k]];
                        not_beyond += usize::from(!beyond(axes.map(|a| dot(a, sub(pb, center)))));
                    }
                }
            }
            Self::Capsule { .. } => return false,
        }
        not_beyond == 0
    }

    /// Per sample k of `a` and `b` (x, y, z slices, one value per sample),
    /// whether the first stage of [`Shape::penetrates`] alone clears the
    /// segment: for a half-space its whole test, for a box its slab clip,
    /// computed alike so the same bits decide; a capsule is never cleared
    /// here. Branch-free over the samples, so the loop vectorizes.
    // Inlined whole into its AVX2 copy, on purpose.
    #[allow(clippy::inline_always)]
    #[inline(always)]
    pub(super) fn clear_samples(&self, c: f64, a: [&[f64]; 3], b: [&[f64]; 3], clear: &mut [bool]) {
        let n = clear.len();
        let (ax, ay, az) = (&a[0][..n], &a[1][..n], &a[2][..n]);
        let (bx, by, bz) = (&b[0][..n], &b[1][..n], &b[2][..n]);
        match *self {
            Self::HalfSpace { normal, offset } => {
                for k in 0..n {
                    let pa = [ax[k], ay[k], az[k]];
                    let pb = [bx[k], by[k], bz[k]];
                    clear[k] = (dot(normal, pa) - offset).min(dot(normal, pb) - offset) >= c;
                }
            }
            Self::Box { center, axes, half } if axes == IDENTITY => {
                // The world's axes (a table): axes[j]·d is d[j] exactly
                // (1·x + 0·y + 0·z, for finite values), so the same tests
                // decide with a third of the arithmetic.
                let h = half.map(|h| h + c);
                for k in 0..n {
                    let la = [ax[k] - center[0], ay[k] - center[1], az[k] - center[2]];
                    let lb = [bx[k] - center[0], by[k] - center[1], bz[k] - center[2]];
                    clear[k] = beyond_one_face(la, lb, h);
                }
            }
            Self::Box { center, axes, half } => {
                let h = half.map(|h| h + c);
                if let Some([(m0, s0), (m1, s1), (m2, s2)]) = signed_permutation(&axes) {
                    // The world's axes permuted and signed (a wall): each
                    // axes[j]·d is s d[m] exactly, so the same tests decide
                    // on one coordinate per axis.
                    let (a, b) = ([ax, ay, az], [bx, by, bz]);
                    let (a0, a1, a2) = (a[m0], a[m1], a[m2]);
                    let (b0, b1, b2) = (b[m0], b[m1], b[m2]);
                    let (c0, c1, c2) = (center[m0], center[m1], center[m2]);
                    for k in 0..n {
                        let la = [s0 * (a0[k] - c0), s1 * (a1[k] - c1), s2 * (a2[k] - c2)];
                        let lb = [s0 * (b0[k] - c0), s1 * (b1[k] - c1), s2 * (b2[k] - c2)];
                        clear[k] = beyond_one_face(la, lb, h);
                    }
                    return;
                }
                for k in 0..n {
                    let pa = [ax[k], ay[k], az[k]];
                    let pb = [bx[k], by[k], bz[k]];
                    let la = axes.map(|x| dot(x, sub(pa, center)));
                    let lb = axes.map(|x| dot(x, sub(pb, center)));
                    clear[k] = beyond_one_face(la, lb, h);
                }
            }
            Self::Capsule { .. } => clear.fill(false),
        }
    }

    /// Whether `clearance(a, b, r) < −margin`, with `c = r − margin`:
    /// the same answer by cheaper means (slab clips first, the exact
    /// distance only near an edge).
    #[inline]
    #[must_use]
    pub fn penetrates(&self, a: [f64; 3], b: [f64; 3], c: f64) -> bool {
        match *self {
            Self::HalfSpace { normal, offset } => {
                (dot(normal, a) - offset).min(dot(normal, b) - offset) < c
            }
            Self::Capsule { a: p, b: q, radius } => {
                let reach = radius + c;
                reach > 0.0 && segments_distance2(a, b, p, q) < reach * reach
            }
            Self::Box { center, axes, half } => {
                let la = axes.map(|x| dot(x, sub(a, center)));
                let lb = axes.map(|x| dot(x, sub(b, center)));
                // Both ends beyond one face's plane, moved out by c: the
                // segment cannot come within c of the box (or, for c < 0,
                // enter the box shrunk by −c). Most far samples stop here.
                for k in 0..3 {
                    let h = half[k] + c;
                    if (la[k] >= h && lb[k] >= h) || (la[k] <= -h && lb[k] <= -h) {
                        return false;
                    }
                }
                let d = sub(lb, la);
                if c <= 0.0 {
                    // Deeper than −c inside: inside the box shrunk by −c.
                    return segment_meets_box(la, d, half.map(|h| h + c));
                }
                if !segment_meets_box(la, d, half.map(|h| h + c)) {
                    return false;
                }
                segment_meets_box(la, d, half) || segment_box_distance2(la, d, half) < c * c
            }
        }
    }
}
