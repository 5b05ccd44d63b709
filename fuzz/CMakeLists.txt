# libFuzzer harnesses (MAXQ_BUILD_FUZZ=ON, clang only; docs/reliability.md). The whole tree is then
# compiled with -fsanitize=fuzzer-no-link plus the sanitizers of MAXQ_SANITIZE (forced on), and
# each harness links -fsanitize=fuzzer. tools/fuzz.sh builds the starting corpus and runs them; the
# ctest label "fuzz" runs each for MAXQ_FUZZ_CI_SECONDS (60 s) through tools/fuzz.sh.
set(MAXQ_FUZZ_CI_SECONDS 60 CACHE STRING "Seconds per harness for the ctest label 'fuzz'")
set(MAXQ_FUZZ_CI_SEED 1 CACHE STRING "libFuzzer -seed of the ctest label 'fuzz' (repeatable runs)")

# The file-format harnesses need only the io module (they build fast); the dataset harnesses
# link the whole core through maxq_fuzz_common (scratch folder, the example's systems).
add_library(maxq_fuzz_common STATIC fuzz_common.cpp)
target_link_libraries(maxq_fuzz_common PUBLIC maxq_core)
target_include_directories(maxq_fuzz_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(maxq_fuzz_common PRIVATE MAXQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(maxq_fuzz_common PRIVATE ${MAXQ_WARNINGS})

function(maxq_add_fuzzer name)
  cmake_parse_arguments(F "" "KEYWORD" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE ${MAXQ_WARNINGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(F_KEYWORD)
    # fuzz_dataset.cpp is compiled once (maxq_fuzz_dataset); the keyword is a one-line TU.
    set(_kw ${CMAKE_CURRENT_BINARY_DIR}/${name}_keyword.cpp)
    file(CONFIGURE OUTPUT ${_kw} CONTENT
      "extern const char* const maxqFuzzKeyword;\nconst char* const maxqFuzzKeyword = \"${F_KEYWORD}\";\n")
    target_sources(${name} PRIVATE ${_kw})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  if(MAXQ_BUILD_TESTS)
    add_test(NAME ${name} COMMAND bash ${CMAKE_SOURCE_DIR}/tools/fuzz.sh ${MAXQ_FUZZ_CI_SECONDS} ${name})
    set_tests_properties(${name} PROPERTIES LABELS "fuzz" TIMEOUT 900
      ENVIRONMENT "MAXQ_FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR};MAXQ_FUZZ_NO_BUILD=1;MAXQ_FUZZ_SEED=${MAXQ_FUZZ_CI_SEED}")
  endif()
endfunction()

maxq_add_fuzzer(fuzz_inp SOURCES fuzz_inp.cpp LIBS maxq_io)
maxq_add_fuzzer(fuzz_qdr SOURCES fuzz_qdr.cpp LIBS maxq_io)
maxq_add_fuzzer(fuzz_mfile SOURCES fuzz_mfile.cpp LIBS maxq_io)
maxq_add_fuzzer(fuzz_ascii SOURCES fuzz_ascii.cpp LIBS maxq_io)
maxq_add_fuzzer(fuzz_input_table SOURCES fuzz_input_table.cpp ${CMAKE_SOURCE_DIR}/core/sim/input_table.cpp
                LIBS maxq_io)
maxq_add_fuzzer(fuzz_run_csv SOURCES fuzz_run_csv.cpp LIBS maxq_sim)

# One harness per dataset kind: fuzz_dataset.cpp compiled once, plus the keyword of each.
add_library(maxq_fuzz_dataset OBJECT fuzz_dataset.cpp)
target_link_libraries(maxq_fuzz_dataset PUBLIC maxq_fuzz_common)
target_compile_options(maxq_fuzz_dataset PRIVATE ${MAXQ_WARNINGS})
foreach(_kind
    "vehicle|FLIGHT VEHICLE INPUT DATA"
    "mixing|MIXING LOGIC MATRIX"
    "actuator|ACTUATOR MODEL"
    "transfer_functions|SYSTEM OF TRANSFER FUNCTIONS"
    "interconnection|INTERCONNECTION OF SYSTEMS"
    "frequency_analysis|FREQUENCY CONTROL ANALYSIS"
    "simulation|SIMULATION"
    "convert|CONVERT TO MATLAB FORMAT"
    "import|IMPORT FROM MATLAB FORMAT"
    "trim|TRIM / STATIC PERFORMANCE ANALYSIS")
  string(REPLACE "|" ";" _kv "${_kind}")
  list(GET _kv 0 _n)
  list(GET _kv 1 _k)
  maxq_add_fuzzer(fuzz_ds_${_n} SOURCES $<TARGET_OBJECTS:maxq_fuzz_dataset> KEYWORD "${_k}" LIBS maxq_fuzz_common)
endforeach()
