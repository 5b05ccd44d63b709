cmake_minimum_required(VERSION 3.25)
project(MaxQ VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAXQ_BUILD_GUI "Build the Qt workbench (widgets/, app/gui)" ON)
option(MAXQ_BUILD_TESTS "Build the tests" ON)
option(MAXQ_BUILD_BENCH "Build the benchmarks" ON)

option(MAXQ_SANITIZE "Build everything with ASan + UBSan (float-cast-overflow included), no recovery" OFF)
option(MAXQ_BUILD_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; implies MAXQ_SANITIZE)" OFF)

option(MAXQ_WERROR "Treat compiler warnings as errors (tools/build.sh, and so CI, turns it on)" OFF)

set(MAXQ_WARNINGS -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict inside std::string (concatenation, one-character assignment) for
  # buffers that cannot overlap, with sizes of 2^63 bytes (GCC bug 105329); off for GCC 12 only.
  list(APPEND MAXQ_WARNINGS -Wno-restrict)
endif()
if(MAXQ_WERROR)
  list(APPEND MAXQ_WARNINGS -Werror)
endif()

# Sanitizers apply to every target (core, CLI, tests, harnesses); docs/reliability.md.
if(MAXQ_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MAXQ_BUILD_FUZZ=ON needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(MAXQ_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MAXQ_SANITIZE)
  set(_maxq_san -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
  add_compile_options(${_maxq_san} -fno-omit-frame-pointer)
  add_link_options(${_maxq_san})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(Threads REQUIRED)
# The render plugin (a shared module) links the static core libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_subdirectory(core)

if(MAXQ_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets PrintSupport Svg Test)
  find_package(QCustomPlotQt6 REQUIRED CONFIG)
  set(CMAKE_AUTOMOC ON)
  set(CMAKE_AUTORCC ON)
endif()
# widgets/ always builds its Qt-free plot-spec library; its Qt targets only with MAXQ_BUILD_GUI.
add_subdirectory(widgets)
add_subdirectory(app/cli)
if(MAXQ_BUILD_GUI)
  add_subdirectory(app/gui)
endif()

# Install rules, the Debian package and the tarball (CPack); before tests/ (the install test
# reads its settings).
add_subdirectory(packaging)

# Deterministic test systems (tests/support/test_systems.hpp): Qt-free, shared by the tests and
# the benchmarks, never part of the installed product.
if(MAXQ_BUILD_TESTS OR MAXQ_BUILD_BENCH)
  add_library(maxq_test_systems STATIC ${CMAKE_SOURCE_DIR}/tests/support/test_systems.cpp)
  target_include_directories(maxq_test_systems PUBLIC ${CMAKE_SOURCE_DIR}/tests/support)
  target_link_libraries(maxq_test_systems PUBLIC maxq_linear)
  target_compile_options(maxq_test_systems PRIVATE ${MAXQ_WARNINGS})
  set_target_properties(maxq_test_systems PROPERTIES AUTOMOC OFF)
endif()

if(MAXQ_BUILD_TESTS)
  enable_testing()
  find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
  add_subdirectory(tests)
endif()

if(MAXQ_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(MAXQ_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
