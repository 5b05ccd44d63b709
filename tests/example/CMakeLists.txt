maxq_add_qtest(test_example SOURCES test_example.cpp LIBS maxq_cli_lib LABELS "example;octave")
