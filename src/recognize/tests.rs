use super::*;
use crate::profile::minimum_jerk;
use crate::rng::Rng;
use crate::task::{Demonstrations, Task};

fn series(name: &str, names: &[&str], times: Vec<f64>, values: Vec<f64>) -> TimeSeries {
    TimeSeries::new(
        name,
        names.iter().map(|n| (*n).to_owned()).collect(),
        times,
        values,
    )
    .unwrap()
}

/// The embedded task's synthetic demonstrations, with another seed and
/// noise (`noise_mm` only moves the circle's).
fn task_demos(task: &str, seed: u64, noise: f64) -> Vec<TimeSeries> {
    let mut task = Task::load(task).unwrap();
    match &mut task.demonstrations {
        Demonstrations::Circle {
            seed: s, noise_mm, ..
        } => {
            *s = seed;
            *noise_mm = noise;
        }
        Demonstrations::Paint { seed: s, .. } => *s = seed,
    }
    let scene = task.load_scene().unwrap();
    task.synthesize(&scene).unwrap()
}

/// A third action for the clean task's tracker: a figure eight (a
/// lemniscate of Gerono) in the circle's plane, over the same centre and
/// span, starting at the same point, with the same timing and noise model
/// as `synthetic::circle` (8-12 s at 30 Hz, minimum-jerk phase, centre
/// jitter σ = 5 mm, start-phase jitter σ = 3°, per-sample noise).
fn figure_eight(repetitions: usize, seed: u64, noise_mm: f64) -> Vec<TimeSeries> {
    let (centre, r) = ([500.0, -350.0, 350.0], 150.0);
    let mut rng = Rng::new(seed ^ 0x0038);
    (0..repetitions)
        .map(|k| {
            let duration = rng.range(8.0, 12.0);
            let c = centre.map(|c| c + 5.0 * rng.normal());
            let phase0 = 3f64.to_radians() * rng.normal();
            let n = (duration * 30.0).floor() as usize;
            let times: Vec<f64> = (0..=n).map(|i| i as f64 / 30.0).collect();
            let mut values = Vec::with_capacity(times.len() * 3);
            for t in &times {
                let p = phase0 + std::f64::consts::TAU * minimum_jerk(t / duration);
                let (x, y) = (-r * p.cos(), -r * p.sin() * p.cos());
                for (v, ck) in [x, y, 0.0].iter().zip(c) {
                    values.push(ck + v + noise_mm * rng.normal());
                }
            }
            series(
                &format!("eight_{k}.csv"),
                &["x_mm", "y_mm", "z_mm"],
                times,
                values,
            )
        })
        .collect()
}

fn synthetic_sets(seed: u64, noise_mm: f64) -> Vec<DemonstrationSet> {
    vec![
        DemonstrationSet {
            name: "clean".into(),
            repetitions: task_demos("teo-clean", seed, noise_mm),
        },
        DemonstrationSet {
            name: "paint".into(),
            repetitions: task_demos("teo-paint", seed, noise_mm),
        },
        DemonstrationSet {
            name: "eight".into(),
            repetitions: figure_eight(7, seed, noise_mm),
        },
    ]
}

/// Regression, seed 1 at the tasks' 5 mm noise: every repetition of the
/// three synthetic actions is recognized as its own action.
#[test]
fn leave_one_out_seed_1_is_diagonal() {
    let c = leave_one_out(&synthetic_sets(1, 5.0), 1.0, &Options::default()).unwrap();
    assert_eq!(c.actions, ["clean", "paint", "eight"]);
    assert_eq!(c.counts, [[7, 0, 0], [0, 4, 0], [0, 0, 7]]);
    // Paint shares no column with the others: it is compared with itself
    // alone, and the others never with it.
    for t in &c.trials {
        assert_eq!(t.scores[1].is_some(), t.action == 1, "{t:?}");
    }
}

/// Capability over a population: 20 seeds at 4× the tasks' noise (20 mm
/// per axis per sample), 360 repetitions left out; the rate is printed.
#[test]
fn leave_one_out_over_20_seeds_at_20_mm_noise() {
    let (mut correct, mut total) = (0, 0);
    for seed in 1..=20 {
        let c = leave_one_out(&synthetic_sets(seed, 20.0), 1.0, &Options::default()).unwrap();
        correct += c.correct();
        total += c.total();
    }
    println!("synthetic leave-one-out, 20 mm noise, seeds 1-20: {correct}/{total}");
    assert_eq!(total, 20 * 18);
    assert!(correct * 100 >= total * 99, "{correct}/{total}");
}

