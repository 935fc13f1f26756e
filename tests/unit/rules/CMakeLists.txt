# The embedded-rules check must really fail on an object that allocates:
# a probe library that calls malloc and operator new is fed to the same script.
add_library(skyray_rule_probe STATIC heap_probe.cpp)
add_test(NAME embedded_rules_reject_heap_probe
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:skyray_rule_probe>
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/toolchains/check_embedded_rules.cmake)
set_tests_properties(embedded_rules_reject_heap_probe PROPERTIES WILL_FAIL TRUE)
add_test(NAME embedded_rules_accept_core
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:skyray_core>
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/toolchains/check_embedded_rules.cmake)
