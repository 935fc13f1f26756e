# ports/streams: the dataset's raw sensor streams (gnss.ubx, lidar.pcap,
# xsens) read from files into the run driver's inputs, through the hal/ and
# hal/app decoders.
add_library(skyray_streams STATIC
  ubx_log_reader.cpp
  velodyne_capture_frames.cpp
  xsens_attitude_reader.cpp
)
target_link_libraries(skyray_streams PUBLIC skyray_ports skyray_posix skyray_pipeline skyray_hal)
skyray_target_options(skyray_streams)
