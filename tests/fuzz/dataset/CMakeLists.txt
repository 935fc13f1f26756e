if(TARGET skyray_dataset)
  skyray_add_fuzzer(dataset_yaml SOURCES dataset_yaml_fuzz.cpp LIBS skyray_dataset)
endif()
