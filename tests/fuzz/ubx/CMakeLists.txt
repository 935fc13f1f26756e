# The hal/ubx sources are compiled into the target itself (not taken from
# skyray_hal) so that libFuzzer's coverage instrumentation sees them:
# skyray_add_fuzzer only instruments the target's own sources.
file(GLOB SKYRAY_UBX_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hal/ubx/*.cpp)
skyray_add_fuzzer(ubx SOURCES ubx_fuzz.cpp ${SKYRAY_UBX_FUZZ_SOURCES} LIBS skyray_core)
