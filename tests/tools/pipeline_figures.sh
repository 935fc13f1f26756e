#!/bin/bash
# pipeline_figures.sh <build> <work-dir> [<datasets-dir>]
#
# Regenerates docs/figures/ (docs/results-pipeline.md "Figures"): the 300 s
# `medium` drive of seed 1 and the `deep` drive of seed 2, skyray mode, every
# figure `skyray eval` draws (2D error over time and its CDF, estimated vs true
# delay, skyplots of chosen epochs, the top view of the drive and of one epoch).
# A drive is simulated into <work-dir> unless <datasets-dir> holds it under the
# names pipeline_results.py --keep-datasets uses (medium-s1-300s, deep-s2-300s).
# About 1 min per drive to simulate (~4 GB of PCD each), 15 s to run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "$1" && pwd); work=$(mkdir -p "$2" && cd "$2" && pwd)
data=${3:+$(cd "$3" && pwd)}
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
for drive in medium:1 deep:2; do
  preset=${drive%:*}; seed=${drive#*:}; name=$preset-s$seed-300s
  ds=$work/$name
  if [ -n "$data" ] && [ -f "$data/$name/dataset.yaml" ]; then ds=$data/$name
  elif [ ! -f "$ds/dataset.yaml" ]; then
    "$build/skyray" sim "$preset" --seed "$seed" --duration-s 300 --out "$ds" > "$work/$name.sim.log"
  fi
  "$build/skyray" run "$ds" --out "$work/run-$name" 2> "$work/run-$name.log"
  "$build/skyray" eval "$ds" "$work/run-$name" --out "$work/report-$name" > "$work/report-$name.txt"
  dest=$root/docs/figures/$preset-s$seed
  mkdir -p "$dest"
  for f in error_2d error_cdf delay skyplot topview topview_epoch; do cp "$work/report-$name/$f.svg" "$dest/"; done
  echo "$dest: $(grep '^figures:' "$work/report-$name.txt")"
done
