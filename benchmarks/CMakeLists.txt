find_package(benchmark REQUIRED)

# One executable per benchmarks/*_bench.cc, linked to the static twin so private kernels can
# be timed. Each is also registered as a ctest smoke run (label "benchmark"), so a broken
# benchmark fails the suite; the real measurements are run by hand as docs/benchmarks.md shows
# (build/benchmarks/<name>_bench, with --benchmark_out=FILE.json to keep a run to compare).
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(_src IN LISTS _benches)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE hotrack_fixtures benchmark::benchmark hotrack_warnings)
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
  if(HOTRACK_BUILD_TESTS)
    add_test(NAME benchmark/${_name}_smoke
             COMMAND ${_name} --benchmark_min_time=0.01 --benchmark_repetitions=1)
    set_tests_properties(benchmark/${_name}_smoke PROPERTIES LABELS "benchmark")
  endif()
endforeach()
