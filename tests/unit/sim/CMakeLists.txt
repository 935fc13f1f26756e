if(NOT TARGET skyray_sim)
  return()  # host-only (libccd); absent in cross builds
endif()
skyray_add_gtest(sim_geometry_test SOURCES geometry_test.cpp LIBS skyray_sim LABELS unit)
skyray_add_gtest(sim_lidar_coverage_test SOURCES lidar_coverage_test.cpp LIBS skyray_sim LABELS unit)
skyray_add_gtest(sim_visibility_test SOURCES visibility_test.cpp LIBS skyray_sim LABELS unit)
skyray_add_gtest(sim_determinism_test SOURCES determinism_test.cpp LIBS skyray_sim LABELS unit)
# Reads the Hong Kong broadcast ephemerides in ../shared/data and runs Debian rnx2rtkp.
skyray_add_gtest(sim_realdata_test SOURCES sim_realdata_test.cpp LIBS skyray_sim skyray_dataset LABELS realdata)
skyray_add_gtest(sim_lidar_test SOURCES lidar_test.cpp LIBS skyray_sim LABELS unit)
skyray_add_gtest(sim_pcap_test SOURCES pcap_test.cpp LIBS skyray_sim skyray_hal LABELS unit)
