# ECU firmware path: hal/app engine pieces, the engine on real data against
# RTKLIB, and the Cortex-M7 firmware under QEMU against the host replay.
skyray_add_gtest(ecu_unit_test
  SOURCES ephemeris_table_test.cpp byte_ring_test.cpp position_line_test.cpp pipeline_path_test.cpp
  LIBS skyray_hal)
find_package(Threads REQUIRED)
target_link_libraries(ecu_unit_test PRIVATE Threads::Threads)
skyray_add_gtest(ecu_engine_realdata_test
  SOURCES engine_realdata_test.cpp
  LIBS skyray_ubx_tools
  LABELS realdata)

# Firmware vs host replay. The firmware is built here, in <build>/_m7 (the same
# directory and options as skyray.sh), by a setup test, so a host build does not
# pay for the cross build; the comparison test needs that fixture.
if(NOT CMAKE_CROSSCOMPILING)
  find_program(SKYRAY_ARM_GXX arm-none-eabi-g++)
  find_program(SKYRAY_QEMU_ARM qemu-system-arm)
  if(SKYRAY_ARM_GXX AND SKYRAY_QEMU_ARM)
    set(_m7 ${CMAKE_BINARY_DIR}/_m7)
    add_test(NAME ecu_firmware_build
      COMMAND sh -c "${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${_m7} -G Ninja -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi-cortex-m7.cmake -DCMAKE_BUILD_TYPE=MinSizeRel -DSKYRAY_HOST=OFF >/dev/null && ${CMAKE_COMMAND} --build ${_m7} -j2")
    set_tests_properties(ecu_firmware_build PROPERTIES FIXTURES_SETUP ecu_firmware TIMEOUT 1200 RUN_SERIAL ON)
    add_test(NAME ecu_firmware_matches_host
      COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/firmware_check.sh ${CMAKE_BINARY_DIR} ${_m7})
    set_tests_properties(ecu_firmware_matches_host PROPERTIES FIXTURES_REQUIRED ecu_firmware TIMEOUT 300)
    # Shared-data drive (GPS + BeiDou, 1760 epochs, ~5 s under QEMU).
    add_test(NAME ecu_firmware_matches_host_hk
      COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/firmware_check.sh ${CMAKE_BINARY_DIR} ${_m7} hk-tst-2019)
    set_tests_properties(ecu_firmware_matches_host_hk PROPERTIES FIXTURES_REQUIRED ecu_firmware TIMEOUT 300
      LABELS realdata)
    # The LiDAR-aided path (vlp16-small map + NlosPipeline) on a 10 s simulated VLP-16
    # drive streamed as UBX + pcap + MTData2 + odometry (~25 s under QEMU); realdata:
    # the simulator takes its broadcast ephemerides from ../shared/data.
    add_test(NAME ecu_firmware_pipeline_matches_host
      COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/firmware_pipeline_check.sh ${CMAKE_BINARY_DIR} ${_m7})
    set_tests_properties(ecu_firmware_pipeline_matches_host PROPERTIES FIXTURES_REQUIRED ecu_firmware TIMEOUT 1200
      LABELS realdata)
  else()
    add_test(NAME ecu_firmware_matches_host
      COMMAND sh -c "echo 'NOT BUILT: arm-none-eabi-g++ or qemu-system-arm is missing (./skyray.sh deps installs them)'; exit 77")
    set_tests_properties(ecu_firmware_matches_host PROPERTIES SKIP_RETURN_CODE 77)
  endif()
elseif(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  # aarch64 vs x86-64 through the pipeline: this build's pipeline_replay (under
  # qemu-aarch64) against the host build's, which skyray.sh keeps in the parent
  # directory (build/ and build/_a64); realdata: the simulated drive needs ../shared/data.
  set(SKYRAY_X86_BUILD_DIR ${CMAKE_BINARY_DIR}/.. CACHE PATH "Host (x86-64) build with skyray, dataset_streams, pipeline_replay")
  add_test(NAME ecu_cross_pipeline_x86_vs_a64
    COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/cross_compare_pipeline.sh ${SKYRAY_X86_BUILD_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(ecu_cross_pipeline_x86_vs_a64 PROPERTIES TIMEOUT 900 LABELS realdata)
endif()

# The LiDAR-aided runner is independent of read sizes (and, in the ASan build,
# runs under the sanitizers); realdata: the simulated drive needs ../shared/data.
if(NOT CMAKE_CROSSCOMPILING AND TARGET dataset_streams)
  add_test(NAME ecu_pipeline_replay_chunking
    COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/pipeline_chunk_check.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(ecu_pipeline_replay_chunking PROPERTIES TIMEOUT 900 LABELS realdata)
endif()

# Own binary: it replaces the global allocators (tests/common/alloc_counter.hpp).
skyray_add_gtest(ecu_noalloc_test SOURCES engine_noalloc_test.cpp LIBS skyray_ubx_tools)
