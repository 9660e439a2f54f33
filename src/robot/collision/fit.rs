//! Capsules that hold every point of a link: the shapes the obstacle check
//! tests ([`crate::scene::obstacles`]).
//!
//! ## One capsule
//! For an axis direction u, the thinnest capsule along u that holds the
//! points has as radius r the radius of the smallest circle holding the
//! points projected on the plane normal to u (Welzl's algorithm), and its
//! axis through that circle's centre. Point i, at t_i along u and d_i ≤ r
//! from the axis, lies inside when the segment [lo, hi] comes within
//! s_i = √(r² − d_i²) of t_i along u, so lo = min(t_i + s_i) and
//! hi = max(t_i − s_i) (a single point, when lo > hi, anywhere between).
//! The direction is chosen to make the capsule's volume least: from each
//! principal axis of the points, a pattern search over directions with a
//! halving step. Whatever the search finds, the capsule holds every point:
//! the radius is then raised to the largest distance of a point from the
//! segment, plus [`PAD`].
//!
//! ## Several capsules
//! One capsule fits a hand with spread fingers badly. So a link's points
//! are split, greedily: each step splits one group in two (2-means, seeded
//! by cutting along its principal axis at its mean) where that leaves the
//! least total volume, up to [`FitOptions::max_capsules`]; of these fits,
//! the one with the fewest capsules whose volume is within
//! [`FitOptions::tolerance`] of the least is taken.
//! A capsule holding some vertices does not hold the triangles between
//! them and another capsule's, so the geometry comes as convex *pieces*
//! (a mesh's triangles, a primitive whole): after each split, a piece that
//! no single capsule holds joins, whole, the group holding most of it, and
//! the grown groups are fitted again, until every piece lies in one
//! capsule. Then the capsules' union holds every piece, so the surface.
//!
//! ## References
//! - E. Welzl, "Smallest enclosing disks (balls and ellipsoids)", *New
//!   Results and New Trends in Computer Science*, LNCS 555, 1991.
//! - C. Ericson, *Real-Time Collision Detection*, Morgan Kaufmann 2005,
//!   §4.5 (sphere-swept volumes) and §5.1.2 (closest point on a segment).

use super::LinkGeometry;

/// What the radius is raised by past the farthest point, metres: a
/// nanometre, so rounding in a check cannot put a point outside.
pub const PAD: f64 = 1e-9;

/// A capsule in a chain frame: the points within `radius` of the segment
/// a–b.
#[derive(Debug, Clone, PartialEq)]
pub struct Capsule {
    /// The link it bounds.
    pub link: String,
    /// How many of the chain's moving joints carry it: its ends are in the
    /// chain's frame after them (see [`super::LinkGeometry::joints`]).
    pub joints: usize,
    /// One end, metres.
    pub a: [f64; 3],
    /// The other end, metres.
    pub b: [f64; 3],
    /// Radius, metres.
    pub radius: f64,
}

impl Capsule {
    /// The distance from `p` to the capsule's axis segment, metres.
    #[must_use]
    pub fn axis_distance(&self, p: [f64; 3]) -> f64 {
        segment_distance(self.a, self.b, p)
    }

    /// Its volume, m³.
    #[must_use]
    pub fn volume(&self) -> f64 {
        volume(norm(sub(self.b, self.a)), self.radius)
    }
}

/// How a link's points are split into capsules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// The most capsules per link.
    pub max_capsules: usize,
    /// How much more total volume than the least found (with up to
    /// `max_capsules`) the fewest capsules may have and be chosen, as a
    /// fraction.
    pub tolerance: f64,
}

impl Default for FitOptions {
    /// Four capsules per link at most, and the fewest within a tenth of
    /// the least volume. Four fits TEO's hand (its palm and three fingers)
    /// while the kernel's cost stays within 1.5× of the radii model's (see
    /// CHANGELOG); a tenth takes a capsule more only where the shape has a
    /// real further part, not for a few per cent of volume.
    fn default() -> Self {
        Self {
            max_capsules: 4,
            tolerance: 0.1,
        }
    }
}

