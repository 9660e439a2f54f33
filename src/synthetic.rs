//! Synthetic demonstrations, standing in for a Kinect tracking a coloured
//! marker: the recordings of the reference experiments are not public.
//!
//! - **circle** (the clean task): the hand-held object goes once round a
//!   circle ([`Circle`]: centre, radius, plane normal and duration range;
//!   the reference task's is horizontal, 30 cm across at table height,
//!   where TEO's right hand can reach, and starts on its −x side). Each
//!   repetition lasts 8–12 s (the task's range) at 30 Hz and follows a minimum-jerk phase
//!   profile (a person speeds up and slows down). Between repetitions the
//!   centre jitters by about 1 cm (σ = 5 mm per axis) and the start phase
//!   by a few degrees (σ = 3°); every sample gets Gaussian noise of
//!   `noise_mm` per axis. Columns `t,x_mm,y_mm,z_mm`.
//! - **paint**: the percentage of a wall of `cells` cells painted, rising
//!   in steps of 100/cells %. A person paints at a steady but uneven pace:
//!   the strokes fall in slots whose lengths vary by σ = 20 %, over 14–18 s
//!   at 30 Hz. Column `t,painted_pct`.
//!
//! Same options and seed, same data.

use crate::error::{Error, Field, Result};
use crate::profile::minimum_jerk;
use crate::rng::Rng;
use crate::series::TimeSeries;

/// Phase of the circle's start point: the side nearest the robot (−x).
pub const CIRCLE_START_PHASE: f64 = std::f64::consts::PI;
/// Sampling rate of the synthetic tracker, Hz.
pub const TRACKER_RATE: f64 = 30.0;

/// Options common to every kind of synthetic demonstration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of repetitions.
    pub repetitions: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// Tracking noise per axis, mm (circle only).
    pub noise_mm: f64,
}

/// The circle the hand-held object goes round once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre, metres, world frame.
    pub center: [f64; 3],
    /// Radius, metres.
    pub radius: f64,
    /// The normal of the circle's plane (any length but zero);
    /// [`HORIZONTAL`] for the clean task's table.
    pub normal: [f64; 3],
    /// Shortest and longest duration of a repetition, seconds.
    pub duration_s: [f64; 2],
}

/// The normal of a horizontal circle: world +z.
pub const HORIZONTAL: [f64; 3] = [0.0, 0.0, 1.0];
/// A repetition of the clean task lasts 8–12 s.
pub const CIRCLE_DURATION_S: [f64; 2] = [8.0, 12.0];

/// The longest repetition [`circle`] synthesizes, seconds: one hour, 108,000
/// tracker samples. A demonstration lasts seconds; the cap refuses a
/// duration whose samples would not fit in memory before any is allocated.
pub const MAX_DURATION_S: f64 = 3600.0;

/// Most tracker samples [`circle`] synthesizes over all its repetitions:
/// ten million, 320 MB of times and positions (four `f64` each), about
/// 93 hours at [`TRACKER_RATE`]. Each cap alone ([`MAX_REPETITIONS`],
/// [`MAX_DURATION_S`]) admits 1000 one-hour repetitions, 3.5 GB, which ran
/// out of memory under a 3 GB limit; the bound is on memory, not on any
/// result.
pub const MAX_TOTAL_SAMPLES: usize = 10_000_000;

/// Which of [`circle_size`]'s caps a circle's demonstrations exceed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CircleSize {
    /// Their durations: not 0 < shortest ≤ longest ≤ [`MAX_DURATION_S`].
    Duration,
    /// Their samples over all repetitions: over [`MAX_TOTAL_SAMPLES`].
    Samples,
}

