# ports/sim: urban-canyon scenario simulator (host code; may allocate, use
# threads and files). Geometry queries go through libccd (Debian libccd-dev).
find_package(ccd REQUIRED)
find_package(Threads REQUIRED)

add_library(skyray_sim STATIC
  convex_prism.cpp
  ccd_intersect.cpp
  route_path.cpp
  trajectory.cpp
  scene.cpp
  city_builder.cpp
  lidar_model.cpp
  lidar_sim.cpp
  signal_path.cpp
)
target_include_directories(skyray_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skyray_sim PUBLIC skyray_ports skyray_core ccd Threads::Threads)
skyray_target_options(skyray_sim)
