#!/bin/bash
# edge_centroid.sh <work-dir>
#
# The "finer edge test" experiment of docs/pipeline.md (not in the product:
# edge_centroid.patch next to this script holds its code). A fixed-step block
# (N_k > N_thres over the 2x2x2 stencil) is kept only if the voxels whose point
# centroid lies within edge_centroid_radius_m of the ray hold more than N_thres
# points; else the march goes on (a ray grazing a roof or facade edge).
# Builds HEAD + the patch in a worktree under <work-dir>, simulates the 60 s
# `medium` and the 300 s `deep` drive of seed 1, runs skyray mode without and
# with the test, and prints detection / false alarms per elevation bin (map
# verdicts and final verdicts) and CR-WLS/WLS (mean, median) from `skyray eval`.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../../.." && pwd)
work=$(mkdir -p "$1" && cd "$1" && pwd)
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$root/../shared/data}
. "$here/patched_build.sh"
patched_build "$work" HEAD "$here/edge_centroid.patch" skyray
sky="$work/build/skyray"
for drive in medium:60 deep:300; do
  preset=${drive%%:*}; dur=${drive#*:}; ds="$work/${preset}1"
  [ -f "$ds/dataset.yaml" ] || "$sky" sim "$preset" --seed 1 --duration-s "$dur" --out "$ds" >/dev/null
  for r in 0 0.25 0.35; do
    out="$work/run_${preset}1_r$r"
    echo "map: {edge_centroid_radius_m: $r}" > "$out.yaml"
    "$sky" run "$ds" --config "$out.yaml" --out "$out" >"$out.log" 2>&1
    "$sky" eval "$ds" "$out" --out "$out/rep" >/dev/null
    python3 - "$out/rep/report.json" "$preset" "$r" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
def bins(key):
    return " | ".join("%d-%d det %.1f %% FA %.1f %% (%d/%d)" % (b["lo_deg"], b["hi_deg"], 100 * b["detection_rate"],
                      100 * b["false_alarm_rate"], b["false_alarms"], b["true_los"]) for b in r[key])
m = r["methods"]
print("%s seed 1, edge radius %s m: CR/WLS mean %.3f median %.3f" % (sys.argv[2], sys.argv[3],
      m["cr-wls"]["mean_2d_m"] / m["wls"]["mean_2d_m"], m["cr-wls"]["median_2d_m"] / m["wls"]["median_2d_m"]))
print("  map:   " + bins("nlos_detection_map"))
print("  final: " + bins("nlos_detection"))
PY
  done
done
