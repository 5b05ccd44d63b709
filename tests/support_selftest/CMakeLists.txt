maxq_add_qtest(test_support_selftest SOURCES test_support_selftest.cpp LABELS "support")
