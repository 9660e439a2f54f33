//! Time in the search, checked against the timing stage over seeds.

use std::sync::atomic::AtomicBool;

use super::{Instance, Task, default_rate, limit_specs};
use crate::execute::Motions;
use crate::guide::{SimulateOptions, simulate};
use crate::primitives::{Library, library, segment, xi_for_count};
use crate::search::{Outcome, Silent};
use crate::timing::limits;

use super::SceneProblem;

fn instance(name: &str) -> Instance {
    Task::load(name).unwrap().instance().unwrap()
}

/// The task's library from guided seed `seed` (τ and count from the task).
fn seeded(t: &Instance, seed: u64) -> Library {
    let guided = simulate(
        &t.scene.chain,
        &SimulateOptions {
            seed,
            ..t.task.guide_options(&t.scene)
        },
    )
    .unwrap();
    let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
    let choice = xi_for_count(&segments, t.task.primitives.count).unwrap();
    library(&segments, choice.xi, "guided").unwrap()
}

/// Per point: the search's lower bound, the timed arrival, its lateness
/// and whether the search met (accepted) it.
fn timed_points(t: &Instance, lib: &Library, engine: &str) -> Vec<(f64, f64, f64, bool)> {
    let options = t.task.search_options();
    let (motions, out) = t
        .search_timed(
            lib,
            "guided",
            engine,
            &options,
            true,
            &Silent,
            &AtomicBool::new(false),
        )
        .unwrap();
    let specs = limit_specs(Some(&t.task), &t.scene);
    let resolved = limits::resolve(&t.scene.chain, t.scene.preset, &specs, lib).unwrap();
    let problem = SceneProblem::new(&t.scene, &motions, &t.points)
        .with_timing(&resolved.limits, default_rate(&motions), None)
        .unwrap();
    let lengths: Vec<usize> = out.steps.iter().map(|s| s.actions.len()).collect();
    let earliest = problem
        .clock()
        .unwrap()
        .earliest(&lengths, &t.points.times, &out.sequence);
    let timed = time_outcome(t, lib, &motions, &out);
    out.steps
        .iter()
        .zip(&timed.points)
        .zip(&earliest)
        .map(|((s, p), e)| (*e, p.arrival_s, p.lateness_s, s.met))
        .collect()
}

fn time_outcome(
    t: &Instance,
    lib: &Library,
    motions: &Motions,
    out: &Outcome,
) -> super::TimedSolution {
    t.time_outcome(lib, motions, out).unwrap()
}

/// The guarantee, over guided seeds, both tasks, the default engine: every
/// point the search accepted on time is on time when timed (within the
/// tolerance, one output sample), and the lower bound is never later than
/// the timed arrival. Prints the bound's looseness (timed arrival over
/// the bound, median).
#[test]
fn accepted_on_time_is_on_time_when_timed_and_the_bound_is_below_over_seeds() {
    let mut ratios = Vec::new();
    let (mut accepted, mut points) = (0, 0);
    for name in ["teo-paint", "teo-clean"] {
        let t = instance(name);
        for seed in 1..=4 {
            let lib = seeded(&t, seed);
            let tolerance = 1.0 / default_rate(&Motions::bind(&t.scene, &lib, "l").unwrap());
            for (k, (earliest, arrival, late, met)) in timed_points(&t, &lib, "incremental")
                .into_iter()
                .enumerate()
            {
                points += 1;
                assert!(
                    earliest <= arrival + 1e-9,
                    "{name} seed {seed} point {}: bound {earliest} s after the timed arrival {arrival} s",
                    k + 1
                );
                if earliest > 0.0 {
                    ratios.push(arrival / earliest);
                }
                if met {
                    accepted += 1;
                    assert!(
                        late <= tolerance * (1.0 + 1e-9),
                        "{name} seed {seed} point {}: accepted on time, timed {late} s late",
                        k + 1
                    );
                }
            }
        }
    }
    ratios.sort_by(f64::total_cmp);
    eprintln!(
        "{accepted} of {points} points accepted on time; timed arrival / lower bound: median {:.3}, min {:.3}, max {:.3}",
        ratios[ratios.len() / 2],
        ratios[0],
        ratios[ratios.len() - 1]
    );
    assert!(ratios[0] >= 1.0 - 1e-9);
}

