# Host tools for the ECU path: RINEX -> recorded UBX stream, and the host
# replay of that stream through the firmware's position engine.
add_library(skyray_ubx_tools STATIC ubx_stream_writer.cpp rinex_ubx_stream.cpp)
target_link_libraries(skyray_ubx_tools PUBLIC skyray_ports skyray_hal)
skyray_target_options(skyray_ubx_tools)

add_executable(rinex_to_ubx rinex_to_ubx.cpp)
target_link_libraries(rinex_to_ubx PRIVATE skyray_ubx_tools)
skyray_target_options(rinex_to_ubx)

add_executable(ubx_replay ubx_replay.cpp)
target_link_libraries(ubx_replay PRIVATE skyray_hal)
skyray_target_options(ubx_replay)

# sizeof() of every static structure of the ECU path, for docs/embedded.md.
add_executable(memory_layout memory_layout.cpp)
target_link_libraries(memory_layout PRIVATE skyray_hal)
skyray_target_options(memory_layout)

set_target_properties(rinex_to_ubx ubx_replay memory_layout PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The LiDAR-aided ECU path on the host: dataset -> odometry/rig streams (needs
# the yaml-cpp dataset loader), and the replay of the five streams through the
# firmware's hal/app runner. The replay needs no yaml-cpp, so it also builds for
# aarch64 (tests/tools/cross_compare_pipeline.sh); it takes the host map arena's
# source directly rather than ports/lidar_io, which needs yaml-cpp.
add_executable(pipeline_replay pipeline_replay.cpp ${PROJECT_SOURCE_DIR}/ports/lidar_io/map_arena.cpp)
target_link_libraries(pipeline_replay PRIVATE skyray_hal)
skyray_target_options(pipeline_replay)
set_target_properties(pipeline_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(TARGET skyray_dataset AND TARGET skyray_lidar_io)
  add_executable(dataset_streams dataset_streams.cpp)
  target_link_libraries(dataset_streams PRIVATE skyray_dataset skyray_lidar_io skyray_hal)
  skyray_target_options(dataset_streams)
  set_target_properties(dataset_streams PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# Accuracy of the built-in registration on simulated drives (docs/registration.md).
if(TARGET skyray_report)
  add_executable(skyray_registration_eval registration_eval_main.cpp)
  target_link_libraries(skyray_registration_eval PRIVATE skyray_report)
  skyray_target_options(skyray_registration_eval)
  add_executable(skyray_compare_runs compare_runs_main.cpp)
  target_link_libraries(skyray_compare_runs PRIVATE skyray_report)
  skyray_target_options(skyray_compare_runs)
  set_target_properties(skyray_registration_eval skyray_compare_runs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
