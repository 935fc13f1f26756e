if(TARGET skyray_report AND TARGET skyray_sim)
  skyray_add_gtest(test_pipeline_sim_e2e SOURCES test_pipeline_sim_e2e.cpp LIBS skyray_report skyray_sim
                   LABELS realdata)
endif()
if(TARGET skyray_report AND TARGET skyray_sim)
  skyray_add_gtest(test_pipeline_faults SOURCES test_pipeline_faults.cpp LIBS skyray_report skyray_sim
                   LABELS realdata)
endif()
