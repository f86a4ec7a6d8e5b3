# Examples. Each is a plain program over the public API: it links hotrack::hotrack only
# (docs/examples.md). This file serves both the main build (HOTRACK_BUILD_EXAMPLES, programs in
# build/examples/) and a build of its own against an installed copy, exactly as a user builds:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/hotrack && cmake --build build-examples
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(hotrack_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  option(HOTRACK_EXAMPLES_TESTS "Register the examples' tests with ctest" OFF)
  if(HOTRACK_EXAMPLES_TESTS)
    enable_testing()
  endif()
endif()
if(NOT TARGET hotrack::hotrack)
  find_package(hotrack REQUIRED)
endif()

# Tests of the examples run with the main suite, or standalone with HOTRACK_EXAMPLES_TESTS.
set(HOTRACK_EXAMPLES_WITH_TESTS OFF)
if(HOTRACK_BUILD_TESTS OR HOTRACK_EXAMPLES_TESTS)
  set(HOTRACK_EXAMPLES_WITH_TESTS ON)
endif()

# The main build's warning flags; a standalone build uses the same ones.
add_library(hotrack_example_flags INTERFACE)
if(TARGET hotrack_warnings)
  target_link_libraries(hotrack_example_flags INTERFACE hotrack_warnings)
elseif(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hotrack_example_flags INTERFACE -Wall -Wextra -Wpedantic)
endif()

# hotrack_add_example(<name> <sources...> [INSTALL] [LINK <targets...>]): an example program in
# the build tree's examples/ (or the subfolder of the calling CMakeLists.txt). INSTALL: a tool a
# user runs (the colour picker, the OpenNI2 programs), installed into bin/ beside `hotrack`.
include(GNUInstallDirs)
function(hotrack_add_example name)
  cmake_parse_arguments(ARG "INSTALL" "" "LINK" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE hotrack::hotrack hotrack_example_flags ${ARG_LINK})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(ARG_INSTALL)
    set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# The examples parse their options with CLI11 (Debian libcli11-dev, header only), as the hotrack
# tool does; without it they are skipped.
find_path(HOTRACK_EXAMPLES_CLI11_DIR CLI/CLI.hpp)
if(HOTRACK_EXAMPLES_CLI11_DIR)
  foreach(_example write_sequence minimal_track bench_recorded)
    hotrack_add_example(${_example} ${_example}/main.cc)
    target_include_directories(${_example} PRIVATE ${HOTRACK_EXAMPLES_CLI11_DIR})
  endforeach()
else()
  message(STATUS "hotrack examples: write_sequence, minimal_track and bench_recorded skipped "
                 "(CLI11 not found)")
endif()

# The colour picker shows a window when it can: it needs OpenCV's highgui.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs highgui)
if(OpenCV_FOUND AND HOTRACK_EXAMPLES_CLI11_DIR)
  hotrack_add_example(color_picker color_picker/main.cc INSTALL
                      LINK opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
  target_include_directories(color_picker PRIVATE ${HOTRACK_EXAMPLES_CLI11_DIR})
else()
  message(STATUS "hotrack examples: color_picker skipped (OpenCV highgui or CLI11 not found)")
endif()

# A custom energy term added to the tracker (its own folder and CMakeLists.txt).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/custom_term/CMakeLists.txt)
  add_subdirectory(custom_term)
endif()

# The OpenNI2 capture adapter and its programs, when OpenNI2 is installed.
add_subdirectory(openni2)

if(HOTRACK_EXAMPLES_WITH_TESTS)
  # Each example runs in the suite on small inputs: a broken example fails it.
  set(_seq ${CMAKE_CURRENT_BINARY_DIR}/example_sequence)
  if(TARGET write_sequence)
    add_test(NAME examples/write_sequence COMMAND write_sequence ${_seq} 8)
    set_tests_properties(examples/write_sequence PROPERTIES LABELS examples
                         FIXTURES_SETUP example_sequence)
    add_test(NAME examples/minimal_track COMMAND minimal_track 4)
    set_tests_properties(examples/minimal_track PROPERTIES LABELS examples)
    add_test(NAME examples/bench_recorded
             COMMAND bench_recorded ${_seq} --frames 2 --min-time 0.01)
    set_tests_properties(examples/bench_recorded PROPERTIES LABELS examples
                         FIXTURES_REQUIRED example_sequence)
    # --help is help (it was read as a file name or a number before CLI11), and a value out of
    # range an error naming the option; the values are checked before anything is read or written.
    add_test(NAME examples/write_sequence_help COMMAND write_sequence --help)
    set_tests_properties(examples/write_sequence_help PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "Frames to write; 1 to 100000, default 30")
    add_test(NAME examples/write_sequence_bad_arg
             COMMAND write_sequence ${CMAKE_CURRENT_BINARY_DIR}/example_sequence_bad_arg 0)
    set_tests_properties(examples/write_sequence_bad_arg PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "FRAMES: Value 0 not in range 1 to 100000")
    add_test(NAME examples/minimal_track_help COMMAND minimal_track --help)
    set_tests_properties(examples/minimal_track_help PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "Frames to render and track[^\n]*1 to 100000, default 10")
    add_test(NAME examples/minimal_track_bad_arg COMMAND minimal_track 4x)
    set_tests_properties(examples/minimal_track_bad_arg PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "FRAMES: Value 4x not in range 1 to 100000")
    add_test(NAME examples/bench_recorded_help COMMAND bench_recorded --help)
    set_tests_properties(examples/bench_recorded_help PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "--min-time[^\n]*\n *Least time[^\n]*more than 0 and at most 60, default 0.2")
    add_test(NAME examples/bench_recorded_bad_arg COMMAND bench_recorded ${_seq} --min-time 0)
    set_tests_properties(examples/bench_recorded_bad_arg PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "--min-time: Value 0 not in range")
  endif()
  if(TARGET color_picker)
    add_test(NAME examples/color_picker
             COMMAND color_picker ${_seq} --frame 0 --at 193,120 --mask ${_seq}_mask.png)
    set_tests_properties(examples/color_picker PROPERTIES LABELS examples
                         FIXTURES_REQUIRED example_sequence ENVIRONMENT "DISPLAY=")
    # --help is help (it was read as a file name before CLI11), and a bad --at an error naming it.
    add_test(NAME examples/color_picker_help COMMAND color_picker --help)
    set_tests_properties(examples/color_picker_help PROPERTIES LABELS examples
                         PASS_REGULAR_EXPRESSION "--rect[^\n]*X,Y,W,H")
    add_test(NAME examples/color_picker_bad_at COMMAND color_picker ${_seq} --at 12)
    set_tests_properties(examples/color_picker_bad_at PROPERTIES LABELS examples
                         FIXTURES_REQUIRED example_sequence
                         PASS_REGULAR_EXPRESSION "--at 12: must be X,Y")
  endif()
endif()
