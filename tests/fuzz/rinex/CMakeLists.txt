skyray_add_fuzzer(rinex_obs SOURCES rinex_obs_fuzz.cpp LIBS skyray_ports)
skyray_add_fuzzer(rinex_nav SOURCES rinex_nav_fuzz.cpp LIBS skyray_ports)
