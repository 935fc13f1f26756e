# ports/posix: host byte ports (serial, UDP, files, pcap replay) for `skyray live`
# and `skyray decode`. POSIX only; cross builds for the ECU leave it out.
add_library(skyray_posix STATIC
  byte_port.cpp
  serial_port.cpp
  udp_socket.cpp
  file_port.cpp
  pcap_replay_port.cpp
  live_config.cpp
)
target_link_libraries(skyray_posix PUBLIC skyray_hal skyray_core yaml-cpp)
target_include_directories(skyray_posix PUBLIC ${PROJECT_SOURCE_DIR})
skyray_target_options(skyray_posix)
