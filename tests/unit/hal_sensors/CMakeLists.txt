# Unit and real-data tests of the hal sensor decoders (Velodyne, pcap, Xsens).
skyray_add_gtest(test_hal_sensors_unit
  SOURCES velodyne_unit_test.cpp pcap_unit_test.cpp xsens_unit_test.cpp
  LIBS skyray_hal)
skyray_add_gtest(test_hal_sensors_realdata
  SOURCES velodyne_reference_test.cpp velodyne_small_pcap_test.cpp xsens_golden_test.cpp
  LIBS skyray_hal
  LABELS realdata)
skyray_add_gtest(test_hal_sensors_split
  SOURCES split_test.cpp
  LIBS skyray_hal
  LABELS realdata)
skyray_add_gtest(test_hal_sensors_alloc
  SOURCES alloc_test.cpp
  LIBS skyray_hal
  LABELS realdata)
