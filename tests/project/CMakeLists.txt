maxq_add_qtest(test_batch SOURCES test_batch_main.cpp test_batch.cpp test_malformed.cpp test_docs_examples.cpp LABELS project)
maxq_add_qtest(test_cli_files SOURCES test_cli_files.cpp LIBS maxq_cli_lib LABELS "project;cli")
# Hostile input files through the maxq-cli process (exit codes, messages, memory, no writes outside).
maxq_add_qtest(test_hostile_inputs SOURCES test_hostile_inputs.cpp LIBS maxq_core LABELS "project;cli")
target_compile_definitions(test_hostile_inputs PRIVATE MAXQ_CLI_PATH="$<TARGET_FILE:maxq-cli>")
add_dependencies(test_hostile_inputs maxq-cli)
if(MAXQ_BUILD_GUI)
  target_compile_definitions(test_hostile_inputs PRIVATE MAXQ_HAVE_RENDER=1)
endif()
