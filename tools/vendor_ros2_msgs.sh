#!/usr/bin/env bash
# Vendors the ROS 2 interface definitions that src/export writes, per
# distro, into tests/fixtures/ros2/<distro>/, with each package's licence
# and a PROVENANCE.md naming the commit every file came from.
#
# usage: tools/vendor_ros2_msgs.sh CONTROL_MSGS_GIT COMMON_INTERFACES_GIT RCL_INTERFACES_GIT
# Each argument is a (bare or not) git directory of the upstream repository:
#   github.com/ros-controls/control_msgs, github.com/ros2/common_interfaces,
#   github.com/ros2/rcl_interfaces.
set -euo pipefail
control=$1 common=$2 rcl=$3
out=tests/fixtures/ros2
# distro  control_msgs-ref  common_interfaces-ref  rcl_interfaces-ref
distros=(
  "humble humble humble humble"
  "jazzy jazzy jazzy jazzy"
  "rolling master rolling rolling"
)
control_files=(action/FollowJointTrajectory.action msg/JointTolerance.msg msg/JointComponentTolerance.msg)
declare -A common_files=(
  [trajectory_msgs]="msg/JointTrajectory.msg msg/JointTrajectoryPoint.msg msg/MultiDOFJointTrajectory.msg msg/MultiDOFJointTrajectoryPoint.msg"
  [std_msgs]="msg/Header.msg msg/Float64.msg"
  [sensor_msgs]="msg/JointState.msg"
  [geometry_msgs]="msg/Point.msg msg/PointStamped.msg msg/Quaternion.msg msg/Transform.msg msg/Twist.msg msg/Vector3.msg"
)
rcl_files=(msg/Time.msg msg/Duration.msg)

take() { # git-dir ref repo-path dest
  mkdir -p "$(dirname "$4")"
  git --git-dir="$1" show "$2:$3" > "$4"
}
licence() { # git-dir ref package dest: the package's LICENSE, else the repository's
  if git --git-dir="$1" cat-file -e "$2:$3/LICENSE" 2>/dev/null; then
    take "$1" "$2" "$3/LICENSE" "$4"
  else
    take "$1" "$2" LICENSE "$4"
  fi
}

prov=$out/PROVENANCE.md
mkdir -p "$out"
{
  echo "# Provenance of the vendored ROS 2 interface definitions"
  echo
  echo "Written by tools/vendor_ros2_msgs.sh. Only the files that cgda's ROS 2"
  echo "writers use (and the types those files name) are copied, byte for byte,"
  echo "with each package's licence. They are test data: src/export's tests"
  echo "parse them and check every exported message against them."
  echo
  echo "| distro | package | repository | ref | commit | commit date |"
  echo "|---|---|---|---|---|---|"
} > "$prov"
for line in "${distros[@]}"; do
  read -r distro cref iref rref <<< "$line"
  d=$out/$distro
  rm -rf "$d"
  c=$(git --git-dir="$control" rev-parse "$cref")
  for f in "${control_files[@]}"; do take "$control" "$c" "control_msgs/$f" "$d/control_msgs/$f"; done
  licence "$control" "$c" control_msgs "$d/control_msgs/LICENSE"
  echo "| $distro | control_msgs | ros-controls/control_msgs | $cref | $c | $(git --git-dir="$control" log -1 --format=%cs "$c") |" >> "$prov"
  i=$(git --git-dir="$common" rev-parse "$iref")
  for p in trajectory_msgs std_msgs sensor_msgs geometry_msgs; do
    for f in ${common_files[$p]}; do take "$common" "$i" "$p/$f" "$d/$p/$f"; done
    licence "$common" "$i" "$p" "$d/$p/LICENSE"
    echo "| $distro | $p | ros2/common_interfaces | $iref | $i | $(git --git-dir="$common" log -1 --format=%cs "$i") |" >> "$prov"
  done
  r=$(git --git-dir="$rcl" rev-parse "$rref")
  for f in "${rcl_files[@]}"; do take "$rcl" "$r" "builtin_interfaces/$f" "$d/builtin_interfaces/$f"; done
  licence "$rcl" "$r" builtin_interfaces "$d/builtin_interfaces/LICENSE"
  echo "| $distro | builtin_interfaces | ros2/rcl_interfaces | $rref | $r | $(git --git-dir="$rcl" log -1 --format=%cs "$r") |" >> "$prov"
done
{
  echo
  echo "Refs are the distros' release branches as they stood at those commits"
  echo "(control_msgs' rolling is its master branch). Licences: control_msgs"
  echo "BSD-3-Clause; common_interfaces and rcl_interfaces Apache-2.0."
} >> "$prov"
