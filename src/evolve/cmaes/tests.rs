//! The CMA-ES against Hansen's `purecma` (goldens from
//! `tools/cmaes_golden.py`) and on standard functions.

use serde_json::Value;

use super::{Cmaes, Parameters};
use crate::rng::Rng;

const GOLDEN: &str = include_str!("../../../tests/fixtures/evolve/cmaes_golden.json");

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn close(what: &str, got: f64, want: f64, tolerance: f64) {
    let scale = want.abs().max(1e-300);
    assert!(
        (got - want).abs() <= tolerance * scale.max(1.0),
        "{what}: got {got:e}, purecma {want:e}"
    );
}

/// The golden cases: for each, every generation's state after telling it
/// purecma's candidates and values, to 1e-9.
#[test]
fn tell_matches_purecma() {
    let doc: Value = serde_json::from_str(GOLDEN).expect("the golden file is JSON");
    let cases = doc["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 4);
    let mut generations = 0;
    for case in cases {
        let name = case["function"].as_str().expect("a name");
        let n = case["dimension"].as_u64().expect("n") as usize;
        let start = numbers(&case["start"]);
        let sigma0 = case["sigma0"].as_f64().expect("sigma0");
        let mut es = Cmaes::new(&start, sigma0, None).expect("valid");
        let p = &case["params"];
        let mine = es.params().clone();
        assert_eq!(
            mine.lambda as u64,
            p["lambda"].as_u64().expect("lambda"),
            "{name}"
        );
        assert_eq!(mine.mu as u64, p["mu"].as_u64().expect("mu"), "{name}");
        for (a, b) in mine.weights.iter().zip(numbers(&p["weights"])) {
            close(&format!("{name} weight"), *a, b, 1e-12);
        }
        for (field, value) in [
            ("mueff", mine.mueff),
            ("cc", mine.cc),
            ("cs", mine.cs),
            ("c1", mine.c1),
            ("cmu", mine.cmu),
            ("damps", mine.damps),
            ("chi_n", mine.chi_n),
            ("lazy_gap_evals", mine.lazy_gap_evals),
        ] {
            close(
                &format!("{name} {field}"),
                value,
                p[field].as_f64().expect(field),
                1e-12,
            );
        }
        for (g, gen_) in case["generations"]
            .as_array()
            .expect("generations")
            .iter()
            .enumerate()
        {
            let candidates: Vec<Vec<f64>> = gen_["candidates"]
                .as_array()
                .expect("candidates")
                .iter()
                .map(numbers)
                .collect();
            let values = numbers(&gen_["values"]);
            // purecma decomposes C in its ask, before sampling.
            es.update_eigensystem();
            es.tell(&candidates, &values);
            let at = format!("{name} (n = {n}) generation {}", g + 1);
            assert_eq!(
                es.decomposed_at as u64,
                gen_["decomposed_at"].as_u64().expect("decomposed_at"),
                "{at}: the lazy decomposition"
            );
            assert_eq!(
                es.evaluations() as u64,
                gen_["evaluations"].as_u64().expect("evals")
            );
            close(
                &format!("{at} σ"),
                es.sigma(),
                gen_["sigma"].as_f64().expect("sigma"),
                1e-9,
            );
            for (label, got, want) in [
                ("mean", es.mean().to_vec(), numbers(&gen_["mean"])),
                ("pc", es.pc().to_vec(), numbers(&gen_["pc"])),
                ("ps", es.ps().to_vec(), numbers(&gen_["ps"])),
            ] {
                for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                    close(&format!("{at} {label}[{i}]"), *a, *b, 1e-9);
                }
            }
            let c: Vec<Vec<f64>> = gen_["c"]
                .as_array()
                .expect("c")
                .iter()
                .map(numbers)
                .collect();
            // C's entries relative to its largest: off-diagonal entries
            // pass through zero.
            let largest = c.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (i, row) in c.iter().enumerate() {
                for (j, want) in row.iter().enumerate() {
                    let got = es.covariance(i, j);
                    assert!(
                        (got - want).abs() <= 1e-9 * largest,
                        "{at} C[{i}][{j}]: got {got:e}, purecma {want:e}"
                    );
                }
            }
            generations += 1;
        }
    }
    assert_eq!(generations, 135);
}