/// Whether `repetitions` circles of `[shortest, longest]` seconds are
/// within the caps, checked before anything is allocated; if not, which
/// cap and what to do (the caller names the file and field).
pub(crate) fn circle_size(
    repetitions: usize,
    [shortest, longest]: [f64; 2],
) -> std::result::Result<(), (CircleSize, String)> {
    if !(shortest.is_finite()
        && longest.is_finite()
        && shortest > 0.0
        && longest >= shortest
        && longest <= MAX_DURATION_S)
    {
        return Err((
            CircleSize::Duration,
            format!(
                "needs 0 < shortest <= longest <= {MAX_DURATION_S} seconds, got {shortest:?} and {longest:?}"
            ),
        ));
    }
    // Each repetition has at most floor(longest × rate) + 1 samples; the
    // second factor is capped above, so the product saturates at worst.
    let most = repetitions.saturating_mul((longest * TRACKER_RATE).floor() as usize + 1);
    if most > MAX_TOTAL_SAMPLES {
        return Err((
            CircleSize::Samples,
            format!(
                "{repetitions} repetitions of up to {longest} s make up to {most} samples at {TRACKER_RATE} Hz; \
                 at most {MAX_TOTAL_SAMPLES} in all are supported: fewer or shorter repetitions"
            ),
        ));
    }
    Ok(())
}

/// Two orthonormal vectors spanning the plane of `normal` (unit): for
/// world +z exactly x and y, so that a horizontal circle starts on its −x
/// side. `u` is world x (or y, for a normal close to x) made orthogonal
/// to the normal; `v = n × u`.
pub(crate) fn plane_axes(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let along = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
    let u = [
        a[0] - along * n[0],
        a[1] - along * n[1],
        a[2] - along * n[2],
    ];
    let len = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = u.map(|c| c / len);
    let v = [
        n[1] * u[2] - n[2] * u[1],
        n[2] * u[0] - n[0] * u[2],
        n[0] * u[1] - n[1] * u[0],
    ];
    (u, v)
}

/// Most repetitions synthesized at once (one file each).
pub const MAX_REPETITIONS: usize = 1000;

fn check(options: &Options) -> Result<()> {
    if options.repetitions == 0 {
        return Err(Error::InvalidParameter {
            field: Field::Repetitions,
            message: "must be at least 1".into(),
        });
    }
    if options.repetitions > MAX_REPETITIONS {
        return Err(Error::InvalidParameter {
            field: Field::Repetitions,
            message: format!(
                "{} repetitions; at most {MAX_REPETITIONS} are supported",
                options.repetitions
            ),
        });
    }
    // Above 1e300 mm the noisy positions themselves overflow to infinity.
    if !(options.noise_mm.is_finite() && (0.0..=1e300).contains(&options.noise_mm)) {
        return Err(Error::InvalidParameter {
            field: Field::Noise,
            message: format!(
                "must be a non-negative number of millimetres, at most 1e300, got {}",
                options.noise_mm
            ),
        });
    }
    Ok(())
}

fn sample_times(duration: f64) -> Vec<f64> {
    let n = (duration * TRACKER_RATE).floor() as usize;
    (0..=n).map(|i| i as f64 / TRACKER_RATE).collect()
}

/// Repetitions of going once round `circle` (see the module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] for zero repetitions or negative noise;
/// [`Error::InvalidValue`] for a
/// circle that is not finite with a positive radius.
pub fn circle(circle: &Circle, options: &Options) -> Result<Vec<TimeSeries>> {
    check(options)?;
    if !(circle.center.iter().all(|c| c.is_finite())
        && circle.radius.is_finite()
        && circle.radius > 0.0)
    {
        return Err(Error::InvalidValue {
            name: "circle".into(),
            message: format!(
                "needs a finite centre and a positive radius in metres, got {:?} and {}",
                circle.center, circle.radius
            ),
        });
    }
    let norm = circle.normal.iter().map(|c| c * c).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 1e-9) {
        return Err(Error::InvalidValue {
            name: "circle normal".into(),
            message: format!("needs a finite, non-zero vector, got {:?}", circle.normal),
        });
    }
    let [shortest, longest] = circle.duration_s;
    if let Err((size, message)) = circle_size(options.repetitions, circle.duration_s) {
        return Err(Error::InvalidValue {
            name: match size {
                CircleSize::Duration => "circle duration",
                CircleSize::Samples => "circle repetitions × duration",
            }
            .into(),
            message,
        });
    }
    let n = circle.normal.map(|c| c / norm);
    let (u, v) = plane_axes(n);
    let mut rng = Rng::new(options.seed);
    (0..options.repetitions)
        .map(|r| {
            let duration = rng.range(shortest, longest);
            let centre = circle.center.map(|c| c * 1000.0 + 5.0 * rng.normal());
            let phase0 = CIRCLE_START_PHASE + 3f64.to_radians() * rng.normal();
            let times = sample_times(duration);
            let mut values = Vec::with_capacity(times.len() * 3);
            for t in &times {
                let phase = phase0 + std::f64::consts::TAU * minimum_jerk(t / duration);
                let r = circle.radius * 1000.0;
                // For a horizontal circle u = x and v = y exactly: the
                // terms in 0 add nothing, so the files are the same as
                // before the plane was a parameter.
                let (c, si) = (r * phase.cos(), r * phase.sin());
                for k in 0..3 {
                    values
                        .push(centre[k] + (c * u[k] + si * v[k]) + options.noise_mm * rng.normal());
                }
            }
            let names = ["x_mm", "y_mm", "z_mm"].map(String::from).to_vec();
            TimeSeries::new(format!("clean_{r}.csv"), names, times, values)
        })
        .collect()
}

