#!/usr/bin/env python3
"""The README's comparison table (issue 34) from `cgda sweep` results.

Reads the results CSVs of sweeps/evolution*.toml and prints one row per
task and engine: the runs, every point met, the points met, the points
met on time (and the runs that met every point on time), the median
evaluations (the `nodes` column: SICS's nodes, the evolutionary engines'
simulated executions) and the median and largest `seconds` (the search's
wall time per run; with `--threads 1` and RAYON_NUM_THREADS=1, one core).

Usage: python3 tools/evolution_table.py evolution.csv evolution-clean.csv \
           evolution-off.csv evolution-fte.csv evolution-fte-clean.csv
(a file whose name has `-off` holds runs with time out of the search)
"""
import csv
import statistics
import sys

ORDER = ["incremental-off", "incremental", "pilot", "iet", "fte", "fte-dtw"]
NAMES = {
    "incremental-off": "SICS, time out of the search (the paper's)",
    "incremental": "SICS (`incremental`), time in the search",
    "pilot": "pilot",
    "iet": "IET",
    "fte": "FTE (point costs)",
    "fte-dtw": "FTE (DTW, the lab's)",
}


def main(paths):
    rows = []
    for p in paths:
        # A grid with time out of the search (sweeps/evolution-off.toml).
        off = "-off" in p
        with open(p, newline="") as f:
            for r in csv.DictReader(f):
                if off:
                    r["engine"] += "-off"
                rows.append(r)
    # The same run in two grids (evolution.toml's clean half is
    # evolution-clean.toml) counts once.
    groups, seen = {}, set()
    for r in rows:
        key = (r["task"], r["engine"], r["source"], r["seed"], r["tau_s"], r["count"], r["depth"])
        if key in seen:
            continue
        seen.add(key)
        groups.setdefault((r["task"], r["engine"]), []).append(r)
    print("| task | engine | seeds | every point met | points met | met on time (every point) | median evaluations | median s (max) |")
    print("|---|---|---|---|---|---|---|---|")
    for task in sorted({t for t, _ in groups}, key=lambda t: (t != "teo-paint", t)):
        for engine in ORDER:
            g = groups.get((task, engine))
            if not g:
                continue
            seeds = sorted(int(r["seed"]) for r in g)
            span = f"{seeds[0]}–{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else ",".join(map(str, seeds))
            points = sum(int(r["points"]) for r in g)
            met = sum(int(r["met"]) for r in g)
            on_time = sum(int(r["met_on_time"]) for r in g)
            all_met = sum(r["all_met"] == "true" for r in g)
            all_on_time = sum(r["all_met_on_time"] == "true" for r in g)
            nodes = statistics.median(int(r["nodes"]) for r in g)
            secs = [float(r["seconds"]) for r in g]
            print(
                f"| {task} | {NAMES[engine]} | {span} | {all_met} / {len(g)} | {met} / {points} | "
                f"{on_time} / {points} ({all_on_time} / {len(g)}) | {nodes:,.0f} | "
                f"{statistics.median(secs):.2f} ({max(secs):.1f}) |"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
