//! The per-sample check ([`Body::first_hit`]): the points the active
//! pairs need, computed batched from the tip towards the base, then each
//! pair scanned, its cheap stage over all samples first.

use std::ops::Range;

use super::cover::{FRAME_SLACK, frame_points};
use super::{Body, CLEAR_CHUNK, Pair, Point, Shape, clear_dispatch, dot};
use crate::robot::kinematics;

/// A primitive's samples, as [`Body::first_hit`] takes them.
#[derive(Clone, Copy)]
struct Samples<'a> {
    n: usize,
    q: &'a [f64],
    sin: &'a [f64],
    cos: &'a [f64],
    tail: Option<(usize, &'a [[f64; 3]])>,
}

/// What [`Body::first_hit`] has put in its buffer so far, besides the
/// points `fill` computes: bit i for point i, the first 64 points.
#[derive(Default)]
struct Frame {
    /// Points computed by kinematics (or filled, for a fixed one).
    have: u64,
    /// Whether the frame's vectors (u, v, u × v) are there.
    ready: bool,
    /// The frame's origin (a point's index), once `ready`.
    origin: usize,
    /// Capsule ends placed from the frame.
    placed: u64,
}

/// The first sample in `range` that the cheap stage of `shape` (radius
/// less margin `c`, segment ends `a`, `b`) does not clear and `test`
/// accepts.
fn scan(
    shape: &Shape,
    c: f64,
    a: [&[f64]; 3],
    b: [&[f64]; 3],
    range: Range<usize>,
    clear: &mut [bool; CLEAR_CHUNK],
    mut test: impl FnMut(usize) -> bool,
) -> Option<usize> {
    let mut begin = range.start;
    while begin < range.end {
        let stop = range.end.min(begin + CLEAR_CHUNK);
        let r = begin..stop;
        let flags = &mut clear[..stop - begin];
        clear_dispatch(
            shape,
            c,
            [&a[0][r.clone()], &a[1][r.clone()], &a[2][r.clone()]],
            [&b[0][r.clone()], &b[1][r.clone()], &b[2][r.clone()]],
            flags,
        );
        for (k, _) in r.zip(flags.iter()).filter(|(_, c)| !**c) {
            if test(k) {
                return Some(k);
            }
        }
        begin = stop;
    }
    None
}

