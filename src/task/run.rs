//! The timing stage's default rate, which a search with time in it and the
//! timing of its path share.

use crate::execute::Motions;

/// The timing stage's default output rate for `motions`: the library's,
/// rounded to 1 µHz ([`super::time_path`]).
#[must_use]
pub fn default_rate(motions: &Motions) -> f64 {
    (motions.rate * 1e6).round() / 1e6
}