/// A one-ulp change in one told value's rank changes the state: the
/// golden comparison is sensitive to the order the update uses.
#[test]
fn tell_depends_on_the_ranking() {
    let start = [0.5, -0.5, 0.25];
    let mut rng = Rng::new(7);
    let mut a = Cmaes::new(&start, 0.3, None).expect("valid");
    let mut b = a.clone();
    let mut xs = Vec::new();
    a.ask(&mut rng, &mut xs);
    let mut values: Vec<f64> = xs.iter().map(|x| sphere(x)).collect();
    a.tell(&xs, &values);
    values.swap(0, 1);
    b.update_eigensystem();
    b.tell(&xs, &values);
    assert_ne!(a.mean(), b.mean());
}

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64
        + x.iter()
            .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos())
            .sum::<f64>()
}

/// Minimizes `f` from `start` for at most `budget` evaluations; the best
/// value seen.
fn minimize(
    f: fn(&[f64]) -> f64,
    start: &[f64],
    sigma: f64,
    lambda: Option<usize>,
    budget: usize,
    seed: u64,
) -> f64 {
    let mut es = Cmaes::new(start, sigma, lambda).expect("valid");
    let mut rng = Rng::new(seed);
    let mut xs = Vec::new();
    let mut best = f64::INFINITY;
    while es.evaluations() < budget && es.stalled().is_none() {
        es.ask(&mut rng, &mut xs);
        let values: Vec<f64> = xs.iter().map(|x| f(x)).collect();
        best = values.iter().fold(best, |m, v| m.min(*v));
        es.tell(&xs, &values);
    }
    best
}

/// Whether `met` of `runs` is a rate no worse than purecma's (from the
/// golden file, 200 seeds) less 3.5 standard errors of the two rates.
fn no_worse_than_purecma(key: &str, met: usize, runs: usize) {
    let doc: Value = serde_json::from_str(GOLDEN).expect("the golden file is JSON");
    let r = &doc["rates"][key];
    let theirs = r["met"].as_f64().expect("met") / r["runs"].as_f64().expect("runs");
    let ours = met as f64 / runs as f64;
    let se =
        (theirs * (1.0 - theirs) * (1.0 / runs as f64 + 1.0 / r["runs"].as_f64().expect("runs")))
            .sqrt();
    assert!(
        ours >= theirs - 3.5 * se,
        "{key}: {met}/{runs} = {ours:.3}, purecma {theirs:.3} (3.5 standard errors: {:.3})",
        3.5 * se
    );
}

/// Property: the sphere in 10-D to 1e-10 within 3000 evaluations on each
/// of 20 seeds; over 100 seeds, Rosenbrock in 5-D (from 0, σ = 0.5) to
/// 1e-8 and Rastrigin in 2-D (from (3, −3), σ = 2, λ = 50, a large
/// population as Hansen advises for multimodal functions) to its global
/// minimum (below 1e-6), each within 20,000 evaluations, at a rate no
/// worse than purecma's on the same problem (a Rosenbrock run may end in
/// its local minimum near (−1, 1, …), a Rastrigin run in a local one).
#[test]
fn converges_on_standard_functions() {
    for seed in 1..=20 {
        let best = minimize(sphere, &[1.0; 10], 0.5, None, 3000, seed);
        assert!(best < 1e-10, "sphere, seed {seed}: {best:e}");
    }
    let rosen = (1..=100)
        .filter(|&seed| minimize(rosenbrock, &[0.0; 5], 0.5, None, 20_000, seed) < 1e-8)
        .count();
    no_worse_than_purecma("rosenbrock-5", rosen, 100);
    let rastr = (1..=100)
        .filter(|&seed| minimize(rastrigin, &[3.0, -3.0], 2.0, Some(50), 20_000, seed) < 1e-6)
        .count();
    no_worse_than_purecma("rastrigin-2", rastr, 100);
    eprintln!("CMA-ES over 100 seeds: Rosenbrock 5-D {rosen}, Rastrigin 2-D {rastr}");
}

#[test]
fn parameters_refuse_what_cannot_run() {
    assert!(Parameters::new(0, None).is_err());
    assert!(Parameters::new(3, Some(1)).is_err());
    assert!(Cmaes::new(&[0.0], 0.0, None).is_err());
    assert!(Cmaes::new(&[f64::NAN], 1.0, None).is_err());
}
