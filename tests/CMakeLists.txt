find_package(GTest REQUIRED)
# HOTRACK_FUZZ and hotrack_add_fuzzer(), for the libFuzzer targets (off by default).
include(HotrackFuzz)

# hotrack_add_module_tests(<module> LINK <target>): one executable per tests/<module>/*_test.cc,
# registered with ctest as "<module>/<file name>" (e.g. io/sequence_test). One ctest entry per
# file, not per gtest case: a process per case costs more than most cases take. Run one case
# with the executable itself: build/tests/io_sequence_test --gtest_filter='SequenceReader.*'.
# LINK hotrack          — the shared library, public API only (proves the exports);
# LINK hotrack_internal — the static twin, for tests of private code under src/.
# INTERNAL <name>...    — these files (e.g. png_header_test) link hotrack_internal instead: the
#                         private pieces of a module whose other tests use the public API.
function(hotrack_add_module_tests module)
  cmake_parse_arguments(ARG "" "LINK" "LABELS;INTERNAL" ${ARGN})
  file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
  foreach(_src IN LISTS _tests)
    get_filename_component(_name ${_src} NAME_WE)
    set(_target ${module}_${_name})
    set(_link ${ARG_LINK})
    if(_name IN_LIST ARG_INTERNAL)
      set(_link hotrack_internal)
    endif()
    add_executable(${_target} ${_src})
    target_link_libraries(${_target} PRIVATE hotrack_test_support ${_link} GTest::gtest_main
                                             GTest::gmock hotrack_warnings)
    set_target_properties(${_target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    add_test(NAME ${module}/${_name} COMMAND ${_target} --gtest_brief=1)
    set_tests_properties(${module}/${_name} PROPERTIES LABELS "${module};${ARG_LABELS}")
  endforeach()
endfunction()

# Helpers shared by tests (temporary directories, small synthetic sequences).
add_library(hotrack_test_support STATIC support/test_support.cc)
target_include_directories(hotrack_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hotrack_test_support PUBLIC hotrack_headers opencv_imgcodecs)
target_compile_definitions(hotrack_test_support PUBLIC
  HOTRACK_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}"
  HOTRACK_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(module core io eval model gmm segmentation sim energy optim classify forest tracker cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

add_subdirectory(packaging)

# libFuzzer targets for the readers of outside data and for track() (listed in
# tests/fuzz/CMakeLists.txt; docs/building.md, "Fuzz targets"): clang with -DHOTRACK_FUZZ=ON only.
if(HOTRACK_FUZZ)
  add_subdirectory(fuzz)
endif()

# The accuracy run on the six full-length generated sequences with every ablation
# (scripts/accuracy.sh, docs/accuracy.md): minutes of work, so it carries the label "long" and
# is left out of the default suite. With CHECK_GOAL=1 it fails unless the full tracker meets
# the goal (combined <= 10 mm, >= 98 % of frames under 30 mm).
add_test(NAME accuracy/six_sequences
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/accuracy.sh ${PROJECT_BINARY_DIR}/accuracy)
set_tests_properties(accuracy/six_sequences PROPERTIES
  LABELS "long;accuracy"
  ENVIRONMENT "HOTRACK=$<TARGET_FILE:hotrack_cli>;CHECK_GOAL=1")
