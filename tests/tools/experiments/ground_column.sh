#!/bin/bash
# ground_column.sh <work-dir> [<pipeline_results work dir holding the 300 s datasets>]
#
# The "columns that stand on the ground" experiment of docs/map.md (not in the
# product: ground_column.patch next to this script holds its code). Rule (b)
# calls a ray "likely blocked" when it enters never-observed space above an
# occupied column, on the premise that walls continue upward. With the patch
# the column must also stand on the ground: occupied voxels from its top down
# to within SKYRAY_GX_FOOT m (default 2) of the road, no gap longer than
# SKYRAY_GX_GAP voxels (default 4). Tree crowns (2.5-3.5 m above the road at
# their lowest) and bus sides whose lower part was carved away do not.
# Builds HEAD + the patch in a worktree under <work-dir>, then runs
# tests/tools/pipeline_results.py in skyray mode on the six 300 s drives
# (medium and deep, seeds 1-3) with the default knobs and with gap 6 / foot
# 2.5 m, and prints its pooled tables. Datasets are simulated into <work-dir>
# unless a pipeline_results work dir that already holds them is given.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd)
data=${2:-}
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" HEAD "$here/ground_column.patch" skyray
for variant in "4 2.0" "6 2.5"; do
  set -- $variant
  runs="$work/gap$1_foot$2"
  mkdir -p "$runs"
  if [ -n "$data" ]; then
    for p in medium deep; do for s in 1 2 3; do ln -sfn "$(cd "$data" && pwd)/$p-s$s-300s" "$runs/$p-s$s-300s"; done; done
  fi
  echo "## gap $1 voxels, foot $2 m"
  SKYRAY_GX_GAP=$1 SKYRAY_GX_FOOT=$2 python3 "$root/tests/tools/pipeline_results.py" --build "$work/build" \
    --work "$runs" --keep-datasets --modes skyray --out - | grep -A4 "^Pooled"
done