/// From the frame's origin o and the points w, t (x, y, z rows of n
/// samples each), writes u = w − o, v = t − o and u × v into `out` (nine
/// rows), in a copy compiled for AVX2 where the CPU has it.
fn vectors_dispatch(points: [[&[f64]; 3]; 3], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, as checked on the line above.
        #[allow(unsafe_code)]
        unsafe {
            vectors_avx2(points, out);
        }
        return;
    }
    vectors(points, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn vectors_avx2(points: [[&[f64]; 3]; 3], out: &mut [f64]) {
    vectors(points, out);
}

// Inlined whole into its AVX2 copy, on purpose.
#[allow(clippy::inline_always)]
#[inline(always)]
pub(super) fn vectors([o, w, t]: [[&[f64]; 3]; 3], out: &mut [f64]) {
    let n = out.len() / 9;
    let (u, rest) = out.split_at_mut(3 * n);
    let (v, x) = rest.split_at_mut(3 * n);
    for j in 0..3 {
        let (oj, wj, tj) = (&o[j][..n], &w[j][..n], &t[j][..n]);
        let (uj, vj) = (&mut u[j * n..(j + 1) * n], &mut v[j * n..(j + 1) * n]);
        for k in 0..n {
            uj[k] = wj[k] - oj[k];
            vj[k] = tj[k] - oj[k];
        }
    }
    let (ux, uy, uz) = (&u[..n], &u[n..2 * n], &u[2 * n..3 * n]);
    let (vx, vy, vz) = (&v[..n], &v[n..2 * n], &v[2 * n..3 * n]);
    let (xx, rest) = x.split_at_mut(n);
    let (xy, xz) = rest.split_at_mut(n);
    let (xy, xz) = (&mut xy[..n], &mut xz[..n]);
    for k in 0..n {
        xx[k] = uy[k] * vz[k] - uz[k] * vy[k];
        xy[k] = uz[k] * vx[k] - ux[k] * vz[k];
        xz[k] = ux[k] * vy[k] - uy[k] * vx[k];
    }
}

/// Writes o + a u + b v + g (u × v) (`vectors` as [`vectors`] writes
/// them, coefficients `[a, b, g]`) into `out` (x, y, z rows), in a copy
/// compiled for AVX2 where the CPU has it.
fn affine_dispatch(o: [&[f64]; 3], vectors: &[f64], c: [f64; 3], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, as checked on the line above.
        #[allow(unsafe_code)]
        unsafe {
            affine_avx2(o, vectors, c, out);
        }
        return;
    }
    affine(o, vectors, c, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn affine_avx2(o: [&[f64]; 3], vectors: &[f64], c: [f64; 3], out: &mut [f64]) {
    affine(o, vectors, c, out);
}

// Inlined whole into its AVX2 copy, on purpose.
#[allow(clippy::inline_always)]
#[inline(always)]
pub(super) fn affine(o: [&[f64]; 3], vectors: &[f64], [a, b, g]: [f64; 3], out: &mut [f64]) {
    let n = out.len() / 3;
    for j in 0..3 {
        let oj = &o[j][..n];
        let (uj, vj, xj) = (
            &vectors[j * n..(j + 1) * n],
            &vectors[(3 + j) * n..(4 + j) * n],
            &vectors[(6 + j) * n..(7 + j) * n],
        );
        let pj = &mut out[j * n..(j + 1) * n];
        for k in 0..n {
            pj[k] = oj[k] + a * uj[k] + b * vj[k] + g * xj[k];
        }
    }
}

/// Bit i of a 64-point set (none for later points).
fn bit(i: usize) -> u64 {
    if i < 64 { 1 << i } else { 0 }
}

impl Body {
    /// Point i's coordinates over the samples (x, y, z rows of `n`).
    fn coords<'a>(
        &self,
        buffer: &'a [f64],
        tool: [&'a [f64]; 3],
        n: usize,
        i: usize,
    ) -> [&'a [f64]; 3] {
        if matches!(self.points[i], Point::Tool) {
            tool
        } else {
            let b = &buffer[3 * n * i..3 * n * (i + 1)];
            [&b[..n], &b[n..2 * n], &b[2 * n..]]
        }
    }

    /// Computes point i (a [`Point::Prefix`]) over the samples into
    /// `buffer`: with the chain's unmoved last joints applied once
    /// (`s.tail`, [`Body::tail_points`]) where it spans them, the same bits.
    fn compute(&self, i: usize, s: Samples<'_>, buffer: &mut [f64]) {
        let n = s.n;
        if let Point::Prefix { chain, joints, .. } = &self.points[i] {
            let (x, rest) = buffer[3 * n * i..3 * n * (i + 1)].split_at_mut(n);
            let (y, z) = rest.split_at_mut(n);
            match s.tail {
                Some((head, from)) if head < *joints => {
                    let m = head * n;
                    kinematics::head_points_with_trig(
                        chain,
                        head,
                        from[i],
                        &s.q[..m],
                        &s.sin[..m],
                        &s.cos[..m],
                        x,
                        y,
                        z,
                    );
                }
                _ => {
                    let m = joints * n;
                    kinematics::tool_points_with_trig(
                        chain,
                        &s.q[..m],
                        &s.sin[..m],
                        &s.cos[..m],
                        x,
                        y,
                        z,
                    );
                }
            }
        }
    }

    /// Writes into `buffer` the points the `active` pairs need, per sample
    /// ([`Body::first_hit`]'s arguments), from the tip towards the base:
    /// once a point is computed, the pairs of the links ending at it that
    /// it settles ([`Body::settle`]) no longer need their near end.
    /// Returns which points it wrote (bit i for point i < 64).
    fn fill(&self, s: Samples<'_>, beyond: &[u8], active: &mut [bool], buffer: &mut [f64]) -> u64 {
        let n = s.n;
        let mut have = 0u64;
        for &i in self.computed.iter().rev() {
            let needed = self
                .pairs
                .iter()
                .zip(&*active)
                .any(|(pair, &on)| on && (pair.ends.0 == i || pair.ends.1 == i));
            if !needed {
                continue;
            }
            self.compute(i, s, buffer);
            have |= bit(i);
            let [x, y, z] = self.coords(buffer, [&[]; 3], n, i);
            self.settle(i, [x, y, z], beyond, active);
        }
        for &i in &self.fixed {
            self.fill_fixed(i, n, buffer);
            have |= bit(i);
        }
        have
    }

    /// Writes fixed point i's coordinates over `n` samples into `buffer`.
    fn fill_fixed(&self, i: usize, n: usize, buffer: &mut [f64]) {
        if let Point::Fixed(p) = &self.points[i] {
            for (c, v) in buffer[3 * n * i..3 * n * (i + 1)]
                .chunks_exact_mut(n)
                .zip(p)
            {
                c.fill(*v);
            }
        }
    }

    /// Point i's coefficients in the frame the unmoved joints hang from
    /// ([`Body::tail_points`]), when `s` has them and i < 64.
    fn coefficients(&self, s: Samples<'_>, i: usize) -> Option<[f64; 3]> {
        let (_, from) = s.tail?;
        let c = *from.get(self.points.len() + i)?;
        (i < 64 && c[0].is_finite()).then_some(c)
    }

    /// Places point i (coefficients `c`) from the frame over the samples,
    /// into its second slot in `buffer` ([`Body::buffer_len`]): first the
    /// frame's origin o and the points u, v lead to, by kinematics where
    /// not in `buffer` yet, and u, v, u × v.
    #[allow(clippy::many_single_char_names)]
    fn place(
        &self,
        s: Samples<'_>,
        (i, c): (usize, [f64; 3]),
        tool: [&[f64]; 3],
        frame: &mut Frame,
        buffer: &mut [f64],
    ) {
        if frame.placed & bit(i) != 0 {
            return;
        }
        let n = s.n;
        let count = self.points.len();
        if !frame.ready {
            let (Some((head, _)), Some(arm)) = (s.tail, self.arm.as_deref()) else {
                return;
            };
            let (o, w, t) =
                frame_points(arm, &self.points, head).expect("coefficients need the frame");
            frame.origin = o;
            for j in [o, w] {
                if frame.have & bit(j) == 0 {
                    if matches!(self.points[j], Point::Fixed(_)) {
                        self.fill_fixed(j, n, buffer);
                    } else {
                        self.compute(j, s, buffer);
                    }
                    frame.have |= bit(j);
                }
            }
            let (points, rest) = buffer.split_at_mut(3 * n * count);
            let o = self.coords(points, tool, n, o);
            let w = self.coords(points, tool, n, w);
            let t = self.coords(points, tool, n, t);
            vectors_dispatch([o, w, t], &mut rest[..9 * n]);
            frame.ready = true;
        }
        let (points, rest) = buffer.split_at_mut(3 * n * count);
        let o = self.coords(points, tool, n, frame.origin);
        let (vectors, placed) = rest.split_at_mut(9 * n);
        let out = &mut placed[3 * n * i..3 * n * (i + 1)];
        affine_dispatch(o, &vectors[..9 * n], c, out);
        frame.placed |= bit(i);
    }

    /// Point i placed from the frame ([`Body::place`]): x, y, z rows.
    fn placed<'a>(&self, buffer: &'a [f64], n: usize, i: usize) -> [&'a [f64]; 3] {
        let start = 3 * n * (self.points.len() + 3 + i);
        let b = &buffer[start..start + 3 * n];
        [&b[..n], &b[n..2 * n], &b[2 * n..]]
    }

    /// Whether the segment `a`–`b` of radius less margin `c` penetrates
    /// pair's obstacle, with the pair's cheap rejection first.
    #[inline]
    fn pair_hits(&self, pair: &Pair, a: [f64; 3], b: [f64; 3], c: f64) -> bool {
        if pair.reject2.is_finite() {
            let m = [0, 1, 2].map(|j| 0.5 * (a[j] + b[j]) - pair.centre[j]);
            if dot(m, m) > pair.reject2 {
                return false;
            }
        }
        self.obstacles[pair.obstacle].shape.penetrates(a, b, c)
    }

    /// [`Body::first_hit`]'s scan of covered pair `p` (its part's radius
    /// less the margin `exact`) over samples `..own_end`: its cover first,
    /// and from the first sample the cover might penetrate at, the part's
    /// own ends (computed into `buffer` once per call, `done`).
    #[allow(clippy::too_many_arguments)]
    fn covered_hit(
        &self,
        s: Samples<'_>,
        (p, exact): (usize, f64),
        own_end: usize,
        tool: [&[f64]; 3],
        clear: &mut [bool; CLEAR_CHUNK],
        (done, frame): (&mut u64, &mut Frame),
        buffer: &mut [f64],
    ) -> Option<usize> {
        let n = s.n;
        let pair = &self.pairs[p];
        let at = |x: [&[f64]; 3], k: usize| [x[0][k], x[1][k], x[2][k]];
        let shape = &self.obstacles[pair.obstacle].shape;
        let (ea, eb) = self.parts[pair.part].ends;
        let (ca, cb) = {
            let b: &[f64] = buffer;
            (
                self.coords(b, tool, n, pair.ends.0),
                self.coords(b, tool, n, pair.ends.1),
            )
        };
        let mut from = scan(shape, pair.c, ca, cb, 0..own_end, clear, |k| {
            self.pair_hits(pair, at(ca, k), at(cb, k), pair.c)
        })?;
        if let (Some(a), Some(b)) = (self.coefficients(s, ea), self.coefficients(s, eb)) {
            // The cover might penetrate from sample `from`: the capsule
            // placed from its frame, FRAME_SLACK larger, holds the
            // capsule too, and tighter.
            self.place(s, (ea, a), tool, frame, buffer);
            self.place(s, (eb, b), tool, frame, buffer);
            debug_assert!(frame.ready, "coefficients come with a tail");
            let b: &[f64] = buffer;
            let (pa, pb) = (self.placed(b, n, ea), self.placed(b, n, eb));
            let c = exact + FRAME_SLACK;
            from = scan(shape, c, pa, pb, from..own_end, clear, |k| {
                shape.penetrates(at(pa, k), at(pb, k), c)
            })?;
        }
        // The cover might penetrate at sample `from`: the part's own ends,
        // from there.
        for i in [ea, eb] {
            if i >= 64 || *done & (1 << i) == 0 {
                self.compute(i, s, buffer);
                if i < 64 {
                    *done |= 1 << i;
                }
            }
        }
        let b: &[f64] = buffer;
        let (a, b) = (self.coords(b, tool, n, ea), self.coords(b, tool, n, eb));
        scan(shape, exact, a, b, from..own_end, clear, |k| {
            shape.penetrates(at(a, k), at(b, k), exact)
        })
    }

    /// The first of `n` samples (joint-major `q`, `sin`, `cos` as in
    /// [`kinematics::tool_points_with_trig`], tool points `tool`) at which
    /// a part penetrates an obstacle: (sample, part, obstacle), among the
    /// pairs `active` marks ([`Body::screen`]; all of them, with `beyond`
    /// all 0, for a full check), less those the tool points and the joint
    /// origins computed settle ([`Body::settle`], which clears them in
    /// `active`). A covered part (a fitted capsule) has its own ends
    /// computed only when its cover might penetrate at some sample, and is
    /// tested from there. `tail`: when the chain's last joints hold the
    /// values [`Body::tail_points`] was given, how many joints come before
    /// them and its points. `buffer` holds [`Body::buffer_len`] values. No
    /// allocation.
    #[allow(clippy::too_many_arguments)]
    pub fn first_hit(
        &self,
        n: usize,
        q: &[f64],
        sin: &[f64],
        cos: &[f64],
        tool: [&[f64]; 3],
        beyond: &[u8],
        active: &mut [bool],
        buffer: &mut [f64],
        tail: Option<(usize, &[[f64; 3]])>,
    ) -> Option<(usize, usize, usize)> {
        self.settle(self.tool(), tool, beyond, active);
        if !active.iter().any(|a| *a) {
            return None;
        }
        let s = Samples {
            n,
            q,
            sin,
            cos,
            tail,
        };
        let mut frame = Frame {
            have: self.fill(s, beyond, active, buffer),
            ..Frame::default()
        };
        let active: &[bool] = active;
        // The answer is the least (sample, pair) hit, pairs in their order:
        // the first sample hit, and at it the first pair, as a
        // sample-by-sample walk finds them. Each pair is scanned up to the
        // best so far: through its sample if the pair comes before the best
        // one's, else before it.
        let end = |best: Option<(usize, usize)>, p: usize| {
            best.map_or(n, |(k, q)| if p < q { k + 1 } else { k })
        };
        let at = |x: [&[f64]; 3], k: usize| [x[0][k], x[1][k], x[2][k]];
        let mut best: Option<(usize, usize)> = None;
        let mut clear = [false; CLEAR_CHUNK];
        // Which covered parts' own ends are in `buffer` (the first 64
        // points; later ones are computed each time they are needed).
        let mut done = 0u64;
        for (p, pair) in self.pairs.iter().enumerate() {
            if !active[p] {
                continue;
            }
            if let Some(exact) = pair.exact {
                let own_end = end(best, p);
                if let Some(k) = self.covered_hit(
                    s,
                    (p, exact),
                    own_end,
                    tool,
                    &mut clear,
                    (&mut done, &mut frame),
                    buffer,
                ) {
                    best = Some((k, p));
                }
                continue;
            }
            // A tool-point pair whose last segment's pair is active too is
            // scanned with it: only where that pair's pre-pass does not
            // clear a sample can the tool point penetrate.
            let with = match self.implied_by[p] {
                Some(h) if active[h] => Some(h),
                Some(_) | None => None,
            };
            if self.implies[p].is_some_and(|t| active[t]) {
                // Scanned with its tool-point pair, above.
                continue;
            }
            let scan_pair = with.unwrap_or(p);
            let scanned = &self.pairs[scan_pair];
            let b: &[f64] = buffer;
            let ends = |pair: &Pair| {
                (
                    self.coords(b, tool, n, pair.ends.0),
                    self.coords(b, tool, n, pair.ends.1),
                )
            };
            let (sa, sb) = ends(scanned);
            let (pa, pb) = ends(pair);
            let shape = &self.obstacles[scanned.obstacle].shape;
            let own_end = end(best, scan_pair);
            let tool_end = with.map_or(0, |_| end(best, p));
            let mut found = None;
            scan(
                shape,
                scanned.c,
                sa,
                sb,
                0..own_end.max(tool_end),
                &mut clear,
                |k| {
                    if k < tool_end && self.pair_hits(pair, at(pa, k), at(pb, k), pair.c) {
                        found = Some((k, p));
                    } else if k < own_end
                        && self.pair_hits(scanned, at(sa, k), at(sb, k), scanned.c)
                    {
                        found = Some((k, scan_pair));
                    }
                    found.is_some()
                },
            );
            if found.is_some() {
                best = found;
            }
        }
        best.map(|(k, p)| (k, self.pairs[p].part, self.pairs[p].obstacle))
    }
}
