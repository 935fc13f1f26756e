# Test tree. Each sub-folder with a CMakeLists.txt is picked up by its parent,
# so parts can be added without editing shared files.
function(skyray_add_subdirs)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

add_library(skyray_test_common INTERFACE)
target_include_directories(skyray_test_common INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(skyray_test_common INTERFACE
  SKYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SKYRAY_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

if(SKYRAY_TESTS)
  if(CMAKE_CROSSCOMPILING)
    # Cross test builds (aarch64 under qemu-user): googletest from Debian's sources.
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
    if(NOT TARGET GTest::gtest)
      add_library(GTest::gtest ALIAS gtest)
      add_library(GTest::gtest_main ALIAS gtest_main)
    endif()
  else()
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
  # skyray_add_gtest(name SOURCES a.cpp ... LIBS lib ... [LABELS label])
  # One label per test: gtest_discover_tests flattens a list-valued LABELS property
  # (CMake 3.25), so a second label would silently become a bogus property name.
  function(skyray_add_gtest name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    list(LENGTH T_LABELS n_labels)
    if(n_labels GREATER 1)
      message(FATAL_ERROR "skyray_add_gtest(${name}): give one label, not '${T_LABELS}'")
    endif()
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} skyray_test_common GTest::gtest GTest::gtest_main)
    skyray_target_options(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  endfunction()
  add_subdirectory(unit)
  if(NOT CMAKE_CROSSCOMPILING)
    add_subdirectory(realdata)  # needs rnx2rtkp and the host CLI
    add_subdirectory(tools)     # the docs generators' own checks
  endif()
endif()

add_subdirectory(fuzz)

if(SKYRAY_BENCH AND NOT SKYRAY_FUZZ AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
endif()
