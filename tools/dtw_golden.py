#!/usr/bin/env python3
"""Golden values for src/recognize/dtw.rs from two independent references.

Writes tests/fixtures/recognize/dtw_golden.json: random multivariate
sequences (equal and unequal lengths, 1 to 4 features, with and without a
Sakoe-Chiba band) and their DTW distances under both costs:

- "euclidean": the sum of per-sample Euclidean distances along the best
  path (dtaidistance inner_dist="euclidean"; tslearn dtw_path_from_metric
  with metric="euclidean");
- "squared_euclidean": the square root of the sum of squared distances
  (dtaidistance's default; tslearn.metrics.dtw).

The two references must agree to 1e-12 (relative) on every case, or the
script stops. A band of radius w is tslearn's sakoe_chiba_radius=w and
dtaidistance's window=w+1.

Usage: python3 tools/dtw_golden.py  (needs numpy, dtaidistance, tslearn)
"""
import json
import pathlib

import numpy as np
from dtaidistance import dtw_ndim
from tslearn.metrics import dtw as ts_dtw, dtw_path_from_metric

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests/fixtures/recognize/dtw_golden.json"


def dtai(a, b, w, inner):
    kwargs = {"inner_dist": inner, "use_c": False}
    if w is not None:
        kwargs["window"] = w + 1
    return float(dtw_ndim.distance(a, b, **kwargs))


def tsl(a, b, w, euclidean):
    kwargs = {}
    if w is not None:
        kwargs = {"global_constraint": "sakoe_chiba", "sakoe_chiba_radius": w}
    if euclidean:
        return float(dtw_path_from_metric(a, b, metric="euclidean", **kwargs)[1])
    return float(ts_dtw(a, b, **kwargs))


def agree(x, y, what):
    if abs(x - y) > 1e-12 * max(abs(x), 1.0):
        raise SystemExit(f"{what}: dtaidistance {x!r} != tslearn {y!r}")
    return x


def main():
    rng = np.random.default_rng(20141)
    cases = []
    shapes = [
        (1, 1, 1, None), (2, 3, 1, None), (5, 5, 1, 0), (5, 5, 1, 1),
        (10, 10, 2, None), (10, 10, 2, 2), (12, 7, 3, None), (12, 7, 3, 1),
        (7, 12, 3, 2), (30, 30, 3, 3), (30, 30, 3, None), (40, 25, 4, 5),
        (25, 40, 4, 0), (50, 50, 1, 5), (50, 50, 3, 10), (1, 20, 2, None),
        (20, 1, 2, 3), (33, 34, 3, 0), (60, 45, 2, None), (60, 60, 4, 8),
    ]
    for k, (n, m, width, w) in enumerate(shapes):
        a = rng.normal(scale=10.0, size=(n, width))
        # A warped, noisy copy for half of them: realistic near-matches.
        if k % 2 == 0 and n > 1:
            u = np.sort(rng.uniform(0, n - 1, size=m))
            b = np.stack([np.interp(u, np.arange(n), a[:, f]) for f in range(width)], axis=1)
            b += rng.normal(scale=0.5, size=b.shape)
        else:
            b = rng.normal(scale=10.0, size=(m, width))
        name = f"case{k}_{n}x{m}x{width}_w{w}"
        e = agree(dtai(a, b, w, "euclidean"), tsl(a, b, w, True), name + " euclidean")
        s = agree(dtai(a, b, w, "squared euclidean"), tsl(a, b, w, False), name + " squared")
        cases.append({
            "name": name,
            "width": width,
            "window": w,
            "a": [float(v) for v in a.ravel()],
            "b": [float(v) for v in b.ravel()],
            "euclidean": e,
            "squared_euclidean": s,
        })
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({
        "generator": "tools/dtw_golden.py (dtaidistance and tslearn, which agree on each case)",
        "cases": cases,
    }, indent=1) + "\n")
    print(f"{len(cases)} cases -> {OUT.name}")


if __name__ == "__main__":
    main()
