if(TARGET skyray_report AND TARGET skyray_sim)
  # ~70 s on the shared 2-core machine (a 60 s drive, registration, five runs). realdata: the
  # simulator takes its broadcast ephemerides from ../shared/data, so without that folder
  # `skyray.sh test` leaves it out with the other real-data tests (it failed there when it
  # was labelled slow); the sanitizer pass leaves it out by name, as the other long drives.
  skyray_add_gtest(test_registration_sim_e2e SOURCES test_registration_sim_e2e.cpp LIBS skyray_report skyray_sim
                   LABELS realdata)
endif()
