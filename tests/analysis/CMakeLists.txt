maxq_add_gtest(test_frequency_response SOURCES test_frequency_response.cpp LIBS maxq_analysis LABELS "analysis;octave")
