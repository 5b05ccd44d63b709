maxq_add_qtest(test_sweep SOURCES test_sweep.cpp LIBS maxq_cli_lib Qt6::Core LABELS "sweep;example")
add_dependencies(test_sweep maxq-cli)
target_compile_definitions(test_sweep PRIVATE MAXQ_CLI_PATH="$<TARGET_FILE:maxq-cli>")
