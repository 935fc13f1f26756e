#!/usr/bin/env bash
# Regenerates docs/embedded.md: sizeof() of the ECU path's static structures
# (x86-64 host and Cortex-M7, the latter printed by the firmware under QEMU),
# .text/.data/.bss of core+hal per target, the firmware image's sections, and
# the worst-case stack depth of the epoch path from GCC -fstack-usage /
# -fcallgraph-info (Cortex-M7, MinSizeRel, the flags the ECU image is built with).
#   tests/tools/memory_report.sh [build-dir=build] [out=docs/embedded.md]
# Builds what it needs: <build> (host, must be configured), <build>/_m7_report
# (Cortex-M7 with .su/.ci files) and <build>/_a64_libs (aarch64 core+hal only).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=$(cd "${1:-$ROOT/build}" && pwd)
OUT=${2:-$ROOT/docs/embedded.md}
JOBS=${SKYRAY_JOBS:-2}
M7=$B/_m7_report
A64=$B/_a64_libs
log() { printf '[memory_report] %s\n' "$*" >&2; }

log "host tools ($B)"
cmake --build "$B" -j "$JOBS" --target memory_layout skyray_core skyray_hal >/dev/null
log "Cortex-M7 with -fstack-usage -fcallgraph-info=su ($M7)"
# Only the per-config flags are given, so the toolchain's CPU flags (CMAKE_CXX_FLAGS_INIT) stay.
cmake -S "$ROOT" -B "$M7" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/arm-none-eabi-cortex-m7.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel -DSKYRAY_HOST=OFF \
  "-DCMAKE_CXX_FLAGS_MINSIZEREL=-Os -DNDEBUG -fstack-usage -fcallgraph-info=su" \
  "-DCMAKE_C_FLAGS_MINSIZEREL=-Os -DNDEBUG -fstack-usage -fcallgraph-info=su" >/dev/null
cmake --build "$M7" -j "$JOBS" >/dev/null
log "aarch64 core+hal ($A64)"
cmake -S "$ROOT" -B "$A64" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/aarch64-linux-gnu.cmake" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKYRAY_HOST=OFF >/dev/null
cmake --build "$A64" -j "$JOBS" >/dev/null

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
log "firmware --sizes under QEMU"
timeout 60 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native,arg=skyray_fw,arg=--sizes -kernel "$M7/skyray_fw.elf" \
  </dev/null >"$TMP/m7_sizes.md"
"$B/memory_layout" >"$TMP/x86_sizes.md"

# size -t prints per-object rows and a (TOTALS) row: text data bss dec hex.
lib_row() {  # target size-tool core.a hal.a
  local t=$1 tool=$2 core=$3 hal=$4
  read -r ct cd cb _ < <("$tool" -t "$core" | awk '/TOTALS/{print $1, $2, $3}')
  read -r ht hd hb _ < <("$tool" -t "$hal" | awk '/TOTALS/{print $1, $2, $3}')
  printf '| %s | %d | %d | %d | %d | %d | %d | %.1f KiB |\n' "$t" "$ct" "$cd" "$cb" "$ht" "$hd" "$hb" \
    "$(awk "BEGIN{print ($ct + $ht) / 1024}")"
}
m7_text_kib=$(arm-none-eabi-size -t "$M7/core/libskyray_core.a" "$M7/hal/libskyray_hal.a" | awk '/TOTALS/{printf "%.1f", $1/1024}')
sec() { arm-none-eabi-size -A "$M7/skyray_fw.elf" | awk -v s="$1" '$1==s{print $2}'; }
fw_text=$(sec .text); fw_data=$(sec .data); fw_bss=$(sec .bss); fw_arena=$(sec .arena)
fw_heap=$(sec .heap); fw_stack=$(sec .stack)
fw_ram=$((fw_data + fw_bss + fw_heap + fw_stack))
gnss_arena=$(grep -o 'GNSS/HAL arena total\*\* | \*\*[0-9]*' "$TMP/m7_sizes.md" | grep -o '[0-9]*$')

ROOTS=("main" "skyray::hal::UbxFramerBase::feed" "skyray::hal::UbxPositionEngine::process_epoch" "skyray::SppSolver::solve")
INDIRECT="UbxFramerBase::parse_buffer=UbxDecoder::FrameAdapter::on_ubx_frame;UbxFramerBase::flush=UbxDecoder::FrameAdapter::on_ubx_frame;UbxDecoder::on_frame=UbxPositionEngine::SinkAdapter::on_;UbxPositionEngine::process_epoch=SemihostingOutput::on_position"
python3 "$ROOT/tests/tools/firmware_stack_depth.py" "$M7" "${ROOTS[@]}" --indirect "$INDIRECT" >"$TMP/stack.md"
log "firmware vs host replay"
cmake --build "$B" -j "$JOBS" --target rinex_to_ubx ubx_replay >/dev/null
"$ROOT/tests/tools/firmware_check.sh" "$B" "$M7" 2>/dev/null | sed 's/^/    /' >"$TMP/check.txt"
"$ROOT/tests/tools/firmware_check.sh" "$B" "$M7" hk-tst-2019 2>/dev/null | sed 's/^/    /' >>"$TMP/check.txt" ||
  echo "    hk-tst-2019: not run (shared data absent)" >>"$TMP/check.txt"
