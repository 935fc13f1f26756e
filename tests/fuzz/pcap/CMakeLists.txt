skyray_add_fuzzer(pcap SOURCES pcap_fuzz.cpp LIBS skyray_hal)
