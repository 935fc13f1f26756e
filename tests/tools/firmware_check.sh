#!/usr/bin/env bash
# Firmware vs host: converts the bundled GEONET sample (BSD, tests/data/rtklib-test-rinex)
# to a UBX stream, runs it through the Cortex-M7 firmware under QEMU mps2-an500 and
# through the host replay, and requires the printed lines to be identical. Each line
# carries the IEEE-754 bits of x, y, z (hal/app/position_line.hpp), so "identical"
# means bit-identical positions.
#   tests/tools/firmware_check.sh <host-build> <m7-build> [epochs]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
HOST=${1:-$ROOT/build}
M7=${2:-$ROOT/build/_m7}
EPOCHS=${3:-120}
QEMU_TIMEOUT_S=${SKYRAY_QEMU_TIMEOUT_S:-120}
DATA=$ROOT/tests/data/rtklib-test-rinex
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for f in "$HOST/rinex_to_ubx" "$HOST/ubx_replay" "$M7/skyray_fw.elf"; do
  [ -e "$f" ] || { echo "firmware_check: $f is missing (build it first)" >&2; exit 1; }
done
"$HOST/rinex_to_ubx" "$DATA/07590920.05o" "$DATA/07590920.05n" --epochs "$EPOCHS" --out "$TMP/geonet.ubx"
"$HOST/ubx_replay" "$TMP/geonet.ubx" > "$TMP/host.txt"
rc=0
start=$(date +%s.%N)
timeout "$QEMU_TIMEOUT_S" qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native,arg=skyray_fw,arg="$TMP/geonet.ubx" \
  -kernel "$M7/skyray_fw.elf" < /dev/null > "$TMP/fw_raw.txt" 2>&1 || rc=$?
end=$(date +%s.%N)
if [ "$rc" -ne 0 ]; then
  echo "firmware_check: firmware exited with $rc (124 = QEMU timeout after ${QEMU_TIMEOUT_S}s)" >&2
  tail -5 "$TMP/fw_raw.txt" >&2
  exit 1
fi
grep -v '^#' "$TMP/fw_raw.txt" > "$TMP/fw.txt" || true
n_host=$(wc -l < "$TMP/host.txt")
n_ok=$(grep -c ',ok,' "$TMP/host.txt" || true)
if ! cmp -s "$TMP/host.txt" "$TMP/fw.txt"; then
  echo "firmware_check: firmware and host replay differ" >&2
  diff "$TMP/host.txt" "$TMP/fw.txt" | head -6 >&2
  exit 1
fi
if [ "$n_host" -lt "$EPOCHS" ] || [ "$n_ok" -lt 1 ]; then
  echo "firmware_check: only $n_host lines ($n_ok solved) for $EPOCHS epochs" >&2
  exit 1
fi
grep '^#' "$TMP/fw_raw.txt" || true
printf 'firmware_check: %d epoch lines (%d solved): Cortex-M7 firmware == host replay bit for bit (QEMU %.1f s)\n' \
  "$n_host" "$n_ok" "$(awk "BEGIN{print $end - $start}")"
