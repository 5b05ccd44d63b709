# maxq-cli: the command line on the engine core. The verbs are a library so tests can call them.
file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _cli_src ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(maxq_cli_lib STATIC ${_cli_src})
target_include_directories(maxq_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxq_cli_lib PUBLIC maxq_core maxq_plotspec ${CMAKE_DL_LIBS})
target_compile_definitions(maxq_cli_lib PRIVATE MAXQ_RENDER_ABI="${MAXQ_RENDER_ABI}")
target_compile_options(maxq_cli_lib PRIVATE ${MAXQ_WARNINGS})
if(MAXQ_BUILD_GUI)
  # Offscreen plots for `analyze` and `plot` come from the render plugin, loaded on first use
  # (render_client.hpp); maxq-cli itself links no Qt.
  add_dependencies(maxq_cli_lib maxq_render_plugin)
  target_compile_definitions(maxq_cli_lib PUBLIC MAXQ_HAVE_RENDER=1)
  target_compile_definitions(maxq_cli_lib PRIVATE
    MAXQ_RENDER_PLUGIN_BUILD_PATH="$<TARGET_FILE:maxq_render_plugin>")
endif()

add_executable(maxq-cli main.cpp)
target_link_libraries(maxq-cli PRIVATE maxq_cli_lib)
set_target_properties(maxq-cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The bundled example of a build-tree executable (an installed one finds <prefix>/share/maxq/examples).
target_compile_definitions(maxq_cli_lib PUBLIC MAXQ_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/data/examples")
