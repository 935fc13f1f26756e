skyray_add_fuzzer(map SOURCES map_fuzz.cpp LIBS skyray_map)
