cmake_minimum_required(VERSION 3.16)

# The version is defined once, in include/hotrack/version.h; CMake reads it from there.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/hotrack/version.h" _hotrack_version_lines
     REGEX "^#define HOTRACK_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _hotrack_version_lines)
  if(_line MATCHES "^#define HOTRACK_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)$")
    set(_hotrack_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()
project(hotrack
  VERSION ${_hotrack_MAJOR}.${_hotrack_MINOR}.${_hotrack_PATCH}
  DESCRIPTION "Real-time joint tracking of a hand and a rigid object from RGB-D"
  LANGUAGES CXX)

set(HOTRACK_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(HOTRACK_IS_TOP_LEVEL ON)
endif()

option(HOTRACK_BUILD_TESTS "Build the test suite" ${HOTRACK_IS_TOP_LEVEL})
option(HOTRACK_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ${HOTRACK_IS_TOP_LEVEL})
option(HOTRACK_BUILD_TOOLS "Build the hotrack command-line tool" ${HOTRACK_IS_TOP_LEVEL})
option(HOTRACK_BUILD_EXAMPLES "Build the examples" ${HOTRACK_IS_TOP_LEVEL})
option(HOTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HOTRACK_SANITIZE_THREAD "Build with ThreadSanitizer (not with HOTRACK_SANITIZE)" OFF)
option(HOTRACK_CLANG_TIDY "Run clang-tidy on the library sources when it is found" OFF)

if(HOTRACK_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HotrackCompilerOptions)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Threads REQUIRED)
# zlib: the CRC-32 of the forest files and of PNG headers (src/forest/forest_io.cc).
find_package(ZLIB REQUIRED)
# Highway: portable SIMD with run-time dispatch for the energy kernels (Debian libhwy-dev).
find_package(hwy REQUIRED)
# tinygltf (Debian libtinygltf-dev): reads the skinned glTF 2.0 hand mesh (src/sim/mesh_hand.cc).
# Only its header is used, compiled once into the library (src/sim/tinygltf_impl.cc) without
# image support, so neither the library nor its users link Debian's libtinygltf.so; its JSON
# parser is nlohmann-json (a header, too).
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h)
if(NOT TINYGLTF_INCLUDE_DIR)
  message(FATAL_ERROR "tiny_gltf.h not found: install libtinygltf-dev (scripts/setup.sh)")
endif()
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src)
if(HOTRACK_BUILD_TESTS OR HOTRACK_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)  # fixtures over private code, outside the library
endif()

if(HOTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HOTRACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(HOTRACK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# Python bindings (python/, docs/python.md): on at top level when pybind11 (Debian pybind11-dev),
# Python 3's headers (python3-dev) and NumPy (python3-numpy) are found; off as a subproject
# (add_subdirectory) unless asked for. Debian's /usr/bin/python3 is preferred over whatever
# `python3` is first on PATH (a pyenv shim, say); -DPython3_EXECUTABLE=... chooses another.
set(_hotrack_python_default OFF)
if(HOTRACK_IS_TOP_LEVEL OR HOTRACK_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(HOTRACK_IS_TOP_LEVEL AND Python3_FOUND AND pybind11_FOUND)
    set(_hotrack_python_default ON)
  endif()
endif()
option(HOTRACK_PYTHON "Build the Python bindings (python/)" ${_hotrack_python_default})
if(HOTRACK_PYTHON)
  add_subdirectory(python)
endif()
