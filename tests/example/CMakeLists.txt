if(MAXQ_BUILD_GUI)
  # The PNG checks decode the images with QImage (maxq-cli itself links no Qt).
  maxq_add_gtest(test_example SOURCES test_example.cpp LIBS maxq_cli_lib Qt6::Gui LABELS "example;octave")
else()
  maxq_add_gtest(test_example SOURCES test_example.cpp LIBS maxq_cli_lib LABELS "example;octave")
endif()
