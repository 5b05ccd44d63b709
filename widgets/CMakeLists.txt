# The widget layer, in four targets (the Qt-free part in widgets/plot/):
#   maxq_plotspec       - PlotSpec (plain data) and the builders that turn core results into
#                         specs (Nichols, Bode, sigma, time histories, sweeps). No Qt: built even with
#                         MAXQ_BUILD_GUI=OFF, used by the CLI.
#   maxq_render         - PlotSpec -> QCustomPlot, on screen or offscreen (PNG/PDF/SVG/CSV).
#   maxq_render_plugin  - maxq_render as a loadable module (lib/maxq/plugins/maxq_render_plugin.so) that
#                         maxq-cli loads on first use, so verbs that draw nothing start without Qt.
#   maxq_widgets        - main window, Session, Prompter, dialogs, panes, on top of maxq_core.
# qcustomplot.h is included only by plot_adapter.cpp and plot_pane.cpp (about 10 s per TU).
set(MAXQ_RENDER_ABI "${PROJECT_VERSION}-${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}"
    CACHE INTERNAL "ABI tag shared by maxq-cli and its render plugin")
# widgets/plot/ holds the Qt-free headers and sources: PlotSpec, its builders and the render
# interface (render_plot.hpp); included as "plot/plot_spec.hpp" etc.
set(_plot ${CMAKE_CURRENT_SOURCE_DIR}/plot)
add_library(maxq_plotspec STATIC
  ${_plot}/plot_spec.cpp ${_plot}/plot_spec.hpp
  ${_plot}/plot_builders.cpp ${_plot}/plot_builders.hpp
  ${_plot}/sweep_plots.cpp ${_plot}/sweep_plots.hpp)
target_include_directories(maxq_plotspec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_plotspec PUBLIC maxq_analysis maxq_sim maxq_project)
target_compile_options(maxq_plotspec PRIVATE ${MAXQ_WARNINGS})
set_target_properties(maxq_plotspec PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(NOT MAXQ_BUILD_GUI)
  return()
endif()

set(_render_src
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_adapter.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot_adapter.hpp
  ${_plot}/render_plot.hpp)
add_library(maxq_render STATIC ${_render_src})
target_include_directories(maxq_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_render PUBLIC maxq_plotspec Qt6::Widgets Qt6::PrintSupport Qt6::Svg
                      QCustomPlotQt6::QCustomPlotQt6)
target_compile_options(maxq_render PRIVATE ${MAXQ_WARNINGS})
set_target_properties(maxq_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(maxq_render_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/render_plugin.cpp)
target_link_libraries(maxq_render_plugin PRIVATE maxq_render)
target_compile_options(maxq_render_plugin PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(maxq_render_plugin PRIVATE MAXQ_RENDER_ABI="${MAXQ_RENDER_ABI}")
# The core libraries it links are static: build them position-independent (CMake does this for
# the whole tree below via CMAKE_POSITION_INDEPENDENT_CODE).
set_target_properties(maxq_render_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/maxq/plugins)
# In a folder of its own below lib/maxq: a private plugin, not a library for ldconfig.
install(TARGETS maxq_render_plugin LIBRARY DESTINATION lib/maxq/plugins)

file(GLOB _w_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
list(REMOVE_ITEM _w_src ${_render_src} ${CMAKE_CURRENT_SOURCE_DIR}/render_plugin.cpp)
add_library(maxq_widgets STATIC ${_w_src} ${CMAKE_SOURCE_DIR}/resources/maxq.qrc)
target_include_directories(maxq_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_widgets PUBLIC maxq_core maxq_render Qt6::Widgets Qt6::PrintSupport
                      Qt6::Svg QCustomPlotQt6::QCustomPlotQt6)
target_compile_options(maxq_widgets PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(maxq_widgets PUBLIC MAXQ_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/data/examples")
