# The Python bindings: the package `hotrack` (python/hotrack/*.py, *.pyi) around the pybind11
# extension `hotrack._hotrack` (python/src/*.cc), built into <build>/python/hotrack so that
# PYTHONPATH=<build>/python imports it from the build tree. docs/python.md.
#
# Reached from the top-level CMakeLists.txt when HOTRACK_PYTHON is ON, after
# find_package(Python3 ... Development.Module NumPy) and find_package(pybind11 CONFIG).
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "HOTRACK_PYTHON needs pybind11 (Debian pybind11-dev), Python 3's headers "
                      "(python3-dev) and NumPy (python3-numpy): scripts/setup.sh installs them")
endif()
message(STATUS "hotrack: Python bindings for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
               "pybind11 ${pybind11_VERSION}")

include(GNUInstallDirs)

set(HOTRACK_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/hotrack)
file(GLOB _hotrack_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# NO_EXTRAS: no link-time optimisation (a serial LTO link costs a minute, the call overhead
# it could save is a few microseconds) and no stripping.
pybind11_add_module(hotrack_python MODULE NO_EXTRAS ${_hotrack_python_sources})
target_include_directories(hotrack_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hotrack_python PRIVATE hotrack::hotrack Threads::Threads hotrack_warnings)
target_compile_definitions(hotrack_python PRIVATE
  HOTRACK_PYTHON_VERSION_INFO="${PROJECT_VERSION}")

# Where `cmake --install` puts the package: <prefix>/<HOTRACK_PYTHON_INSTALL_DIR>/hotrack. The
# default is the interpreter's own layout relative to its prefix (Debian:
# lib/python3/dist-packages), so that PYTHONPATH=<prefix>/lib/python3/dist-packages finds it.
if(NOT DEFINED HOTRACK_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig as s; n = 'deb_system' if 'deb_system' in s.get_scheme_names() else 'posix_prefix'; print(s.get_path('platlib', n, vars={'platbase': '', 'base': ''}).lstrip('/'))"
    OUTPUT_VARIABLE _hotrack_platlib OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _hotrack_platlib)
    set(_hotrack_platlib "lib/python3/dist-packages")
  endif()
  set(HOTRACK_PYTHON_INSTALL_DIR "${_hotrack_platlib}" CACHE STRING
      "Where cmake --install puts the Python package hotrack, relative to the prefix")
endif()
# The installed module finds the installed libhotrack.so from where it lies; a copy of
# the SONAME link of libhotrack.so put next to it (the wheel, python/build_backend/hotrack_build.py) is
# found too.
file(RELATIVE_PATH _hotrack_python_to_lib
     /${HOTRACK_PYTHON_INSTALL_DIR}/hotrack /${CMAKE_INSTALL_LIBDIR})
set_target_properties(hotrack_python PROPERTIES
  OUTPUT_NAME _hotrack
  LIBRARY_OUTPUT_DIRECTORY ${HOTRACK_PYTHON_PACKAGE_DIR}
  INSTALL_RPATH "$ORIGIN;$ORIGIN/${_hotrack_python_to_lib}")

# The pure-Python parts of the package, copied next to the extension whenever they change.
set(_hotrack_python_files __init__.py __init__.pyi py.typed)
set(_hotrack_python_copies "")
foreach(_file IN LISTS _hotrack_python_files)
  add_custom_command(
    OUTPUT ${HOTRACK_PYTHON_PACKAGE_DIR}/${_file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/hotrack/${_file}
            ${HOTRACK_PYTHON_PACKAGE_DIR}/${_file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hotrack/${_file}
    COMMENT "hotrack python: ${_file}")
  list(APPEND _hotrack_python_copies ${HOTRACK_PYTHON_PACKAGE_DIR}/${_file})
endforeach()
add_custom_target(hotrack_python_files ALL DEPENDS ${_hotrack_python_copies})
add_dependencies(hotrack_python hotrack_python_files)

install(TARGETS hotrack_python
  LIBRARY DESTINATION ${HOTRACK_PYTHON_INSTALL_DIR}/hotrack COMPONENT python)
foreach(_file IN LISTS _hotrack_python_files)
  install(FILES hotrack/${_file} DESTINATION ${HOTRACK_PYTHON_INSTALL_DIR}/hotrack
          COMPONENT python)
endforeach()

# A C++ twin of bench_overhead.py's loop: the same frames and options through Tracker::track,
# so that the Python call's overhead is measured against the C++ call (python/bench_overhead.py).
add_executable(hotrack_py_bench_cpp bench/track_loop.cc)
target_link_libraries(hotrack_py_bench_cpp PRIVATE hotrack::hotrack hotrack_warnings)
set_target_properties(hotrack_py_bench_cpp PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

if(HOTRACK_BUILD_TESTS)
  # The pytest suite (python/tests), in ctest as python/pytest. It needs the CLI for the
  # comparison with `hotrack track` (skipped without it).
  set(_hotrack_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
                          "MPLBACKEND=Agg"
                          "HOTRACK_PY_BENCH_CPP=$<TARGET_FILE:hotrack_py_bench_cpp>")
  if(TARGET hotrack_cli)
    list(APPEND _hotrack_python_env "HOTRACK_CLI=$<TARGET_FILE:hotrack_cli>")
  endif()
  add_test(NAME python/pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/tests -q
                   -p no:cacheprovider
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python/pytest PROPERTIES
    LABELS python
    ENVIRONMENT "${_hotrack_python_env}"
    TIMEOUT 300)
  # `pip install .` from the repository into a fresh venv, then a sequence tracked from outside
  # it (python/tools/check_pip_install.py; it reuses this build directory).
  add_test(NAME python/pip_install
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_pip_install.py
                   --build-dir ${PROJECT_BINARY_DIR})
  set_tests_properties(python/pip_install PROPERTIES
    LABELS "python;packaging"
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600)
  # The example runs on a short generated sequence (plots only where matplotlib is installed).
  add_test(NAME python/example_track_and_plot
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/track_and_plot.py
                   --frames 10 --out ${CMAKE_CURRENT_BINARY_DIR}/example_track_and_plot)
  set_tests_properties(python/example_track_and_plot PROPERTIES
    LABELS "python;examples"
    ENVIRONMENT "${_hotrack_python_env}"
    TIMEOUT 120)
endif()