/// A link's fit: its capsules and how well they fit its points.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFit {
    /// The link.
    pub link: String,
    /// Its capsules (none when the link has no geometry).
    pub capsules: Vec<Capsule>,
    /// How many distinct points they were fitted to.
    pub points: usize,
    /// How far the farthest point lies beyond the capsules, metres (≤ 0:
    /// every point inside).
    pub beyond: f64,
    /// How loose they are: the largest distance from a point of a
    /// capsule's surface (sampled) to the nearest point fitted, metres.
    pub slack: f64,
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn volume(length: f64, r: f64) -> f64 {
    std::f64::consts::PI * r * r * (length + 4.0 / 3.0 * r)
}

/// The distance from `p` to the segment a–b.
#[must_use]
pub fn segment_distance(a: [f64; 3], b: [f64; 3], p: [f64; 3]) -> f64 {
    let d = sub(b, a);
    let dd = dot(d, d);
    let t = if dd > 0.0 {
        (dot(sub(p, a), d) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(p, [0, 1, 2].map(|k| a[k] + t * d[k])))
}

/// Two unit vectors completing unit `u` to an orthonormal basis.
fn basis(u: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let helper = if u[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let v = cross(u, helper);
    let v = v.map(|x| x / norm(v));
    (v, cross(u, v))
}

/// The smallest circle holding `pts` (Welzl, iteratively, in a fixed
/// shuffled order): centre and radius. The radius may be short by
/// rounding; callers recompute distances.
fn min_circle(pts: &[[f64; 2]], order: &[usize]) -> ([f64; 2], f64) {
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let outside = |c: [f64; 2], r: f64, p: [f64; 2]| d(c, p) > r * (1.0 + 1e-12) + 1e-15;
    let mid = |a: [f64; 2], b: [f64; 2]| {
        let c = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        (c, d(c, a))
    };
    let three = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let (bx, by) = (b[0] - a[0], b[1] - a[1]);
        let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
        let den = 2.0 * (bx * cy - by * cx);
        if den.abs() < 1e-300 {
            // Collinear: the farthest pair's circle.
            let pairs = [mid(a, b), mid(a, c), mid(b, c)];
            return pairs
                .into_iter()
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap_or(mid(a, b));
        }
        let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
        let ux = (cy * b2 - by * c2) / den;
        let uy = (bx * c2 - cx * b2) / den;
        let centre = [a[0] + ux, a[1] + uy];
        (centre, d(centre, a))
    };
    let p = |i: usize| pts[order[i]];
    let (mut c, mut r) = (p(0), 0.0);
    for i in 1..order.len() {
        if !outside(c, r, p(i)) {
            continue;
        }
        (c, r) = (p(i), 0.0);
        for j in 0..i {
            if !outside(c, r, p(j)) {
                continue;
            }
            (c, r) = mid(p(i), p(j));
            for k in 0..j {
                if outside(c, r, p(k)) {
                    (c, r) = three(p(i), p(j), p(k));
                }
            }
        }
    }
    (c, r)
}

/// A fixed pseudo-random order of `n` indices (Welzl's expected linear
/// time needs one; fixed, so fits are reproducible).
fn shuffled(n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    let mut rng = crate::rng::Rng::new(0x5eed_cab5);
    for i in (1..n).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    order
}

/// The thinnest capsule along unit `u` holding `pts` (see the module
/// docs): ends and radius, before padding.
fn along(pts: &[[f64; 3]], order: &[usize], u: [f64; 3]) -> ([f64; 3], [f64; 3], f64) {
    let (v, w) = basis(u);
    let flat: Vec<[f64; 2]> = pts.iter().map(|&p| [dot(p, v), dot(p, w)]).collect();
    let (c2, _) = min_circle(&flat, order);
    let radial = |q: [f64; 2]| ((q[0] - c2[0]).powi(2) + (q[1] - c2[1]).powi(2)).sqrt();
    let r = flat.iter().map(|&q| radial(q)).fold(0.0, f64::max);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (p, q) in pts.iter().zip(&flat) {
        let t = dot(*p, u);
        let s = (r * r - radial(*q).powi(2)).max(0.0).sqrt();
        lo = lo.min(t + s);
        hi = hi.max(t - s);
    }
    if lo > hi {
        let m = 0.5 * (lo + hi);
        (lo, hi) = (m, m);
    }
    let centre = [0, 1, 2].map(|k| c2[0] * v[k] + c2[1] * w[k]);
    let a = [0, 1, 2].map(|k| centre[k] + lo * u[k]);
    let b = [0, 1, 2].map(|k| centre[k] + hi * u[k]);
    (a, b, r)
}

/// A capsule's ends and radius.
type Fitted = ([f64; 3], [f64; 3], f64);

/// Point groups and the capsules fitted to them.
type Groups = Vec<(Vec<usize>, Fitted)>;

/// The principal axes of `pts` (unit, by decreasing spread).
fn principal_axes(pts: &[[f64; 3]]) -> [[f64; 3]; 3] {
    let n = pts.len() as f64;
    let mean = [0, 1, 2].map(|k| pts.iter().map(|p| p[k]).sum::<f64>() / n);
    let mut cov = nalgebra::Matrix3::<f64>::zeros();
    for p in pts {
        let d = nalgebra::Vector3::from(sub(*p, mean));
        cov += d * d.transpose();
    }
    let eig = nalgebra::SymmetricEigen::new(cov);
    let mut idx = [0, 1, 2];
    idx.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    idx.map(|i| {
        let c = eig.eigenvectors.column(i);
        let u = [c[0], c[1], c[2]];
        let l = norm(u);
        if l > 0.0 && l.is_finite() {
            u.map(|x| x / l)
        } else {
            [0.0, 0.0, 1.0]
        }
    })
}

/// The least-volume capsule holding `pts` found by the direction search,
/// padded: (a, b, radius).
fn one_capsule(pts: &[[f64; 3]]) -> ([f64; 3], [f64; 3], f64) {
    let order = shuffled(pts.len());
    let cost = |u: [f64; 3]| {
        let (a, b, r) = along(pts, &order, u);
        (volume(norm(sub(b, a)), r), (a, b, r))
    };
    let mut best: Option<(f64, [f64; 3], Fitted)> = None;
    for start in principal_axes(pts) {
        let (mut u, (mut v, mut shape)) = (start, cost(start));
        let mut step = 0.25;
        while step > 2e-3 {
            let (e1, e2) = basis(u);
            let mut improved = false;
            for (s1, s2) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
                let cand = [0, 1, 2].map(|k| u[k] + step * (s1 * e1[k] + s2 * e2[k]));
                let cand = cand.map(|x| x / norm(cand));
                let (cv, cs) = cost(cand);
                if cv < v {
                    (u, v, shape, improved) = (cand, cv, cs, true);
                }
            }
            if !improved {
                step /= 2.0;
            }
        }
        if best.as_ref().is_none_or(|b| v < b.0) {
            best = Some((v, u, shape));
        }
    }
    let (_, _, (a, b, _)) = best.unwrap_or((0.0, [0.0; 3], (pts[0], pts[0], 0.0)));
    let r = pts
        .iter()
        .map(|&p| segment_distance(a, b, p))
        .fold(0.0, f64::max);
    (a, b, r + PAD)
}

