#!/usr/bin/env bash
# The short simulated drive of the ECU pipeline checks, as the byte streams the
# firmware takes: `skyray sim medium --seed 1 --duration-s 10 --lidar VLP-16
# --pcap --ubx --xsens` (gnss/raw.ubx, lidar/drive.pcap, ahrs/mt.bin; the nav
# files come from ../shared/data) plus dataset_streams (odom.bin, rig.bin).
#   tests/tools/sim_streams.sh <host-build> <out-dir>
# Prints the five stream paths in the order pipeline_replay and skyray_fw take them.
set -euo pipefail
HOST=$1
OUT=$2
SECONDS_=${SKYRAY_ECU_SIM_SECONDS:-10}
for f in "$HOST/skyray" "$HOST/dataset_streams"; do
  [ -x "$f" ] || { echo "sim_streams: $f is missing (build it first)" >&2; exit 1; }
done
rm -rf "$OUT/sim" && mkdir -p "$OUT"
"$HOST/skyray" sim medium --seed 1 --duration-s "$SECONDS_" --lidar VLP-16 --pcap --ubx --xsens --out "$OUT/sim" >/dev/null
"$HOST/dataset_streams" "$OUT/sim" "$OUT" >/dev/null
echo "$OUT/sim/gnss/raw.ubx $OUT/sim/lidar/drive.pcap $OUT/sim/ahrs/mt.bin $OUT/odom.bin $OUT/rig.bin"
