#!/usr/bin/env bash
# skyray: one entry point for set-up, build, demo, tests and benchmarks.
#   ./skyray.sh demo    install what is missing, build, run the main job on bundled data
#   ./skyray.sh test    install what is missing, build, run every test (unit, real data,
#                       ASan+UBSan build, fuzzers for a bounded time)
#   ./skyray.sh build   build only (into build/)
#   ./skyray.sh bench   build and run the benchmarks (build/bench/summary.json)
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
JOBS=${SKYRAY_JOBS:-$(nproc)}
FUZZ_SECONDS=${SKYRAY_FUZZ_SECONDS:-20}
export SKYRAY_SHARED_DATA=${SKYRAY_SHARED_DATA:-$ROOT/../shared/data}

# Debian packages the project needs (build, tests, reference tools, cross targets).
PACKAGES=(cmake ninja-build g++ pkg-config libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
          libccd-dev libyaml-cpp-dev libnanoflann-dev clang libclang-rt-14-dev rtklib librtklib-dev python3
          g++-aarch64-linux-gnu qemu-user gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi
          qemu-system-arm)

log() { printf '\033[1m[skyray]\033[0m %s\n' "$*" >&2; }

install_deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if ((${#missing[@]})); then
    log "installing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

configure_build() {  # dir, extra cmake args...
  local dir=$1; shift
  cmake -S "$ROOT" -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -j "$JOBS"
}

# Debug info as line tables only (-g1): backtraces, gdb's `bt` and the sanitizers' reports
# keep function, file and line, and the generated code is the same as with -g; a test TU
# compiles about a quarter faster and its object is ~5x smaller (test_map_scenes.cpp:
# 18.9 -> 14.3 s, 6.4 -> 1.2 MB), which is most of what the test command spends.
G1_RELWITHDEBINFO=("-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")

build() { configure_build build -DCMAKE_BUILD_TYPE=RelWithDebInfo "${G1_RELWITHDEBINFO[@]}"; }

shared_data_check() {
  if [ ! -d "$SKYRAY_SHARED_DATA" ]; then
    log "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!"
    log "!! shared data folder $SKYRAY_SHARED_DATA is absent: these REAL-DATA tests"
    log "!! (label 'realdata') DID NOT RUN, nor the aarch64/x86-64 position comparison:"
    ctest --test-dir build -N -L realdata 2>/dev/null | grep -E '^ *Test +#' | sed 's/^ */[skyray] !!   /' >&2 || true
    log "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!"
    if [ "${CI:-}" = "true" ]; then log "CI=true and no shared data: failing"; exit 1; fi
    return 1
  fi
  return 0
}

run_tests() {
  install_deps
  build
  local have_data=1
  shared_data_check || have_data=0
  log "unit + real-data tests (build/)"
  if ((have_data)); then
    ctest --test-dir build --output-on-failure -j "$JOBS"
  else
    ctest --test-dir build --output-on-failure -j "$JOBS" -LE realdata
  fi
  # The simulated end-to-end drive (600 LiDAR frames) and the fault drives (9 runs of 200
  # frames) take minutes under ASan Debug; they run in the normal build above, their parts
  # (sim, map, pipeline unit tests) run here. So do the raw-stream drives (StreamsE2e, ~4 min
  # each under ASan as each simulates its own drive): their decoders run here in the hal unit
  # tests and the fuzzers below.
  log "sanitizer build (ASan+UBSan) of the tests (build/_asan)"
  # Debug (asserts on) at -O1, as the ASan docs advise: at -O0 the Eigen-heavy registration
  # and simulation tests ran 5-6 min each and the stage took 27 min of test time on 2 cores,
  # which put the whole command at 78 min against CI's 90. GCC 12 with the sanitizers at -O1
  # warns "may be used uninitialized" inside libstdc++'s <regex> (std::function moves in
  # _NFA::_M_insert_*; a known false positive of sanitizer builds), so that one warning is
  # not an error here; the normal build above keeps every warning an error.
  configure_build build/_asan -DCMAKE_BUILD_TYPE=Debug -DSKYRAY_SANITIZE=ON -DSKYRAY_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1 -Wno-error=maybe-uninitialized" "-DCMAKE_C_FLAGS_DEBUG=-O1 -g1"
  if ((have_data)); then
    ASAN_OPTIONS=detect_leaks=1 ctest --test-dir build/_asan --output-on-failure -j "$JOBS" -LE slow -E 'ecu_firmware|PipelineSimE2e|PipelineFaults|StreamsE2e|RegistrationSimE2e'
  else
    ASAN_OPTIONS=detect_leaks=1 ctest --test-dir build/_asan --output-on-failure -j "$JOBS" -LE 'slow|realdata' -E 'ecu_firmware|PipelineSimE2e|PipelineFaults|StreamsE2e|RegistrationSimE2e'
  fi
  log "ECU targets: Cortex-M7 bare metal (build/_m7) and aarch64 Linux (build/_a64, tests under qemu-aarch64)"
  configure_build build/_m7 -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/arm-none-eabi-cortex-m7.cmake" \
    -DCMAKE_BUILD_TYPE=MinSizeRel -DSKYRAY_HOST=OFF
  configure_build build/_a64 -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/aarch64-linux-gnu.cmake" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "${G1_RELWITHDEBINFO[@]}" -DSKYRAY_BENCH=OFF
  if ((have_data)); then
    # Includes ecu_cross_pipeline_x86_vs_a64 (tests/tools/cross_compare_pipeline.sh): a simulated
    # VLP-16 drive through the NLOS pipeline on aarch64 vs x86-64 (build/), bit for bit.
    ctest --test-dir build/_a64 --output-on-failure -j "$JOBS"
    tests/tools/cross_compare.sh build build/_a64
  else
    ctest --test-dir build/_a64 --output-on-failure -j "$JOBS" -LE realdata
  fi
  log "fuzz targets (clang libFuzzer, ${FUZZ_SECONDS}s each) (build/_fuzz)"
  configure_build build/_fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo "${G1_RELWITHDEBINFO[@]}" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DSKYRAY_FUZZ=ON -DSKYRAY_TESTS=OFF -DSKYRAY_BENCH=OFF
  local f
  for f in build/_fuzz/tests/fuzz/fuzz_*; do
    [ -x "$f" ] || continue
    local name corpus work
    name=$(basename "$f")
    corpus="$ROOT/tests/fuzz/corpus/${name#fuzz_}"
    work="build/_fuzz/work/$name"
    rm -rf "$work"; mkdir -p "$work"
    [ -d "$corpus" ] && cp -r "$corpus"/. "$work"/ 2>/dev/null || true
    log "fuzzing $name"
    "$f" -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 "$work" \
      >"build/_fuzz/$name.log" 2>&1 || { tail -50 "build/_fuzz/$name.log"; log "FUZZER $name FAILED"; exit 1; }
    grep -E 'stat::number_of_executed_units' "build/_fuzz/$name.log" | sed "s/^/[$name] /" >&2 || true
  done
  log "all tests passed"
}

demo() {
  install_deps
  build
  local data="$ROOT/tests/data/rtklib-test-rinex"
  log "SPP on the bundled GSI GEONET sample (station 0759, RINEX 2.10)"
  mkdir -p build/demo
  ./build/skyray spp "$data/07590920.05o" "$data/07590920.05n" --weighting rtklib --gate rtklib \
    --truth-ecef -3976219.5082,3382372.5671,3652512.9849 --out build/demo/solution.csv
  if [ -d "$SKYRAY_SHARED_DATA/hk-tst-2020-f9p-static" ]; then
    # The simulator takes real broadcast ephemerides from ../shared/data (not bundled: licence).
    log "LiDAR-aided pipeline on a simulated 60 s 'medium' urban canyon (seed 1): WLS, WLS-NE, R-WLS, CR-WLS"
    rm -rf build/demo/sim build/demo/run
    ./build/skyray sim medium --seed 1 --duration-s 60 --out build/demo/sim >/dev/null
    ./build/skyray run build/demo/sim --methods all --mode skyray --out build/demo/run
    ./build/skyray eval build/demo/sim build/demo/run --out build/demo/report
    sed -n '1,40p' build/demo/report/report.md
    log "report and SVG figures: build/demo/report/"
  else
    log "shared data absent: the simulated LiDAR pipeline demo needs ../shared/data ephemerides; skipped"
  fi
}

bench() {
  install_deps
  # -O2: issue 3 states its timing targets "on one core at -O2" (CMake's Release is -O3).
  local opt="-O2 -DNDEBUG"
  configure_build build -DCMAKE_BUILD_TYPE=Release -DSKYRAY_BENCH=ON "-DCMAKE_CXX_FLAGS_RELEASE=$opt" \
    "-DCMAKE_C_FLAGS_RELEASE=$opt"
  mkdir -p build/bench
  # Provenance of the figures (docs/performance.md prints it): commit, date, load.
  local commit dirty load_before b
  commit=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
  dirty=false
  [ -n "$(git -C "$ROOT" status --porcelain --untracked-files=no 2>/dev/null)" ] && dirty=true
  load_before=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo '?')
  while IFS= read -r b; do
    log "benchmark $(basename "$b")"
    SKYRAY_BENCH_SUMMARY="$ROOT/build/bench/summary.json" \
      "$b" --benchmark_out="build/bench/$(basename "$b").json" --benchmark_out_format=json
  done < <(find build/tests/bench -type f -name 'bench_*' -perm -u+x | sort)
  printf '{"commit": "%s", "dirty": %s, "date": "%s", "cpus": %s, "flags": "%s", "load_before": "%s", "load_after": "%s"}\n' \
    "$commit" "$dirty" "$(date -u +%Y-%m-%d)" "$(nproc)" "$opt" "$load_before" \
    "$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo '?')" > build/bench/run_info.json
}

results() {
  install_deps
  build
  shared_data_check || exit 1
  tests/tools/spp_results.sh build docs/results.md
  tests/tools/memory_report.sh build docs/embedded.md
  { echo "# Performance"; echo; echo "## skyray spp vs rnx2rtkp (TST 2019 drive, 1760 epochs, GPS+BDS)"; echo;
    echo "Whole-process wall time, alternating runs, produced by \`tests/tools/spp_speed.sh\`:"; echo;
    tests/tools/spp_speed.sh build 11
    if [ -f build/bench/summary.json ]; then
      echo; echo "## Map engine vs kd-tree (issue 3), from \`./skyray.sh bench\` (build/bench/summary.json)"; echo
      echo "Same run, same window, thread CPU time, one core; ratios < 1: the grid is faster/smaller."; echo
      python3 tests/tools/map_bench_table.py build/bench/summary.json
      echo; echo "What each change gave, with its paired A/B runs and instruction counts: \`docs/map.md\` \"Measured\"."
    else
      echo; echo "Map engine table: run \`./skyray.sh bench\` first (no build/bench/summary.json)."
    fi
    echo; echo "## Whole pipeline epoch (issue 5), from \`./skyray.sh bench\` (build/bench/bench_pipeline_epoch.json)"; echo
    if [ -f build/bench/bench_pipeline_epoch.json ]; then
      python3 tests/tools/pipeline_bench_table.py build/bench/bench_pipeline_epoch.json
    else
      echo "Run \`./skyray.sh bench\` first (no build/bench/bench_pipeline_epoch.json)."
    fi; } > docs/performance.md
  log "wrote docs/results.md, docs/performance.md and docs/embedded.md"
}

case "${1:-}" in
  demo) demo ;;
  results) results ;;
  test) run_tests ;;
  build) install_deps; build ;;
  bench) bench ;;
  deps) install_deps ;;
  *) echo "usage: $0 demo|test|build|bench|results" >&2; exit 2 ;;
esac
