#!/bin/bash
# extended_walls.sh <build> <datasets-dir> <work-dir>
#
# The parameter sweep behind docs/pipeline.md "Measured" item 9 (map (d),
# reflectors on walls extended into unobserved space): skyray mode on the six
# 300 s drives (medium and deep, seeds 1-3) with (d) off, and with the weight
# and redundancy gate of its corrections and the sweep's column depth varied.
# <datasets-dir> holds the drives as tests/tools/pipeline_results.py
# --keep-datasets leaves them (medium-s1-300s, ...); each variant gets its own
# work folder of symlinks to them, so nothing is simulated twice. Prints the
# pooled table of each variant (pipeline_results.py's "Pooled over the seeds").
# Then the truth-label runs (--nlos-oracle) on deep with the LOS-count gate
# (extended_wall_min_los) at 0 / 4 (shipped) / 5 / 6. About 2 min per variant
# on 2 cores.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd); data=$(cd "$2" && pwd); work=$(mkdir -p "$3" && cd "$3" && pwd)
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$here/../../../shared/data}
declare -A variants=(
  [off]="map: {reflector_extends_walls: false}"
  [shipped]=""
  [no_gate]="extended_wall_min_usable: 0"
  [gate6]="extended_wall_min_usable: 6"
  [gate10]="extended_wall_min_usable: 10"
  [weight03]="extended_wall_weight: 0.3"
  [full_weight_no_gate]=$'extended_wall_weight: 1.0\nextended_wall_min_usable: 0'
  [depth20]="map: {extended_wall_depth_voxels: 20}"
  [depth80]="map: {extended_wall_depth_voxels: 80}"
  [los0]="extended_wall_min_los: 0"
  [los5]="extended_wall_min_los: 5"
  [los6]="extended_wall_min_los: 6"
)
run_variant() {  # run_variant <name> <modes> <presets>
  local name=$1 modes=$2 presets=$3
  local dir="$work/$name-$modes"
  mkdir -p "$dir"
  for p in ${presets//,/ }; do
    for s in 1 2 3; do
      ds="$p-s$s-300s"
      [ -e "$dir/$ds" ] || ln -s "$data/$ds" "$dir/$ds"
    done
  done
  printf '%s\n' "${variants[$name]}" > "$dir/params.yaml"
  python3 "$here/pipeline_results.py" --build "$build" --work "$dir" --keep-datasets --modes "$modes" \
    --presets "$presets" --config "$dir/params.yaml" --out "$dir/results.md"
  echo "### $name ($modes): ${variants[$name]:-(skyray defaults)}"
  grep -A2 '^| run | CR/WLS mean' "$dir/results.md" | grep -v '^|---'
}
for name in off shipped no_gate gate6 gate10 weight03 full_weight_no_gate depth20 depth80; do
  run_variant "$name" skyray medium,deep
done
for name in off los0 shipped los5 los6; do
  run_variant "$name" oracle deep
done
