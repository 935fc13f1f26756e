skyray_add_gtest(test_core
  SOURCES time_test.cpp geodesy_test.cpp weighting_test.cpp kepler_orbit_test.cpp spp_solver_test.cpp sat_id_test.cpp
  LIBS skyray_core skyray_ports)

# Independent reference: Debian's RTKLIB 2.4.3 b34 shared library (librtklib-dev
# ships the library without headers; the few C prototypes are declared in the test).
if(NOT CMAKE_CROSSCOMPILING)
  find_library(RTKLIB_LIBRARY NAMES RTKLib)
  if(RTKLIB_LIBRARY)
    skyray_add_gtest(test_core_vs_rtklib_lib SOURCES models_vs_rtklib_test.cpp LIBS skyray_core ${RTKLIB_LIBRARY})
  else()
    message(FATAL_ERROR "librtklib-dev (libRTKLib.so) not found: ./skyray.sh installs it")
  endif()
endif()

skyray_add_gtest(test_core_nomalloc SOURCES spp_nomalloc_test.cpp LIBS skyray_core skyray_ports)