/// Splits the points `idx` of `pts` in two by 2-means, seeded by a cut
/// along their principal axis at their mean; `None` when one side would
/// be empty.
fn split(pts: &[[f64; 3]], idx: &[usize]) -> Option<(Vec<usize>, Vec<usize>)> {
    let sub_pts: Vec<[f64; 3]> = idx.iter().map(|&i| pts[i]).collect();
    let u = principal_axes(&sub_pts)[0];
    let n = sub_pts.len() as f64;
    let mean_t = sub_pts.iter().map(|p| dot(*p, u)).sum::<f64>() / n;
    let mut side: Vec<bool> = sub_pts.iter().map(|p| dot(*p, u) > mean_t).collect();
    for _ in 0..20 {
        let centroid = |s: bool| {
            let (mut c, mut m) = ([0.0; 3], 0.0);
            for (p, _) in sub_pts.iter().zip(&side).filter(|(_, x)| **x == s) {
                c = [0, 1, 2].map(|k| c[k] + p[k]);
                m += 1.0;
            }
            (m > 0.0).then(|| c.map(|x| x / m))
        };
        let (Some(c0), Some(c1)) = (centroid(false), centroid(true)) else {
            return None;
        };
        let next: Vec<bool> = sub_pts
            .iter()
            .map(|p| norm(sub(*p, c1)) < norm(sub(*p, c0)))
            .collect();
        if next == side {
            break;
        }
        side = next;
    }
    let a: Vec<usize> = idx
        .iter()
        .zip(&side)
        .filter(|(_, s)| !**s)
        .map(|(i, _)| *i)
        .collect();
    let b: Vec<usize> = idx
        .iter()
        .zip(&side)
        .filter(|(_, s)| **s)
        .map(|(i, _)| *i)
        .collect();
    (!a.is_empty() && !b.is_empty()).then_some((a, b))
}

