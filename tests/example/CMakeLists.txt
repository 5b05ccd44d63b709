if(MAXQ_BUILD_GUI)
  # The PNG checks decode the images with QImage, and QTEST_MAIN makes the QApplication the render plugin draws in (maxq-cli itself links no Qt).
  maxq_add_qtest(test_example SOURCES test_example.cpp LIBS maxq_cli_lib Qt6::Widgets LABELS "example;octave")
else()
  maxq_add_qtest(test_example SOURCES test_example.cpp LIBS maxq_cli_lib LABELS "example;octave")
endif()
maxq_add_qtest(test_flex_example SOURCES test_flex_example.cpp LABELS "example")
