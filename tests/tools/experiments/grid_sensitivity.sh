#!/bin/bash
# grid_sensitivity.sh <work-dir> [seed (default 1)] [duration-s (default 60)] [deep seeds (default "1 2")]
#
# The grid-sensitivity experiments of docs/registration.md "Grid sensitivity:
# where it is" (not in the product: grid_sensitivity.patch next to this script
# adds the knobs `ray_votes` (majority of 5 or 9 rays from sub-voxel shifted
# starts), `map.plane_half_extent` (5x5x5 plane fit) and
# `map.specular_tolerance_deg` and `map.specular_pick_best` (the candidate with
# the smallest mirror error wins, not the closest) to the YAML config, and prints one DBG line per
# blocked satellite with the reflector search's counts). Builds 60a7601 (the
# commit the figures were measured at, where the patch applies) + the patch in a
# worktree under <work-dir>, simulates a `medium` drive, runs
# tests/tools/grid_shift_agreement.sh for each config and summarises
# (grid_sensitivity.py); then the mirror errors where only one of the true-pose
# and first shifted-grid runs found a reflector, and the delay errors of the
# best-aligned candidate by its mirror error (grid_sensitivity.py bands), the
# winners' normals (normals), and CR-WLS/WLS of the shipped rule against the
# best-aligned rule on 300 s `deep` drives.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd); seed=${2:-1}; dur=${3:-60}; deep_seeds=${4:-"1 2"}
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" 60a7601 "$here/grid_sensitivity.patch" skyray skyray_compare_runs
export SKYRAY="$work/build/skyray"
ds="$work/medium$seed"
[ -f "$ds/dataset.yaml" ] || "$SKYRAY" sim medium --seed "$seed" --duration-s "$dur" --out "$ds" >/dev/null
configs=("base:" "votes5:ray_votes: 5" "votes9:ray_votes: 9" "plane5:map: {plane_half_extent: 2}"
         "tol10:map: {specular_tolerance_deg: 10}" "best5:map: {specular_pick_best: true}"
         "best75:map: {specular_pick_best: true, specular_tolerance_deg: 7.5}"
         "best10:map: {specular_pick_best: true, specular_tolerance_deg: 10}")
dirs=()
for c in "${configs[@]}"; do
  name=${c%%:*}; keys=${c#*:}; gs="$work/gs_$name"; args=()
  if [ -n "$keys" ]; then echo "$keys" > "$gs.yaml"; args=(--config "$gs.yaml"); fi
  [ -f "$gs.txt" ] || bash "$work/src/tests/tools/grid_shift_agreement.sh" "$work/build" "$ds" "$gs" ${args[@]+"${args[@]}"} > "$gs.txt"
  dirs+=("$gs")
done
python3 "$here/grid_sensitivity.py" summary "$ds" "${dirs[@]}"
python3 "$here/grid_sensitivity.py" mirror "$work/gs_base/run_truth.err" "$work/gs_base/run_shifta.err"
python3 "$here/grid_sensitivity.py" bands "$ds" "$work/gs_base/run_truth.err"
python3 "$here/grid_sensitivity.py" normals "$work/gs_base/run_truth.err"
python3 "$here/grid_sensitivity.py" mechanisms "$work/gs_base/run_truth.err" "$work/gs_base/run_shifta.err"
ratio() {  # ratio <report.md>: CR-WLS / WLS mean and median
  awk -F'|' '$2 ~ /^ wls / {wm=$6; wd=$8} $2 ~ /^ cr-wls / {cm=$6; cd=$8} END {printf "CR/WLS mean %.3f median %.3f", cm/wm, cd/wd}' "$1"
}
for s in $deep_seeds; do
  dd="$work/deep$s"
  [ -f "$dd/dataset.yaml" ] || "$SKYRAY" sim deep --seed "$s" --duration-s 300 --out "$dd" >/dev/null
  for c in "base:" "best75:map: {specular_pick_best: true, specular_tolerance_deg: 7.5}" \
           "best10:map: {specular_pick_best: true, specular_tolerance_deg: 10}"; do
    name=${c%%:*}; keys=${c#*:}; out="$work/run_deep${s}_$name"; args=()
    if [ -n "$keys" ]; then echo "$keys" > "$out.yaml"; args=(--config "$out.yaml"); fi
    "$SKYRAY" run "$dd" ${args[@]+"${args[@]}"} --out "$out" >"$out.log" 2>&1
    "$SKYRAY" eval "$dd" "$out" --out "$out/rep" >/dev/null
    echo "deep seed $s 300 s, $name: $(ratio "$out/rep/report.md")"
  done
done
