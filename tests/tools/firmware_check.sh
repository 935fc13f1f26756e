#!/usr/bin/env bash
# Firmware vs host: converts the bundled GEONET sample (BSD, tests/data/rtklib-test-rinex)
# to a UBX stream, runs it through the Cortex-M7 firmware under QEMU mps2-an500 and
# through the host replay (same hal/app code), and compares the lines epoch by epoch:
# same times and statuses, and x, y, z (read back from the IEEE-754 bits each line
# carries, hal/app/position_line.hpp) within 1e-6 m. Not bit-identity: newlib's libm
# (fdlibm) and glibc's sin/cos/atan2/exp differ in the last bits, which moves the
# positions by about 1e-7 m; the script reports how many coordinates are bit-identical.
#   tests/tools/firmware_check.sh <host-build> <m7-build> [geonet|hk-tst-2019]
# geonet (default): bundled GEONET 0759 sample, GPS, 120 epochs.
# hk-tst-2019: shared-data Hong Kong drive (u-blox M8T, GPS + BeiDou, 1760 epochs).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
HOST=${1:-$ROOT/build}
M7=${2:-$ROOT/build/_m7}
CASE=${3:-geonet}
QEMU_TIMEOUT_S=${SKYRAY_QEMU_TIMEOUT_S:-120}
case "$CASE" in
  geonet)
    D=$ROOT/tests/data/rtklib-test-rinex
    INPUTS=("$D/07590920.05o" "$D/07590920.05n"); SYSTEMS=G; EPOCHS=120 ;;
  hk-tst-2019)
    D=${SKYRAY_SHARED_DATA:-$ROOT/../shared/data}/hk-tst-2019-m8t-drive
    INPUTS=("$D/COM3_190428_124409.obs" "$D/hksc1180.19n" "$D/hksc1180.19b"); SYSTEMS=GC; EPOCHS=1760 ;;
  *) echo "firmware_check: unknown case $CASE (geonet|hk-tst-2019)" >&2; exit 2 ;;
esac
for f in "${INPUTS[@]}"; do
  [ -e "$f" ] || { echo "firmware_check: $f is missing" >&2; exit 1; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for f in "$HOST/rinex_to_ubx" "$HOST/ubx_replay" "$M7/skyray_fw.elf"; do
  [ -e "$f" ] || { echo "firmware_check: $f is missing (build it first)" >&2; exit 1; }
done
"$HOST/rinex_to_ubx" "${INPUTS[@]}" --systems "$SYSTEMS" --epochs "$EPOCHS" --out "$TMP/stream.ubx"
"$HOST/ubx_replay" "$TMP/stream.ubx" --systems "$SYSTEMS" > "$TMP/host.txt"
rc=0
start=$(date +%s.%N)
timeout "$QEMU_TIMEOUT_S" qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native,arg=skyray_fw,arg="$TMP/stream.ubx",arg=--systems,arg="$SYSTEMS" \
  -kernel "$M7/skyray_fw.elf" < /dev/null > "$TMP/fw_raw.txt" 2>&1 || rc=$?
end=$(date +%s.%N)
if [ "$rc" -ne 0 ]; then
  echo "firmware_check: firmware exited with $rc (124 = QEMU timeout after ${QEMU_TIMEOUT_S}s)" >&2
  tail -5 "$TMP/fw_raw.txt" >&2
  exit 1
fi
grep -v '^#' "$TMP/fw_raw.txt" > "$TMP/fw.txt" || true
python3 - "$TMP/host.txt" "$TMP/fw.txt" "$EPOCHS" "$CASE" <<'PY'
import struct, sys
host = [l.rstrip("\n").split(",") for l in open(sys.argv[1])]
fw = [l.rstrip("\n").split(",") for l in open(sys.argv[2])]
epochs = int(sys.argv[3])
def val(hexbits):
    return struct.unpack(">d", bytes.fromhex(hexbits))[0]
def bits(hexbits):
    return struct.unpack(">q", bytes.fromhex(hexbits))[0]
if len(host) != len(fw) or len(host) < epochs:
    sys.exit(f"firmware_check: {len(fw)} firmware lines vs {len(host)} host lines for {epochs} epochs")
worst_m, worst_ulp, same, coords, solved = 0.0, 0, 0, 0, 0
for h, f in zip(host, fw):
    if h[0] != f[0] or h[4] != f[4]:
        sys.exit(f"firmware_check: epoch/status differ: host {h[0]} {h[4]} firmware {f[0]} {f[4]}")
    solved += h[4] == "ok"
    for k in (5, 6, 7):
        coords += 1
        d = abs(val(h[k]) - val(f[k]))
        worst_m = max(worst_m, d)
        worst_ulp = max(worst_ulp, abs(bits(h[k]) - bits(f[k])))
        same += h[k] == f[k]
if worst_m > 1e-6:
    sys.exit(f"firmware_check: positions differ by {worst_m:.3e} m (> 1e-6 m)")
if solved == 0:
    sys.exit("firmware_check: no solved epoch")
print(f"firmware_check ({sys.argv[4]}): {len(host)} epoch lines ({solved} solved): Cortex-M7 firmware == host replay within "
      f"1e-6 m (worst {worst_m:.2e} m, {worst_ulp} ulp); {same}/{coords} coordinates bit-identical; "
      f"times and statuses identical")
PY
grep '^#' "$TMP/fw_raw.txt" || true
printf 'firmware_check: QEMU run %.2f s\n' "$(awk "BEGIN{print $end - $start}")"
