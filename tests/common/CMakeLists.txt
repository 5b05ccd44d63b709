maxq_add_qtest(test_json SOURCES test_json.cpp)
