#!/bin/bash
# callgrind_ab.sh <base-commit> <new-commit> <work-dir>
#
# Instruction counts of the map's hot paths at two commits (deterministic, so
# they show a few-percent change that wall time on a shared VM cannot):
# march_from over test_map_march_reference's rays, carve_frame over
# test_map_beyond_paper's scenes, and, over a simulated 10 s `medium` drive
# replayed by `skyray run` (real HDL-32E density), insert_frame (voxelise, evict,
# transient pass, carving) and process_epoch (the epochs' LOS marches and
# reflector sweeps on that real map, plus the solves). Builds both commits (Release, -g1) in
# worktrees under <work-dir>. Needs valgrind (apt-get install valgrind; a
# measuring tool, not part of the test command) and ../shared/data for the
# simulator's ephemerides. docs/map.md quotes its output.
set -euo pipefail
base=$1; new=$2; work=$(mkdir -p "$3" && cd "$3" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
command -v valgrind >/dev/null || { echo "callgrind_ab: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
count() {  # count <binary> <function pattern>: instructions inside the function (and what it calls)
  local out="$work/cg.$$.out"
  local bin=$1 fn=$2; shift 2
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect="$fn" --callgrind-out-file="$out" "$bin" "$@" >/dev/null 2>&1
  awk '/^summary:/ {print $2}' "$out"; rm -f "$out"
}
declare -A n
for c in "$base" "$new"; do
  src="$work/src_$c"
  [ -d "$src" ] || git -C "$root" worktree add --detach "$src" "$c" >/dev/null 2>&1
  cmake -S "$src" -B "$work/build_$c" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g1 -DSKYRAY_BENCH=OFF >/dev/null
  cmake --build "$work/build_$c" --target test_map_march_reference test_map_beyond_paper skyray >/dev/null
  n[$c,march]=$(count "$work/build_$c/tests/unit/map/test_map_march_reference" 'skyray::RayMarcher::march_from*')
  n[$c,carve]=$(count "$work/build_$c/tests/unit/map/test_map_beyond_paper" 'skyray::SlidingWindowMap::carve_frame*')
  drive="$work/drive10"
  [ -f "$drive/dataset.yaml" ] || "$work/build_$c/skyray" sim medium --seed 1 --duration-s 10 --out "$drive" >/dev/null
  n[$c,insert]=$(count "$work/build_$c/skyray" 'skyray::SlidingWindowMap::insert_frame*' run "$drive" --out "$work/run_$c")
  n[$c,epoch]=$(count "$work/build_$c/skyray" 'skyray::NlosPipeline::process_epoch*' run "$drive" --out "$work/run_$c")
done
for k in march carve insert epoch; do
  awk -v k="$k" -v a="${n[$base,$k]}" -v b="${n[$new,$k]}" -v ca="$base" -v cb="$new" \
    'BEGIN {printf "%s: %s %.0f -> %s %.0f instructions (%+.1f %%)\n", k, ca, a, cb, b, 100 * (b - a) / a}'
done
