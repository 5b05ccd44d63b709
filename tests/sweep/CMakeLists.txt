if(MAXQ_BUILD_GUI)
  # QTEST_MAIN makes a QApplication (Qt6::Widgets) for the render plugin that the in-process
  # `maxq-cli sweep` runs draw their plots with.
  maxq_add_qtest(test_sweep SOURCES test_sweep.cpp LIBS maxq_cli_lib Qt6::Widgets LABELS "sweep;example")
else()
  maxq_add_qtest(test_sweep SOURCES test_sweep.cpp LIBS maxq_cli_lib LABELS "sweep;example")
endif()
add_dependencies(test_sweep maxq-cli)
target_compile_definitions(test_sweep PRIVATE MAXQ_CLI_PATH="$<TARGET_FILE:maxq-cli>")
