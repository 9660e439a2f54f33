#!/usr/bin/env python3
"""Joins `cgda library check` with a sweep's runs: does the check flag
every target a run missed, and how many does it flag that the run met?

    cgda sweep sweeps/library-check.toml -o library-check.csv --threads 1
    python3 tools/library_check_join.py library-check.csv --cgda target/release/cgda \
        --work check-work

For each row of the sweep (a task, a guided seed, the pilot), the script
rebuilds the row's library (`guide simulate --seed`, `primitives --count
--reversible`), runs `library check --json` on it, and, for a row that did
not meet every point, searches again (`search --engine pilot
--timing off --threads 1`) to learn which targets the run missed:
`library check --solution` names them (cells its path left unpainted,
points it did not meet). The search's points met must equal the row's.
A row that met every point missed no target.

Prints, per task: targets missed and how many of them were flagged, the
false alarms (flagged but met), and the runs. Writes the joined
per-target table as CSV with --out.
"""

import argparse
import csv
import json
import os
import subprocess
import sys


def run(cmd):
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    return done.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", help="the sweep's CSV (sweeps/library-check.toml)")
    ap.add_argument("--cgda", default="cgda", help="the cgda binary")
    ap.add_argument("--work", default="check-work", help="a folder for the libraries")
    ap.add_argument("--bin", type=float, help="library check --bin")
    ap.add_argument("--out", help="the joined per-target table (CSV)")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    rows = list(csv.DictReader(open(args.sweep)))
    joined = []
    refs = {}
    for row in rows:
        task, seed, count = row["task"], row["seed"], row["count"]
        reversible = row.get("reversible", "true") == "true"
        stem = os.path.join(args.work, f"{task}-{seed}-{count}")
        guided, library = stem + "-guided.csv", stem + "-library.json"
        if not os.path.exists(library):
            run([args.cgda, "guide", "simulate", "--task", task, "--seed", seed, "-o", guided])
            prim = [args.cgda, "primitives", guided, "--task", task, "--count", count]
            if reversible:
                prim.append("--reversible")
            run(prim + ["-o", library])
        check = [args.cgda, "library", "check", "--task", task, "--library", library, "--json"]
        if args.bin:
            check += ["--bin", str(args.bin)]
        all_met = row["all_met"] == "true"
        if not all_met:
            if task not in refs:
                demos = os.path.join(args.work, f"{task}-demos")
                run([args.cgda, "demos", "task", task, "-o", demos])
                # The reference the sweep searched: the task's own, which
                # `library check` uses without --reference.
                refs[task] = os.path.join(args.work, f"{task}-reference.csv")
            solution = stem + "-solution.json"
            if not os.path.exists(solution):
                run([args.cgda, "search", "--task", task, "--library", library,
                     "--reference", reference_of(args, task, refs),
                     "--engine", row["engine"], "--depth", row["depth"],
                     "--timing", "off", "--threads", "1", "-q", "-o", solution])
            met = json.load(open(solution))["met"]
            if str(met) != row["met"]:
                sys.exit(f"{task} seed {seed}: the search met {met} points, the sweep {row['met']}")
            check += ["--solution", solution]
        out = json.loads(run(check))
        for t in out["targets"]:
            missed = t.get("missed", False)
            joined.append({
                "task": task, "seed": seed, "run_all_met": all_met,
                "target": t["name"], "flagged": t["level"] is None,
                "missed": missed, "level": t["level"], "budget": t["budget"],
                "distance": round(t["distance"], 1), "unit": t["unit"],
                "walk_stopped": out["stopped"], "configurations": out["configurations"],
            })
    if args.out:
        with open(args.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(joined[0]))
            w.writeheader()
            w.writerows(joined)
    for task in sorted({j["task"] for j in joined}):
        mine = [j for j in joined if j["task"] == task]
        seeds = sorted({j["seed"] for j in mine}, key=int)
        failing = sorted({j["seed"] for j in mine if not j["run_all_met"]}, key=int)
        missed = [j for j in mine if j["missed"]]
        caught = [j for j in missed if j["flagged"]]
        alarms = [j for j in mine if j["flagged"] and not j["missed"]]
        flagged_runs = sorted({j["seed"] for j in mine if j["flagged"]}, key=int)
        print(f"{task}: {len(seeds)} runs, {len(failing)} missing some target "
              f"(seeds {' '.join(failing) or '-'})")
        print(f"  targets missed: {len(missed)}, flagged by the check: {len(caught)}")
        for j in missed:
            if not j["flagged"]:
                print(f"    not flagged: seed {j['seed']} {j['target']} "
                      f"(reached by {j['level']} primitives, budget {j['budget']})")
        print(f"  false alarms (flagged, met): {len(alarms)} of {len(mine)} targets, "
              f"in {len({j['seed'] for j in alarms})} runs")
        print(f"  runs with a flag: {len(flagged_runs)} (seeds {' '.join(flagged_runs) or '-'})")


def reference_of(args, task, refs):
    """The task's reference, as `cgda generalize` makes it from the task's
    demonstrations and settings."""
    path = refs[task]
    if not os.path.exists(path):
        demos = os.path.join(args.work, f"{task}-demos")
        files = sorted(os.path.join(demos, f) for f in os.listdir(demos) if f.endswith(".csv"))
        # Both embedded tasks: 1 s intervals, 200 samples, ends held.
        run([args.cgda, "generalize", *files, "--interval", "1.0", "--samples", "200",
             "--ends", "hold", "-o", path])
    return path


if __name__ == "__main__":
    main()
