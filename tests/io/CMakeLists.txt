maxq_add_qtest(test_inp_file SOURCES test_inp_file.cpp LABELS io)
maxq_add_qtest(test_qdr_file SOURCES test_qdr_file.cpp LABELS io)
maxq_add_qtest(test_matlab SOURCES test_matlab.cpp LABELS "io;octave")
maxq_add_qtest(test_stale_temp_files SOURCES test_stale_temp_files.cpp LABELS io)