#[test]
fn an_action_against_itself_scores_zero_and_is_best() {
    let clean = generalize_sampled(&task_demos("teo-clean", 3, 5.0));
    let eight = generalize_sampled(&figure_eight(5, 3, 5.0));
    let actions = [
        Action {
            name: "clean".into(),
            trajectory: clean.clone(),
        },
        Action {
            name: "eight".into(),
            trajectory: eight,
        },
    ];
    let r = Recognizer::new(&actions, &Options::default())
        .unwrap()
        .recognize(&clean)
        .unwrap();
    assert_eq!(r.best().action, "clean");
    assert_eq!(r.best().score, 0.0);
    assert!(r.scores[1].score > 0.1, "{:?}", r.scores);
}

fn generalize_sampled(reps: &[TimeSeries]) -> TimeSeries {
    crate::generalize::generalize(reps, 1.0)
        .unwrap()
        .sample(DEFAULT_SAMPLES)
        .unwrap()
}

#[test]
fn scales_pool_a_unit_and_leave_constants_alone() {
    let times = vec![0.0, 1.0, 2.0, 3.0];
    let a = series(
        "a.csv",
        &["x_mm", "y_mm", "flag"],
        times.clone(),
        vec![
            0.0, 10.0, 5.0, 2.0, 10.0, 5.0, 4.0, 10.0, 5.0, 6.0, 10.0, 5.0,
        ],
    );
    let b = series("b.csv", &["x_mm"], times, vec![6.0, 4.0, 2.0, 0.0]);
    let actions = [
        Action {
            name: "a".into(),
            trajectory: a,
        },
        Action {
            name: "b".into(),
            trajectory: b,
        },
    ];
    let options = Options {
        samples: 4,
        ..Options::default()
    };
    let r = Recognizer::new(&actions, &options).unwrap();
    let scales = r.scales();
    assert_eq!(
        scales
            .iter()
            .map(|s| s.feature.as_str())
            .collect::<Vec<_>>(),
        ["x_mm", "y_mm", "flag"]
    );
    // mm pools x over both actions (mean 3, squares 9+1+1+9 twice = 40)
    // and y (constant 10: squares 0) over 12 values: √(40/12).
    let mm = (40.0f64 / 12.0).sqrt();
    assert!((scales[0].scale - mm).abs() < 1e-12, "{scales:?}");
    assert_eq!(scales[0].scale, scales[1].scale);
    assert_eq!(scales[0].group, "mm");
    assert!(scales[2].constant && scales[2].scale == 1.0, "{scales:?}");
    // Per feature, y is constant on its own.
    let per = Options {
        scaling: Scaling::PerFeature,
        ..options
    };
    let r = Recognizer::new(&actions, &per).unwrap();
    assert!(r.scales()[1].constant);
    assert!((r.scales()[0].scale - (40.0f64 / 8.0).sqrt()).abs() < 1e-12);
}

#[test]
fn per_unit_scores_do_not_depend_on_the_unit() {
    let clean = generalize_sampled(&task_demos("teo-clean", 4, 5.0));
    let eight = generalize_sampled(&figure_eight(5, 4, 5.0));
    let query = figure_eight(1, 99, 10.0).remove(0);
    let in_metres = |s: &TimeSeries| {
        let names = ["x_m", "y_m", "z_m"].map(String::from).to_vec();
        let values = s.values().iter().map(|v| v / 1000.0).collect();
        TimeSeries::new(s.source(), names, s.times().to_vec(), values).unwrap()
    };
    let score = |c: &TimeSeries, e: &TimeSeries, q: &TimeSeries| {
        let actions = [
            Action {
                name: "clean".into(),
                trajectory: c.clone(),
            },
            Action {
                name: "eight".into(),
                trajectory: e.clone(),
            },
        ];
        Recognizer::new(&actions, &Options::default())
            .unwrap()
            .recognize(q)
            .unwrap()
    };
    let mm = score(&clean, &eight, &query);
    let m = score(&in_metres(&clean), &in_metres(&eight), &in_metres(&query));
    assert_eq!(mm.best().action, "eight");
    for (a, b) in mm.scores.iter().zip(&m.scores) {
        assert!((a.score - b.score).abs() < 1e-9 * a.score, "{a:?} vs {b:?}");
    }
    // Raw, the unit changes everything.
    let raw = Options {
        scaling: Scaling::Raw,
        ..Options::default()
    };
    let actions = [Action {
        name: "eight".into(),
        trajectory: in_metres(&eight),
    }];
    let r = Recognizer::new(&actions, &raw)
        .unwrap()
        .recognize(&in_metres(&query))
        .unwrap();
    assert!((r.best().score * 1000.0 - mm.scores[1].score).abs() > 1e-3);
}

