//! Tests of the path, the time scaling and the verification.

use proptest::prelude::*;

use super::*;

// From tools/pchip_golden.py (SciPy's PchipInterpolator), as printed.
#[allow(clippy::unreadable_literal, clippy::excessive_precision)]
mod golden {
    pub const SAMPLES: [[f64; 2]; 7] = [
        [0.0, 0.0],
        [0.1, 0.05],
        [0.3, 0.06],
        [0.25, 0.3],
        [0.25, 0.31],
        [0.25, 0.7],
        [-0.2, 0.71],
    ];
    // (s, [q, dq, ddq] per joint)
    pub const GOLDEN: [(f64, [[f64; 3]; 2]); 11] = [
        (
            0.0,
            [
                [0.0, 0.05000000000000003, 0.13333333333333328],
                [0.0, 0.07, -0.013333333333333336],
            ],
        ),
        (
            0.3,
            [
                [0.020550000000000006, 0.0855, 0.10333333333333328],
                [
                    0.020040000000000002,
                    0.062400000000000004,
                    -0.03733333333333334,
                ],
            ],
        ),
        (
            1.0,
            [
                [0.1, 0.13333333333333333, 0.6666666666666665],
                [0.05, 0.01666666666666666, -0.04506666666666664],
            ],
        ),
        (
            1.5,
            [
                [0.21666666666666667, 0.2666666666666666, -0.1333333333333333],
                [
                    0.054683333333333334,
                    0.0060333333333333315,
                    0.002533333333333325,
                ],
            ],
        ),
        (
            2.25,
            [
                [0.2921875, -0.05624999999999999, -0.14999999999999997],
                [0.09929999999999999, 0.2676, 0.6624],
            ],
        ),
        (
            2.9,
            [
                [0.2514, -0.027000000000000024, 0.23999999999999988],
                [0.29189760000000003, 0.1384319999999999, -1.0598399999999997],
            ],
        ),
        (
            3.5,
            [
                [0.25, 0.0, 0.0],
                [
                    0.30496249999999997,
                    0.005325000000000003,
                    0.00030000000000000165,
                ],
            ],
        ),
        (4.0, [[0.25, 0.0, 0.0], [0.31, 0.019500000000000017, 2.223]]),
        (
            4.75,
            [
                [0.25, 0.0, 0.0],
                [0.6372343749999999, 0.4363125000000001, -1.1115],
            ],
        ),
        (
            5.5,
            [
                [
                    0.10937499999999999,
                    -0.5062500000000001,
                    -0.6750000000000002,
                ],
                [0.7074375, 0.010125000000000009, -0.019500000000000017],
            ],
        ),
        (
            6.0,
            [
                [
                    -0.20000000000000007,
                    -0.6750000000000002,
                    -2.220446049250313e-16,
                ],
                [0.71, 0.0, -0.02100000000000002],
            ],
        ),
    ];
}
use golden::{GOLDEN, SAMPLES};

fn golden_path() -> Path {
    Path::new(2, SAMPLES.iter().flatten().copied().collect()).unwrap()
}

#[test]
fn path_matches_scipy_pchip() {
    let path = golden_path();
    let last = path.len() - 1;
    for (s, expected) in GOLDEN {
        // SciPy evaluates a knot with the segment to its right.
        let segment = (s.floor() as usize).min(last - 1);
        let u = s - segment as f64;
        for (j, want) in expected.iter().enumerate() {
            let jet = path.jet(segment, u, j);
            for (got, want, what) in [
                (jet.q, want[0], "q"),
                (jet.dq, want[1], "dq"),
                (jet.ddq, want[2], "ddq"),
            ] {
                assert!(
                    (got - want).abs() < 1e-12,
                    "s = {s}, joint {j}, {what}: {got} vs {want}"
                );
            }
        }
    }
}

