if(CMAKE_CROSSCOMPILING)
  return()  # drives the host CLI and yaml-cpp
endif()
skyray_add_gtest(test_ports SOURCES rinex_reader_test.cpp cli_bad_input_test.cpp dataset_config_test.cpp nmea_output_test.cpp LIBS skyray_ports skyray_dataset)
target_compile_definitions(test_ports PRIVATE SKYRAY_CLI_PATH="$<TARGET_FILE:skyray>")
add_dependencies(test_ports skyray)
