#!/usr/bin/env python3
"""Golden values for one library over several guided recordings (issue 31).

Reads the guided CSV files given (``t`` then one column per joint, radians),
cuts each into relative segments of TAU seconds (m = round(TAU * rate) + 1
samples, consecutive segments sharing their end sample, a short tail
dropped), joins the segments of every file in the order given (each file's
in time order), and applies the paper's greedy rule once over the joined
list: the first segment is kept, each later one if its discrepancy
J = sum_k ||a_k - b_k||_2 to every kept one is at least xi.

For each count asked, xi is the largest value that keeps exactly that many
(the candidates are the distinct pairwise J values and the next float above
the largest; the count is constant between them). Written as CSV:
``count,xi_rad,kept`` with kept as space-separated ``recording:segment``
pairs (both 0-based, the segment's index in its own recording).

Independent of cgda: NumPy and the CSV text only.

    python3 tools/merge_primitives.py tests/fixtures/merge/guided-a.csv \
        tests/fixtures/merge/guided-b.csv --counts 5 10 20 \
        > tests/fixtures/merge/golden.csv
"""

import argparse
import sys

import numpy as np

TAU = 0.5


def read(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    names = data.dtype.names
    t = data[names[0]]
    values = np.column_stack([data[n] for n in names[1:]])
    rate = 1.0 / np.median(np.diff(t))
    return list(names[1:]), rate, values


def segments(values, rate):
    step = int(round(TAU * rate))
    count = (len(values) - 1) // step
    out = []
    for s in range(count):
        seg = values[s * step : s * step + step + 1]
        out.append(seg - seg[0])
    return out


def select(J, xi):
    kept = []
    for s in range(J.shape[0]):
        if all(J[s, k] >= xi for k in kept):
            kept.append(s)
    return kept


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("files", nargs="+")
    parser.add_argument("--counts", type=int, nargs="+", required=True)
    args = parser.parse_args()
    joined, origin = [], []
    first = None
    for r, path in enumerate(args.files):
        names, rate, values = read(path)
        if first is None:
            first = (names, rate)
        assert names == first[0] and abs(rate - first[1]) < 1e-6 * rate, path
        segs = segments(values, rate)
        joined.extend(segs)
        origin.extend((r, s) for s in range(len(segs)))
    n = len(joined)
    stack = np.stack(joined)  # n x m x d
    J = np.zeros((n, n))
    for i in range(n):
        J[i] = np.linalg.norm(stack - stack[i], axis=2).sum(axis=1)
    upper = J[np.triu_indices(n, 1)]
    candidates = np.unique(upper)
    candidates = np.append(candidates, np.nextafter(candidates[-1], np.inf))
    counts = np.array([len(select(J, xi)) for xi in candidates])
    out = sys.stdout
    out.write("# tools/merge_primitives.py over %s, tau %s s\n" % (" ".join(a.split("/")[-1] for a in args.files), TAU))
    out.write("count,xi_rad,kept\n")
    for wanted in args.counts:
        exact = np.nonzero(counts == wanted)[0]
        assert len(exact), "no xi keeps %d" % wanted
        xi = candidates[exact].max()
        kept = select(J, xi)
        cells = " ".join("%d:%d" % origin[k] for k in kept)
        out.write("%d,%r,%s\n" % (wanted, float(xi), cells))


if __name__ == "__main__":
    main()
