maxq_add_gtest(test_json SOURCES test_json.cpp)
