# Checks of the scripts that write docs/ (host only; python3 is in skyray.sh's package list).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME test_bench_tables COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_tables.py)
  set_tests_properties(test_bench_tables PROPERTIES LABELS unit)
else()
  message(WARNING "python3 not found: test_bench_tables not registered")
endif()
