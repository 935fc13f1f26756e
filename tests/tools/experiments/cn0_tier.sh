#!/bin/bash
# cn0_tier.sh <work-dir> <clean-work> <urban-work>
#
# The "second tier of (b)" experiment of docs/pipeline.md "Measured" item 11 (not in
# the product: cn0_tier.patch next to this script holds its code and a test). A ray
# the map calls LOS is marched again looking unobserved_tier_depth_voxels (64) down
# and on above the window's top; if it then passes right above an occupied column
# whose top was never observed, and the satellite's C/N0 is
# unobserved_tier_cn0_deficit_db below the envelope this drive's map-LOS satellites
# of its elevation reached in the last 60 epochs (Cn0Envelope), it is NLOS.
#
# <clean-work> and <urban-work> are tests/tools/pipeline_results.py --keep-datasets
# work folders of the six 300 s drives with the clean and the urban C/N0 model
# (docs/results-pipeline.md). Builds af205d6 + the patch in a worktree under
# <work-dir>, links the datasets into fresh work folders and runs
# pipeline_results.py (skyray mode) with the tier at deficits of 5 and 10 dB on
# both, printing each table. About 25 minutes.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd)
clean=$(cd "$2" && pwd); urban=$(cd "$3" && pwd)
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" af205d6 "$here/cn0_tier.patch" skyray
for model in clean urban; do
  src=$clean; tag=""; extra=()
  if [ $model = urban ]; then src=$urban; tag=-cn0urban; extra=(--cn0-model urban); fi
  for th in 5 10; do
    w=$work/$model-$th
    mkdir -p "$w"
    for p in medium deep; do
      for s in 1 2 3; do
        n=$p-s$s-300s$tag
        [ -e "$w/$n" ] || ln -s "$(readlink -f "$src/$n")" "$w/$n"
      done
    done
    printf 'unobserved_tier_depth_voxels: 64\nunobserved_tier_cn0_deficit_db: %s\n' "$th" > "$w/tier.yaml"
    echo "### $model C/N0, tier at $th dB"
    python3 "$work/src/tests/tools/pipeline_results.py" --build "$work/build" --work "$w" --keep-datasets \
      --modes skyray --config "$w/tier.yaml" "${extra[@]}"
  done
done