fn fit_group(pts: &[[f64; 3]], idx: &[usize]) -> Fitted {
    let sub_pts: Vec<[f64; 3]> = idx.iter().map(|&i| pts[i]).collect();
    one_capsule(&sub_pts)
}

fn inside(c: &Fitted, p: [f64; 3]) -> bool {
    segment_distance(c.0, c.1, p) <= c.2
}

/// Grows the groups until every piece lies inside one group's capsule:
/// each piece held by none joins, whole, the group whose capsule holds
/// most of its points, and the groups that grew are fitted again. Each
/// pass adds a point to some group (a piece outside a capsule has a point
/// its group lacks), so it ends.
fn repair(pts: &[[f64; 3]], pieces: &[Vec<usize>], groups: &mut [(Vec<usize>, Fitted)]) {
    loop {
        let mut add: Vec<Vec<usize>> = vec![Vec::new(); groups.len()];
        for piece in pieces {
            let held = |c: &Fitted| piece.iter().filter(|&&i| inside(c, pts[i])).count();
            if groups.iter().any(|(_, c)| held(c) == piece.len()) {
                continue;
            }
            let mut target = 0;
            for (g, (_, c)) in groups.iter().enumerate() {
                if held(c) > held(&groups[target].1) {
                    target = g;
                }
            }
            add[target].extend(piece);
        }
        if add.iter().all(Vec::is_empty) {
            return;
        }
        for ((idx, c), extra) in groups.iter_mut().zip(add) {
            if !extra.is_empty() {
                idx.extend(extra);
                idx.sort_unstable();
                idx.dedup();
                *c = fit_group(pts, idx);
            }
        }
    }
}

/// Capsules holding every one of `pts`, and each of `pieces` (indices
/// into `pts`) inside one of them (see the module docs): (a, b, r).
#[must_use]
pub fn fit_points(
    pts: &[[f64; 3]],
    pieces: &[Vec<usize>],
    options: &FitOptions,
) -> Vec<([f64; 3], [f64; 3], f64)> {
    if pts.is_empty() {
        return Vec::new();
    }
    let vol = |c: &Fitted| volume(norm(sub(c.1, c.0)), c.2);
    let all: Vec<usize> = (0..pts.len()).collect();
    let mut groups = vec![(all.clone(), fit_group(pts, &all))];
    // Every greedy step's fit, 1 to max capsules.
    let mut steps = vec![groups.clone()];
    while groups.len() < options.max_capsules.max(1) {
        let mut best: Option<(f64, Groups)> = None;
        for (i, (g, _)) in groups.iter().enumerate() {
            let Some((x, y)) = split(pts, g) else {
                continue;
            };
            let mut candidate = groups.clone();
            candidate[i] = (x.clone(), fit_group(pts, &x));
            candidate.push((y.clone(), fit_group(pts, &y)));
            repair(pts, pieces, &mut candidate);
            let after: f64 = candidate.iter().map(|g| vol(&g.1)).sum();
            if best.as_ref().is_none_or(|b| after < b.0) {
                best = Some((after, candidate));
            }
        }
        let Some((_, candidate)) = best else {
            break;
        };
        groups = candidate;
        steps.push(groups.clone());
    }
    let totals: Vec<f64> = steps
        .iter()
        .map(|g| g.iter().map(|g| vol(&g.1)).sum())
        .collect();
    let least = totals.iter().copied().fold(f64::INFINITY, f64::min);
    let chosen = totals
        .iter()
        .position(|&t| t <= least * (1.0 + options.tolerance))
        .unwrap_or(0);
    let groups = steps.swap_remove(chosen);
    groups.into_iter().map(|(_, c)| c).collect()
}

