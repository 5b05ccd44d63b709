add_executable(maxq main.cpp)
target_link_libraries(maxq PRIVATE maxq_widgets)
set_target_properties(maxq PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
