find_package(benchmark REQUIRED)
# nanoflann (Debian libnanoflann-dev, header-only) is the kd-tree baseline.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)
if(NANOFLANN_INCLUDE_DIR)
  add_executable(bench_map bench_map.cpp)
  target_include_directories(bench_map SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
  # The benchmark street comes from the scenario simulator (ports/sim).
  target_link_libraries(bench_map PRIVATE skyray_map skyray_sim skyray_test_common benchmark::benchmark)
  skyray_target_options(bench_map)
  # nanoflann 1.4.3 copies a partly initialised bbox when the dynamic index builds its trees.
  target_compile_options(bench_map PRIVATE -Wno-maybe-uninitialized)
else()
  message(WARNING "nanoflann.hpp not found (apt-get install libnanoflann-dev): bench_map not built")
endif()
