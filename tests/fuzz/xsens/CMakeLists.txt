skyray_add_fuzzer(xsens SOURCES xsens_fuzz.cpp LIBS skyray_hal)
