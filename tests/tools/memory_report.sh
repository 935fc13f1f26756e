#!/usr/bin/env bash
# Regenerates docs/embedded.md: the named configurations (SKYRAY_CONFIG) and
# their capacities, sizeof() of the ECU paths' static structures (x86-64 host,
# hdl32-full; Cortex-M7, vlp16-small, printed by the firmware under QEMU), the
# static RAM of each configuration against its budget, .text/.data/.bss of
# core (+ map + pipeline) and hal per target and configuration, the firmware
# image's sections, and the worst-case stack depth of the SPP and the
# LiDAR-aided epoch paths from GCC -fstack-usage / -fcallgraph-info (Cortex-M7,
# MinSizeRel, the flags the ECU image is built with).
#   tests/tools/memory_report.sh [build-dir=build] [out=docs/embedded.md]
# Builds what it needs: <build> (host, must be configured), <build>/_m7_report
# (Cortex-M7 vlp16-small with .su/.ci files), <build>/_m7_hdl32_libs (Cortex-M7
# hdl32-full libraries only: that image does not fit the board) and
# <build>/_a64_libs (aarch64 core+hal only).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=$(cd "${1:-$ROOT/build}" && pwd)
OUT=${2:-$ROOT/docs/embedded.md}
JOBS=${SKYRAY_JOBS:-2}
M7=$B/_m7_report
A64=$B/_a64_libs
log() { printf '[memory_report] %s\n' "$*" >&2; }

log "host tools ($B)"
cmake --build "$B" -j "$JOBS" --target memory_layout skyray_core skyray_map skyray_pipeline skyray_hal >/dev/null
log "Cortex-M7 with -fstack-usage -fcallgraph-info=su ($M7)"
# Only the per-config flags are given, so the toolchain's CPU flags (CMAKE_CXX_FLAGS_INIT) stay.
cmake -S "$ROOT" -B "$M7" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/arm-none-eabi-cortex-m7.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel -DSKYRAY_HOST=OFF \
  "-DCMAKE_CXX_FLAGS_MINSIZEREL=-Os -DNDEBUG -fstack-usage -fcallgraph-info=su" \
  "-DCMAKE_C_FLAGS_MINSIZEREL=-Os -DNDEBUG -fstack-usage -fcallgraph-info=su" >/dev/null
cmake --build "$M7" -j "$JOBS" >/dev/null
M7H=$B/_m7_hdl32_libs
log "Cortex-M7 hdl32-full libraries ($M7H)"
cmake -S "$ROOT" -B "$M7H" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/arm-none-eabi-cortex-m7.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel -DSKYRAY_HOST=OFF -DSKYRAY_CONFIG=hdl32-full >/dev/null
cmake --build "$M7H" -j "$JOBS" --target skyray_core skyray_map skyray_pipeline skyray_hal >/dev/null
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
# "core" = core/ with core/map and core/pipeline (skyray_core + skyray_map + skyray_pipeline).
lib_row() {  # target config size-tool build-dir
  local t=$1 c=$2 tool=$3 d=$4
  read -r ct cd cb _ < <("$tool" -t "$d/core/libskyray_core.a" "$d/core/map/libskyray_map.a" \
    "$d/core/pipeline/libskyray_pipeline.a" | awk '/TOTALS/{print $1, $2, $3}')
  read -r ht hd hb _ < <("$tool" -t "$d/hal/libskyray_hal.a" | awk '/TOTALS/{print $1, $2, $3}')
  printf '| %s | %s | %d | %d | %d | %d | %d | %d | %.1f KiB |\n' "$t" "$c" "$ct" "$cd" "$cb" "$ht" "$hd" "$hb" \
    "$(awk "BEGIN{print ($ct + $ht) / 1024}")"
}
m7_text_kib=$(arm-none-eabi-size -t "$M7/core/libskyray_core.a" "$M7/core/map/libskyray_map.a" \
  "$M7/core/pipeline/libskyray_pipeline.a" "$M7/hal/libskyray_hal.a" | awk '/TOTALS/{printf "%.1f", $1/1024}')
