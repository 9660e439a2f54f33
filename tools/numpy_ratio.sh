#!/bin/sh
# The NumPy SICS (tools/sics_numpy.py) against the engine on one core, on the
# same full trees: clean (20 primitives, d = 4) and paint (15 primitives,
# d = 3), every point, ε = 1e-9 and no pruning, so nothing is accepted and
# every node of every point's tree is evaluated. Prints, per task, both
# times, their ratio, and whether the node counts and choices agree; then
# the same for a per-node NumPy walk on paint's first PER_NODE_POINTS (4).
#
#   tools/numpy_ratio.sh            # PYTHON=... for a Python with NumPy
set -e
cd "$(dirname "$0")/.."
python=${PYTHON:-python3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cargo build --release --quiet --example full_tree
for run in "teo-clean 4" "teo-paint 3"; do
    # shellcheck disable=SC2086
    RAYON_NUM_THREADS=1 "${CARGO_TARGET_DIR:-target}"/release/examples/full_tree $run 1e-9 noprune \
        "export=$dir/workload.json" >/dev/null
    "$python" tools/sics_numpy.py "$dir/workload.json"
done
# The same search walked one primitive from one state at a time (the
# engine's order, NumPy over a primitive's samples only), on paint's first
# points: what a first NumPy version does, and where the time goes then.
"$python" tools/sics_numpy.py "$dir/workload.json" "${PER_NODE_POINTS:-4}" --per-node
