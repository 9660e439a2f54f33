//! Joint trajectories made of via-points, and their simulation.
//!
//! A trajectory is a list of via-points over the library's joints, the
//! first segment starting at the scene's initial configuration. Segment k
//! goes from via-point k−1 to via-point k by linear interpolation in joint
//! space over the library's m samples: it is a relative primitive
//! (offsets (s/(m−1))·(v_k − v_{k−1}), s = 0..m−1) of the same length as
//! the library's, run through the same kernel ([`crate::execute::advance`])
//! with the same joint limits, obstacles and features. The via-points live
//! in the unit box, one coordinate per joint, mapped onto the joint's
//! limits (inset by 1e-9 of its range, so that no interpolated sample
//! rounds past a limit); linear interpolation of points within the limits
//! stays within them.
//!
//! A found trajectory is written as a [`Library`] of its segments, run in
//! order ([`Space::library`]): the timing stage, the replay and every
//! writer take it as they take a searched sequence.

use crate::error::Result;
use crate::execute::{Motions, Scratch, advance};
use crate::primitives::{Library, LibraryParts, Primitive};
use crate::scene::{Scene, State};

/// Where the via-points live: the library's joints, their limits and the
/// segment length.
#[derive(Debug, Clone)]
pub struct Space<'a> {
    scene: &'a Scene,
    library: &'a Library,
    /// Per library joint, the lower limit (inset) and the range.
    lower: Vec<f64>,
    range: Vec<f64>,
    /// The library joints' chain indices.
    joints: Vec<usize>,
}

/// Inset of the limits, relative to the range.
const INSET: f64 = 1e-9;

impl<'a> Space<'a> {
    /// The space of `library`'s joints in `scene`.
    ///
    /// # Errors
    /// As [`Motions::bind`] (a library for other joints).
    pub fn new(scene: &'a Scene, library: &'a Library) -> Result<Self> {
        let motions = Motions::bind(scene, library, library.source())?;
        let (mut lower, mut range) = (Vec::new(), Vec::new());
        for &j in &motions.joints {
            let joint = &scene.chain.joints()[j];
            let width = joint.upper() - joint.lower();
            let inset = if width.is_finite() {
                width * INSET
            } else {
                0.0
            };
            // An unbounded joint is searched over one turn each side.
            let (lo, hi) = if width.is_finite() {
                (joint.lower() + inset, joint.upper() - inset)
            } else {
                let q = scene.initial[j];
                (q - std::f64::consts::PI, q + std::f64::consts::PI)
            };
            lower.push(lo);
            range.push(hi - lo);
        }
        Ok(Self {
            scene,
            library,
            lower,
            range,
            joints: motions.joints,
        })
    }

    /// Joints per via-point.
    #[must_use]
    pub fn width(&self) -> usize {
        self.joints.len()
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The unit-box coordinates of the library joints of `q` (chain
    /// values).
    #[must_use]
    pub fn unit(&self, q: &[f64]) -> Vec<f64> {
        self.joints
            .iter()
            .enumerate()
            .map(|(c, &j)| ((q[j] - self.lower[c]) / self.range[c]).clamp(0.0, 1.0))
            .collect()
    }

    /// Repairs `u` (unit coordinates, one via-point or many) into the box
    /// and maps it to joint values in `out`; returns the squared distance
    /// repaired (the tutorial's boundary penalty, in unit coordinates).
    pub fn repair(&self, u: &[f64], out: &mut Vec<f64>) -> f64 {
        let width = self.width();
        out.clear();
        let mut penalty = 0.0;
        for (i, &v) in u.iter().enumerate() {
            let c = i % width;
            let inside = if v.is_nan() { 0.5 } else { v.clamp(0.0, 1.0) };
            penalty += if v.is_nan() {
                1.0
            } else {
                (v - inside) * (v - inside)
            };
            out.push(self.lower[c] + inside * self.range[c]);
        }
        penalty
    }

    /// The samples of the segment from `from` to `to` (library joint
    /// values): m rows of offsets, the first zero.
    #[must_use]
    pub fn segment(&self, from: &[f64], to: &[f64]) -> Vec<Vec<f64>> {
        let m = self.library.samples();
        let last = (m - 1) as f64;
        (0..m)
            .map(|s| {
                let f = s as f64 / last;
                from.iter().zip(to).map(|(a, b)| f * (b - a)).collect()
            })
            .collect()
    }

    /// A library of `segments` (each from [`segment`](Self::segment)),
    /// run in order: the library's joints, rate and τ, its ξ (which says
    /// nothing here: no segment was selected), described as `source`.
    ///
    /// # Errors
    /// As [`Library::new`] (never for segments of this space).
    pub fn library(&self, segments: Vec<Vec<Vec<f64>>>, source: &str) -> Result<Library> {
        let tau = self.library.tau_s();
        let count = segments.len();
        let parts = LibraryParts {
            source: source.to_owned(),
            sources: Vec::new(),
            tau_s: tau,
            rate_hz: self.library.rate_hz(),
            joints: self.library.joints().to_vec(),
            xi_rad: self.library.xi_rad(),
            segments: count,
            kept_j_range: None,
            primitives: segments
                .into_iter()
                .enumerate()
                .map(|(id, samples)| Primitive {
                    id,
                    segment: id,
                    start_s: id as f64 * tau,
                    source: None,
                    samples,
                    derived: None,
                })
                .collect(),
        };
        Library::new(parts, source)
    }

    /// The library joints' values of `state`.
    #[must_use]
    pub fn joints_of(&self, state: &State) -> Vec<f64> {
        self.joints.iter().map(|&j| state.q[j]).collect()
    }
}

/// Runs the segments of `library` (all of this space) in order from
/// `state`, calling `after(k, state)` after segment k; stops at the first
/// infeasible one. Returns how many ran.
///
/// # Errors
/// As [`Motions::bind`].
pub fn run_segments(
    space: &Space<'_>,
    library: &Library,
    state: &State,
    mut after: impl FnMut(usize, &State),
) -> Result<usize> {
    let motions = Motions::bind(space.scene, library, library.source())?;
    let mut scratch = Scratch::new(space.scene, &motions);
    let mut current = *state;
    for k in 0..motions.len() {
        match advance(space.scene, &motions, &current, k, &mut scratch) {
            Ok(next) => {
                current = next;
                after(k, &current);
            }
            Err(_) => return Ok(k),
        }
    }
    Ok(motions.len())
}
