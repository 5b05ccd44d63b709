maxq_add_qtest(test_batch SOURCES test_batch_main.cpp test_batch.cpp test_malformed.cpp test_docs_examples.cpp LABELS project)
maxq_add_qtest(test_cli_files SOURCES test_cli_files.cpp LIBS maxq_cli_lib LABELS "project;cli")