/// A path like a primitive sequence: `primitives` stretches of `m`
/// samples, each at its own constant joint speeds (a kink at every
/// junction), at `rate` Hz.
fn primitive_path(speeds: &[Vec<f64>], m: usize, rate: f64) -> Path {
    let dof = speeds[0].len();
    let mut q = vec![0.0; dof];
    let mut samples = q.clone();
    for speed in speeds {
        for _ in 1..m {
            for (qj, vj) in q.iter_mut().zip(speed) {
                *qj += vj / rate;
            }
            samples.extend_from_slice(&q);
        }
    }
    Path::new(dof, samples).unwrap()
}

fn speeds_strategy() -> impl Strategy<Value = Vec<Vec<f64>>> {
    (1usize..=4)
        .prop_flat_map(|dof| prop::collection::vec(prop::collection::vec(-0.6f64..0.6, dof), 1..12))
}

const RATE: f64 = 50.0;
const M: usize = 26;

fn limits_for(dof: usize, v: f64, a: f64) -> Limits {
    Limits::new(vec![v; dof], vec![a; dof]).unwrap()
}

/// The end sample of each primitive, at `spacing` seconds apart.
fn waypoints(primitives: usize, spacing: f64) -> Vec<Waypoint> {
    (1..=primitives)
        .map(|k| Waypoint {
            sample: k * (M - 1),
            time_s: k as f64 * spacing,
        })
        .collect()
}

