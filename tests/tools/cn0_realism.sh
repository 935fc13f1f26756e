#!/bin/bash
# cn0_realism.sh <build-dir> <work-dir>
#
# The table of docs/simulator.md "C/N0 realism": how far below the C/N0 envelope
# of their elevation the satellites of a drive lie, split by their true range
# error (tests/tools/cn0_truth_residuals.py), for the real UrbanNav TST 2019
# drive (u-blox M8T, GPS+BDS) and for 300 s simulated `medium` drives (seeds 1
# and 2, GNSS only) with the simulator's clean and urban C/N0 models. Every
# drive is solved by `skyray spp --weighting gogps --gate none --sats`.
# About a minute.
set -euo pipefail
build=$(cd "$1" && pwd)
work=$(mkdir -p "$2" && cd "$2" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
data=${SKYRAY_SHARED_DATA:-$here/../../../shared/data}
tst=$data/hk-tst-2019-m8t-drive
sky=$build/skyray
tool="python3 $here/cn0_truth_residuals.py"

echo "| drive | satellite-epochs | deficit of \|error\| < 3 m, percentiles 10/25/50/75/90 [dB] | deficit of error > 10 m [dB] | flagged at 5 dB (\|e\| < 3 m / e > 10 m) [%] | at 10 dB | at 15 dB | at 20 dB |"
echo "|---|---:|---|---|---|---|---|---|"
"$sky" spp "$tst/COM3_190428_124409.obs" "$tst/hksc1180.19n" "$tst/hksc1180.19b" --systems G,C --weighting gogps \
  --gate none --sats "$work/tst_sats.csv" --out "$work/tst.csv" >/dev/null 2>&1
$tool "$tst/groundTruth_TST.csv" "$work/tst_sats.csv" --label "UrbanNav TST 2019 (real)"
for model in clean urban; do
  for seed in 1 2; do
    ds=$work/medium-s$seed-$model
    rm -rf "$ds"
    "$sky" sim medium --seed "$seed" --duration-s 300 --no-lidar --cn0-model "$model" --shared-data "$data" \
      --out "$ds" >/dev/null
    "$sky" spp "$ds/gnss/obs.rnx" "$ds"/gnss/*.20n "$ds"/gnss/*.20b "$ds"/gnss/*.20l --systems G,C,E \
      --weighting gogps --gate none --sats "$work/medium-s$seed-$model.sats.csv" --out "$work/medium-s$seed-$model.csv" \
      >/dev/null 2>&1
    $tool "$ds/truth/truth.csv" "$work/medium-s$seed-$model.sats.csv" --label "sim medium seed $seed, $model C/N0"
  done
done
