if(TARGET skyray_report AND TARGET skyray_sim)
  # ~70 s on the shared 2-core machine (a 60 s drive, registration, five runs).
  skyray_add_gtest(test_registration_sim_e2e SOURCES test_registration_sim_e2e.cpp LIBS skyray_report skyray_sim
                   LABELS slow)
endif()
