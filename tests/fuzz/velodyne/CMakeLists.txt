skyray_add_fuzzer(velodyne SOURCES velodyne_fuzz.cpp LIBS skyray_hal)
