# core/: pure computation. No I/O, no heap after init, no exceptions, no RTTI.
add_library(skyray_core STATIC
  time/gnss_time.cpp
  geo/wgs84.cpp
  gnss/sat_id.cpp
  gnss/kepler_orbit.cpp
  gnss/glonass_orbit.cpp
  gnss/ephemeris_select.cpp
  gnss/satellite_state.cpp
  gnss/ionosphere.cpp
  gnss/troposphere.cpp
  gnss/signals.cpp
  solver/dop.cpp
  solver/weighting.cpp
  solver/spp_solver.cpp
)
# generated/: skyray/config.hpp, the capacities of the chosen SKYRAY_CONFIG.
target_include_directories(skyray_core PUBLIC ${PROJECT_SOURCE_DIR} ${SKYRAY_GENERATED_DIR})
target_link_libraries(skyray_core PUBLIC Eigen3::Eigen)
# Eigen must never allocate inside core: fixed-size or capped-size matrices only.
target_compile_definitions(skyray_core PUBLIC EIGEN_NO_DEBUG EIGEN_MPL2_ONLY)
skyray_embedded_options(skyray_core)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/map/CMakeLists.txt)
  add_subdirectory(map)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/CMakeLists.txt)
  add_subdirectory(pipeline)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/registration/CMakeLists.txt)
  add_subdirectory(registration)
endif()
