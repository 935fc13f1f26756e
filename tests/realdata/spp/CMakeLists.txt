skyray_add_gtest(test_spp_vs_rtklib SOURCES spp_vs_rtklib_test.cpp LIBS skyray_ports LABELS realdata)
skyray_add_gtest(test_velocity_realdata SOURCES velocity_test.cpp LIBS skyray_ports LABELS realdata)
target_compile_definitions(test_spp_vs_rtklib PRIVATE SKYRAY_CLI_PATH="$<TARGET_FILE:skyray>")
add_dependencies(test_spp_vs_rtklib skyray)