#[test]
fn queries_skip_actions_whose_columns_they_lack() {
    let t = vec![0.0, 1.0];
    let actions = [
        Action {
            name: "xy".into(),
            trajectory: series(
                "xy.csv",
                &["x_mm", "y_mm"],
                t.clone(),
                vec![0.0, 0.0, 1.0, 1.0],
            ),
        },
        Action {
            name: "p".into(),
            trajectory: series("p.csv", &["painted_pct"], t.clone(), vec![0.0, 100.0]),
        },
    ];
    let r = Recognizer::new(&actions, &Options::default()).unwrap();
    // Extra columns are ignored; the order of the query's columns is free.
    let q = series(
        "q.csv",
        &["y_mm", "extra", "x_mm"],
        t.clone(),
        vec![0.0, 7.0, 0.0, 1.0, 7.0, 1.0],
    );
    let rec = r.recognize(&q).unwrap();
    assert_eq!(rec.scores.len(), 1);
    assert_eq!(rec.best().action, "xy");
    assert_eq!(rec.best().score, 0.0);
    assert_eq!(rec.skipped[0].action, "p");
    assert_eq!(rec.skipped[0].missing, ["painted_pct"]);
    let none = series("none.csv", &["z_mm"], t, vec![0.0, 1.0]);
    let e = r.recognize(&none).unwrap_err();
    assert!(matches!(e, Error::NoCommonFeatures { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("none.csv")
            && text.contains("xy: x_mm,y_mm")
            && text.contains("p: painted_pct"),
        "{text}"
    );
}

#[test]
fn bad_settings_and_inputs_are_errors() {
    let t = vec![0.0, 1.0];
    let a = Action {
        name: "a".into(),
        trajectory: series("a.csv", &["x_mm"], t, vec![0.0, 1.0]),
    };
    for (options, field) in [
        (
            Options {
                samples: 1,
                ..Options::default()
            },
            Field::Samples,
        ),
        (
            Options {
                samples: MAX_SAMPLES + 1,
                ..Options::default()
            },
            Field::Samples,
        ),
        (
            Options {
                window: Some(1.5),
                ..Options::default()
            },
            Field::Window,
        ),
        (
            Options {
                window: Some(f64::NAN),
                ..Options::default()
            },
            Field::Window,
        ),
    ] {
        let e = Recognizer::new(std::slice::from_ref(&a), &options).unwrap_err();
        assert!(
            matches!(e, Error::InvalidParameter { field: f, .. } if f == field),
            "{e}"
        );
    }
    assert!(matches!(
        Recognizer::new(&[], &Options::default()),
        Err(Error::NoInput { .. })
    ));
    let e = Recognizer::new(&[a.clone(), a.clone()], &Options::default()).unwrap_err();
    assert!(e.to_string().contains("action `a`"), "{e}");
    let sets = [DemonstrationSet {
        name: "lonely".into(),
        repetitions: vec![a.trajectory],
    }];
    let e = leave_one_out(&sets, 1.0, &Options::default()).unwrap_err();
    assert!(
        e.to_string().contains("`lonely`") && e.to_string().contains("at least 2"),
        "{e}"
    );
}

#[test]
fn resampling_is_linear_in_rescaled_time() {
    // Irregular times from 10 s: u = 0, 0.25, 0.5, 0.75, 1 are t = 10, 11,
    // 12, 13, 14 s; the values are 2t, so they are 20..28 exactly.
    let s = series(
        "s.csv",
        &["v"],
        vec![10.0, 10.5, 12.0, 13.9, 14.0],
        vec![20.0, 21.0, 24.0, 27.8, 28.0],
    );
    let r = rescale(&s, &[0], 5).unwrap();
    for (got, want) in r.iter().zip([20.0, 22.0, 24.0, 26.0, 28.0]) {
        assert!((got - want).abs() < 1e-12, "{r:?}");
    }
}

#[test]
fn a_window_narrows_the_warping() {
    // The same shape at a different pace: unconstrained DTW absorbs it, a
    // zero band compares sample by sample.
    let times: Vec<f64> = (0..=100).map(f64::from).collect();
    let even: Vec<f64> = times.iter().map(|t| (t / 100.0 * 6.0).sin()).collect();
    let uneven: Vec<f64> = times
        .iter()
        .map(|t| ((t / 100.0).powi(2) * 6.0).sin())
        .collect();
    let actions = [Action {
        name: "even".into(),
        trajectory: series("even.csv", &["v"], times.clone(), even),
    }];
    let q = series("q.csv", &["v"], times, uneven);
    let score = |window| {
        let options = Options {
            window,
            ..Options::default()
        };
        Recognizer::new(&actions, &options)
            .unwrap()
            .recognize(&q)
            .unwrap()
            .best()
            .score
    };
    let (free, tight, zero) = (score(None), score(Some(0.05)), score(Some(0.0)));
    assert!(free < tight && tight < zero, "{free} {tight} {zero}");
}
