# GUI tests: QtTest, offscreen. They drive the main window's flows with a ScriptedPrompter and a
# dialog hook, and assert on the data held by models and plots (never on pixels).
add_executable(test_gui test_gui.cpp)
target_link_libraries(test_gui PRIVATE maxq_widgets Qt6::Test)
target_compile_options(test_gui PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(test_gui PRIVATE MAXQ_TEST_TMP="${MAXQ_TEST_TMP}")
add_test(NAME test_gui COMMAND test_gui)
set_tests_properties(test_gui PROPERTIES TIMEOUT 300 LABELS "gui"
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OPENBLAS_NUM_THREADS=1")

# The seed's flow on the bundled example project (data/examples/multi-engine-rlb): both batch
# sets, mixing logic, the pitch FCS dialog, export, nominal vs engine-out frequency analysis.
add_executable(test_gui_example test_gui_example.cpp)
target_link_libraries(test_gui_example PRIVATE maxq_widgets Qt6::Test)
target_compile_options(test_gui_example PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(test_gui_example PRIVATE MAXQ_TEST_TMP="${MAXQ_TEST_TMP}")
add_test(NAME test_gui_example COMMAND test_gui_example)
set_tests_properties(test_gui_example PROPERTIES TIMEOUT 600 LABELS "gui"
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OPENBLAS_NUM_THREADS=1")
maxq_add_qtest(test_gui_flex SOURCES test_gui_flex.cpp LIBS maxq_widgets LABELS "gui")
