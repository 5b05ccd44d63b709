maxq_add_qtest(test_frequency_response SOURCES test_frequency_response.cpp LIBS maxq_analysis LABELS "analysis;octave")
maxq_add_qtest(test_margins SOURCES test_margins.cpp LIBS maxq_analysis LABELS "analysis;octave")
maxq_add_qtest(test_bode SOURCES test_bode.cpp LIBS maxq_analysis LABELS "analysis;octave")
maxq_add_qtest(test_analysis_cli SOURCES test_analysis_cli.cpp LIBS maxq_cli_lib LABELS "analysis;cli")