/// The same over guided seeds 1-40 (the sweeps' population), both tasks:
/// the bound is never later than the timed arrival, and every point
/// accepted on time is on time. Prints the looseness, per point (timed
/// arrival over the bound) and per stretch (the time from the previous
/// point's timed arrival, or t_{k-1} where that is later, to this one's,
/// over the bound's own stretch): README, "On the reference's clock".
/// Minutes of CPU: `cargo test --release --lib bound_over_seeds_1_to_40 --
/// --ignored --nocapture`.
#[test]
#[ignore = "a population: minutes of CPU"]
fn bound_over_seeds_1_to_40() {
    for name in ["teo-paint", "teo-clean"] {
        let t = instance(name);
        let (mut ratios, mut stretches) = (Vec::new(), Vec::new());
        let (mut accepted, mut points) = (0, 0);
        for seed in 1..=40 {
            let lib = seeded(&t, seed);
            let tolerance = 1.0 / default_rate(&Motions::bind(&t.scene, &lib, "l").unwrap());
            let timed = timed_points(&t, &lib, "incremental");
            let (mut before_bound, mut before_arrival) = (0.0_f64, 0.0_f64);
            for (k, &(earliest, arrival, late, met)) in timed.iter().enumerate() {
                points += 1;
                assert!(
                    earliest <= arrival + 1e-9,
                    "{name} seed {seed} point {}: bound {earliest} s after the timed arrival {arrival} s",
                    k + 1
                );
                if earliest > 0.0 {
                    ratios.push(arrival / earliest);
                }
                let start = if k == 0 { 0.0 } else { t.points.times[k - 1] };
                let (from_bound, from_arrival) =
                    (before_bound.max(start), before_arrival.max(start));
                if earliest - from_bound > 1e-6 {
                    stretches.push((arrival - from_arrival) / (earliest - from_bound));
                }
                (before_bound, before_arrival) = (earliest, arrival);
                if met {
                    accepted += 1;
                    assert!(
                        late <= tolerance * (1.0 + 1e-9),
                        "{name} seed {seed} point {}: accepted on time, timed {late} s late",
                        k + 1
                    );
                }
            }
        }
        for v in [&mut ratios, &mut stretches] {
            v.sort_by(f64::total_cmp);
        }
        eprintln!(
            "{name}: {accepted} of {points} points accepted on time, all on time; timed arrival / bound: median {:.3}, min {:.3}, max {:.3}; per stretch ({}): median {:.3}, quartiles {:.3}-{:.3}, min {:.3}",
            ratios[ratios.len() / 2],
            ratios[0],
            ratios[ratios.len() - 1],
            stretches.len(),
            stretches[stretches.len() / 2],
            stretches[stretches.len() / 4],
            stretches[3 * stretches.len() / 4],
            stretches[0],
        );
        assert!(ratios[0] >= 1.0 - 1e-9);
    }
}

/// The lower bound of one primitive against the timing stage's fastest
/// crossing of it alone from rest (from the path's start), over every
/// primitive of a seed's library: never above.
#[test]
fn a_primitive_s_bound_is_below_its_fastest_crossing() {
    let t = instance("teo-clean");
    let lib = seeded(&t, 3);
    let motions = Motions::bind(&t.scene, &lib, "l").unwrap();
    let specs = limit_specs(Some(&t.task), &t.scene);
    let resolved = limits::resolve(&t.scene.chain, t.scene.preset, &specs, &lib).unwrap();
    let problem = SceneProblem::new(&t.scene, &motions, &t.points)
        .with_timing(&resolved.limits, default_rate(&motions), None)
        .unwrap();
    let arrivals = problem.clock().unwrap().arrivals();
    let mut checked = 0;
    for p in 0..motions.len() {
        // Infeasible from the start pose (an obstacle): not timed.
        let Ok(run) = crate::execute::execute(&t.scene, &motions, &[p]) else {
            continue;
        };
        checked += 1;
        let path =
            crate::timing::Path::new(t.scene.chain.dof(), run.joints.values().to_vec()).unwrap();
        let fastest = crate::timing::fastest(&path, &resolved.limits, 0, usize::MAX, 1.0);
        let bound = arrivals.of(None, p);
        assert!(
            bound > 0.0 && bound <= fastest,
            "primitive {p}: bound {bound} s, fastest {fastest} s"
        );
    }
    assert!(checked >= motions.len() / 2, "{checked} checked");
}

