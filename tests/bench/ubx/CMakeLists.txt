find_package(benchmark REQUIRED)
add_executable(bench_ubx bench_ubx.cpp)
target_link_libraries(bench_ubx PRIVATE skyray_hal skyray_test_common benchmark::benchmark)
skyray_target_options(bench_ubx)
