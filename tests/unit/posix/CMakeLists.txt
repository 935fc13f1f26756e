if(CMAKE_CROSSCOMPILING)
  return()  # POSIX host ports and the host CLI
endif()
# Port tests that need only the OS (pty, loopback UDP, temp files).
skyray_add_gtest(test_posix_ports SOURCES posix_ports_test.cpp LIBS skyray_posix util)
# pcap replay of the real captures in ../shared/data.
skyray_add_gtest(test_posix_replay SOURCES pcap_replay_test.cpp LIBS skyray_posix LABELS realdata)
# `skyray live` end to end: file, pty (serial) and loopback-UDP input of the same stream.
skyray_add_gtest(test_posix_live SOURCES live_test.cpp LIBS skyray_posix skyray_ports util)
target_compile_definitions(test_posix_live PRIVATE SKYRAY_CLI_PATH="$<TARGET_FILE:skyray>")
add_dependencies(test_posix_live skyray)
# live with recorded LiDAR (pcap from ../shared/data) and IMU inputs.
skyray_add_gtest(test_posix_live_inputs SOURCES live_inputs_test.cpp LIBS skyray_posix skyray_ports LABELS realdata)
target_compile_definitions(test_posix_live_inputs PRIVATE SKYRAY_CLI_PATH="$<TARGET_FILE:skyray>")
add_dependencies(test_posix_live_inputs skyray)
