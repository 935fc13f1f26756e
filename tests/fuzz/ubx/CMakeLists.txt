# Fuzz builds instrument every library (top CMakeLists.txt), so skyray_hal's
# coverage reaches libFuzzer.
skyray_add_fuzzer(ubx SOURCES ubx_fuzz.cpp LIBS skyray_hal)
