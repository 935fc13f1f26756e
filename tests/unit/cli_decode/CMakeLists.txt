if(CMAKE_CROSSCOMPILING)
  return()  # drives the host CLI
endif()
skyray_add_gtest(test_cli_decode_realdata SOURCES decode_cli_test.cpp LIBS skyray_ports LABELS realdata)
target_compile_definitions(test_cli_decode_realdata PRIVATE SKYRAY_CLI_PATH="$<TARGET_FILE:skyray>")
add_dependencies(test_cli_decode_realdata skyray)
skyray_add_gtest(test_cli_decode_bad_input SOURCES bad_input_test.cpp LIBS skyray_ports)
target_compile_definitions(test_cli_decode_bad_input PRIVATE SKYRAY_CLI_PATH="$<TARGET_FILE:skyray>")
add_dependencies(test_cli_decode_bad_input skyray)