/// What must hold of every timed trajectory.
fn check_timed(path: &Path, limits: &Limits, timed: &Timed) {
    let (speed, accel) = timed.measured_peaks();
    let (written_speed, written_accel) = timed.written_peaks();
    let (all_speed, all_accel) = timed.peaks();
    for j in 0..path.dof() {
        // The written columns keep the limits too, and `peaks` is the
        // larger of the two measures.
        assert!(written_speed[j] <= limits.velocity()[j] * (1.0 + 1e-9));
        assert!(
            written_accel[j] <= limits.acceleration()[j] * (1.0 + 1e-9),
            "joint {j}: written {} > {}",
            written_accel[j],
            limits.acceleration()[j]
        );
        assert_eq!(all_speed[j], speed[j].max(written_speed[j]));
        assert_eq!(all_accel[j], accel[j].max(written_accel[j]));
        assert!(
            speed[j] <= limits.velocity()[j] * (1.0 + 1e-9),
            "joint {j}: {} > {}",
            speed[j],
            limits.velocity()[j]
        );
        assert!(
            accel[j] <= limits.acceleration()[j] * (1.0 + 1e-9),
            "joint {j}: {} > {}",
            accel[j],
            limits.acceleration()[j]
        );
    }
    let series = timed
        .to_series(&(0..path.dof()).map(|j| format!("q{j}")).collect::<Vec<_>>())
        .unwrap();
    for (r, t) in series.times().iter().enumerate() {
        assert_eq!(*t, r as f64 / timed.rate_hz());
    }
    // The path is followed: progress never goes back, covers the path,
    // and each row is the spline at its progress.
    let last = (path.len() - 1) as f64;
    assert_eq!(timed.progress(0), 0.0);
    assert_eq!(timed.progress(timed.len() - 1), last);
    for r in 1..timed.len() {
        assert!(timed.progress(r) >= timed.progress(r - 1));
    }
    for r in 0..timed.len() {
        let s = timed.progress(r);
        let segment = (s.floor() as usize).min(path.len().saturating_sub(2));
        for j in 0..path.dof() {
            if path.len() > 1 {
                assert_eq!(
                    timed.position(r)[j],
                    path.jet(segment, s - segment as f64, j).q
                );
            }
        }
    }
    for a in timed.arrivals() {
        assert_eq!(
            timed.position(a.row),
            path.sample(a.sample),
            "arrival at sample {}",
            a.sample
        );
        assert_eq!(a.time_s, a.row as f64 / timed.rate_hz());
    }
    // Starts and ends at rest.
    assert!(timed.velocity(0).iter().all(|v| *v == 0.0));
    assert!(
        timed
            .velocity(timed.len() - 1)
            .iter()
            .all(|v| v.abs() < 1e-9)
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn path_passes_every_sample_and_stays_between_neighbours(speeds in speeds_strategy()) {
        let path = primitive_path(&speeds, M, RATE);
        for i in 0..path.len() - 1 {
            for j in 0..path.dof() {
                let (a, b) = (path.sample(i)[j], path.sample(i + 1)[j]);
                prop_assert_eq!(path.jet(i, 0.0, j).q, a);
                prop_assert_eq!(path.jet(i, 1.0, j).q, b);
                for k in 1..8 {
                    let q = path.jet(i, f64::from(k) / 8.0, j).q;
                    prop_assert!(q >= a.min(b) - 1e-15 && q <= a.max(b) + 1e-15);
                }
            }
        }
    }

    #[test]
    fn timed_rows_are_on_the_clock_within_limits_and_on_the_path(
        speeds in speeds_strategy(),
        a in 0.5f64..6.0,
        spacing in 0.05f64..2.0,
    ) {
        let path = primitive_path(&speeds, M, RATE);
        let limits = limits_for(path.dof(), 0.5, a);
        let timed = retime(&path, &limits, &waypoints(speeds.len(), spacing), RATE).unwrap();
        check_timed(&path, &limits, &timed);
    }

    #[test]
    fn generous_times_are_met_within_one_sample(speeds in speeds_strategy(), a in 1.0f64..6.0) {
        // Each primitive takes 0.5 s on its own clock; 2 s leaves time to
        // slow down and turn at every junction.
        let path = primitive_path(&speeds, M, RATE);
        let limits = limits_for(path.dof(), 0.5, a);
        let timed = retime(&path, &limits, &waypoints(speeds.len(), 2.0), RATE).unwrap();
        for arrival in timed.arrivals() {
            prop_assert!(arrival.lateness_s().abs() <= 1.0 / RATE, "{arrival:?}");
        }
    }

    #[test]
    fn tight_times_are_reached_as_soon_as_possible_and_reported_late(speeds in speeds_strategy()) {
        let path = primitive_path(&speeds, M, RATE);
        let limits = limits_for(path.dof(), 0.5, 2.0);
        let tight = retime(&path, &limits, &waypoints(speeds.len(), 0.01), RATE).unwrap();
        let free = retime(&path, &limits, &[], RATE).unwrap();
        let last = tight.arrivals().last().unwrap();
        prop_assert!(last.lateness_s() > 0.0);
        // Late arrivals land on the clock, so each can cost a sample.
        prop_assert!(last.time_s <= free.duration_s() + speeds.len() as f64 / RATE + 1e-9);
        // Verification may have lowered a joint's limit in either run by
        // its overshoot between constraint points (about 1 %).
        prop_assert!(last.time_s >= free.duration_s() * 0.97);
    }
}

#[test]
fn a_point_without_primitives_rests_at_the_previous_arrival() {
    let speeds = vec![vec![0.4, -0.2], vec![-0.3, 0.3]];
    let path = primitive_path(&speeds, M, RATE);
    let limits = limits_for(2, 0.5, 2.0);
    let mut points = waypoints(2, 1.0);
    // Point 2 adds nothing: wait at point 1's sample until t = 2 s.
    points.insert(
        1,
        Waypoint {
            sample: M - 1,
            time_s: 2.0,
        },
    );
    points[2].time_s = 3.0;
    let timed = retime(&path, &limits, &points, RATE).unwrap();
    check_timed(&path, &limits, &timed);
    let [first, rest, _] = timed.arrivals() else {
        panic!("three arrivals")
    };
    assert_eq!((first.row, rest.row), (50, 100));
    for r in first.row..=rest.row {
        assert_eq!(timed.position(r), path.sample(M - 1));
        assert!(timed.velocity(r).iter().all(|v| *v == 0.0));
    }
}

#[test]
fn a_path_that_does_not_move_waits_for_its_points() {
    let path = Path::new(1, vec![0.3; 10]).unwrap();
    let limits = limits_for(1, 0.5, 2.0);
    let timed = retime(
        &path,
        &limits,
        &[Waypoint {
            sample: 9,
            time_s: 1.0,
        }],
        RATE,
    )
    .unwrap();
    assert_eq!(timed.arrivals()[0].row, 50);
    assert!((0..timed.len()).all(|r| timed.position(r) == [0.3]));
    let single = Path::new(1, vec![0.3]).unwrap();
    let timed = retime(
        &single,
        &limits,
        &[Waypoint {
            sample: 0,
            time_s: 0.5,
        }],
        RATE,
    )
    .unwrap();
    assert_eq!(timed.len(), 26);
}

#[test]
fn a_fast_raw_path_is_slowed_to_the_limits() {
    // 1.2 rad/s on its own clock against a 0.5 rad/s limit.
    let speeds = vec![vec![1.2], vec![-1.2], vec![1.2]];
    let path = primitive_path(&speeds, M, RATE);
    let limits = limits_for(1, 0.5, 3.0);
    let timed = retime(&path, &limits, &[], RATE).unwrap();
    check_timed(&path, &limits, &timed);
    let (speed, _) = timed.measured_peaks();
    assert!(speed[0] > 0.45, "cruises near the limit: {}", speed[0]);
    // Two reversals: it stops at each.
    assert!(timed.duration_s() > 3.0 * 0.6 / 0.5);
}

#[test]
fn bad_paths_are_refused() {
    assert!(Path::new(0, vec![1.0]).is_err());
    assert!(Path::new(2, vec![]).is_err());
    assert!(Path::new(2, vec![1.0, 2.0, 3.0]).is_err());
    assert!(Path::new(1, vec![1.0, f64::NAN]).is_err());
}

#[test]
fn bad_limits_rates_and_waypoints_are_refused() {
    assert!(Limits::new(vec![1.0], vec![]).is_err());
    assert!(Limits::new(vec![0.0], vec![1.0]).is_err());
    assert!(Limits::new(vec![f64::NAN], vec![1.0]).is_err());
    assert!(Limits::new(vec![f64::INFINITY], vec![1.0]).is_ok());
    assert!(Limits::new(vec![1.0], vec![f64::INFINITY]).is_err());
    assert!(Limits::new(vec![1.0], vec![-1.0]).is_err());
    let path = primitive_path(&[vec![0.1]], M, RATE);
    let limits = limits_for(1, 0.5, 2.0);
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = retime(&path, &limits, &[], rate).unwrap_err().to_string();
        assert!(e.contains("sample rate"), "{e}");
    }
    let past = [Waypoint {
        sample: M,
        time_s: 1.0,
    }];
    assert!(
        retime(&path, &limits, &past, RATE)
            .unwrap_err()
            .to_string()
            .contains("past the path")
    );
    let backwards = [
        Waypoint {
            sample: 5,
            time_s: 1.0,
        },
        Waypoint {
            sample: 3,
            time_s: 2.0,
        },
    ];
    assert!(retime(&path, &limits, &backwards, RATE).is_err());
    let never = [Waypoint {
        sample: 5,
        time_s: 1e300,
    }];
    assert!(
        retime(&path, &limits, &never, RATE)
            .unwrap_err()
            .to_string()
            .contains("rows")
    );
    assert!(retime(&path, &limits_for(2, 0.5, 2.0), &[], RATE).is_err());
}

#[test]
fn a_set_stop_flag_stops_the_timing() {
    let speeds = vec![vec![1.2], vec![-1.2], vec![1.2]];
    let path = primitive_path(&speeds, M, RATE);
    let limits = limits_for(1, 0.5, 3.0);
    let stop = AtomicBool::new(true);
    assert!(matches!(
        retime_unless(&path, &limits, &[], RATE, &stop),
        Err(Error::TimingInterrupted)
    ));
    // Unset, it times as retime does, row for row.
    stop.store(false, Ordering::Relaxed);
    let timed = retime_unless(&path, &limits, &[], RATE, &stop).unwrap();
    assert_eq!(timed, retime(&path, &limits, &[], RATE).unwrap());
}
