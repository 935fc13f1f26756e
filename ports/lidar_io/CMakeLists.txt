# ports/lidar_io: readers of the dataset's LiDAR, pose, attitude and NLOS-truth
# files, the host map arena and the pipeline's YAML parameters.
add_library(skyray_lidar_io STATIC
  point_file_reader.cpp
  sensor_track_readers.cpp
  map_arena.cpp
  pipeline_config.cpp
  builtin_odometry.cpp
)
target_link_libraries(skyray_lidar_io PUBLIC skyray_ports skyray_pipeline skyray_registration yaml-cpp)
skyray_target_options(skyray_lidar_io)