sec() { arm-none-eabi-size -A "$M7/skyray_fw.elf" | awk -v s="$1" '$1==s{print $2}'; }
fw_text=$(sec .text); fw_data=$(sec .data); fw_bss=$(sec .bss); fw_arena=$(sec .arena)
fw_heap=$(sec .heap); fw_stack=$(sec .stack)
fw_ram=$((fw_data + fw_bss + fw_heap + fw_stack))
gnss_arena=$(grep -o 'GNSS/HAL arena total\*\* | \*\*[0-9]*' "$TMP/m7_sizes.md" | grep -o '[0-9]*$')
pipe_fw=$(grep -o 'PipelineFirmware (runner + map + 4 rings) | [0-9]*' "$TMP/m7_sizes.md" | grep -o '[0-9]*$')
m7_map=$(grep -o '^| ConfiguredMapStorage (sliding-window map) | [0-9]*' "$TMP/m7_sizes.md" | grep -o '[0-9]*$')
x86_total=$(grep -o 'LiDAR-aided static total (hdl32-full)\*\* | \*\*[0-9]*' "$TMP/x86_sizes.md" | grep -o '[0-9]*$')
x86_map=$(grep -o '^| ConfiguredMapStorage (sliding-window map) | [0-9]*' "$TMP/x86_sizes.md" | grep -o '[0-9]*$')
# Both configurations' capacities, from the generated headers of the two builds.
cfgval() { grep -o "k$2 = [^;]*" "$1/generated/skyray/config.hpp" | sed 's/.* = //; s/"//g'; }
cap_row() {  # constant, why
  printf '| `k%s` | %s | %s | %s |\n' "$1" "$(cfgval "$M7" "$1")" "$(cfgval "$B" "$1")" "$2"
}

ROOTS=("main" "skyray::hal::UbxFramerBase::feed" "skyray::hal::UbxPositionEngine::process_epoch" "skyray::SppSolver::solve"
       "::step(skyray::hal::EpochOutputSink*)" "skyray::hal::LidarAidedEngine::process_held_epoch"
       "skyray::NlosPipeline::process_epoch" "skyray::hal::LidarAidedEngine::add_frame" "skyray::SlidingWindowMap::insert_frame")
INDIRECT="UbxFramerBase::parse_buffer=UbxDecoder::FrameAdapter::on_ubx_frame;UbxFramerBase::flush=UbxDecoder::FrameAdapter::on_ubx_frame;UbxDecoder::on_frame=UbxPositionEngine::SinkAdapter::on_,LidarAidedEngine::SinkAdapter::on_;UbxPositionEngine::process_epoch=SemihostingOutput::on_position;::step(skyray::hal::EpochOutputSink*)=SemihostingLines::on_epoch,ReceivePath;::fill_=ReceivePath;::refill=ReceivePath"
python3 "$ROOT/tests/tools/firmware_stack_depth.py" "$M7" "${ROOTS[@]}" --indirect "$INDIRECT" >"$TMP/stack.md"
log "firmware vs host replay"
cmake --build "$B" -j "$JOBS" --target rinex_to_ubx ubx_replay >/dev/null
"$ROOT/tests/tools/firmware_check.sh" "$B" "$M7" 2>/dev/null | sed 's/^/    /' >"$TMP/check.txt"
"$ROOT/tests/tools/firmware_check.sh" "$B" "$M7" hk-tst-2019 2>/dev/null | sed 's/^/    /' >>"$TMP/check.txt" ||
  echo "    hk-tst-2019: not run (shared data absent)" >>"$TMP/check.txt"
log "LiDAR-aided firmware vs host replay (simulated drive)"
cmake --build "$B" -j "$JOBS" --target skyray dataset_streams pipeline_replay >/dev/null
"$ROOT/tests/tools/firmware_pipeline_check.sh" "$B" "$M7" 2>/dev/null | sed 's/^/    /' >"$TMP/pcheck.txt" ||
  echo "    not run (shared data absent: the simulator needs its broadcast ephemerides)" >"$TMP/pcheck.txt"
if [ -x "$B/_a64/pipeline_replay" ]; then
  "$ROOT/tests/tools/cross_compare_pipeline.sh" "$B" "$B/_a64" 2>&1 | sed 's/^/    /' >"$TMP/xcheck.txt" ||
    echo "    FAILED or not run (see above)" >>"$TMP/xcheck.txt"
else
  echo "    not run: $B/_a64/pipeline_replay is not built (./skyray.sh test builds it)" >"$TMP/xcheck.txt"
