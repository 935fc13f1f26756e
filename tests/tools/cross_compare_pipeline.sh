#!/usr/bin/env bash
# aarch64 vs x86-64 through the LiDAR-aided pipeline: the same 10 s simulated
# VLP-16 drive (tests/tools/sim_streams.sh: UBX + Velodyne pcap + Xsens +
# odometry streams) through pipeline_replay (hal/app LidarAidedRunner, core/map,
# core/pipeline, all four methods) built for x86-64 and for aarch64 (run under
# qemu-aarch64). Requires bit-identical output lines (positions carry their IEEE
# bits): both builds use -fno-associative-math -ffp-contract=off, so every
# arithmetic operation rounds alike, and both link glibc 2.36's libm. The libm
# part is observed, not guaranteed: glibc picks FMA variants of sin/cos/exp/log
# at run time on x86-64 and is built with fused operations on aarch64, which may
# round a rare argument differently; this check would then fail and say so.
# First the host run is repeated with 7-byte reads: the runner's item order, and
# so the output, must not depend on how the streams are chunked.
#   tests/tools/cross_compare_pipeline.sh <host-build> <a64-build>
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
HOST=${1:-$ROOT/build}
A64=${2:-$ROOT/build/_a64}
for f in "$HOST/pipeline_replay" "$A64/pipeline_replay"; do
  [ -x "$f" ] || { echo "cross_compare_pipeline: $f is missing (build it first)" >&2; exit 1; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
read -r -a S <<< "$("$ROOT/tests/tools/sim_streams.sh" "$HOST" "$TMP")"
"$HOST/pipeline_replay" "${S[@]}" --model VLP-16 > "$TMP/x86.txt" 2> "$TMP/x86.log"
"$HOST/pipeline_replay" "${S[@]}" --model VLP-16 --chunk 7 > "$TMP/x86_7.txt" 2> /dev/null
if ! cmp -s "$TMP/x86.txt" "$TMP/x86_7.txt"; then
  echo "cross_compare_pipeline: x86-64 output depends on the read size (4096 vs 7 bytes)" >&2
  diff "$TMP/x86.txt" "$TMP/x86_7.txt" | head -6 >&2
  exit 1
fi
qemu-aarch64 -L /usr/aarch64-linux-gnu "$A64/pipeline_replay" "${S[@]}" --model VLP-16 > "$TMP/a64.txt" 2> "$TMP/a64.log"
epochs=$(grep -c '^classes' "$TMP/x86.txt" || true)
solved=$(grep -c ',ok,' "$TMP/x86.txt" || true)
[ "$epochs" -ge 8 ] && [ "$solved" -gt 0 ] || { echo "cross_compare_pipeline: only $epochs epochs / $solved solved" >&2; exit 1; }
if ! cmp -s "$TMP/x86.txt" "$TMP/a64.txt"; then
  echo "cross_compare_pipeline: aarch64 and x86-64 pipeline outputs differ" >&2
  diff "$TMP/x86.txt" "$TMP/a64.txt" | head -6 >&2
  exit 1
fi
echo "cross_compare_pipeline: $epochs epochs x 4 methods ($solved method-epochs solved, NLOS counts included): aarch64 == x86-64 bit for bit; x86-64 with 7-byte reads == 4096-byte reads"
