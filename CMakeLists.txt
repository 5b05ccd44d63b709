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

set(MAXQ_WARNINGS -Wall -Wextra -Wpedantic)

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
