find_package(benchmark REQUIRED)
# The map comes from the scenario simulator's street (tests/bench/map/sim_street.hpp),
# the satellites from a 1 s simulated epoch with the broadcast ephemerides of ../shared/data.
if(TARGET skyray_sim AND TARGET skyray_lidar_io)
  add_executable(bench_pipeline_epoch bench_pipeline_epoch.cpp)
  target_link_libraries(bench_pipeline_epoch PRIVATE skyray_pipeline skyray_lidar_io skyray_sim skyray_ports
                        skyray_test_common benchmark::benchmark)
  skyray_target_options(bench_pipeline_epoch)
endif()
