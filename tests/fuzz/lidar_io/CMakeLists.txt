if(TARGET skyray_lidar_io)
  skyray_add_fuzzer(pcd SOURCES pcd_fuzz.cpp LIBS skyray_lidar_io)
endif()
