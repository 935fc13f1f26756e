# core/map: sliding-window LiDAR map, hash grid, ray march (Alg. 2), reflector search (Alg. 3).
add_library(skyray_map STATIC
  voxel_grid.cpp
  frame_ring.cpp
  beam_top.cpp
  frame_scratch.cpp
  sliding_window_map.cpp
  sweep_motion.cpp
  ray_marcher.cpp
  ray_frame.cpp
  plane_fit.cpp
  reflector_search.cpp
)
target_link_libraries(skyray_map PUBLIC skyray_core)
skyray_embedded_options(skyray_map)
