# Project folders: the write guard for read-only and installed example folders, the copy of the
# bundled example (core project/project_folder.hpp) and the CLI verbs that use them.
maxq_add_qtest(test_project_folder SOURCES test_project_folder.cpp LIBS maxq_cli_lib LABELS "project;cli")
