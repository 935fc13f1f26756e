skyray_add_fuzzer(ubx SOURCES ubx_fuzz.cpp LIBS skyray_hal)
