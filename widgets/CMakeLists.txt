# The Qt widget layer: main window, dialogs, plot panes, on top of maxq_core.
file(GLOB _w_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
add_library(maxq_widgets STATIC ${_w_src} ${CMAKE_SOURCE_DIR}/resources/maxq.qrc)
target_include_directories(maxq_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_widgets PUBLIC maxq_core Qt6::Widgets Qt6::PrintSupport Qt6::Svg
                      QCustomPlotQt6::QCustomPlotQt6)
target_compile_options(maxq_widgets PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(maxq_widgets PUBLIC MAXQ_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/data/examples")
