//! Motion profiles: how a point-to-point movement progresses in time.
//!
//! ## References
//! - T. Flash, N. Hogan, "The coordination of arm movements: an
//!   experimentally confirmed mathematical model", *J. Neuroscience* 5(7),
//!   1985 (minimum-jerk profiles).

/// The minimum-jerk profile 10u³ − 15u⁴ + 6u⁵ on [0, 1]: rest to rest,
/// with zero velocity and acceleration at both ends.
#[must_use]
pub fn minimum_jerk(u: f64) -> f64 {
    u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
}

/// The peak of the minimum-jerk profile's derivative (at u = ½): a move of
/// Δ over T seconds peaks at this many times Δ/T.
pub const MINIMUM_JERK_PEAK_SPEED: f64 = 1.875;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_to_rest_with_the_stated_peak() {
        assert_eq!(minimum_jerk(0.0), 0.0);
        assert_eq!(minimum_jerk(1.0), 1.0);
        assert!((minimum_jerk(0.5) - 0.5).abs() < 1e-15);
        let h = 1e-6;
        let peak = (minimum_jerk(0.5 + h) - minimum_jerk(0.5 - h)) / (2.0 * h);
        assert!((peak - MINIMUM_JERK_PEAK_SPEED).abs() < 1e-9, "{peak}");
        let start = (minimum_jerk(h) - minimum_jerk(0.0)) / h;
        assert!(start.abs() < 1e-9);
    }
}
