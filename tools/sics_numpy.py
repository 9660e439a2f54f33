#!/usr/bin/env python3
"""SICS's full tree in NumPy, on the workload cgda's engine ran, to compare
their speed. A comparison script, not a test (cargo test never runs it).

    RAYON_NUM_THREADS=1 cargo run --release --example full_tree -- \\
        teo-paint 3 1e-9 noprune export=paint.json
    python3 tools/sics_numpy.py paint.json          # or tools/numpy_ratio.sh

The workload (`export=` of examples/full_tree.rs) holds the task's start
configuration, joint limits, library offsets (bound to the chain's joints)
and targets, and what the engine did: per point its nodes, the actions it
chose, their cost and its seconds. This script reads the robot from
models/teo.urdf and the obstacles and features from scenes/<scene>.toml on
its own, runs the same search, and checks that, point by point, it evaluates
the same number of nodes and chooses the same actions. It prints both
times and their ratio.

What it runs: every point's full tree, as the engine does with a tiny epsilon
and no pruning: every sequence of 1..d primitives whose proper prefixes are
feasible (nothing is ever accepted), the lowest-cost one taken (ties: the
shallower, then the lexicographically smaller), and the next point searched
from where it ends. It is vectorized as far as NumPy goes: breadth first, one
depth at a time, over all the feasible prefixes and all primitives at once
(in chunks), each step a few array operations over every sample of every
child. The engine walks each depth afresh (iterative deepening, so it also
re-applies the shallower prefixes: 5-7 % more actions on these trees);
the node counts are the same, and this script applies each node once.

With `--per-node` it walks the same tree as the engine walks it instead,
depth by depth, depth-first, one primitive from one state at a time
(NumPy over the primitive's samples only): a first NumPy version's shape,
where Python's cost per node dominates.

What it checks, as the engine does (same semantics, independent code):
- the joint limits at every sample (inclusive bounds);
- forward kinematics of every sample (chain from the URDF; plain sin/cos,
  where the engine uses angle addition: positions agree to ~1e-15 m);
- the obstacles at every sample: the tool point and every link of the arm
  (a segment between consecutive distinct joint origins, then the tool
  point), as capsules of the scene's link radius (the last segment of the
  hand radius), against half-spaces and boxes (the paint wall's solid slab
  included), penetration deeper than the margin making the child
  infeasible. Capsule obstacles are not implemented (neither embedded scene
  has one): the script refuses such a scene;
- the features: the tool point in mm (clean), or the painted cells with
  contact painting (paint), and the cost as the Euclidean distance to the
  point's target.
Unlike the engine, it evaluates every sample of every primitive: the
engine's step kernel first screens a primitive (joint limits by its
extremes, obstacle pairs and features by bounds on its motion) and, where
nothing can happen before its end, evaluates its last sample alone, with
the same result. Both count 25 samples per primitive applied in their
samples per second.
What it does not: the corridor (neither run uses one), time limits, pruning
(it runs with no pruning, as the compared engine run), and the engine's
exact trig (so a cost tie or a boundary sample could in principle differ;
the counts and choices are asserted equal, and have been).
"""
import json
import os
import sys
import time
import tomllib
import xml.etree.ElementTree as ET

import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
# Samples per chunk of children: keeps the temporaries in cache.
CHUNK_SAMPLES = 1 << 15
POPCOUNT = np.array([bin(i).count("1") for i in range(1 << 16)], dtype=np.int64)


def floats(text):
    return np.array([float(x) for x in text.split()])


def load_chain(urdf, base, tip, tool):
    """The movable joints from `base` to `tip`: (origins, axes, base offset)."""
    joints = {}
    for j in ET.parse(urdf).getroot().iter("joint"):
        joints[j.find("child").get("link")] = j
    path, link = [], tip
    while link != base:
        j = joints[link]
        path.append(j)
        link = j.find("parent").get("link")
    path.reverse()
    offset, origins, axes = np.zeros(3), [], []
    for j in path:
        o = j.find("origin")
        xyz = floats(o.get("xyz", "0 0 0")) if o is not None else np.zeros(3)
        rpy = floats(o.get("rpy", "0 0 0")) if o is not None else np.zeros(3)
        assert not rpy.any(), "origins with a rotation are not supported"
        if j.get("type") == "fixed":
            assert not origins, "fixed joints between movable ones are not supported"
            offset = offset + xyz
            continue
        assert j.get("type") == "revolute"
        axis = floats(j.find("axis").get("xyz"))
        k = int(np.argmax(np.abs(axis)))
        assert axis[k] == 1.0 and np.abs(axis).sum() == 1.0, "coordinate axes only"
        origins.append(xyz)
        axes.append(k)
    return origins, axes, offset, np.array(tool, dtype=float)


