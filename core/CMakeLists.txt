# The engine core: plain C++ with Eigen and SUNDIALS, never Qt.
# One static library per module; sources are globbed per folder so a new file is picked up
# without editing this list. Dependencies point one way:
#   common <- linear <- io <- {vehicle, analysis, sim} <- project (datasets, batch runner)

function(maxq_core_module name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(_src)
    add_library(${name} STATIC ${_src})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(${name} PRIVATE ${MAXQ_WARNINGS})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

maxq_core_module(maxq_common   common   Eigen3::Eigen)
# common/version.hpp: the version of project(MaxQ VERSION ...), for --version and the About box.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/common/version.hpp.in ${CMAKE_BINARY_DIR}/generated/common/version.hpp @ONLY)
target_include_directories(maxq_common PUBLIC ${CMAKE_BINARY_DIR}/generated)
maxq_core_module(maxq_linear   linear   maxq_common)
maxq_core_module(maxq_io       io       maxq_linear)
maxq_core_module(maxq_vehicle  vehicle  maxq_io)
maxq_core_module(maxq_analysis analysis maxq_linear Threads::Threads)
maxq_core_module(maxq_sim      sim      maxq_io SUNDIALS::cvode SUNDIALS::nvecserial
                                        SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
maxq_core_module(maxq_project  project  maxq_io maxq_vehicle maxq_analysis maxq_sim)

# Everything in the core, for the CLI, the GUI and the tests.
add_library(maxq_core INTERFACE)
target_link_libraries(maxq_core INTERFACE maxq_project)
