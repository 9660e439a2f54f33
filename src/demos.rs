//! Synthetic demonstrations, standing in for a Kinect tracking a coloured
//! marker: the recordings of the reference experiments are not public.
//!
//! - **clean**: the hand-held object goes once round a horizontal circle of
//!   30 cm diameter at table height, centred at [`CLEAN_CENTRE`], which
//!   TEO's right hand can reach. Each repetition lasts 8–12 s at 30 Hz and
//!   follows a minimum-jerk phase profile (a person speeds up and slows
//!   down). Between repetitions the centre jitters by about 1 cm (σ = 5 mm
//!   per axis) and the start phase by a few degrees (σ = 3°); every sample
//!   gets Gaussian noise of `noise_mm` per axis. Columns `t,x_mm,y_mm,z_mm`.
//! - **paint**: the percentage of a 16-cell wall painted, rising in steps
//!   of 6.25 %. A person paints at a steady but uneven pace: the 16 strokes
//!   fall in slots whose lengths vary by σ = 20 %, over 14–18 s at 30 Hz.
//!   Column `t,painted_pct`.
//!
//! Same options and seed, same data.

use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::series::TimeSeries;

/// Centre of the clean circle in the world frame, metres.
pub const CLEAN_CENTRE: [f64; 3] = [0.5, -0.35, 0.35];
/// Radius of the clean circle, metres (30 cm diameter).
pub const CLEAN_RADIUS: f64 = 0.15;
/// Phase of the circle's start point: the side nearest the robot (−x).
pub const CLEAN_START_PHASE: f64 = std::f64::consts::PI;
/// Sampling rate of the synthetic tracker, Hz.
pub const TRACKER_RATE: f64 = 30.0;
/// Cells of the paint wall: each stroke paints one, 6.25 %.
pub const PAINT_CELLS: usize = 16;

/// Options for the synthetic demonstrations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of repetitions.
    pub repetitions: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// Tracking noise per axis, mm (clean only).
    pub noise_mm: f64,
}

fn check(options: &Options) -> Result<()> {
    if options.repetitions == 0 {
        return Err(Error::InvalidValue {
            name: "--repetitions".into(),
            message: "must be at least 1".into(),
        });
    }
    if !(options.noise_mm.is_finite() && options.noise_mm >= 0.0) {
        return Err(Error::InvalidValue {
            name: "--noise-mm".into(),
            message: format!(
                "must be a non-negative number of millimetres, got {}",
                options.noise_mm
            ),
        });
    }
    Ok(())
}

/// The minimum-jerk profile 10u³ − 15u⁴ + 6u⁵ on [0, 1].
#[must_use]
pub fn minimum_jerk(u: f64) -> f64 {
    u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
}

fn sample_times(duration: f64) -> Vec<f64> {
    let n = (duration * TRACKER_RATE).floor() as usize;
    (0..=n).map(|i| i as f64 / TRACKER_RATE).collect()
}

/// Repetitions of the clean action (see the module docs).
///
/// # Errors
/// [`Error::InvalidValue`] for zero repetitions or negative noise.
pub fn clean(options: &Options) -> Result<Vec<TimeSeries>> {
    check(options)?;
    let mut rng = Rng::new(options.seed);
    (0..options.repetitions)
        .map(|r| {
            let duration = rng.range(8.0, 12.0);
            let centre = CLEAN_CENTRE.map(|c| c * 1000.0 + 5.0 * rng.normal());
            let phase0 = CLEAN_START_PHASE + 3f64.to_radians() * rng.normal();
            let times = sample_times(duration);
            let mut values = Vec::with_capacity(times.len() * 3);
            for t in &times {
                let phase = phase0 + std::f64::consts::TAU * minimum_jerk(t / duration);
                let r = CLEAN_RADIUS * 1000.0;
                values.extend([
                    centre[0] + r * phase.cos() + options.noise_mm * rng.normal(),
                    centre[1] + r * phase.sin() + options.noise_mm * rng.normal(),
                    centre[2] + options.noise_mm * rng.normal(),
                ]);
            }
            let names = ["x_mm", "y_mm", "z_mm"].map(String::from).to_vec();
            TimeSeries::new(format!("clean_{r}.csv"), names, times, values)
        })
        .collect()
}

/// Repetitions of the paint action (see the module docs).
///
/// # Errors
/// [`Error::InvalidValue`] for zero repetitions.
pub fn paint(options: &Options) -> Result<Vec<TimeSeries>> {
    check(options)?;
    let mut rng = Rng::new(options.seed ^ 0x0070_6169_6E74);
    (0..options.repetitions)
        .map(|r| {
            let duration = rng.range(14.0, 18.0);
            let slots: Vec<f64> = (0..PAINT_CELLS)
                .map(|_| (1.0 + 0.2 * rng.normal()).max(0.3))
                .collect();
            let total: f64 = slots.iter().sum();
            let mut end = 0.0;
            let strokes: Vec<f64> = slots
                .iter()
                .map(|w| {
                    end += w;
                    duration * (end - 0.5 * w) / total
                })
                .collect();
            let times = sample_times(duration);
            let values = times
                .iter()
                .map(|t| {
                    100.0 * strokes.iter().filter(|s| *s <= t).count() as f64 / PAINT_CELLS as f64
                })
                .collect();
            TimeSeries::new(
                format!("paint_{r}.csv"),
                vec!["painted_pct".into()],
                times,
                values,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const OPTIONS: Options = Options {
        repetitions: 7,
        seed: 1,
        noise_mm: 5.0,
    };

    #[test]
    fn clean_repetitions_go_round_the_circle() {
        let reps = clean(&OPTIONS).unwrap();
        assert_eq!(reps.len(), 7);
        for rep in &reps {
            let d = rep.times()[rep.len() - 1];
            assert!((8.0..=12.0).contains(&d), "{d}");
            assert!((rep.times()[1] - 1.0 / 30.0).abs() < 1e-12);
            for i in 0..rep.len() {
                let p = rep.row(i);
                let r = (p[0] - 500.0).hypot(p[1] + 350.0);
                assert!((r - 150.0).abs() < 45.0, "radius {r}");
                assert!((p[2] - 350.0).abs() < 40.0);
            }
            // Starts and ends on the near side, having gone once round.
            assert!(rep.row(0)[0] < 380.0 && rep.row(rep.len() - 1)[0] < 380.0);
            assert!(rep.column(0).fold(f64::MIN, f64::max) > 620.0);
        }
        assert_eq!(clean(&OPTIONS).unwrap(), reps, "same seed, same data");
        assert_ne!(clean(&Options { seed: 2, ..OPTIONS }).unwrap(), reps);
    }

    #[test]
    fn paint_rises_in_steps_of_a_sixteenth() {
        for rep in paint(&Options {
            repetitions: 4,
            ..OPTIONS
        })
        .unwrap()
        {
            let v: Vec<f64> = rep.column(0).collect();
            assert_eq!(v[0], 0.0);
            assert_eq!(*v.last().unwrap(), 100.0);
            assert!(
                v.windows(2)
                    .all(|w| w[1] == w[0] || (w[1] - w[0] - 6.25).abs() < 1e-12)
            );
            assert!(v.iter().all(|p| (p / 6.25).fract() == 0.0));
        }
    }

    #[test]
    fn bad_options() {
        assert!(
            clean(&Options {
                repetitions: 0,
                ..OPTIONS
            })
            .is_err()
        );
        assert!(
            clean(&Options {
                noise_mm: -1.0,
                ..OPTIONS
            })
            .is_err()
        );
    }
}
