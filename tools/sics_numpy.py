#!/usr/bin/env python3
"""A straightforward NumPy version of the incremental SICS on the paint task,
to compare with cgda's engine. It is a comparison script, not a test.

    cargo run --release -- guide simulate -o guided.csv
    cargo run --release -- primitives guided.csv --count 15 -o library.json
    cargo run --release -- demos paint -o demos
    cargo run --release -- generalize demos/paint_*.csv -o paint.csv
    python3 tools/sics_numpy.py library.json paint.csv
    cargo run --release -- search --scene teo-paint --library library.json \
        --reference paint.csv --points 16 --snap --epsilon 0.1 --depth 3 \
        --threads 1 -o solution.json

What a researcher would write: TEO's forward kinematics vectorized over a
primitive's samples, the wall test vectorized over samples and cells, and
the paper's search with the state after P stored, depth-first per depth.
"""
import json
import sys
import time

import numpy as np

# TEO right arm (models/teo.urdf): origins without rotation, axes y x z y z y.
ORIGINS = np.array([[0, -0.26292, 0.305 + 0.1932 + 0.3], [0, -0.084, 0], [0, 0, -0.329],
                    [0, 0, 0], [0, 0, -0.202], [0, 0, 0]])
AXES = "yxzyzy"
HAND = np.array([0, 0.00892, -0.2672])
INITIAL = np.radians([-40, -20, 0, -40, 0, 0])
JOINTS = ["FrontalRightShoulder", "SagittalRightShoulder", "AxialRightShoulder",
          "FrontalRightElbow", "AxialRightWrist", "FrontalRightWrist"]
LIMITS = np.radians([[-98.1, 106.0], [-75.5, 22.4], [-80.1, 57.0], [-99.6, 98.4],
                     [-80.4, 99.6], [-115.1, 44.7]])
CELLS = np.array([[0.6, -0.8 + 0.2 * i, 0.32 + 0.2 * j] for i in range(4) for j in range(4)])
RADIUS = 0.12


def fk(q):
    """Tool points of configurations q (m × 6), tip to base."""
    p = np.tile(HAND, (len(q), 1))
    for j in range(5, -1, -1):
        c, s = np.cos(q[:, j]), np.sin(q[:, j])
        x, y, z = p[:, 0].copy(), p[:, 1].copy(), p[:, 2].copy()
        if AXES[j] == "x":
            p[:, 1], p[:, 2] = c * y - s * z, s * y + c * z
        elif AXES[j] == "y":
            p[:, 0], p[:, 2] = c * x + s * z, c * z - s * x
        else:
            p[:, 0], p[:, 1] = c * x - s * y, s * x + c * y
        p += ORIGINS[j]
    return p


def step(state, delta):
    """(q, painted) after one primitive, or None if it leaves the limits."""
    q0, painted = state
    q = q0 + delta  # delta: samples 1..m of the primitive, m × 6
    if np.any(q < LIMITS[:, 0]) or np.any(q > LIMITS[:, 1]):
        return None
    points = fk(q)
    d2 = ((points[:, None, :] - CELLS[None, :, :]) ** 2).sum(axis=2)
    return q[-1], painted | (d2 < RADIUS ** 2).any(axis=0)


def cost(state, target):
    return abs(100.0 * state[1].mean() - target)


def search(deltas, targets, epsilon, depth):
    n = len(deltas)
    painted = (((fk(INITIAL[None, :]) - CELLS) ** 2).sum(axis=1) < RADIUS ** 2)
    state, sequence, met, nodes = (INITIAL, painted), [], 0, 0
    for target in targets:
        best, accepted = None, None
        for d in range(1, depth + 1):
            stack, c = [state], [0] * d
            while True:
                level = len(stack) - 1
                nxt = step(stack[level], deltas[c[level]])
                if nxt is not None and level + 1 == d:
                    nodes += 1
                    k = cost(nxt, target)
                    if best is None or k < best[0]:
                        best = (k, list(c))
                    if k < epsilon:
                        accepted = (k, list(c))
                        break
                elif nxt is not None:
                    stack.append(nxt)
                    continue
                else:
                    nodes += level + 1 == d
                # advance the odometer at `level`
                while level >= 0:
                    c[level] += 1
                    if c[level] < n:
                        break
                    c[level] = 0
                    level -= 1
                if level < 0:
                    break
                del stack[level + 1:]
            if accepted:
                break
        chosen = accepted or best
        if chosen:
            for a in chosen[1]:
                state = step(state, deltas[a])
            sequence += chosen[1]
            met += accepted is not None
    return sequence, met, nodes


def main():
    library = json.load(open(sys.argv[1]))
    ref = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
    t, v = ref[:, 0], ref[:, 1]
    targets = [np.round(np.interp(t[-1] * k / 16, t, v) / 6.25) * 6.25 for k in range(1, 17)]
    deltas = []
    for p in library["primitives"]:
        full = np.zeros((len(p["samples"]) - 1, 6))
        for i, name in enumerate(library["joints"]):
            full[:, JOINTS.index(name)] = np.array(p["samples"])[1:, i]
        deltas.append(full)
    start = time.perf_counter()
    sequence, met, nodes = search(deltas, targets, 0.1, 3)
    seconds = time.perf_counter() - start
    print(f"numpy: {met} of 16 points met, {len(sequence)} primitives, {nodes} nodes in {seconds:.3f} s")
    print("sequence", ",".join(map(str, sequence)))


if __name__ == "__main__":
    main()