log "engine vs rnx2rtkp (ecu_engine_realdata_test)"
cmake --build "$B" -j "$JOBS" --target ecu_engine_realdata_test >/dev/null
rtk=$("$B/tests/unit/ecu/ecu_engine_realdata_test" 2>/dev/null | grep -o 'worst 3D difference.*' | paste -sd ';' - | sed 's/;/; /g')
[ -n "$rtk" ] || rtk="not run (shared data absent)"
# The host RINEX path (skyray spp) on the same GEONET files, against the same rnx2rtkp solution.
SHARED=${SKYRAY_SHARED_DATA:-$ROOT/../shared/data}
host_rtk="not run (shared data absent)"
if [ -f "$SHARED/rtklib-test-rinex/rtklib_spp_07590920.pos" ]; then
  cmake --build "$B" -j "$JOBS" --target skyray >/dev/null
  "$B/skyray" spp "$ROOT/tests/data/rtklib-test-rinex/07590920.05o" "$ROOT/tests/data/rtklib-test-rinex/07590920.05n" \
    --out "$TMP/spp.csv" --ecef "$TMP/spp_ecef.csv" 2>/dev/null
  host_rtk=$(python3 - "$TMP/spp_ecef.csv" "$SHARED/rtklib-test-rinex/rtklib_spp_07590920.pos" <<'PY'
import math, sys
ref = {}
for l in open(sys.argv[2]):
    if not l.startswith("%"):
        f = l.split()
        ref[int(f[0]) * 604800 + round(float(f[1]))] = tuple(map(float, f[2:5]))
d = [math.dist(ref[round(float(f[0]))], tuple(map(float, f[1:4])))
     for f in (l.strip().split(",") for l in list(open(sys.argv[1]))[1:]) if f[4] == "ok" and round(float(f[0])) in ref]
print(f"{max(d) * 1000:.2f} mm worst over {len(d)} epochs")
PY
)
fi
log "libm probe (newlib vs glibc)"
"$ROOT/tests/tools/firmware_libm_probe.sh" >"$TMP/libm.md"
mib() { awk "BEGIN{printf \"%.3f\", $1 / 1048576}"; }

