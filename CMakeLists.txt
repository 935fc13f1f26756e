# skyray: 3D-LiDAR-aided GNSS NLOS mitigation (Wen & Hsu). Apache-2.0.
cmake_minimum_required(VERSION 3.25)
project(skyray VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKYRAY_HOST "Build host-side parts (ports, CLI, tests)" ON)
option(SKYRAY_TESTS "Build unit and real-data tests" ON)
option(SKYRAY_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SKYRAY_BENCH "Build Google Benchmark targets" ON)
option(SKYRAY_SANITIZE "Build everything with ASan+UBSan" OFF)
# Build-time capacities (libswiftnav MAX_CHANNELS style): one named configuration
# (SKYRAY_CONFIG) writes every capacity into <build>/generated/skyray/config.hpp.
include(cmake/skyray_configs.cmake)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# One place for the warning policy (KISS-ICP style): project code is -Werror,
# third-party headers come in as SYSTEM so their warnings never block us.
function(skyray_target_options target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wconversion -Wshadow -Werror
    # Float results must not depend on optimisation choices (PX4-ECL lesson).
    -fno-associative-math -ffp-contract=off)
endfunction()

# Core and HAL are built the way the ECU builds them: no exceptions, no RTTI.
function(skyray_embedded_options target)
  skyray_target_options(${target})
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
endfunction()

# vptr checks need RTTI, which core/ and hal/ are built without.
if(SKYRAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
# Fuzz builds instrument every library (coverage feedback reaches core/hal/ports).
if(SKYRAY_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hal/CMakeLists.txt)
  add_subdirectory(hal)
endif()
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_subdirectory(ports/baremetal)  # the ECU firmware image
endif()
if(SKYRAY_HOST)
  add_subdirectory(ports)
  if(SKYRAY_TESTS OR SKYRAY_FUZZ OR SKYRAY_BENCH)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()

# Fixed-memory rules, checked on every build of every target (host and cross).
set(_skyray_checked_libs $<TARGET_FILE:skyray_core>)
if(TARGET skyray_map)
  list(APPEND _skyray_checked_libs $<TARGET_FILE:skyray_map>)
endif()
if(TARGET skyray_pipeline)
  list(APPEND _skyray_checked_libs $<TARGET_FILE:skyray_pipeline>)
endif()
if(TARGET skyray_registration)
  list(APPEND _skyray_checked_libs $<TARGET_FILE:skyray_registration>)
endif()
get_target_property(_hal_kind skyray_hal TYPE)
if(NOT _hal_kind STREQUAL "INTERFACE_LIBRARY")
  list(APPEND _skyray_checked_libs $<TARGET_FILE:skyray_hal>)
endif()
add_custom_target(check_embedded_rules ALL
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DLIBS=${_skyray_checked_libs}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/toolchains/check_embedded_rules.cmake
  COMMENT "Checking fixed-memory rules (nm: no malloc/new/throw in core and hal)"
  VERBATIM)
add_dependencies(check_embedded_rules skyray_core)
if(NOT _hal_kind STREQUAL "INTERFACE_LIBRARY")
  add_dependencies(check_embedded_rules skyray_hal)
endif()
if(TARGET skyray_map)
  add_dependencies(check_embedded_rules skyray_map)
endif()
if(TARGET skyray_pipeline)
  add_dependencies(check_embedded_rules skyray_pipeline)
endif()
if(TARGET skyray_registration)
  add_dependencies(check_embedded_rules skyray_registration)
endif()
