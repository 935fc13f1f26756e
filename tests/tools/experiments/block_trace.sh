#!/bin/bash
# block_trace.sh <work-dir> <dataset>... [-- skyray run args]
#
# Where the map's false alarms are blocked (docs/map.md (a), the 1.8 m ego
# sweep). block_trace.patch makes the classifier print each marched ray's
# outcome, distance and blocking centroid on stderr (not in the product).
# Builds HEAD + the patch in a worktree under <work-dir>, runs skyray mode on
# each dataset and lists its map false alarms (block_trace.py). The seed-2 stop
# of docs/map.md (a) as it was before the 1.8 m sweep:
#   echo "map: {ego_sweep_half_width_m: 1.2}" > /tmp/w12.yaml
#   block_trace.sh /tmp/bt <work>/deep-s2-300s-stops3 -- --config /tmp/w12.yaml
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd); shift
sets=(); extra=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; extra=("$@"); break; fi
  sets+=("$1"); shift
done
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" HEAD "$here/block_trace.patch" skyray
for ds in "${sets[@]}"; do
  name=$(basename "$ds"); out="$work/run_$name"
  "$work/build/skyray" run "$ds" ${extra[@]+"${extra[@]}"} --out "$out" > /dev/null 2> "$out.dbg"
  echo "### $name"
  python3 "$here/block_trace.py" "$ds" "$out" "$out.dbg"
done
