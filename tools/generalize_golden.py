#!/usr/bin/env python3
"""Regenerate the generalization golden values with SciPy.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install scipy numpy
    /tmp/venv/bin/python tools/generalize_golden.py

Writes small noisy repetitions (a spatial 3-feature circle and a 1-feature
painted percentage) to tests/fixtures/generalize/, then computes, with the
interval definition of src/generalize.rs, the interval averages and
scipy.interpolate.Rbf(function='linear') through them, sampled at 200
evenly spaced times over [0, D]: as it is (`values`, the paper's
extrapolation past the end nodes) and evaluated at the times clipped to
[t_0, t_{N-1}] (`hold_values`, `--ends hold`). For each, `farthest`: the
sample farthest from every repetition (the Euclidean distance to the
nearest point of any repetition's polyline in feature space) and that
distance.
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
    rbfs = [Rbf(nodes, averages[:, f], function="linear") for f in range(averages.shape[1])]
    values = np.column_stack([rbf(times) for rbf in rbfs])
    held = np.clip(times, nodes[0], nodes[-1])
    hold_values = np.column_stack([rbf(held) for rbf in rbfs])
    return averages, times, values, hold_values, d


def distance(value, reps):
    """Distance from value to the nearest point of any repetition's polyline."""
    best = np.inf
    for _, rv in reps:
        a, b = rv[:-1], rv[1:]
        ab = b - a
        den = (ab * ab).sum(axis=1)
        w = np.where(den > 0, ((value - a) * ab).sum(axis=1) / np.where(den > 0, den, 1), 0)
        p = a + np.clip(w, 0, 1)[:, None] * ab
        best = min(best, np.sqrt(((value - p) ** 2).sum(axis=1)).min())
    return best


def farthest(reps, times, values):
    """The sample farthest from every repetition, in feature space."""
    best = (0.0, 0.0)
    for t, row in zip(times, values):
        nearest = distance(row, reps)
        if nearest > best[1]:
            best = (float(t), float(nearest))
    return {"time_s": best[0], "distance": best[1]}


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
        averages, times, values, hold_values, d = generalize(reps)
        expected = {"averages": averages.tolist(), "times": times.tolist(), "values": values.tolist(),
                    "hold_values": hold_values.tolist(),
                    "farthest": {"extrapolate": farthest(reps, times, values),
                                 "hold": farthest(reps, times, hold_values)}}
        (OUT / f"{name}_expected.json").write_text(json.dumps(expected))
        print(f"{name}: N = {len(averages)} intervals, {len(reps)} repetitions")


if __name__ == "__main__":
    main()
