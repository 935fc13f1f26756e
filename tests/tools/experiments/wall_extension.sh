#!/bin/bash
# wall_extension.sh <work-dir> [seeds (default "1 2")] [duration-s (default 120)]
#
# The reflector experiment of docs/pipeline.md "Tried, not landed: reflectors on
# walls extended upward" (not in the product: wall_extension.patch next to this
# script holds its code). Builds HEAD + the patch in a worktree under <work-dir>,
# simulates `deep` drives, runs skyray mode without and with each experimental
# config, and prints CR-WLS/WLS (mean, median) and the delay errors of the
# corrected satellite-epochs (delay_errors.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd); seeds=${2:-"1 2"}; dur=${3:-120}
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" HEAD "$here/wall_extension.patch" skyray
sky="$work/build/skyray"
# name: map keys added to the default skyray mode (MapParams fields of the patch).
configs=(
  "base:"
  "wx16:extrapolated_reflectors: true"
  "wx200:extrapolated_reflectors: true, unobserved_column_depth: 200"
  "top5:extrapolated_reflectors: true, unobserved_column_depth: 200, extrapolated_min_top_m: 5"
  "ground:extrapolated_reflectors: true, unobserved_column_depth: 200, extrapolated_min_top_m: 5, extrapolated_min_ground_cover: 0.7"
  "ground_mindelay:extrapolated_reflectors: true, unobserved_column_depth: 200, extrapolated_min_top_m: 5, extrapolated_min_ground_cover: 0.7, pick_min_delay: true"
  "image:image_delay: true"
)
ratio() {  # ratio <report.md>: CR-WLS / WLS mean and median
  awk -F'|' '$2 ~ /^ wls / {wm=$6; wd=$8} $2 ~ /^ cr-wls / {cm=$6; cd=$8} END {printf "CR/WLS mean %.3f median %.3f", cm/wm, cd/wd}' "$1"
}
for s in $seeds; do
  ds="$work/deep$s"
  [ -f "$ds/dataset.yaml" ] || "$sky" sim deep --seed "$s" --duration-s "$dur" --out "$ds" >/dev/null
  for c in "${configs[@]}"; do
    name=${c%%:*}; keys=${c#*:}; out="$work/run_deep${s}_$name"
    args=()
    if [ -n "$keys" ]; then echo "map: {$keys}" > "$out.yaml"; args=(--config "$out.yaml"); fi
    "$sky" run "$ds" "${args[@]}" --out "$out" >"$out.log" 2>&1
    "$sky" eval "$ds" "$out" --out "$out/rep" >/dev/null
    echo "deep seed $s, $name: $(ratio "$out/rep/report.md"); $(python3 "$here/../delay_errors.py" "$ds" "$out" | tr '\n' ' ')"
  done
done
