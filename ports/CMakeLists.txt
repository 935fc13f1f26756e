# ports/: platform code (POSIX files, RINEX, dataset folders, outputs, the host CLI).
# The only place that may allocate freely, touch the OS or read files.
add_library(skyray_ports STATIC
  common/fixed_fields.cpp
  rinex/rinex_nav_reader.cpp
  rinex/rinex_obs_reader.cpp
)
target_link_libraries(skyray_ports PUBLIC skyray_core)
skyray_target_options(skyray_ports)
find_package(yaml-cpp REQUIRED)
target_sources(skyray_ports PRIVATE io/solution_writer.cpp io/track_readers.cpp io/error_stats.cpp io/kml_writer.cpp dataset/dataset_config.cpp)
target_link_libraries(skyray_ports PUBLIC yaml-cpp)
target_include_directories(skyray_ports PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(skyray cli/main.cpp cli/spp_command.cpp)
target_link_libraries(skyray PRIVATE skyray_ports)
skyray_target_options(skyray)
set_target_properties(skyray PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_subdirectory(sim)
