# GUI tests: QtTest, offscreen. They drive the main window's flows with a ScriptedPrompter and a
# dialog hook, and assert on the data held by models and plots (never on pixels).
add_executable(test_gui test_gui.cpp)
target_link_libraries(test_gui PRIVATE maxq_widgets Qt6::Test)
target_compile_options(test_gui PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(test_gui PRIVATE MAXQ_TEST_TMP="${MAXQ_TEST_TMP}")
add_test(NAME test_gui COMMAND test_gui)
set_tests_properties(test_gui PROPERTIES TIMEOUT 300 LABELS "gui"
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OPENBLAS_NUM_THREADS=1")

# The Flixan example's flow on the bundled example project (data/examples/multi-engine-rlb): both batch
# sets, mixing logic, the pitch FCS dialog, export, nominal vs engine-out frequency analysis.
add_executable(test_gui_example test_gui_example.cpp)
target_link_libraries(test_gui_example PRIVATE maxq_widgets Qt6::Test)
target_compile_options(test_gui_example PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(test_gui_example PRIVATE MAXQ_TEST_TMP="${MAXQ_TEST_TMP}")
add_test(NAME test_gui_example COMMAND test_gui_example)
set_tests_properties(test_gui_example PROPERTIES TIMEOUT 600 LABELS "gui"
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OPENBLAS_NUM_THREADS=1")

# First start: the bundled example copied into Documents/MaxQ (scratch HOME and XDG folders).
maxq_add_qtest(test_first_start SOURCES test_first_start.cpp LIBS maxq_widgets LABELS "gui")
# Trim/ Static Performance Analysis from the menu on the example's nominal input file.
maxq_add_qtest(test_gui_trim SOURCES test_gui_trim.cpp LIBS maxq_widgets LABELS gui)
# The sweep pane on the bundled example's Sweeps-RLB.Inp (every engine out).
add_executable(test_gui_sweep test_gui_sweep.cpp)
set_target_properties(test_gui_sweep PROPERTIES AUTOMOC ON)
target_link_libraries(test_gui_sweep PRIVATE maxq_widgets Qt6::Test)
target_compile_options(test_gui_sweep PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(test_gui_sweep PRIVATE MAXQ_TEST_TMP="${MAXQ_TEST_TMP}")
add_test(NAME test_gui_sweep COMMAND test_gui_sweep)
set_tests_properties(test_gui_sweep PROPERTIES TIMEOUT 300 LABELS "gui"
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OPENBLAS_NUM_THREADS=1")
# The example's engine-out overlay on one phase branch, read from the plotted Nichols and Bode
# data; the hover read-out of the nearest Nichols point.
maxq_add_qtest(test_gui_phase_branch SOURCES test_gui_phase_branch.cpp LIBS maxq_widgets LABELS "gui;example")
maxq_add_qtest(test_gui_flex SOURCES test_gui_flex.cpp LIBS maxq_widgets LABELS "gui")
# The path policy's GUI opt-in (Utilities > Allow Files Outside the Project Folder, QSettings).
maxq_add_qtest(test_gui_path_policy SOURCES test_gui_path_policy.cpp LIBS maxq_widgets LABELS gui)
# The workbench for daily use: GUI margins equal `maxq-cli analyze` on the bundled example;
# diagnostics per run; the margins table layout; legend labels and system choice; the input-file
# editor; file traps (tests/gui/test_gui_workbench.cpp says which).
maxq_add_qtest(test_gui_workbench SOURCES test_gui_workbench.cpp LIBS maxq_widgets maxq_cli_lib LABELS "gui;example")
# Closed-Loop Singular Values and Closed-Loop Time Response as one dialog each (issue 12, item 11):
# validation in place; the plotted data equal the core's sigma() and simulate().
maxq_add_qtest(test_gui_response_dialogs SOURCES test_gui_response_dialogs.cpp LIBS maxq_widgets LABELS gui)
# The systems viewer: 6 significant digits or full precision, headers not clipped, eigenvalues
# sorted with frequency and damping (core poleTable) (issue 12, item 10).
maxq_add_qtest(test_gui_systems_viewer SOURCES test_gui_systems_viewer.cpp LIBS maxq_widgets LABELS gui)
# The Transfer Functions Interconnection dialog (issue 12, item 10): signal names in the connection
# tables, the TF coefficients editable and validated, written by Run and Update Input File.
maxq_add_qtest(test_gui_tf_dialog SOURCES test_gui_tf_dialog.cpp LIBS maxq_widgets LABELS "gui;example")
# Simulation figures from the SIMULATION dataset (issue 16 item 7): a second vehicle (engines 2
# and 7) gets its own panels in `maxq-cli plot --kind time` and in the Time Simulation flow.
maxq_add_qtest(test_gui_sim_figures SOURCES test_gui_sim_figures.cpp LIBS maxq_widgets maxq_cli_lib LABELS gui)