/// With time out of the search, the search is the paper's, bit for bit:
/// the same sequences and costs as the problem without a clock (the
/// default seed's, pinned before time entered the search, in the scene of
/// that time: the arm as the scene's capsules, kept as a fixture).
#[test]
fn timing_off_regression_is_the_paper_search_on_the_default_seed() {
    let mut task = Task::load("teo-paint").unwrap();
    task.scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/scenes/teo-paint-radii.toml"
    )
    .to_owned();
    let t = task.instance().unwrap();
    let guided = simulate(&t.scene.chain, &t.task.guide_options(&t.scene)).unwrap();
    let segments = segment(&guided, t.task.primitives.tau_s).unwrap();
    let choice = xi_for_count(&segments, t.task.primitives.count).unwrap();
    let lib = library(&segments, choice.xi, "guided").unwrap();
    let options = t.task.search_options();
    let stop = AtomicBool::new(false);
    for engine in ["incremental", "naive"] {
        let (_, off) = t
            .search_timed(&lib, "guided", engine, &options, false, &Silent, &stop)
            .unwrap();
        let ids: Vec<Vec<usize>> = off.steps.iter().map(|s| s.actions.clone()).collect();
        assert_eq!(
            ids,
            [
                vec![4, 12, 12],
                vec![1],
                vec![8, 8],
                vec![2, 9],
                vec![3, 11],
                vec![1, 9],
                vec![4, 5],
                vec![2, 11],
                vec![3, 8],
                vec![3],
                vec![4, 9],
                vec![3, 9],
                vec![4, 1],
                vec![0, 1],
                vec![0],
                vec![0],
            ],
            "{engine}"
        );
        assert_eq!(off.steps.iter().filter(|s| s.met).count(), 14);
    }
}

/// The time budget keeps the pruning exact: with it, the incremental
/// engine (which prunes subtrees over the budget) makes the naive engine's
/// choices (which walks every node), on both tasks (seed 1, 20
/// primitives, d = 2, so that naive stays quick). Every point it leaves
/// unmet takes a fallback whose lower bound is within the budget, and the
/// budget changes some choice (the test is not vacuous).
#[test]
fn the_time_budget_prunes_exactly_and_keeps_the_fallback_within_it() {
    let mut changed = false;
    for name in ["teo-paint", "teo-clean"] {
        let mut t = instance(name);
        t.task.primitives.count = 20;
        let lib = seeded(&t, 1);
        let options = crate::search::Options {
            depth: 2,
            ..t.task.search_options()
        };
        let stop = AtomicBool::new(false);
        let run = |t: &Instance, engine: &str| {
            t.search_timed(&lib, "guided", engine, &options, true, &Silent, &stop)
                .unwrap()
        };
        let (_, without) = run(&t, "incremental");
        t.task.search.time_budget = true;
        let (motions, with) = run(&t, "incremental");
        let (_, naive) = run(&t, "naive");
        let ids = |o: &Outcome| -> Vec<Vec<usize>> {
            o.steps.iter().map(|s| s.actions.clone()).collect()
        };
        assert_eq!(ids(&with), ids(&naive), "{name}");
        changed |= ids(&with) != ids(&without);
        let specs = limit_specs(Some(&t.task), &t.scene);
        let resolved = limits::resolve(&t.scene.chain, t.scene.preset, &specs, &lib).unwrap();
        let problem = SceneProblem::new(&t.scene, &motions, &t.points)
            .with_timing(&resolved.limits, default_rate(&motions), None)
            .unwrap();
        let clock = problem.clock().unwrap();
        let lengths: Vec<usize> = with.steps.iter().map(|s| s.actions.len()).collect();
        let earliest = clock.earliest(&lengths, &t.points.times, &with.sequence);
        // Depth 1 from where the point starts: is any node within budget?
        for (k, step) in with.steps.iter().enumerate() {
            let latest = t.points.times[k] + clock.tolerance_s() * (1.0 + 1e-9);
            let mut shortest = lengths.clone();
            shortest[k] = 1;
            let reachable = (0..motions.len()).any(|p| {
                let mut sequence = with.sequence[..lengths[..k].iter().sum()].to_vec();
                sequence.push(p);
                clock.earliest(&shortest[..=k], &t.points.times, &sequence)[k] <= latest
            });
            if !step.met && reachable {
                assert!(
                    earliest[k] <= latest,
                    "{name} point {}: fallback over the budget ({} s > {latest} s)",
                    k + 1,
                    earliest[k]
                );
            }
        }
    }
    assert!(changed, "the budget changed no choice");
}
