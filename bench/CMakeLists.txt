# Benchmarks: not tests. Each bench_*.cpp is one executable; tools/bench.sh runs them beside Octave.
file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_b ${_bench_src})
  get_filename_component(_n ${_b} NAME_WE)
  add_executable(${_n} ${_b})
  target_link_libraries(${_n} PRIVATE maxq_core maxq_test_systems)
  set_target_properties(${_n} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_compile_definitions(${_n} PRIVATE MAXQ_SOURCE_DIR_FOR_BENCH="${CMAKE_SOURCE_DIR}")
endforeach()
# bench_cli_process runs the maxq-cli executable as a process.
target_compile_definitions(bench_cli_process PRIVATE MAXQ_CLI_FOR_BENCH="$<TARGET_FILE:maxq-cli>")
add_dependencies(bench_cli_process maxq-cli)
