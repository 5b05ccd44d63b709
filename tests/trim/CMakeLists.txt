maxq_add_qtest(test_trim_example SOURCES test_trim_example.cpp LIBS maxq_cli_lib LABELS "trim;example;cli")
