#!/usr/bin/env bash
# LiDAR-aided firmware vs host: a 10 s simulated VLP-16 drive (tests/tools/sim_streams.sh)
# streamed as UBX + Velodyne pcap + Xsens MTData2 + odometry records through the
# Cortex-M7 firmware (skyray_fw --pipeline, the build's configuration, normally
# vlp16-small) under QEMU mps2-an500, and through pipeline_replay on the host with
# the firmware's capacities (read from skyray_fw --config). Requires, per epoch and
# method, identical times and statuses, identical classification counts, and
# x, y, z within 1e-6 m (read back from the IEEE bits). Not bit-identity, for the
# libm reason of firmware_check.sh (newlib vs glibc sin/cos/atan2 last bits).
#   tests/tools/firmware_pipeline_check.sh <host-build> <m7-build>
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
HOST=${1:-$ROOT/build}
M7=${2:-$ROOT/build/_m7}
QEMU_TIMEOUT_S=${SKYRAY_QEMU_TIMEOUT_S:-900}
for f in "$HOST/pipeline_replay" "$M7/skyray_fw.elf"; do
  [ -e "$f" ] || { echo "firmware_pipeline_check: $f is missing (build it first)" >&2; exit 1; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
read -r -a S <<< "$("$ROOT/tests/tools/sim_streams.sh" "$HOST" "$TMP")"
qemu() {
  local args="enable=on,target=native,arg=skyray_fw" a
  for a in "$@"; do args="$args,arg=$a"; done
  timeout "$QEMU_TIMEOUT_S" qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
    -semihosting-config "$args" -kernel "$M7/skyray_fw.elf" < /dev/null
}
# config <name> lidar <model> capacity F:P:S:B:V frame-points N max-obs M
read -r _ CONFIG _ MODEL _ CAPACITY _ FRAME_POINTS _ MAX_OBS <<< "$(qemu --config)"
"$HOST/pipeline_replay" "${S[@]}" --model "$MODEL" --capacity "$CAPACITY" --frame-points "$FRAME_POINTS" \
  --chunk 333 > "$TMP/host.txt" 2> "$TMP/host.log"
rc=0
start=$(date +%s.%N)
qemu --pipeline "${S[@]}" > "$TMP/fw_raw.txt" 2>&1 || rc=$?
end=$(date +%s.%N)
if [ "$rc" -ne 0 ]; then
  echo "firmware_pipeline_check: firmware exited with $rc (124 = QEMU timeout after ${QEMU_TIMEOUT_S}s)" >&2
  tail -5 "$TMP/fw_raw.txt" >&2
  exit 1
fi
grep -v '^#' "$TMP/fw_raw.txt" > "$TMP/fw.txt" || true
python3 - "$TMP/host.txt" "$TMP/fw.txt" "$CONFIG" <<'PY'
import struct, sys
host = [l.rstrip("\n").split(",") for l in open(sys.argv[1])]
fw = [l.rstrip("\n").split(",") for l in open(sys.argv[2])]
def val(h): return struct.unpack(">d", bytes.fromhex(h))[0]
def bits(h): return struct.unpack(">q", bytes.fromhex(h))[0]
if len(host) != len(fw) or len(host) < 5 * 8:
    sys.exit(f"firmware_pipeline_check: {len(fw)} firmware lines vs {len(host)} host lines")
worst, worst_ulp, same, coords, solved, epochs = 0.0, 0, 0, 0, 0, 0
for h, f in zip(host, fw):
    if h[0] == "classes":
        epochs += 1
        if h != f:
            sys.exit(f"firmware_pipeline_check: classification differs: host {h} firmware {f}")
        continue
    if h[:2] != f[:2] or h[5] != f[5]:
        sys.exit(f"firmware_pipeline_check: method/epoch/status differ: host {h[:2] + h[5:6]} firmware {f[:2] + f[5:6]}")
    solved += h[5] == "ok"
    for k in (6, 7, 8):
        coords += 1
        worst = max(worst, abs(val(h[k]) - val(f[k])))
        worst_ulp = max(worst_ulp, abs(bits(h[k]) - bits(f[k])))
        same += h[k] == f[k]
if worst > 1e-6:
    sys.exit(f"firmware_pipeline_check: positions differ by {worst:.3e} m (> 1e-6 m)")
if solved == 0:
    sys.exit("firmware_pipeline_check: no solved epoch")
print(f"firmware_pipeline_check ({sys.argv[3]}): {epochs} epochs x 4 methods ({solved} method-epochs solved): "
      f"Cortex-M7 firmware == host pipeline_replay within 1e-6 m (worst {worst:.2e} m, {worst_ulp} ulp); "
      f"{same}/{coords} coordinates bit-identical; times, statuses and NLOS counts identical")
PY
grep '^#' "$TMP/fw_raw.txt" || true
printf 'firmware_pipeline_check: QEMU run %.1f s\n' "$(awk "BEGIN{print $end - $start}")"
