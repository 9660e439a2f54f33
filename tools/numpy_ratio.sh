#!/bin/sh
# The NumPy SICS (tools/sics_numpy.py) against the engine on one core, on the
# same full trees: clean (20 primitives, d = 4) and paint (15 primitives,
# d = 3), every point, ε = 1e-9 and no pruning, so nothing is accepted and
# every node of every point's tree is evaluated. Prints, per task, both
# times, their ratio, and whether the node counts and choices agree.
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
    RAYON_NUM_THREADS=1 target/release/examples/full_tree $run 1e-9 noprune \
        "export=$dir/workload.json" >/dev/null
    "$python" tools/sics_numpy.py "$dir/workload.json"
done
