# hal/: allocation-free, incremental device protocol decoders and device interfaces.
# Sources are collected by glob so that each protocol folder can be added on its own.
file(GLOB_RECURSE SKYRAY_HAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SKYRAY_HAL_SOURCES)
  add_library(skyray_hal STATIC ${SKYRAY_HAL_SOURCES})
else()
  add_library(skyray_hal INTERFACE)
endif()
get_target_property(_hal_type skyray_hal TYPE)
if(_hal_type STREQUAL "INTERFACE_LIBRARY")
  target_link_libraries(skyray_hal INTERFACE skyray_core)
else()
  target_link_libraries(skyray_hal PUBLIC skyray_core)
  # hal/app's LiDAR-aided engine drives core/pipeline (which brings core/map).
  if(TARGET skyray_pipeline)
    target_link_libraries(skyray_hal PUBLIC skyray_pipeline)
  endif()
  skyray_embedded_options(skyray_hal)
endif()
