#!/bin/sh
# Leave-one-out recognition on the lab's real recordings: paint and iron,
# four repetitions each, from roboticslab-uc3m/xgnitive
# (programs/demonstration-feature-selection/datasets/raw/icra2018; YARP
# dataDumper logs). The data is LGPL-2.1 and is not vendored: this script
# reads it from a clone.
#
# Usage: tools/xgnitive_recognition.sh XGNITIVE_GIT_DIR [CGDA]
#   XGNITIVE_GIT_DIR  a clone's .git directory (or a bare clone)
#   CGDA              the cgda binary [default: target/release/cgda]
#
# Each sensor's logs are a separate run, since each has its own clock:
#   painted   paintSquaresOnScreen: the percentage of the wall painted
#   position  teo/rightArm, columns 0-2: the right hand's X, Y, Z (m, read as mm)
#   pose      teo/rightArm, all 7: position and orientation (axis and angle)
#   wrench    jr3: the wrist's force and torque (6 columns)
# The arm's paint data-2.log and data-3.log are byte for byte the same file
# (cgda warns); the runs marked "copy left out" drop data-3.log.
set -eu
git_dir=$1
cgda=${2:-target/release/cgda}
base=programs/demonstration-feature-selection/datasets/raw/icra2018
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

extract() { # sensor-path set-name
    for action in paint iron; do
        mkdir -p "$work/$2/$action"
        for r in 1 2 3 4; do
            git --git-dir="$git_dir" show "HEAD:$base/$action/$1/data-$r.log" \
                > "$work/$2/$action/data-$r.log"
        done
    done
}
extract paintSquaresOnScreen painted
extract teo/rightArm arm
extract jr3 wrench
# The arm's paint logs 2 and 3 are the same file: left out, each would be
# recognized against its own copy. The `arm-once` set keeps one of them.
mkdir -p "$work/arm-once"
cp -r "$work/arm/paint" "$work/arm/iron" "$work/arm-once/"
rm "$work/arm-once/paint/data-3.log"

run() { # title set-name cgda-options...
    title=$1; set_name=$2; shift 2
    echo "### $title"
    echo
    echo '```'
    "$cgda" recognize --leave-one-out "$work/$set_name/paint" "$work/$set_name/iron" "$@" 2>&1 \
        | sed "s|$work/||g"
    echo '```'
    echo
}
arm="x_m,y_m,z_m,axis_x,axis_y,axis_z,angle_deg"
run "painted (%)" painted --names painted_pct
run "hand position (mm)" arm --names "$arm" --units mm --columns x_mm,y_mm,z_mm
run "hand pose (position mm, axis, angle deg)" arm --names "$arm" --units mm
run "hand position (mm), paint's copy left out" arm-once --names "$arm" --units mm \
    --columns x_mm,y_mm,z_mm
run "hand pose, paint's copy left out" arm-once --names "$arm" --units mm
run "wrist force and torque" wrench --names fx,fy,fz,tx,ty,tz
for scaling in feature raw; do
    run "hand position (mm), --scaling $scaling" arm --names "$arm" --units mm \
        --columns x_mm,y_mm,z_mm --scaling "$scaling"
done