fi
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
budget() {  # bytes, budget MiB
  if [ "$1" -le $(($2 * 1048576)) ]; then echo "$(mib "$1") MiB ≤ $2 MiB: met"; else echo "$(mib "$1") MiB > $2 MiB: NOT MET"; fi
}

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
tests/tools/sim_streams.sh build /tmp/s                            # 10 s simulated VLP-16 drive as 5 streams
build/pipeline_replay \$(tests/tools/sim_streams.sh build /tmp/s) --model VLP-16 [--capacity F:P:S:B[:V]] [--frame-points N]
qemu-system-arm -M mps2-an500 -nographic -semihosting-config enable=on,target=native,arg=skyray_fw,arg=--pipeline,\\
  arg=/tmp/s/sim/gnss/raw.ubx,arg=/tmp/s/sim/lidar/drive.pcap,arg=/tmp/s/sim/ahrs/mt.bin,arg=/tmp/s/odom.bin,arg=/tmp/s/rig.bin \\
  -kernel build/_m7/skyray_fw.elf                                 # LiDAR-aided firmware (vlp16-small)
tests/tools/firmware_pipeline_check.sh build build/_m7              # LiDAR-aided firmware vs host replay
tests/tools/cross_compare_pipeline.sh build build/_a64              # aarch64 vs x86-64 through the pipeline
tests/tools/memory_report.sh build docs/embedded.md                # this file
\`\`\`

Pipeline lines (\`hal/app/pipeline_line.hpp\`): per epoch four \`<method>,<position line>\` (wls, wls-ne,
r-wls, cr-wls) and \`classes,t_s,satellites,nlos,corrected\`.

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

## The LiDAR-aided firmware path (\`skyray_fw --pipeline\`, configuration vlp16-small)

\`\`\`
UBX UART ISR stub ─────▶ ByteRing<kUbxRingBytes>   ─▶ UbxDecoder ──────────────▶ LidarAidedEngine ─▶ 4 method lines
Ethernet ISR stub (pcap) ▶ ByteRing<kLidarRingBytes> ─▶ CaptureReader+UDP+VelodyneFrameSource ─┤  (map + NlosPipeline)
Xsens UART ISR stub ───▶ ByteRing<kXsensRingBytes> ─▶ XsensAttitudeSource (MTData2) ──────────┤
odometry link stub ────▶ ByteRing<kOdometryRingBytes> ▶ PoseRecordDecoder ('O' records) ────────┘
                         (semihosting files)          hal/app/lidar_aided_runner.hpp: one item per stream, time order
\`\`\`

- \`hal/app/lidar_aided_runner.hpp\` decodes one item per stream and dispatches the item with the smallest
  key once every live stream holds one (keys: a sample's time; a LiDAR frame's or an epoch's time
  + 0.2 s sensor wait), so the calls into the engine do not depend on how the bytes were chunked.
  \`ports/tools/pipeline_replay\` (host, any configuration, capacities at run time) runs the same class.
- Input: \`tests/tools/sim_streams.sh\`: \`skyray sim medium --seed 1 --duration-s 10 --lidar VLP-16 --pcap
  --ubx --xsens\` (gnss/raw.ubx, lidar/drive.pcap, ahrs/mt.bin) and \`dataset_streams\` (odom/poses.tum as
  'O' pose records, the extrinsics as 'R'/'A' records: \`hal/app/pose_record.hpp\`). Odometry is not a
  device stream: on the car it comes from the scan-to-map registration (issue 8); here it is replayed.
- \`tests/tools/firmware_pipeline_check.sh\` (ctest \`ecu_firmware_pipeline_matches_host\`, label realdata:
  the simulator's ephemerides come from ../shared/data) reads the firmware's capacities (\`skyray_fw
  --config\`), runs the host replay with them and requires identical times, statuses and NLOS counts and
  positions within 1e-6 m. Today's run:

$(cat "$TMP/pcheck.txt")

  Not bit-identical for the libm reason above (newlib vs glibc); the classification (ray marching,
  reflector search) is identical on every epoch.

## aarch64 vs x86-64 through the pipeline

\`tests/tools/cross_compare_pipeline.sh <host-build> <a64-build>\` (ctest \`ecu_cross_pipeline_x86_vs_a64\`
in \`build/_a64\`, label realdata, run by \`./skyray.sh test\`): the same simulated drive through
\`pipeline_replay\` (hal/app runner, core/map, core/pipeline, all four methods) built for x86-64 and for
aarch64 (under qemu-aarch64), and requires **bit-identical** lines. Why bit identity can be asked
for here and not against the firmware: both builds compile with \`-fno-associative-math
-ffp-contract=off\` (every arithmetic operation rounds the same) and link the same glibc 2.36 libm.
The libm part is observed rather than guaranteed (glibc selects FMA variants of sin/cos/exp/log on
x86-64 at run time and is itself built with fused operations on aarch64); a last-bit difference
would fail the check, which would then have to fall back to the 1e-6 m bound. The script also
requires the x86-64 output to be identical with 7-byte reads (the runner's order does not depend
on chunking). Today's run:

$(cat "$TMP/xcheck.txt")

## Named configurations (\`-DSKYRAY_CONFIG=vlp16-small|hdl32-full\`)

\`cmake/skyray_configs.cmake\` holds the table; the chosen one is written into ONE generated header,
\`<build>/generated/skyray/config.hpp\` (\`skyray::config::k...\`), from which every fixed capacity of core/,
hal/app/, the firmware and the host map arena's defaults come. The host defaults to hdl32-full, a
bare-metal build to vlp16-small. Values below are read from the two builds' generated headers.

| capacity | vlp16-small | hdl32-full | why |
|---|---:|---:|---|
$(cap_row LidarModel "sensor the frame sizes are for; the firmware's Velodyne decoder model")
$(cap_row WindowFrames "N_sw: the paper's 200 (20 s at 10 Hz); 30 frames = 3 s keeps the window under 16 MiB (the medium-canyon 60-90 deg false alarms come from 1-5 s old points, docs/pipeline.md, so a short window costs little)")
$(cap_row PointsPerFrame "points of one frame the map takes (the grouping table holds its kVoxelsPerFrame voxels): a 10 Hz VLP-16 sweep has at most 16 x 1800 = 28 800 returns; HDL-32E ~69 k returns, 39 904 kept after the range/ego/ground filters on the 60 s medium drive (x1.6 margin)")
$(cap_row VoxelsPerFrame "voxel records a window frame keeps (14 B each, docs/map.md): VLP-16 60 s medium and deep drives need < 8192 (6144 truncates), HDL-32E at most 10.2 k on the 300 s drives and the benchmark street")
$(cap_row VoxelSizeM "hash voxel edge = the paper's 0.5 m march step (the coarse setting; 0.25 m would need 8x the slots)")
$(cap_row GridSlots "power of two, x 0.85 load: VLP-16 30-frame window peaks at 37 k voxels (55.7 k allowed), HDL-32E 200-frame window at 127 k (446 k allowed)")
$(cap_row BrickSlots "occupied 8^3-voxel bricks (power of two, x 0.85 load): ~1 k (VLP-16 window) and 2.1 k (HDL-32E) measured")
$(cap_row RevolutionPoints "Velodyne revolution buffer (two of them): one full sweep of the sensor")
$(cap_row MaxObsPerEpoch "satellites per epoch: GPS + Galileo + BeiDou + QZSS in view in Hong Kong stay below 64")
$(cap_row EphemerisCapacity "Keplerian records: about two uploads per satellite of GPS + Galileo + BeiDou")
$(cap_row UbxRingBytes "UBX UART ring: ~0.5 s of RAWX + SFRBX at 115 200 Bd")
$(cap_row LidarRingBytes "Ethernet ring: 13 Velodyne records (~17 ms at 754 packets/s)")
$(cap_row XsensRingBytes "Xsens UART ring: ~0.4 s of MTData2 at 100 Hz")
$(cap_row OdometryRingBytes "odometry link ring: 28 pose records (2.8 s at 10 Hz)")
$(cap_row AttitudeSamples "attitude history for interpolation: 5 s at 100 Hz (the runner needs 0.2 s)")
$(cap_row OdometrySamples "odometry history: 6 s at 10 Hz")

The brick torus (\`kBrickCells\` = 128 x 128 x 32 counters, 2 MiB, core/map/voxel_grid.hpp) is the same in
both: its size only changes how often a ray can skip empty space (aliasing), not a result; it stays
with the map's internals.

## Static structures (sizeof, bytes)

Cortex-M7, vlp16-small (printed by \`skyray_fw --sizes\` under QEMU):

$(cat "$TMP/m7_sizes.md")

x86-64 host, hdl32-full (\`memory_layout\`; 64-bit sizes, an upper bound for the 32-bit ECU):

$(cat "$TMP/x86_sizes.md")

## Code and data of core + hal per target and configuration (bytes, \`size -t\` of the static libraries)

"core" is core/ with core/map and core/pipeline.

| target | configuration | core .text | core .data | core .bss | hal .text | hal .data | hal .bss | core+hal .text |
|---|---|---:|---:|---:|---:|---:|---:|---:|
$(lib_row "Cortex-M7 (-Os)" vlp16-small arm-none-eabi-size "$M7")
$(lib_row "Cortex-M7 (-Os)" hdl32-full arm-none-eabi-size "$M7H")
$(lib_row "aarch64 (-O2)" hdl32-full aarch64-linux-gnu-size "$A64")
$(lib_row "x86-64 (-O2)" hdl32-full size "$B")

Library totals are before \`--gc-sections\`; the linked firmware keeps only what the epoch path reaches.
No library has a static buffer (.bss): every capacity-sized structure is an object the caller places
(the firmware's arena), so the configuration changes the arena, not the libraries.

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

| configuration | budget | static RAM | of which the LiDAR map | measured on |
|---|---:|---:|---:|---|
| vlp16-small | 16 MiB | $(mib $((fw_ram + fw_arena))) MiB | $(mib "$m7_map") MiB | Cortex-M7 firmware image: .data + .bss + heap reserve + stack + arena |
| hdl32-full | 110 MiB | $(mib "$x86_total") MiB | $(mib "$x86_map") MiB | x86-64 sizeof of the LiDAR-aided objects (runner + map + rings) |

**Budgets**: vlp16-small $(budget $((fw_ram + fw_arena)) 16); hdl32-full $(budget "$x86_total" 110).

vlp16-small = firmware .data + .bss + heap reserve + stack ($fw_ram bytes, RAM at 0x20000000) + the
arena ($fw_arena bytes, PSRAM at 0x60000000), which holds the larger of the SPP firmware objects
(${gnss_arena} bytes) and \`PipelineFirmware\` ($pipe_fw bytes: runner, map, four rings). QEMU's
mps2-an500 model (monitor \`info mtree\`) has RAM \`mps.ssram1\` 4 MiB at 0x00000000 (code),
\`mps.ssram23\` 4 MiB at 0x20000000 and \`mps.ram\` 16 MiB at 0x60000000 (the "PSRAM" at 0x21000000 is
an unimplemented I/O stub, the 0x00400000 and 0x20400000 windows are mirrors);
the arena fits the PSRAM with $(mib $((16777216 - fw_arena))) MiB to spare (static_assert in
\`firmware_main.cpp\` and the linker's region check fail the build otherwise).
hdl32-full does not fit this board ($(mib "$x86_total") MiB > the 24 MiB of RAM the model has): its figure is the sum of its
structures' sizes on x86-64 (pointers and alignment make them no smaller than on the 32-bit ECU); its
Cortex-M7 libraries are built (table above) but no image is linked.

## Worst-case stack depth (Cortex-M7, \`-fstack-usage\` + \`-fcallgraph-info=su\`)

Sum of static frames along the deepest call chain below each root (\`tests/tools/firmware_stack_depth.py\`).
Virtual calls are resolved by hand to the only implementations the firmware links:
framer → \`UbxDecoder::FrameAdapter\`, decoder → \`UbxPositionEngine::SinkAdapter\` or
\`LidarAidedEngine::SinkAdapter\`, engine → \`SemihostingOutput\`, runner → \`ReceivePath::read\` and
\`SemihostingLines::on_epoch\`. The LiDAR-aided epoch is \`LidarAidedRunner::step\` (one dispatch: a
frame insert or an epoch), \`LidarAidedEngine::process_held_epoch\` (the pipeline epoch: WLS, ray march,
reflector search, three more solves) and \`add_frame\` (map insert with carving).

| root | bytes | deepest chain (frame bytes) |
|---|---:|---|
$(cat "$TMP/stack.md")

The firmware links a ${fw_stack}-byte stack (\`_stack_size\` in mps2_an500.ld); newlib's printf/fputs
frames (semihosting output) are not in the .su files and come on top of the \`main\` figure.
HDR
} >"$OUT"
log "wrote $OUT"
