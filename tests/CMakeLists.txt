# Tests: one folder per core module (and gui/), each with its own CMakeLists.txt.
# maxq_add_qtest(NAME SOURCES source... LIBS lib... LABELS label...) builds one QtTest program
# (QTEST_GUILESS_MAIN for core tests, moc on) linked with maxq_test_support, and registers it.
# Tests that call Octave get the label "octave"; MAXQ_OCTAVE is the interpreter's path.

find_program(MAXQ_OCTAVE NAMES octave-cli octave)
set(MAXQ_TEST_TMP ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${MAXQ_TEST_TMP})

# tests/support: the one test-support library (QtTest comparisons that name the worst entry, scratch
# folders, the Octave runner, CSV reading, the example project, seeded systems and test vehicles).
add_library(maxq_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
target_include_directories(maxq_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(maxq_test_support PUBLIC maxq_core maxq_test_systems Qt6::Test Eigen3::Eigen)
target_compile_options(maxq_test_support PRIVATE ${MAXQ_WARNINGS})
target_compile_definitions(maxq_test_support PUBLIC
  MAXQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MAXQ_TEST_TMP="${MAXQ_TEST_TMP}"
  MAXQ_OCTAVE="${MAXQ_OCTAVE}")

function(maxq_add_qtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE maxq_test_support ${T_LIBS})
  target_compile_options(${name} PRIVATE ${MAXQ_WARNINGS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 LABELS "${T_LABELS}"
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;OPENBLAS_NUM_THREADS=1;MALLOC_MMAP_THRESHOLD_=100000000;MALLOC_TRIM_THRESHOLD_=1000000000")
endfunction()

file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d ${_test_dirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    get_filename_component(_n ${_d} NAME)
    if(_n STREQUAL "gui" AND NOT MAXQ_BUILD_GUI)
      continue()
    endif()
    add_subdirectory(${_d})
  endif()
endforeach()
