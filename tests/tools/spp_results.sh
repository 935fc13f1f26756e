#!/usr/bin/env bash
# Produces docs/results.md: skyray spp on every real dataset in ../shared/data,
# next to Debian RTKLIB rnx2rtkp (run here, same files and settings), against
# each folder's ground truth. Usage: tests/tools/spp_results.sh [build-dir] [out.md]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}
OUT=${2:-$ROOT/docs/results.md}
DATA=${SKYRAY_SHARED_DATA:-$ROOT/../shared/data}
SKY=$BUILD/skyray
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

run_case() {  # title folder conf navsys systems truth-arg obs nav...
  local title=$1 folder=$2 conf=$3 navsys=$4 systems=$5 truth=$6; shift 6
  local d=$DATA/$folder files=() f
  for f in "$@"; do files+=("$d/$f"); done
  sed "s/^pos1-navsys.*/pos1-navsys        =$navsys/; s/^out-solformat.*/out-solformat      =llh/" "$d/$conf" > "$TMP/rtk.conf"
  rnx2rtkp -k "$TMP/rtk.conf" -p 0 -m 15 -o "$TMP/rtk.pos" "${files[@]}" 2>/dev/null
  echo "### $title"
  echo
  echo "Files: \`$folder/\` $*; systems $systems; elevation mask 15°; broadcast Klobuchar, Saastamoinen."
  echo
  local mode
  for mode in "rtklib rtklib" "gogps none" "gogps rtklib" "rtklib none"; do
    set -- $mode
    echo "**skyray \`--weighting $1 --gate $2\`** vs rnx2rtkp (\`$conf\`, navsys $navsys):"
    echo
    "$SKY" spp "${files[@]}" --systems "$systems" --weighting "$1" --gate "$2" --out "$TMP/sol.csv" \
      $truth --reference-pos "$TMP/rtk.pos" 2>/dev/null
    echo
  done
}

{
  cat <<'HDR'
# Results: single point positioning on real data

Produced by `tests/tools/spp_results.sh` (run by `./skyray.sh results`) from the recordings in
`../shared/data`; every number below is recomputed by that command. "reference" is Debian RTKLIB
2.4.3 b34 `rnx2rtkp` run by the script on the same files with the folder's `spp.conf`
(navsys as stated). Errors are horizontal (2D, metres) against each folder's ground truth;
"avail." is the share of truth epochs with a solution; "common" rows use only the epochs both
solve. `--gate rtklib` is RTKLIB's validation (chi-square at α = 0.001 and GDOP ≤ 30);
`--gate none` keeps every converged solution; `--weighting gogps` is the paper's SNR/elevation
model (eq. 12 corrected, docs/algorithms.md §2: T = 50, F = 10, A = 30, a = 30, no clamp).

The LiDAR-aided pipeline (WLS, WLS-NE, R-WLS, CR-WLS with the map; skyray, paper and oracle
modes on simulated 300 s drives, 3 seeds per canyon, against issue 5's targets) is in
`docs/results-pipeline.md`, produced by `tests/tools/pipeline_results.py`.

HDR
  run_case "GSI GEONET 0759 (static, GPS, RINEX 2.10, truth = published ECEF)" rtklib-test-rinex spp.conf 1 G \
    "--truth-ecef -3976219.5082,3382372.5671,3652512.9849" 07590920.05o 07590920.05n
  run_case "UrbanNav TST 2019 u-blox M8T drive (GPS+BDS)" hk-tst-2019-m8t-drive spp.conf 33 G,C \
    "--truth $DATA/hk-tst-2019-m8t-drive/groundTruth_TST.csv" COM3_190428_124409.obs hksc1180.19n hksc1180.19b
  run_case "TST 2020 u-blox F9P static (GPS+BDS)" hk-tst-2020-f9p-static spp.conf 33 G,C \
    "--truth $DATA/hk-tst-2020-f9p-static/groundTruth_TST.csv" 2020_06_03_TST_03.obs hksc155c.20n hksc155d.20n hksc155c.20b hksc155d.20b
  run_case "TST 2020 u-blox F9P static (GPS+GLO+GAL+BDS)" hk-tst-2020-f9p-static spp.conf 45 G,R,E,C \
    "--truth $DATA/hk-tst-2020-f9p-static/groundTruth_TST.csv" 2020_06_03_TST_03.obs hksc155c.20n hksc155d.20n \
    hksc155c.20b hksc155d.20b hksc155c.20l hksc155d.20l hksc155c.20g hksc155d.20g
} > "$OUT"
echo "wrote $OUT" >&2
