#!/usr/bin/env python3
"""Regenerate the generalization golden values with SciPy.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install scipy numpy
    /tmp/venv/bin/python tools/generalize_golden.py

Writes small noisy repetitions (a spatial 3-feature circle and a 1-feature
painted percentage) to tests/fixtures/generalize/, then computes, with the
interval definition of src/generalize.rs, the interval averages and
scipy.interpolate.Rbf(function='linear') through them, sampled at 200
evenly spaced times over [0, D].
"""
import json
from pathlib import Path

import numpy as np
from scipy.interpolate import Rbf

OUT = Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "generalize"
SAMPLES = 200


def write_csv(path, names, t, values):
    with path.open("w") as f:
        f.write(",".join(["t"] + names) + "\n")
        for ti, row in zip(t, values):
            f.write(",".join(repr(float(v)) for v in [ti, *row]) + "\n")


def generalize(reps, interval=1.0):
    durations = [t[-1] - t[0] for t, _ in reps]
    d = sum(durations) / len(durations)
    n = max(2, int(np.floor(d / interval + 0.5)))
    sums = np.zeros((n, reps[0][1].shape[1]))
    counts = np.zeros(n, dtype=int)
    for (t, v), dur in zip(reps, durations):
        for ti, row in zip(t, v):
            u = (ti - t[0]) / dur
            k = min(int(u * n), n - 1)
            sums[k] += row
            counts[k] += 1
    averages = sums / counts[:, None]
    nodes = np.array([(k + 0.5) / n * d for k in range(n)])
    times = np.array([d * i / (SAMPLES - 1) for i in range(SAMPLES)])
    values = np.column_stack([Rbf(nodes, averages[:, f], function="linear")(times)
                              for f in range(averages.shape[1])])
    return averages, times, values


def main():
    rng = np.random.default_rng(3)
    OUT.mkdir(parents=True, exist_ok=True)
    sets = {}
    # Spatial: a circle in mm, 3 repetitions of 4-6 s at 30 Hz, noise 5 mm.
    reps = []
    for r in range(3):
        dur = rng.uniform(4.0, 6.0)
        t = np.arange(0.0, dur, 1 / 30) + rng.uniform(0, 100)
        u = (t - t[0]) / (t[-1] - t[0])
        phase = np.pi + 2 * np.pi * u
        v = np.column_stack([500 + 150 * np.cos(phase), -350 + 150 * np.sin(phase), 350 + 0 * u])
        v += rng.normal(0, 5, v.shape)
        write_csv(OUT / f"clean_{r}.csv", ["x_mm", "y_mm", "z_mm"], t, v)
        reps.append((t, v))
    sets["clean"] = reps
    # One feature: a painted percentage in steps of 6.25 %, 2 repetitions.
    reps = []
    for r in range(2):
        dur = rng.uniform(7.0, 9.0)
        t = np.arange(0.0, dur, 1 / 30)
        steps = np.sort(rng.uniform(0, dur, 16))
        v = (6.25 * np.searchsorted(steps, t, side="right"))[:, None]
        write_csv(OUT / f"paint_{r}.csv", ["painted_pct"], t, v)
        reps.append((t, v))
    sets["paint"] = reps
    for name, reps in sets.items():
        averages, times, values = generalize(reps)
        expected = {"averages": averages.tolist(), "times": times.tolist(), "values": values.tolist()}
        (OUT / f"{name}_expected.json").write_text(json.dumps(expected))
        print(f"{name}: N = {len(averages)} intervals, {len(reps)} repetitions")


if __name__ == "__main__":
    main()