/// Repetitions of painting a wall of `cells` cells (see the module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] for zero repetitions, [`Error::InvalidValue`]
/// for no cells.
pub fn paint(cells: usize, options: &Options) -> Result<Vec<TimeSeries>> {
    check(options)?;
    if cells == 0 {
        return Err(Error::InvalidValue {
            name: "cells".into(),
            message: "a wall needs at least one cell".into(),
        });
    }
    let mut rng = Rng::new(options.seed ^ 0x0070_6169_6E74);
    (0..options.repetitions)
        .map(|r| {
            let duration = rng.range(14.0, 18.0);
            let slots: Vec<f64> = (0..cells)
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
                .map(|t| 100.0 * strokes.iter().filter(|s| *s <= t).count() as f64 / cells as f64)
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

    /// The clean task's circle: 30 cm across at table height.
    const CIRCLE: Circle = Circle {
        center: [0.5, -0.35, 0.35],
        radius: 0.15,
        normal: HORIZONTAL,
        duration_s: CIRCLE_DURATION_S,
    };

    const OPTIONS: Options = Options {
        repetitions: 7,
        seed: 1,
        noise_mm: 5.0,
    };

    #[test]
    fn circle_repetitions_go_round_the_circle() {
        let reps = circle(&CIRCLE, &OPTIONS).unwrap();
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
        assert_eq!(
            circle(&CIRCLE, &OPTIONS).unwrap(),
            reps,
            "same seed, same data"
        );
        assert_ne!(
            circle(&CIRCLE, &Options { seed: 2, ..OPTIONS }).unwrap(),
            reps
        );
    }

    #[test]
    fn paint_rises_in_steps_of_a_sixteenth() {
        for rep in paint(
            16,
            &Options {
                repetitions: 4,
                ..OPTIONS
            },
        )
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
            circle(
                &CIRCLE,
                &Options {
                    repetitions: 0,
                    ..OPTIONS
                }
            )
            .is_err()
        );
        assert!(
            circle(
                &CIRCLE,
                &Options {
                    noise_mm: -1.0,
                    ..OPTIONS
                }
            )
            .is_err()
        );
        // Was an error about line 1 of a file that was never written.
        let e = circle(
            &CIRCLE,
            &Options {
                noise_mm: 1.7e308,
                ..OPTIONS
            },
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    field: Field::Noise,
                    ..
                }
            ),
            "{e}"
        );
        for repetitions in [MAX_REPETITIONS + 1, usize::MAX] {
            let options = Options {
                repetitions,
                ..OPTIONS
            };
            let e = paint(16, &options).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter {
                        field: Field::Repetitions,
                        ..
                    }
                ) && e.to_string().contains("at most 1000"),
                "{e}"
            );
        }
    }

    /// The horizontal circle exactly as it was computed before the plane
    /// and the durations were parameters: the embedded task's files must
    /// not change by a bit.
    #[test]
    fn a_horizontal_circle_is_bit_for_bit_the_fixed_one() {
        let reps = circle(&CIRCLE, &OPTIONS).unwrap();
        let mut rng = Rng::new(OPTIONS.seed);
        for rep in &reps {
            let duration = rng.range(8.0, 12.0);
            let centre = CIRCLE.center.map(|c| c * 1000.0 + 5.0 * rng.normal());
            let phase0 = CIRCLE_START_PHASE + 3f64.to_radians() * rng.normal();
            let times = sample_times(duration);
            assert_eq!(rep.times(), times.as_slice());
            let mut values = Vec::new();
            for t in &times {
                let phase = phase0 + std::f64::consts::TAU * minimum_jerk(t / duration);
                let r = CIRCLE.radius * 1000.0;
                values.extend([
                    centre[0] + r * phase.cos() + OPTIONS.noise_mm * rng.normal(),
                    centre[1] + r * phase.sin() + OPTIONS.noise_mm * rng.normal(),
                    centre[2] + OPTIONS.noise_mm * rng.normal(),
                ]);
            }
            let same = rep
                .values()
                .iter()
                .zip(&values)
                .all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(
                same && rep.values().len() == values.len(),
                "{}",
                rep.source()
            );
        }
    }

    #[test]
    fn a_tilted_circle_lies_in_its_plane_within_its_durations() {
        let tilted = Circle {
            center: [0.4, 0.1, 0.6],
            radius: 0.1,
            normal: [-2.0, 0.0, 0.0], // a vertical wall facing the robot
            duration_s: [5.0, 6.0],
        };
        let options = Options {
            noise_mm: 0.0,
            ..OPTIONS
        };
        for rep in circle(&tilted, &options).unwrap() {
            let d = rep.times()[rep.len() - 1];
            assert!((5.0 - 1.0 / 30.0..=6.0).contains(&d), "{d}");
            for i in 0..rep.len() {
                let p = rep.row(i);
                // In the plane x = 400 mm up to the centre's 5 mm jitter,
                // and about 100 mm from the centre's axis.
                assert!((p[0] - 400.0).abs() < 25.0, "{p:?}");
                let r = (p[1] - 100.0).hypot(p[2] - 600.0);
                assert!((r - 100.0).abs() < 30.0, "radius {r}");
            }
        }
        for (normal, duration_s, wanted) in [
            ([0.0; 3], [8.0, 12.0], "non-zero"),
            (HORIZONTAL, [12.0, 8.0], "shortest <= longest"),
            (HORIZONTAL, [0.0, 8.0], "0 < shortest"),
            // Once a "capacity overflow" panic, then unbounded memory.
            (HORIZONTAL, [1e300, 1e300], "<= 3600 seconds"),
            (HORIZONTAL, [1e6, 1e6], "<= 3600 seconds"),
        ] {
            let bad = Circle {
                normal,
                duration_s,
                ..CIRCLE
            };
            let e = circle(&bad, &OPTIONS).unwrap_err();
            assert!(e.to_string().contains(wanted), "{e}");
        }
    }

    #[test]
    fn circle_refuses_more_samples_in_all_than_the_cap_before_allocating() {
        // 93 one-hour repetitions are 93 × 108,001 samples, just over the
        // cap; 1000 of them (each cap alone admits that) once ran out of
        // memory: 3.5 GB.
        for repetitions in [93, MAX_REPETITIONS] {
            let long = Circle {
                duration_s: [MAX_DURATION_S, MAX_DURATION_S],
                ..CIRCLE
            };
            let options = Options {
                repetitions,
                ..OPTIONS
            };
            let e = circle(&long, &options).unwrap_err();
            let most = repetitions * 108_001;
            assert!(
                matches!(e, Error::InvalidValue { .. })
                    && e.to_string().contains(&format!("up to {most} samples"))
                    && e.to_string().contains("at most 10000000"),
                "{e}"
            );
        }
    }

    #[test]
    fn plane_axes_are_orthonormal_and_exact_for_the_vertical() {
        assert_eq!(plane_axes(HORIZONTAL), ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]));
        let n = [0.6, 0.0, 0.8];
        let (u, v) = plane_axes(n);
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        for (a, b, want) in [
            (u, u, 1.0),
            (v, v, 1.0),
            (u, v, 0.0),
            (u, n, 0.0),
            (v, n, 0.0),
        ] {
            assert!((dot(a, b) - want).abs() < 1e-12);
        }
    }
}
