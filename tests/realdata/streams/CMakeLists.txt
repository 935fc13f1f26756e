if(TARGET skyray_report AND TARGET skyray_sim)
  skyray_add_gtest(test_streams_e2e SOURCES streams_e2e_test.cpp LIBS skyray_report skyray_sim skyray_streams
                   LABELS realdata)
endif()
