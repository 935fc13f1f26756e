# hal/ubx + hal/nmea tests. Tests that read ../shared/data carry the realdata label.
skyray_add_gtest(hal_ubx_unit_test
  SOURCES framer_test.cpp rawx_convert_test.cpp nav_bits_test.cpp lnav_test.cpp bds_inav_test.cpp nav_pvt_test.cpp nmea_writer_test.cpp assembler_test.cpp
  LIBS skyray_hal)
skyray_add_gtest(hal_ubx_realdata_test
  SOURCES rawx_realdata_test.cpp sfrbx_realdata_test.cpp split_resync_realdata_test.cpp ephemeris_roundtrip_test.cpp
  LIBS skyray_hal skyray_ports
  LABELS realdata)
skyray_add_gtest(hal_ubx_noalloc_test
  SOURCES noalloc_test.cpp
  LIBS skyray_hal
  LABELS realdata)
