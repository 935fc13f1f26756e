#!/bin/bash
# grid_sensitivity.sh <work-dir> [seed (default 1)] [duration-s (default 60)]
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
# best-aligned candidate by its mirror error (grid_sensitivity.py bands).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd); seed=${2:-1}; dur=${3:-60}
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
src="$work/src"
if [ ! -d "$src" ]; then
  git -C "$root" worktree add --detach "$src" 60a7601 >/dev/null
  git -C "$src" apply "$here/grid_sensitivity.patch"
fi
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKYRAY_TESTS=OFF -DSKYRAY_BENCH=OFF >/dev/null
cmake --build "$work/build" --target skyray skyray_compare_runs >/dev/null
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
  [ -f "$gs.txt" ] || bash "$src/tests/tools/grid_shift_agreement.sh" "$work/build" "$ds" "$gs" ${args[@]+"${args[@]}"} > "$gs.txt"
  dirs+=("$gs")
done
python3 "$here/grid_sensitivity.py" summary "$ds" "${dirs[@]}"
python3 "$here/grid_sensitivity.py" mirror "$work/gs_base/run_truth.err" "$work/gs_base/run_shifta.err"
python3 "$here/grid_sensitivity.py" bands "$ds" "$work/gs_base/run_truth.err"
