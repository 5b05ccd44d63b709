maxq_add_gtest(test_example SOURCES test_example.cpp LIBS maxq_cli_lib LABELS "example;octave")
maxq_add_qtest(test_flex_example SOURCES test_flex_example.cpp LABELS "example")
