# ports/sim: urban-canyon scenario simulator (host code; may allocate, use
# threads and files). Geometry queries go through libccd (Debian libccd-dev).
find_package(ccd REQUIRED)
find_package(Threads REQUIRED)

add_library(skyray_sim STATIC
  convex_prism.cpp
  ccd_intersect.cpp
  route_path.cpp
  trajectory.cpp
  scene.cpp
  city_builder.cpp
  lidar_model.cpp
  lidar_sim.cpp
  velodyne_pcap_writer.cpp
  signal_path.cpp
  lidar_coverage.cpp
  pose_sensors.cpp
  xsens_stream_writer.cpp
  gnss_sim.cpp
  rinex_obs_writer.cpp
  sim_runner.cpp
  sim_command.cpp
  rtklib_check.cpp
)
target_include_directories(skyray_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skyray_sim PUBLIC skyray_ubx_tools skyray_ports skyray_hal skyray_core ccd Threads::Threads)
target_compile_definitions(skyray_sim PRIVATE SKYRAY_SIM_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
skyray_target_options(skyray_sim)

add_executable(skyray_sim_tool sim_tool_main.cpp)
target_link_libraries(skyray_sim_tool PRIVATE skyray_sim)
skyray_target_options(skyray_sim_tool)
set_target_properties(skyray_sim_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
