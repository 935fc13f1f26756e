skyray_add_gtest(test_stream_sources SOURCES stream_sources_test.cpp LIBS skyray_hal LABELS hal)
