# custom_term: a term of one's own added to the tracker (docs/api.md, "Terms of your own").
# Included by examples/CMakeLists.txt (in the hotrack build, or in a build of examples/ against
# an installed copy), or configured on its own against an installed hotrack as a user's project:
#   cmake -S examples/custom_term -B build-custom-term -DCMAKE_PREFIX_PATH=/path/to/prefix
if(NOT TARGET hotrack::hotrack)
  cmake_minimum_required(VERSION 3.16)
  project(hotrack_custom_term LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(hotrack REQUIRED)
endif()

# Its options are parsed with CLI11 (Debian libcli11-dev, header only); without it, it is skipped.
find_path(HOTRACK_EXAMPLES_CLI11_DIR CLI/CLI.hpp)
if(NOT HOTRACK_EXAMPLES_CLI11_DIR)
  message(STATUS "hotrack examples: custom_term skipped (CLI11 not found)")
  return()
endif()

if(COMMAND hotrack_add_example)
  hotrack_add_example(custom_term main.cc)  # examples/CMakeLists.txt's flags and output folder
else()
  add_executable(custom_term main.cc)
  target_link_libraries(custom_term PRIVATE hotrack::hotrack)
  if(TARGET hotrack_warnings)
    target_link_libraries(custom_term PRIVATE hotrack_warnings)
  elseif(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(custom_term PRIVATE -Wall -Wextra -Wpedantic)
  endif()
endif()
target_include_directories(custom_term PRIVATE ${HOTRACK_EXAMPLES_CLI11_DIR})

if(HOTRACK_EXAMPLES_WITH_TESTS)
  # A short run: the gradient check and 20 frames tracked without and with the term.
  add_test(NAME examples/custom_term COMMAND custom_term 20)
  set_tests_properties(examples/custom_term PROPERTIES LABELS examples)
  # --help is help, and a bad FRAMES (checked before anything is generated) an error naming it.
  add_test(NAME examples/custom_term_help COMMAND custom_term --help)
  set_tests_properties(examples/custom_term_help PROPERTIES LABELS examples
                       PASS_REGULAR_EXPRESSION "SEQUENCE_DIR NX NY NZ D: your recording")
  add_test(NAME examples/custom_term_bad_arg COMMAND custom_term 0)
  set_tests_properties(examples/custom_term_bad_arg PROPERTIES LABELS examples
                       PASS_REGULAR_EXPRESSION "FRAMES: Value 0 not in range 1 to 100000")
endif()
