# Fuzz targets. Each target source defines LLVMFuzzerTestOneInput.
#  - SKYRAY_FUZZ=ON (clang): fuzz_<name>, a libFuzzer binary in build/.../tests/fuzz/,
#    run by ./skyray.sh test for a bounded time with tests/fuzz/corpus/<name>/ as seed.
#  - otherwise: replay_<name>, a plain binary that runs every corpus file once,
#    registered as a ctest (so the gcc and ASan builds replay the committed corpus).
set(SKYRAY_FUZZ_BIN ${CMAKE_CURRENT_BINARY_DIR})
function(skyray_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  if(SKYRAY_FUZZ)
    add_executable(fuzz_${name} ${F_SOURCES})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr
                           -fno-sanitize-recover=all)  # UB must stop the fuzzer, not scroll by
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} skyray_test_common)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SKYRAY_FUZZ_BIN})
  elseif(SKYRAY_TESTS)
    add_executable(replay_${name} ${F_SOURCES} ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
    target_link_libraries(replay_${name} PRIVATE ${F_LIBS} skyray_test_common)
    set_target_properties(replay_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SKYRAY_FUZZ_BIN})
    add_test(NAME replay_${name} COMMAND replay_${name} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${name})
    set_tests_properties(replay_${name} PROPERTIES LABELS fuzz-replay)
  endif()
endfunction()
skyray_add_subdirs()
