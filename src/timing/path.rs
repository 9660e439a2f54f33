//! The geometric joint path through a sequence's samples.
//!
//! Sample `i` sits at path parameter `s = i`. Each joint is interpolated
//! by a monotone cubic Hermite spline (PCHIP, Fritsch and Carlson): C¹,
//! through every sample, and between two samples never outside the range
//! they span, so a path whose samples are within the joint limits stays
//! within them everywhere. A polyline would force a stop at every sample;
//! a global C² spline would overshoot at the junctions between primitives,
//! where the direction changes within one sample. Where a joint reverses,
//! its slope is zero at that sample.
//!
//! ## References
//! - F. N. Fritsch, R. E. Carlson, "Monotone piecewise cubic
//!   interpolation", *SIAM J. Numer. Anal.* 17(2), 1980.

use crate::error::{Error, Field, Result};

/// A joint path: samples and their PCHIP slopes (per unit of `s`).
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    dof: usize,
    samples: Vec<f64>,
    slopes: Vec<f64>,
    moving: Vec<bool>,
}

/// A joint's value and its first and second derivatives in `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet {
    /// q(s).
    pub q: f64,
    /// dq/ds.
    pub dq: f64,
    /// d²q/ds².
    pub ddq: f64,
}

impl Path {
    /// The path through `samples` (row-major, `dof` values per sample).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if `dof` is 0, or `samples` is empty or
    /// not a whole number of rows; [`Error::InvalidParameter`] for a value
    /// that is not finite.
    pub fn new(dof: usize, samples: Vec<f64>) -> Result<Self> {
        if dof == 0 || samples.is_empty() || !samples.len().is_multiple_of(dof) {
            return Err(Error::LengthMismatch {
                what: format!("a joint path of {dof} joints"),
                expected: dof.max(1) * (samples.len() / dof.max(1)).max(1),
                found: samples.len(),
            });
        }
        if let Some(v) = samples.iter().find(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                field: Field::Sequence,
                message: format!("a joint path holds {v}; every value must be finite"),
            });
        }
        let n = samples.len() / dof;
        let mut slopes = vec![0.0; samples.len()];
        for j in 0..dof {
            let q = |i: usize| samples[i * dof + j];
            let delta = |i: usize| q(i + 1) - q(i);
            for i in 0..n {
                slopes[i * dof + j] = if n < 2 {
                    0.0
                } else if n == 2 {
                    delta(0)
                } else if i == 0 {
                    end_slope(delta(0), delta(1))
                } else if i == n - 1 {
                    end_slope(delta(n - 2), delta(n - 3))
                } else {
                    interior_slope(delta(i - 1), delta(i))
                };
            }
        }
        let moving = (0..dof)
            .map(|j| (1..n).any(|i| samples[i * dof + j].to_bits() != samples[j].to_bits()))
            .collect();
        Ok(Self {
            dof,
            samples,
            slopes,
            moving,
        })
    }

    /// Values per sample.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len() / self.dof
    }

    /// Whether there are none (never: see [`Path::new`]).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Whether joint `j` ever moves (a joint that does not constrains
    /// nothing).
    #[must_use]
    pub fn moves(&self, j: usize) -> bool {
        self.moving[j]
    }

    /// Sample `i`.
    #[must_use]
    pub fn sample(&self, i: usize) -> &[f64] {
        &self.samples[i * self.dof..(i + 1) * self.dof]
    }

    /// Joint `j` at `u ∈ [0, 1]` within segment `segment` (between samples
    /// `segment` and `segment + 1`). At `u = 0` and `u = 1` the value is
    /// the sample itself, bit for bit.
    #[must_use]
    #[allow(clippy::float_cmp)] // u = 1 exactly is the end sample
    pub fn jet(&self, segment: usize, u: f64, j: usize) -> Jet {
        let d = self.dof;
        let (q0, q1) = (
            self.samples[segment * d + j],
            self.samples[(segment + 1) * d + j],
        );
        let (m0, m1) = (
            self.slopes[segment * d + j],
            self.slopes[(segment + 1) * d + j],
        );
        let delta = q1 - q0;
        let c = 3.0 * delta - 2.0 * m0 - m1;
        let e = m0 + m1 - 2.0 * delta;
        let q = if u == 1.0 {
            q1
        } else {
            q0 + u * (m0 + u * (c + u * e))
        };
        Jet {
            q,
            dq: m0 + u * (2.0 * c + 3.0 * u * e),
            ddq: 2.0 * c + 6.0 * u * e,
        }
    }
}

/// The harmonic mean of the neighbouring secants, or 0 at an extremum:
/// Fritsch–Carlson's slope on a uniform grid (SciPy's `PchipInterpolator`).
pub(crate) fn interior_slope(before: f64, after: f64) -> f64 {
    if before * after <= 0.0 {
        0.0
    } else {
        2.0 / (1.0 / before + 1.0 / after)
    }
}

/// The one-sided three-point slope at an end, limited to keep the shape
/// (SciPy's `PchipInterpolator` end condition).
pub(crate) fn end_slope(first: f64, second: f64) -> f64 {
    let m = (3.0 * first - second) / 2.0;
    if m * first <= 0.0 {
        0.0
    } else if first * second <= 0.0 && m.abs() > 3.0 * first.abs() {
        3.0 * first
    } else {
        m
    }
}
