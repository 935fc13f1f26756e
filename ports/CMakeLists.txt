# ports/: platform code (POSIX files, RINEX, dataset folders, outputs, the host CLI).
# The only place that may allocate freely, touch the OS or read files.
add_library(skyray_ports STATIC
  common/fixed_fields.cpp
  rinex/rinex_nav_reader.cpp
  rinex/rinex_obs_reader.cpp
)
target_link_libraries(skyray_ports PUBLIC skyray_core skyray_hal)
skyray_target_options(skyray_ports)
target_sources(skyray_ports PRIVATE io/solution_writer.cpp io/track_readers.cpp io/error_stats.cpp io/kml_writer.cpp io/nmea_output.cpp)

# dataset.yaml loader: yaml-cpp on the host (a well-kept parser beats a hand-written one);
# cross builds for the ECU test targets have no yaml-cpp and leave it out.
find_package(yaml-cpp QUIET)
if(yaml-cpp_FOUND)
  add_library(skyray_dataset STATIC dataset/dataset_config.cpp)
  target_link_libraries(skyray_dataset PUBLIC skyray_ports yaml-cpp)
  skyray_target_options(skyray_dataset)
elseif(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "yaml-cpp not found: ./skyray.sh installs libyaml-cpp-dev")
endif()
target_include_directories(skyray_ports PUBLIC ${PROJECT_SOURCE_DIR})

if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim)  # host-only scenario simulator (libccd)
endif()
# POSIX byte ports (serial, UDP, files, pcap replay): host and aarch64 Linux builds.
add_subdirectory(posix)

# LiDAR-aided pipeline on the host: dataset readers, run driver, reports.
if(TARGET skyray_pipeline AND TARGET skyray_dataset)
  add_subdirectory(lidar_io)
  add_subdirectory(streams)  # gnss.ubx / lidar.pcap / xsens dataset streams
  add_subdirectory(report)
endif()

# Every ports/cli/*.cpp is part of the CLI; commands register themselves.
file(GLOB SKYRAY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(NOT yaml-cpp_FOUND)
  # `skyray live` reads live.yaml with yaml-cpp; cross builds without it have no live command.
  list(FILTER SKYRAY_CLI_SOURCES EXCLUDE REGEX "/live_command\\.cpp$")
endif()
add_executable(skyray ${SKYRAY_CLI_SOURCES})
target_link_libraries(skyray PRIVATE skyray_ports skyray_hal)
if(TARGET skyray_dataset)
  target_link_libraries(skyray PRIVATE skyray_dataset)
endif()
if(TARGET skyray_sim)
  target_link_libraries(skyray PRIVATE skyray_sim)
  target_compile_definitions(skyray PRIVATE SKYRAY_HAVE_SIM)
endif()
if(TARGET skyray_posix)
  target_link_libraries(skyray PRIVATE skyray_posix)
endif()
if(TARGET skyray_report)
  target_link_libraries(skyray PRIVATE skyray_report)
  target_compile_definitions(skyray PRIVATE SKYRAY_HAVE_PIPELINE)
endif()
skyray_target_options(skyray)
set_target_properties(skyray PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ECU path host tools (rinex_to_ubx, ubx_replay, memory_layout).
add_subdirectory(tools)
