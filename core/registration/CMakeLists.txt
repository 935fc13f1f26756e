# core/registration: built-in scan-to-map LiDAR registration (issue 8).
add_library(skyray_registration STATIC
  plane_voxel_map.cpp
  scan_preprocess.cpp
  scan_to_map_registration.cpp
)
target_link_libraries(skyray_registration PUBLIC skyray_map skyray_core)
skyray_embedded_options(skyray_registration)
