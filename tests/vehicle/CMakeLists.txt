maxq_add_gtest(test_vehicle_model SOURCES test_vehicle_model.cpp LABELS vehicle)
maxq_add_gtest(test_mixing_logic SOURCES test_mixing_logic.cpp LABELS vehicle)
maxq_add_gtest(test_actuators SOURCES test_actuators.cpp LABELS vehicle)