def rotate(cols, axis, c, s, need=(0, 1, 2)):
    """R ← R·Rot(axis, q), R as three columns (3 × N each; None for a
    column of the identity's); only the columns in `need` are computed."""
    x, y, z = cols
    i, j = [(1, 2), (2, 0), (0, 1)][axis]  # the columns the rotation mixes
    a, b = cols[i], cols[j]
    unit = np.eye(3)
    if a is None:
        a = unit[i][:, None]
    if b is None:
        b = unit[j][:, None]
    out = list(cols)
    if i in need:
        out[i] = a * c + b * s
    if j in need:
        out[j] = b * c - a * s
    return out


def move(p, cols, v):
    """p + R·v for the non-zero components of v."""
    for k in range(3):
        if v[k] != 0.0:
            column = np.eye(3)[k][:, None] if cols[k] is None else cols[k]
            p = p + column * v[k]
    return p


def arm(chain, q):
    """The arm's points at configurations q (joints × N): the first joint's
    origin, every later distinct joint origin, then the tool point (3 × N
    each), as the engine's obstacle check takes them. R is kept as columns,
    starting from the identity's (None), and the last rotation computes only
    the columns the tool offset needs."""
    origins, axes, offset, tool = chain
    n = q.shape[1]
    cols = [None, None, None]
    p = np.broadcast_to((offset + origins[0])[:, None], (3, n))
    points = [p]
    last = len(axes) - 1
    for k, axis in enumerate(axes):
        if k > 0:
            p = move(p, cols, origins[k])
            if np.any(origins[k] != 0.0):
                points.append(p)
        need = tuple(np.flatnonzero(tool)) if k == last else (0, 1, 2)
        cols = rotate(cols, axis, np.cos(q[k]), np.sin(q[k]), need)
    points.append(move(p, cols, tool))
    return points


def load_scene(name):
    with open(os.path.join(ROOT, "scenes", f"{name}.toml"), "rb") as f:
        s = tomllib.load(f)
    assert s["robot"]["preset"] == "teo"
    col = s.get("collision", {})
    margin = col.get("margin", 0.005)
    obstacles = []
    for o in s.get("obstacles", []):
        if o["kind"] == "half_space":
            n = np.array(o["normal"], dtype=float)
            n /= np.linalg.norm(n)
            obstacles.append(("half_space", n, float(n @ np.array(o["point"]))))
        elif o["kind"] == "box":
            assert "x_axis" not in o and "z_axis" not in o, "axis-aligned boxes only"
            obstacles.append(("box", np.array(o["center"], float), np.array(o["size"], float) / 2))
        else:
            raise SystemExit(f"scene {name}: {o['kind']} obstacles are not implemented here")
    features = []
    for f in s["features"]:
        if f["kind"] == "position":
            assert f.get("axes", ["x", "y", "z"]) == ["x", "y", "z"]
            features.append(("position",))
            continue
        assert f["kind"] == "paint"
        n = np.array(f["normal"], float)
        n /= np.linalg.norm(n)
        up = np.array(f["up"], float)
        up = up - (up @ n) * n
        up /= np.linalg.norm(up)
        right = np.cross(up, n)
        center = np.array(f["center"], float)
        rows, columns, cell = f["rows"], f["columns"], f["cell"]
        centres = np.array([center + (c - (columns - 1) / 2) * cell * right
                            + (r - (rows - 1) / 2) * cell * up
                            for r in range(rows) for c in range(columns)])
        assert len(centres) <= 16, "at most 16 cells (one 16-bit word)"
        contact = f.get("contact", 0.03)
        contact = None if contact == "none" else contact
        features.append(("paint", centres, f["radius"], n, float(n @ center), contact))
        if contact is not None:
            # The wall's solid slab: `thickness` behind the face, over the cells.
            t = f.get("thickness", 0.05)
            assert np.allclose(np.abs(n), np.abs(n).round()) and np.allclose(np.abs(up), np.abs(up).round())
            half = np.abs(n) * t / 2 + np.abs(right) * columns * cell / 2 + np.abs(up) * rows * cell / 2
            obstacles.append(("box", center - n * t / 2, half))
    assert len(features) == 1, "one feature"
    return {
        "margin": margin,
        "link": col.get("link_radius", 0.0),
        "hand": col.get("hand_radius", 0.0),
        "obstacles": obstacles,
        "feature": features[0],
    }


