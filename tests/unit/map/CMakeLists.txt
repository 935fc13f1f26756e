skyray_add_gtest(test_map_scenes SOURCES test_map_scenes.cpp LIBS skyray_map LABELS map)
skyray_add_gtest(test_map_property SOURCES test_map_property.cpp LIBS skyray_map LABELS map)
skyray_add_gtest(test_map_noalloc SOURCES test_map_noalloc.cpp LIBS skyray_map LABELS map)
skyray_add_gtest(test_map_bad_input SOURCES test_map_bad_input.cpp LIBS skyray_map LABELS map)
