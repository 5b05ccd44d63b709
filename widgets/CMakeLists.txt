# The Qt widget layer, in two targets:
#   maxq_render  - PlotSpec (plain data) -> QCustomPlot, on screen or offscreen (PNG/PDF/SVG/CSV).
#                  Its public headers plot_spec.hpp and render_plot.hpp have no Qt types, so the
#                  CLI can link it for `maxq-cli plot` / `analyze` without seeing Qt.
#   maxq_widgets - main window, Session, Prompter, dialogs, panes, on top of maxq_core.
# qcustomplot.h is included only by plot_adapter.cpp and plot_pane.cpp (about 10 s per TU).
set(_render_src
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_spec.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot_spec.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_adapter.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot_adapter.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_builders.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot_builders.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep_plots.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sweep_plots.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render_plot.hpp)
add_library(maxq_render STATIC ${_render_src})
target_include_directories(maxq_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_render PUBLIC maxq_analysis maxq_sim maxq_project Qt6::Widgets Qt6::PrintSupport Qt6::Svg
                      QCustomPlotQt6::QCustomPlotQt6)
target_compile_options(maxq_render PRIVATE ${MAXQ_WARNINGS})

file(GLOB _w_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
list(REMOVE_ITEM _w_src ${_render_src})
add_library(maxq_widgets STATIC ${_w_src} ${CMAKE_SOURCE_DIR}/resources/maxq.qrc)
target_include_directories(maxq_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_widgets PUBLIC maxq_core maxq_render Qt6::Widgets Qt6::PrintSupport
                      Qt6::Svg QCustomPlotQt6::QCustomPlotQt6)
target_compile_options(maxq_widgets PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(maxq_widgets PUBLIC MAXQ_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/data/examples")
