# The install test (label "packaging"): build the .deb and the tarball with CPack, unpack, run,
# validate, lint; tests/packaging/packaging_test.sh has one step per test. The first test makes
# the package (a fixture the others need). Needs the GUI build (the package holds maxq).
if(NOT MAXQ_BUILD_GUI)
  return()
endif()
set(_work ${MAXQ_TEST_TMP}/packaging)
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/packaging_test.sh)
foreach(step deb run readonly validate lintian broken)
  add_test(NAME packaging_${step}
           COMMAND bash ${_script} ${step} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${_work} ${PROJECT_VERSION} ${MAXQ_APP_ID})
  set_tests_properties(packaging_${step} PROPERTIES LABELS "packaging" TIMEOUT 600
                       ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
  if(step STREQUAL "deb")
    set_tests_properties(packaging_${step} PROPERTIES FIXTURES_SETUP maxq_package)
  else()
    set_tests_properties(packaging_${step} PROPERTIES FIXTURES_REQUIRED maxq_package)
  endif()
endforeach()
