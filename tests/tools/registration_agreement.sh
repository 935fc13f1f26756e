#!/bin/bash
# registration_agreement.sh <build-dir> <work-dir> <dataset>...
#
# Issue 8 Done-when 2 over several drives (docs/registration.md): for each
# dataset, tests/tools/grid_shift_agreement.sh (true poses, the same poses on
# three shifted grids, the built-in registration; skyray mode), then one row:
# satellite-epochs, same class and same LOS/NLOS of built-in vs true poses, the
# range of the six exact-pose pairs (the grid-noise floor of that drive) and
# CR-WLS mean 2D of both runs; last the pooled agreement. Extra skyray run
# arguments go after "--" (e.g. -- --mode paper).
#   tests/tools/registration_agreement.sh build /tmp/ra /data/medium-s1-300s /data/deep-s1-300s
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1; work=$2; shift 2
sets=(); extra=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; extra=("$@"); break; fi
  sets+=("$1"); shift
done
[ ${#sets[@]} -gt 0 ] || { echo "registration_agreement: no dataset given" >&2; exit 2; }
mkdir -p "$work"
echo "| drive | satellite-epochs | same class | same LOS/NLOS | exact-pose pairs, same class | CR-WLS built-in / true poses [m] |"
echo "|---|---:|---:|---:|---|---|"
tot_n=0; tot_same=0
for ds in "${sets[@]}"; do
  name=$(basename "$ds")
  out="$work/$name"
  bash "$here/grid_shift_agreement.sh" "$build" "$ds" "$out" "${extra[@]}" > "$out.txt" 2>&1 ||
    { echo "registration_agreement: grid_shift_agreement.sh failed on $ds (see $out.txt)" >&2; exit 1; }
  line=$(grep "^truth *vs builtin" "$out.txt")
  n=$(sed 's/.*compared \([0-9]*\),.*/\1/' <<< "$line")
  cls=$(sed 's/.*same class \([0-9.]*\) %.*/\1/' <<< "$line")
  los=$(sed 's/.*same LOS\/NLOS \([0-9.]*\) %.*/\1/' <<< "$line")
  pairs=$(grep -v builtin "$out.txt" | grep "same class" | sed 's/.*same class \([0-9.]*\) %.*/\1/' | sort -n)
  lo=$(head -1 <<< "$pairs"); hi=$(tail -1 <<< "$pairs")
  cr=$("$build/skyray_compare_runs" "$ds" "$out/run_builtin" "$out/run_truth" | awk '/^cr-wls/ {print $5 " / " $8}')
  echo "| $name | $n | $cls % | $los % | $lo-$hi % | $cr |"
  tot_n=$((tot_n + n))
  tot_same=$(awk -v a="$tot_same" -v n="$n" -v c="$cls" 'BEGIN {printf "%.4f", a + n * c / 100}')
done
awk -v s="$tot_same" -v n="$tot_n" 'BEGIN {printf "| pooled | %d | %.2f %% | | | |\n", n, 100 * s / n}'
