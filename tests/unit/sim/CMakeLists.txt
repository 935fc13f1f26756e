skyray_add_gtest(sim_geometry_test SOURCES geometry_test.cpp LIBS skyray_sim LABELS unit)
skyray_add_gtest(sim_visibility_test SOURCES visibility_test.cpp LIBS skyray_sim LABELS unit)