def meets_box(a, d, h):
    """Whether the segments a + t d, t in [0, 1], meet the open box |x| < h
    (3 × N arrays; by slabs)."""
    lo = np.zeros(a.shape[1])
    hi = np.ones(a.shape[1])
    ok = np.ones(a.shape[1], dtype=bool)
    for k in range(3):
        with np.errstate(divide="ignore", invalid="ignore"):
            t0 = (-h[k] - a[k]) / d[k]
            t1 = (h[k] - a[k]) / d[k]
        flat = d[k] == 0.0
        ok &= ~flat | (np.abs(a[k]) < h[k])
        lo = np.where(flat, lo, np.maximum(lo, np.minimum(t0, t1)))
        hi = np.where(flat, hi, np.minimum(hi, np.maximum(t0, t1)))
    return ok & (lo < hi)


def box_distance2(a, d, h):
    """Squared distance from the segments a + t d to the box |x| <= h: a
    convex piecewise quadratic in t, minimized on each piece in closed form."""
    n = a.shape[1]
    ts = [np.zeros(n), np.ones(n)]
    for k in range(3):
        for face in (-h[k], h[k]):
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (face - a[k]) / d[k]
            ts.append(np.where((t > 0) & (t < 1), t, 1.0))
    ts = np.sort(np.array(ts), axis=0)
    best = np.full(n, np.inf)
    for i in range(len(ts) - 1):
        t0, t1 = ts[i], ts[i + 1]
        mid = 0.5 * (t0 + t1)
        num = np.zeros(n)
        den = np.zeros(n)
        bounds = []
        for k in range(3):
            x = a[k] + mid * d[k]
            b = np.where(x > h[k], h[k], np.where(x < -h[k], -h[k], np.nan))
            out = ~np.isnan(b)
            bounds.append((b, out))
            num += np.where(out, (a[k] - b) * d[k], 0.0)
            den += np.where(out, d[k] * d[k], 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(den > 0, np.clip(-num / den, t0, t1), t0)
        s = np.zeros(n)
        for k, (b, out) in enumerate(bounds):
            s += np.where(out, (a[k] + t * d[k] - b) ** 2, 0.0)
        best = np.minimum(best, s)
    return best


def penetrates(obstacle, a, b, c):
    """Whether the capsules a–b (3 × N) with radius less margin c go deeper
    than the margin into the obstacle."""
    if obstacle[0] == "half_space":
        _, n, offset = obstacle
        return np.minimum(n @ a, n @ b) - offset < c
    _, center, half = obstacle
    la = a - center[:, None]
    lb = b - center[:, None]
    far = np.zeros(a.shape[1], dtype=bool)
    for k in range(3):
        h = half[k] + c
        far |= ((la[k] >= h) & (lb[k] >= h)) | ((la[k] <= -h) & (lb[k] <= -h))
    out = np.zeros(a.shape[1], dtype=bool)
    near = np.flatnonzero(~far)
    if len(near) == 0:
        return out
    la, d = la[:, near], (lb - la)[:, near]
    if c <= 0:
        out[near] = meets_box(la, d, half + c)
        return out
    hit = meets_box(la, d, half)
    rest = np.flatnonzero(~hit)
    if len(rest):
        hit[rest] = box_distance2(la[:, rest], d[:, rest], half) < c * c
    out[near] = hit
    return out


class Search:
    def __init__(self, workload):
        self.w = workload
        self.scene = load_scene(workload["scene"])
        self.chain = load_chain(os.path.join(ROOT, "models", "teo.urdf"), "world",
                                "right_wrist_frontal_link", [0.0, 0.00892, -0.2672])
        dof = len(workload["initial"])
        assert len(self.chain[0]) == dof
        self.lower = np.array(workload["lower"])[:, None]
        self.upper = np.array(workload["upper"])[:, None]
        deltas = np.array(workload["deltas"])  # primitive × step × library joint
        self.n, self.m = deltas.shape[0], deltas.shape[1]
        self.deltas = np.zeros((dof, self.n * self.m))
        for c, j in enumerate(workload["joints"]):
            self.deltas[j] = deltas[:, :, c].ravel()
        self.dof = dof
        points = len(arm(self.chain, np.zeros((dof, 1))))
        s = self.scene
        # (first point, second point, radius): the tool point, then the links.
        self.parts = [(points - 1, points - 1, 0.0)] + [
            (i - 1, i, s["hand"] if i == points - 1 else s["link"]) for i in range(1, points)]

    def expand(self, q, bits, action=None):
        """Every primitive (or only `action`) from every state (q: joints ×
        B, bits: B): for each of the B × n children in lexicographic order,
        whether it is feasible, and for the feasible ones their q, bits and
        tool point."""
        b, n, m = q.shape[1], self.n, self.m
        deltas = self.deltas
        if action is not None:
            n, deltas = 1, deltas[:, action * m:(action + 1) * m]
        qs = (q[:, :, None] + deltas[:, None, :]).reshape(self.dof, b * n * m)
        ok = ((qs >= self.lower) & (qs <= self.upper)).all(axis=0)
        ok = ok.reshape(b * n, m).all(axis=1)
        alive = np.flatnonzero(ok)
        sample = (alive[:, None] * m + np.arange(m)).ravel()
        qs = qs[:, sample]
        points = arm(self.chain, qs)
        hit = np.zeros(len(sample), dtype=bool)
        s = self.scene
        for first, second, radius in self.parts:
            for obstacle in s["obstacles"]:
                hit |= penetrates(obstacle, points[first], points[second], radius - s["margin"])
        clear = ~hit.reshape(len(alive), m).any(axis=1)
        ok[alive[~clear]] = False
        keep = alive[clear]
        samples = np.flatnonzero(np.repeat(clear, m))
        tool = points[-1][:, samples]
        child_bits = np.repeat(bits, n)[keep]
        f = s["feature"]
        if f[0] == "paint":
            _, centres, radius, normal, offset, contact = f
            touch = np.arange(len(samples))
            if contact is not None:
                touch = np.flatnonzero(np.abs(normal @ tool - offset) <= contact)
            if len(touch):
                p = tool[:, touch]
                d2 = ((p[None, :, :] - centres[:, :, None]) ** 2).sum(axis=1)
                painted = ((d2 < radius * radius) * (1 << np.arange(len(centres)))[:, None]).sum(axis=0)
                np.bitwise_or.at(child_bits, touch // m, painted.astype(child_bits.dtype))
        last = tool[:, m - 1::m]
        qlast = qs.reshape(self.dof, len(alive), m)[:, clear, m - 1]
        return ok, keep, qlast, child_bits, last

    def cost(self, bits, last, target):
        f = self.scene["feature"]
        if f[0] == "paint":
            pct = 100.0 * POPCOUNT[bits] / len(f[1])
            return np.sqrt((pct - target[0]) ** 2)
        v = last * 1000.0
        return np.sqrt(((v[0] - target[0]) ** 2 + (v[1] - target[1]) ** 2) + (v[2] - target[2]) ** 2)

    def point(self, q, bits, target, depth):
        """One point's full tree: (nodes, chosen actions, cost)."""
        n = self.n
        best = None  # (cost, depth, index)
        levels = []  # per depth: (parent index, action) of each feasible node
        nodes = 0
        for k in range(1, depth + 1):
            b = q.shape[1]
            nodes += b * n
            chunk = max(1, CHUNK_SAMPLES // (n * self.m))
            parts = []
            for lo in range(0, b, chunk):
                ok, keep, qn, bn, last = self.expand(q[:, lo:lo + chunk], bits[lo:lo + chunk])
                parts.append((keep + lo * n, qn, bn, last))
            keep = np.concatenate([p[0] for p in parts])
            q = np.concatenate([p[1] for p in parts], axis=1)
            bits = np.concatenate([p[2] for p in parts])
            last = np.concatenate([p[3] for p in parts], axis=1)
            levels.append((keep // n, keep % n))
            if len(keep):
                costs = self.cost(bits, last, target)
                i = int(np.argmin(costs))
                if best is None or costs[i] < best[0]:
                    best = (float(costs[i]), k, i)
            if len(keep) == 0:
                break
        if best is None:
            return nodes, [], None
        cost, k, i = best
        actions = []
        for parent, action in reversed(levels[:k]):
            actions.append(int(action[i]))
            i = parent[i]
        return nodes, actions[::-1], cost

    def point_per_node(self, q, bits, target, depth):
        """The same tree as `point`, walked as the engine walks it (and as
        a first NumPy version would): depth by depth, depth-first with a
        stack of states, one primitive from one state per step, vectorized
        over the primitive's samples only."""
        n = self.n
        best, nodes, pruned = None, 0, set()
        for d in range(1, depth + 1):
            c = [0] * d
            stack = [(q, bits)]
            while True:
                level = len(stack) - 1
                prefix = tuple(c[:level + 1])
                leaf = level + 1 == d
                if leaf or prefix not in pruned:
                    sq, sb = stack[level]
                    ok, keep, qn, bn, last = self.expand(sq, sb, c[level])
                    if not len(keep):
                        nodes += leaf
                        pruned.add(prefix)
                    elif leaf:
                        nodes += 1
                        cost = float(self.cost(bn, last, target)[0])
                        if best is None or cost < best[0]:
                            best = (cost, list(c))
                    else:
                        stack.append((qn, bn))
                        continue
                while level >= 0:
                    c[level] += 1
                    if c[level] < n:
                        break
                    c[level] = 0
                    level -= 1
                if level < 0:
                    break
                del stack[level + 1:]
        if best is None:
            return nodes, [], None
        return nodes, best[1], best[0]

    def follow(self, q, bits, actions):
        for a in actions:
            ok, keep, qn, bn, _ = self.expand(q, bits)
            j = int(np.flatnonzero(keep == a)[0])
            q, bits = qn[:, j:j + 1], bn[j:j + 1]
        return q, bits

    def initial(self):
        q = np.array(self.w["initial"], float)[:, None]
        bits = np.zeros(1, dtype=np.int64)
        f = self.scene["feature"]
        if f[0] == "paint":
            p = arm(self.chain, q)[-1][:, 0]
            _, centres, radius, normal, offset, contact = f
            if contact is None or abs(normal @ p - offset) <= contact:
                for i, c in enumerate(centres):
                    if ((p - c) ** 2).sum() < radius * radius:
                        bits[0] |= 1 << i
        return q, bits


def tie(actions, cost, engine):
    """Whether the engine's choice differs from ours only by a tie: the same
    primitives in another order, at the same cost to 1e-9. Joint offsets add,
    so every order of the same primitives ends at the same configuration (a
    position feature sees only the end): in exact arithmetic they tie, and
    which one wins depends on rounding (the engine adds the offsets in its
    own order and takes the trig by angle addition)."""
    e = engine["actions"]
    return (sorted(actions) == sorted(e) and cost is not None and engine["cost"] is not None
            and abs(cost - engine["cost"]) <= 1e-9 * max(1.0, abs(cost)))


def main():
    if len(sys.argv) < 2:
        raise SystemExit("usage: sics_numpy.py WORKLOAD.json [POINTS] [--per-node]")
    with open(sys.argv[1]) as f:
        w = json.load(f)
    engine = w["engine"]
    assert not w["prune"], "the engine's run must be unpruned (noprune)"
    args = [a for a in sys.argv[2:] if a != "--per-node"]
    per_node = "--per-node" in sys.argv[2:]
    points = int(args[0]) if args else len(w["targets"])
    search = Search(w)
    q, bits = search.initial()
    tool = arm(search.chain, q)[-1][:, 0]
    assert np.allclose(tool, w["initial_point"], atol=1e-12), (tool, w["initial_point"])
    same, ties = True, 0
    began = time.perf_counter()
    total_nodes = 0
    for i, target in enumerate(w["targets"][:points]):
        walk = search.point_per_node if per_node else search.point
        nodes, actions, cost = walk(q, bits, np.array(target), w["depth"])
        total_nodes += nodes
        e = engine["points"][i]
        if nodes == e["nodes"] and actions != e["actions"] and tie(actions, cost, e):
            ties += 1
        elif (nodes, actions) != (e["nodes"], e["actions"]):
            same = False
            print(f"point {i + 1}: numpy {nodes} nodes, actions {actions}, cost {cost}; "
                  f"engine {e['nodes']} nodes, actions {e['actions']}, cost {e['cost']}")
        # On from where the engine went (the same, unless a tie or a miss).
        q, bits = search.follow(q, bits, e["actions"])
    seconds = time.perf_counter() - began
    engine_seconds = sum(p["seconds"] for p in engine["points"][:points])
    m = search.m
    print(f"{w['task']} primitives={search.n} depth={w['depth']} points={points}: "
          f"numpy{' per node' if per_node else ''} {total_nodes} nodes in {seconds:.3f} s ({total_nodes * m / seconds:.3e} samples/s); "
          f"engine ({engine['threads']} thread{'s' if engine['threads'] > 1 else ''}) "
          f"{sum(p['nodes'] for p in engine['points'][:points])} nodes in {engine_seconds:.4f} s; "
          f"numpy/engine {seconds / engine_seconds:.1f}x; "
          f"same nodes and actions at every point: {'yes' if same else 'NO'}"
          f"{f' (at {ties} a permutation of equal cost: a tie)' if ties else ''}")
    if engine["threads"] != 1:
        print("note: the engine ran on more than one thread; export with RAYON_NUM_THREADS=1")
    sys.exit(0 if same else 1)


if __name__ == "__main__":
    main()
