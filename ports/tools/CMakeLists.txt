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

# The LiDAR-aided ECU path on the host: dataset -> odometry/rig/Xsens streams,
# and the replay of all five streams through the firmware's hal/app runner.
if(TARGET skyray_lidar_io)
  add_executable(dataset_streams dataset_streams.cpp)
  target_link_libraries(dataset_streams PRIVATE skyray_dataset skyray_lidar_io skyray_hal)
  skyray_target_options(dataset_streams)
  add_executable(pipeline_replay pipeline_replay.cpp)
  target_link_libraries(pipeline_replay PRIVATE skyray_lidar_io skyray_hal)
  skyray_target_options(pipeline_replay)
  set_target_properties(dataset_streams pipeline_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
