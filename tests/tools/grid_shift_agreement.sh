#!/bin/bash
# grid_shift_agreement.sh <build-dir> <dataset> <work-dir> [skyray run args...]
#
# How much of the NLOS classification is decided by where the map's voxel grid
# falls (docs/registration.md, issue 8 Done-when 2). Runs the dataset with its
# true LiDAR poses (truth/lidar_poses.tum), with the same poses shifted by three
# constant sub-voxel offsets, and with the built-in registration; prints the
# class agreement of every pair. A shift changes nothing physical: the pairwise
# agreement of the exact-pose runs is the map's own grid-noise floor, the level
# any odometry can be held to.
set -euo pipefail
build=$1; data=$(readlink -f "$2"); work=$3; shift 3
extra=("$@")
sky="$build/skyray"; cmp="$build/skyray_compare_runs"
[ -x "$sky" ] && [ -x "$cmp" ] || { echo "grid_shift_agreement: build $build first" >&2; exit 2; }
[ -f "$data/truth/lidar_poses.tum" ] || { echo "grid_shift_agreement: $data has no truth/lidar_poses.tum" >&2; exit 2; }
mkdir -p "$work"
view() {  # view <name> <poses file>: the dataset with another odometry file
  local v="$work/$1"; rm -rf "$v"; mkdir -p "$v"
  for s in gnss lidar ahrs truth odom; do [ -e "$data/$s" ] && ln -s "$data/$s" "$v/$s"; done
  cp "$2" "$v/poses.tum"
  sed "s#^odometry:.*#odometry: poses.tum#" "$data/dataset.yaml" > "$v/dataset.yaml"
}
view truth "$data/truth/lidar_poses.tum"
names=(truth)
for sh in "a 0.23 0.17 0.11" "b 0.07 0.31 0.19" "c 0.41 0.05 0.29"; do
  set -- $sh
  awk -v dx="$2" -v dy="$3" -v dz="$4" '{printf "%s %.6f %.6f %.6f %s %s %s %s\n",$1,$2+dx,$3+dy,$4+dz,$5,$6,$7,$8}' \
    "$data/truth/lidar_poses.tum" > "$work/poses_shift$1.tum"
  view "shift$1" "$work/poses_shift$1.tum"
  names+=("shift$1")
done
for n in "${names[@]}"; do "$sky" run "$work/$n" ${extra[@]+"${extra[@]}"} --out "$work/run_$n" > /dev/null 2> "$work/run_$n.err"; done
"$sky" run "$data" --odometry builtin ${extra[@]+"${extra[@]}"} --out "$work/run_builtin" > /dev/null 2> "$work/run_builtin.err"
names+=(builtin)
for ((i = 0; i < ${#names[@]}; ++i)); do
  for ((j = i + 1; j < ${#names[@]}; ++j)); do
    a=${names[$i]}; b=${names[$j]}
    printf '%-8s vs %-8s %s\n' "$a" "$b" "$("$cmp" "$data" "$work/run_$a" "$work/run_$b" | head -1)"
  done
done
