#!/usr/bin/env bash
# Writes a solution's ROS 2 bag and joints.csv with CGDA_BIN and checks the
# bag with tools/check_ros2_bag.py (rosbags), then checks that the same
# check refuses copies with one message broken.
#
# usage: tools/ci_ros2_bag.sh CGDA_BIN PYTHON   (PYTHON has rosbags)
set -euo pipefail
cgda=$(realpath "$1") python=$2
tool=$(realpath "$(dirname "$0")/check_ros2_bag.py")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
"$cgda" guide simulate -o guided.csv > /dev/null
"$cgda" primitives guided.csv --count 15 -o lib.json > /dev/null
"$cgda" demos paint -o paint > /dev/null
"$cgda" generalize paint/paint_0.csv paint/paint_1.csv paint/paint_2.csv paint/paint_3.csv -o paint.csv > /dev/null
"$cgda" search --task teo-paint --library lib.json --reference paint.csv -o sol.json --joints joints.csv > /dev/null
"$cgda" export --solution sol.json --library lib.json --to ros2-bag -o run.mcap > /dev/null
"$python" "$tool" run.mcap joints.csv
# Copies with one message broken (tools/break_ros2_bag.py, valid checksums):
# a frame_id length one too long, a position one ulp off.
for mode in length value; do
    "$python" "$(dirname "$tool")/break_ros2_bag.py" run.mcap "broken_$mode" "$mode"
    if "$python" "$tool" "broken_$mode" joints.csv > /dev/null 2> broken.err; then
        echo "error: tools/check_ros2_bag.py accepted a bag with a broken $mode" >&2
        exit 1
    fi
    echo "a bag with a broken $mode is refused: $(head -c 160 broken.err)"
done