/// A link's points in its chain frame (every element's hull points
/// carried by the link's frame, distinct) and its convex pieces as
/// indices into them ([`super::Element::pieces`]).
#[must_use]
pub fn link_points(link: &LinkGeometry) -> (Vec<[f64; 3]>, Vec<Vec<usize>>) {
    let mut all = Vec::new();
    let mut pieces = Vec::new();
    for e in &link.elements {
        let base = all.len();
        all.extend(e.hull_points().into_iter().map(|p| link.frame.apply(p)));
        pieces.extend(
            e.pieces()
                .into_iter()
                .map(|p| p.into_iter().map(|i| base + i).collect::<Vec<_>>()),
        );
    }
    let key = |p: &[f64; 3]| p.map(f64::to_bits);
    let mut distinct: Vec<[u64; 3]> = all.iter().map(key).collect();
    distinct.sort_unstable();
    distinct.dedup();
    let remap: Vec<usize> = all
        .iter()
        .map(|p| distinct.binary_search(&key(p)).unwrap_or(0))
        .collect();
    let pieces = pieces
        .into_iter()
        .map(|p| {
            let mut p: Vec<usize> = p.into_iter().map(|i| remap[i]).collect();
            p.sort_unstable();
            p.dedup();
            p
        })
        .collect();
    let pts = distinct.iter().map(|b| b.map(f64::from_bits)).collect();
    (pts, pieces)
}

/// How far the farthest of `pts` lies beyond `capsules` (≤ 0: all inside),
/// metres.
#[must_use]
pub fn beyond(capsules: &[Capsule], pts: &[[f64; 3]]) -> f64 {
    pts.iter()
        .map(|&p| {
            capsules
                .iter()
                .map(|c| c.axis_distance(p) - c.radius)
                .fold(f64::INFINITY, f64::min)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The largest distance from sampled points of the capsules' surfaces to
/// the nearest of `pts`, metres: how loose the fit is.
fn slack(capsules: &[Capsule], pts: &[[f64; 3]]) -> f64 {
    let mut worst: f64 = 0.0;
    for c in capsules {
        let d = sub(c.b, c.a);
        let l = norm(d);
        let u = if l > 0.0 {
            d.map(|x| x / l)
        } else {
            [0.0, 0.0, 1.0]
        };
        let (v, w) = basis(u);
        // Rings along the cylinder and over each hemisphere's pole.
        let mut samples = Vec::new();
        for i in 0..=8 {
            let t = l * f64::from(i) / 8.0;
            for j in 0..12 {
                let a = std::f64::consts::TAU * f64::from(j) / 12.0;
                let (s, co) = a.sin_cos();
                samples
                    .push([0, 1, 2].map(|k| c.a[k] + t * u[k] + c.radius * (co * v[k] + s * w[k])));
            }
        }
        for (end, sign) in [(c.a, -1.0), (c.b, 1.0)] {
            samples.push([0, 1, 2].map(|k| end[k] + sign * c.radius * u[k]));
        }
        for s in samples {
            let nearest = pts
                .iter()
                .map(|&p| norm(sub(p, s)))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(nearest);
        }
    }
    worst
}

/// Fits every link of `links` (see [`fit_points`]); a link without
/// geometry gets no capsule.
#[must_use]
pub fn fit(links: &[LinkGeometry], options: &FitOptions) -> Vec<LinkFit> {
    links
        .iter()
        .map(|link| {
            let (pts, pieces) = link_points(link);
            let capsules: Vec<Capsule> = fit_points(&pts, &pieces, options)
                .into_iter()
                .map(|(a, b, radius)| Capsule {
                    link: link.link.clone(),
                    joints: link.joints,
                    a,
                    b,
                    radius,
                })
                .collect();
            LinkFit {
                link: link.link.clone(),
                beyond: if pts.is_empty() {
                    0.0
                } else {
                    beyond(&capsules, &pts)
                },
                slack: slack(&capsules, &pts),
                points: pts.len(),
                capsules,
            }
        })
        .collect()
}
