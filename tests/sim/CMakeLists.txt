maxq_add_qtest(test_sim_core SOURCES test_sim_core.cpp LABELS sim)
maxq_add_qtest(test_sim_octave SOURCES test_sim_octave.cpp LABELS "sim;octave")
maxq_add_qtest(test_sim_cli SOURCES test_sim_cli.cpp LIBS maxq_cli_lib LABELS "sim;cli")
maxq_add_qtest(test_sim_processor SOURCES test_sim_processor.cpp LIBS maxq_cli_lib LABELS "sim;cli")
