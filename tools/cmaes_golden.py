#!/usr/bin/env python3
"""Golden values for src/evolve/cmaes.rs from Hansen's own CMA-ES.

The reference is `purecma` (cma.more_algorithms.purecma, in the `cma`
package, 4.x): N. Hansen's minimal (mu/mu_w, lambda)-CMA-ES after his
tutorial, with its parameters, its squared-length step-size update and
its lazy eigendecomposition.

For each case (a standard function, a dimension, a start and a step
size), purecma runs a number of generations from a seeded
random.Random; every generation's candidates (from its `ask`), their
function values, and the state after its `tell` (mean, sigma, the
covariance matrix C, the evolution paths pc and ps, the evaluations
counted) are written. The Rust test feeds the SAME candidates and values
to its own tell and compares the state after each generation to 1e-9:
the sampling is not compared (the two draw from different generators),
the update is. The strategy parameters (weights, mueff, cc, cs, c1, cmu,
damps, chiN, the lazy gap) are written too, for the defaults, and
purecma's own success rates on Rosenbrock (5-D) and Rastrigin (2-D,
lambda = 50) over 200 seeds, for the convergence property's bounds.

Writes tests/fixtures/evolve/cmaes_golden.json.

Usage: python3 tools/cmaes_golden.py  (needs the `cma` package)
"""
import json
import math
import pathlib
import random

import cma
from cma.more_algorithms import purecma

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests/fixtures/evolve/cmaes_golden.json"


def sphere(x):
    return sum(v * v for v in x)


def rosenbrock(x):
    return sum(100 * (x[i + 1] - x[i] ** 2) ** 2 + (1 - x[i]) ** 2 for i in range(len(x) - 1))


def rastrigin(x):
    return 10 * len(x) + sum(v * v - 10 * math.cos(2 * math.pi * v) for v in x)


def ellipsoid(x):
    n = len(x)
    return sum(10 ** (6 * i / (n - 1)) * v * v for i, v in enumerate(x))


FUNCTIONS = {"sphere": sphere, "rosenbrock": rosenbrock, "rastrigin": rastrigin, "ellipsoid": ellipsoid}

# name, dimension, start, sigma, generations, seed
CASES = [
    ("sphere", 2, [1.0, -2.0], 0.5, 25, 1),
    ("rosenbrock", 5, [0.1] * 5, 0.3, 40, 2),
    ("rastrigin", 6, [2.0, -1.5, 0.5, 3.0, -2.5, 1.0], 1.0, 40, 3),
    ("ellipsoid", 8, [1.0] * 8, 0.5, 30, 4),
]


def matrix(c, n):
    return [[float(c[i][j]) for j in range(n)] for i in range(n)]


def run(name, n, start, sigma, generations, seed):
    rng = random.Random(seed)
    es = purecma.CMAES(list(start), sigma, randn=rng.normalvariate)
    p = es.params
    case = {
        "function": name,
        "dimension": n,
        "start": list(start),
        "sigma0": sigma,
        "params": {
            "lambda": p.lam,
            "mu": p.mu,
            "weights": [float(w) for w in p.weights],
            "mueff": p.mueff,
            "cc": p.cc,
            "cs": p.cs,
            "c1": p.c1,
            "cmu": p.cmu,
            "damps": p.damps,
            "chi_n": p.chiN,
            "lazy_gap_evals": p.lazy_gap_evals,
        },
        "generations": [],
    }
    f = FUNCTIONS[name]
    for _ in range(generations):
        xs = es.ask()
        fs = [f(x) for x in xs]
        es.tell(xs, fs)
        case["generations"].append(
            {
                "candidates": [[float(v) for v in x] for x in xs],
                "values": fs,
                "mean": [float(v) for v in es.xmean],
                "sigma": es.sigma,
                "c": matrix(es.C, n),
                "pc": [float(v) for v in es.pc],
                "ps": [float(v) for v in es.ps],
                "evaluations": es.counteval,
                # when purecma last decomposed C (its lazy update)
                "decomposed_at": es.C.updated_eval,
            }
        )
    return case


# Success rates of purecma itself, for the Rust property test's bounds:
# name, function, start, sigma, lambda (None: the default), budget,
# the value under which a run succeeds, seeds.
RATES = [
    ("rosenbrock-5", "rosenbrock", [0.0] * 5, 0.5, None, 20000, 1e-8, 200),
    ("rastrigin-2", "rastrigin", [3.0, -3.0], 2.0, 50, 20000, 1e-6, 200),
]


def best_value(f, start, sigma, lam, budget, seed):
    rng = random.Random(seed)
    es = purecma.CMAES(list(start), sigma, popsize=lam, randn=rng.normalvariate, maxfevals=budget)
    best = math.inf
    while not es.stop():
        xs = es.ask()
        fs = [f(x) for x in xs]
        best = min(best, min(fs))
        es.tell(xs, fs)
    return best


def rates():
    out = {}
    for key, name, start, sigma, lam, budget, target, seeds in RATES:
        f = FUNCTIONS[name]
        met = sum(best_value(f, start, sigma, lam, budget, s) < target for s in range(seeds))
        out[key] = {"met": met, "runs": seeds, "target": target, "budget": budget}
    return out


def main():
    cases = [run(*c) for c in CASES]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        "generator": "tools/cmaes_golden.py",
        "reference": f"cma {cma.__version__}, cma.more_algorithms.purecma",
        "cases": cases,
        "rates": rates(),
    }
    OUT.write_text(json.dumps(doc, indent=None, separators=(",", ":")) + "\n")
    print(f"wrote {OUT.name}: {len(cases)} cases, {sum(len(c['generations']) for c in cases)} generations")


if __name__ == "__main__":
    main()