{
  cat <<HDR
# ECU embedded figures

Generated by \`tests/tools/memory_report.sh\` on $(date -u +%Y-%m-%d) from commit
\`$(git -C "$ROOT" rev-parse --short HEAD)\`; do not edit by hand, re-run the script.
Compilers: host $(c++ --version | head -1); Cortex-M7 $(arm-none-eabi-g++ --version | head -1)
(MinSizeRel \`-Os\`, \`-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb\`, newlib-nano);
aarch64 $(aarch64-linux-gnu-g++ --version | head -1) (RelWithDebInfo \`-O2\`).

## How to run

\`\`\`
cmake --build build --target rinex_to_ubx ubx_replay            # host tools (ports/tools)
build/rinex_to_ubx tests/data/rtklib-test-rinex/07590920.05o tests/data/rtklib-test-rinex/07590920.05n \\
  --epochs 20 --out build/geonet20.ubx                            # RINEX -> SFRBX + RAWX stream
build/ubx_replay build/geonet20.ubx [--systems GC] [--chunk N]    # host replay, one line per epoch
qemu-system-arm -M mps2-an500 -nographic -semihosting-config \\
  enable=on,target=native,arg=skyray_fw,arg=build/geonet20.ubx -kernel build/_m7/skyray_fw.elf
tests/tools/firmware_check.sh build build/_m7 [geonet|hk-tst-2019] # firmware vs host
tests/tools/memory_report.sh build docs/embedded.md                # this file
\`\`\`

Line format (\`hal/app/position_line.hpp\`): \`t_s,x_m,y_m,z_m,status,xbits,ybits,zbits\` with t in GPST
seconds since 1980-01-06, ECEF metres to 0.1 mm, then the IEEE-754 bits of x, y, z in hex.
Semihosting arguments cannot contain commas (QEMU's option syntax): write \`--systems GC\`.

## The firmware path

\`\`\`
UART RX ISR stub ──push──▶ ByteRing<8192> (SPSC) ──pop──▶ UbxDecoder ──▶ UbxPositionEngine ──▶ position line
(semihosting file chunks)   hal/app/byte_ring.hpp        hal/ubx          hal/app            hal/app/position_line
\`\`\`

- \`ports/baremetal/firmware_main.cpp\` (QEMU mps2-an500) and \`ports/tools/ubx_replay\` (host) run the same
  \`hal/app\` code and print the same line, formatted with integer arithmetic (no printf) and ending in the
  IEEE-754 bits of x, y, z.
- \`tests/tools/firmware_check.sh <host-build> <m7-build>\` (ctest \`ecu_firmware_matches_host\`, which
  builds \`<build>/_m7\` in the fixture \`ecu_firmware_build\`) converts the bundled GEONET sample with
  \`rinex_to_ubx\` (120 epochs; \`ecu_firmware_matches_host_hk\`, label realdata: the Hong Kong M8T drive,
  GPS + BeiDou, 1760 epochs), runs both, and requires identical epoch times and statuses and positions
  within 1e-6 m (read back from the printed IEEE bits). Today's run:

$(cat "$TMP/check.txt")

  **Not bit-identical**: the firmware's libm (newlib) and the host's (glibc) round some
  trigonometric results differently in the last bit (\`tests/tools/firmware_libm_probe.sh\`, same
  200 arguments on both, same \`-ffp-contract=off\`), which moves positions by ~1e-7 m. Bit identity
  would need one implementation of these functions in core/ used by both builds.

$(sed 's/^/  /' "$TMP/libm.md")
- \`ecu_engine_realdata_test\`: the UBX path against RTKLIB rnx2rtkp on the same files (GEONET bound 3 mm,
  Hong Kong bound 1 mm): $rtk.
  On GEONET the host RINEX path (\`skyray spp\`) agrees with rnx2rtkp to $host_rtk; the UBX path adds the broadcast-resolution
  round trip: the RINEX 2 header's Klobuchar coefficients are printed with 4 digits and are not on
  the ICD grid (alpha0 = 12.004 LSB is sent as 12), and the ephemerides come back as the exact
  broadcast values while rnx2rtkp uses RINEX's 12-digit prints (M0 = 2.47111681993 rad is 1e-11 rad,
  0.3 mm along-track, away from the broadcast value).

## Static structures (sizeof, bytes)

Cortex-M7 (printed by \`skyray_fw --sizes\` under QEMU):

$(cat "$TMP/m7_sizes.md")

x86-64 host (\`memory_layout\`):

$(cat "$TMP/x86_sizes.md")

## Code and data of core + hal per target (bytes, \`size -t\` of the static libraries)

| target | core .text | core .data | core .bss | hal .text | hal .data | hal .bss | core+hal .text |
|---|---:|---:|---:|---:|---:|---:|---:|
$(lib_row "Cortex-M7 (-Os)" arm-none-eabi-size "$M7/core/libskyray_core.a" "$M7/hal/libskyray_hal.a")
$(lib_row "aarch64 (-O2)" aarch64-linux-gnu-size "$A64/core/libskyray_core.a" "$A64/hal/libskyray_hal.a")
$(lib_row "x86-64 (-O2)" size "$B/core/libskyray_core.a" "$B/hal/libskyray_hal.a")

Library totals are before \`--gc-sections\`; the linked firmware keeps only what the epoch path reaches.

**Budget: \`.text\` of core+hal on Cortex-M7 ≤ 512 KiB — measured ${m7_text_kib} KiB.**

## Firmware image \`skyray_fw.elf\` (Cortex-M7, after --gc-sections, incl. newlib-nano)

| section | bytes | region |
|---|---:|---|
| .text (code + rodata) | $fw_text | CODE 4 MiB @ 0x00000000 |
| .data | $fw_data | RAM 4 MiB @ 0x20000000 |
| .bss | $fw_bss | RAM |
| .heap (newlib reserve, unused by skyray) | $fw_heap | RAM |
| .stack | $fw_stack | RAM |
| .arena (static arena, section .skyray_arena) | $fw_arena | PSRAM 16 MiB @ 0x60000000 |

## Static RAM per configuration

| configuration | budget | GNSS/HAL (measured) | LiDAR map | total |
|---|---:|---:|---:|---:|
| vlp16-small | 16 MiB | $(mib $((fw_ram + fw_arena))) MiB | _reserved: map branch_ | _pending_ |
| hdl32-full | 110 MiB | $(mib $((fw_ram + fw_arena))) MiB | _reserved: map branch_ | _pending_ |

GNSS/HAL = firmware .data + .bss + heap reserve + stack + arena ($fw_ram + $fw_arena bytes; the arena's
GNSS objects alone are ${gnss_arena} bytes). The map's capacities are being written on another branch:
the firmware reserves \`SKYRAY_FW_MAP_ARENA_BYTES\` (0 today) in the same arena, and the static_assert in
\`firmware_main.cpp\` fails the build if the arena outgrows the 16 MiB PSRAM of the QEMU board.
The hdl32-full budget (110 MiB) does not fit this board's PSRAM: that configuration needs the real ECU's RAM map.

## Worst-case stack depth (Cortex-M7, \`-fstack-usage\` + \`-fcallgraph-info=su\`)

Sum of static frames along the deepest call chain below each root (\`tests/tools/firmware_stack_depth.py\`).
Virtual calls are resolved by hand to the only implementations the firmware links:
framer → \`UbxDecoder::FrameAdapter\`, decoder → \`UbxPositionEngine::SinkAdapter\`,
engine → \`SemihostingOutput\`.

| root | bytes | deepest chain (frame bytes) |
|---|---:|---|
$(cat "$TMP/stack.md")

The firmware links a ${fw_stack}-byte stack (\`_stack_size\` in mps2_an500.ld); newlib's printf/fputs
frames (semihosting output) are not in the .su files and come on top of the \`main\` figure.
HDR
} >"$OUT"
log "wrote $OUT"
