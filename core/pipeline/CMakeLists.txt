# core/pipeline: the 3D-LiDAR-aided NLOS positioning pipeline (map + solver, four methods).
add_library(skyray_pipeline STATIC
  pose_interpolation.cpp
  nlos_classifier.cpp
  method_adjust.cpp
  nlos_pipeline.cpp
  sweep_motion_track.cpp
)
target_link_libraries(skyray_pipeline PUBLIC skyray_map skyray_core)
skyray_embedded_options(skyray_pipeline)
