skyray_add_gtest(test_map_scenes SOURCES test_map_scenes.cpp LIBS skyray_map LABELS map)
