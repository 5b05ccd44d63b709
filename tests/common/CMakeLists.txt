maxq_add_qtest(test_json SOURCES test_json.cpp)
maxq_add_qtest(test_input_policy SOURCES test_input_policy.cpp LIBS maxq_core LABELS "common")
maxq_add_qtest(test_core_hygiene SOURCES test_core_hygiene.cpp LIBS maxq_core LABELS "common")
