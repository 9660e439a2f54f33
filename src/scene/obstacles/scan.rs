//! The per-sample check ([`Body::first_hit`]): the points the active
//! pairs need, computed batched from the tip towards the base, then each
//! pair scanned, its cheap stage over all samples first.

use std::ops::Range;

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
    fn fill(&self, s: Samples<'_>, beyond: &[u8], active: &mut [bool], buffer: &mut [f64]) {
        let n = s.n;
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
            let [x, y, z] = self.coords(buffer, [&[]; 3], n, i);
            self.settle(i, [x, y, z], beyond, active);
        }
        for &i in &self.fixed {
            if let Point::Fixed(p) = &self.points[i] {
                for (c, v) in buffer[3 * n * i..3 * n * (i + 1)]
                    .chunks_exact_mut(n)
                    .zip(p)
                {
                    c.fill(*v);
                }
            }
        }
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
        done: &mut u64,
        buffer: &mut [f64],
    ) -> Option<usize> {
        let n = s.n;
        let pair = &self.pairs[p];
        let at = |x: [&[f64]; 3], k: usize| [x[0][k], x[1][k], x[2][k]];
        let shape = &self.obstacles[pair.obstacle].shape;
        let (ca, cb) = {
            let b: &[f64] = buffer;
            (
                self.coords(b, tool, n, pair.ends.0),
                self.coords(b, tool, n, pair.ends.1),
            )
        };
        let from = scan(shape, pair.c, ca, cb, 0..own_end, clear, |k| {
            self.pair_hits(pair, at(ca, k), at(cb, k), pair.c)
        })?;
        // The cover might penetrate at sample `from`: the part's own ends,
        // from there.
        let (ea, eb) = self.parts[pair.part].ends;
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
        self.fill(s, beyond, active, buffer);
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
                if let Some(k) =
                    self.covered_hit(s, (p, exact), own_end, tool, &mut clear, &mut done, buffer)
                {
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
