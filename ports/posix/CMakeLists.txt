# ports/posix: host byte ports (serial, UDP, files, pcap replay) for `skyray live`
# and `skyray decode`. POSIX (Linux host or aarch64 Linux ECU); the live.yaml
# loader needs yaml-cpp and is left out where it is missing (cross builds).
add_library(skyray_posix STATIC
  byte_port.cpp
  serial_port.cpp
  udp_socket.cpp
  file_port.cpp
  pcap_replay_port.cpp
)
target_link_libraries(skyray_posix PUBLIC skyray_hal skyray_core)
if(yaml-cpp_FOUND)
  target_sources(skyray_posix PRIVATE live_config.cpp)
  target_link_libraries(skyray_posix PUBLIC yaml-cpp)
endif()
target_include_directories(skyray_posix PUBLIC ${PROJECT_SOURCE_DIR})
skyray_target_options(skyray_posix)
