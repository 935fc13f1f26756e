# Bare-metal firmware for QEMU mps2-an500 (Cortex-M7) with semihosting I/O.
enable_language(C)
add_executable(skyray_fw startup.c firmware_main.cpp)
target_link_libraries(skyray_fw PRIVATE skyray_hal skyray_core)
target_include_directories(skyray_fw PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(skyray_fw PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wconversion -Wshadow -Werror>)
target_link_options(skyray_fw PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld --specs=rdimon.specs
  -u _printf_float -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/skyray_fw.map -Wl,--print-memory-usage)
set_target_properties(skyray_fw PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
