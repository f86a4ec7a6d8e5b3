# Packaging cannot silently break: a separate consumer project is configured, built and run
# against (1) the installed package through find_package, and (2) the source tree through
# add_subdirectory.
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(_consumer_flags "")
if(HOTRACK_SANITIZE)
  set(_consumer_flags "-fsanitize=address,undefined")
endif()

add_test(NAME packaging/install
  COMMAND ${CMAKE_COMMAND} -E env ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
set_tests_properties(packaging/install PROPERTIES FIXTURES_SETUP hotrack_installed LABELS packaging)

add_test(NAME packaging/find_package
  COMMAND ${CMAKE_COMMAND}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BINARY=${CMAKE_CURRENT_BINARY_DIR}/find_package
    -DCONSUMER_ARGS=-DCMAKE_PREFIX_PATH=${_prefix}
    -DCONSUMER_FLAGS=${_consumer_flags}
    -DEXPECTED_LIBRARY=${_prefix}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(packaging/find_package PROPERTIES FIXTURES_REQUIRED hotrack_installed
  LABELS packaging)

add_test(NAME packaging/add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BINARY=${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory
    -DCONSUMER_ARGS=-DHOTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_FLAGS=${_consumer_flags}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(packaging/add_subdirectory PROPERTIES LABELS packaging TIMEOUT 900)

# The installed tree holds the public headers and nothing private.
add_test(NAME packaging/installed_files
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_installed.cmake)
set_tests_properties(packaging/installed_files PROPERTIES FIXTURES_REQUIRED hotrack_installed
  LABELS packaging)

# The examples, built as a user builds them (docs/examples.md): examples/ configured as a
# project of its own against the installed package (find_package(hotrack)), built, and one of
# them run. Its build directory is kept between runs, so only the first run compiles.
add_test(NAME packaging/examples
  COMMAND ${CMAKE_COMMAND}
    -DEXAMPLES_SOURCE=${PROJECT_SOURCE_DIR}/examples
    -DEXAMPLES_BINARY=${CMAKE_CURRENT_BINARY_DIR}/examples
    -DPREFIX=${_prefix}
    -DCONSUMER_FLAGS=${_consumer_flags}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.cmake)
set_tests_properties(packaging/examples PROPERTIES FIXTURES_REQUIRED hotrack_installed
  LABELS packaging TIMEOUT 900)

# The pkg-config file: the consumer compiled and linked with `pkg-config --cflags --libs
# hotrack` alone, no CMake, and run.
add_test(NAME packaging/pkg_config
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cc
    -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/pkg_config_consumer -DCXX=${CMAKE_CXX_COMPILER}
    -DCONSUMER_FLAGS=${_consumer_flags}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pkg_config.cmake)
set_tests_properties(packaging/pkg_config PROPERTIES FIXTURES_REQUIRED hotrack_installed
  LABELS packaging)

# The ABI rule of docs/api.md ("Version"), with libabigail (scripts/abi-check.sh): the library
# just built against the last release's ABI (abi/, made by scripts/abi-dump.sh), and the
# checker itself against three small libraries, so that it is known to fail when it should.
# The last release, whose ABI abi/ holds; a release adds its own file and moves this on.
set(HOTRACK_ABI_BASELINE 0.2.0)
find_program(HOTRACK_ABIDIFF abidiff)
find_program(HOTRACK_ABIDW abidw)
if(HOTRACK_ABIDIFF AND HOTRACK_ABIDW AND HOTRACK_ABI_DEBUG_INFO)
  add_test(NAME packaging/abi_checker
    COMMAND ${CMAKE_COMMAND} -DCHECKER=${PROJECT_SOURCE_DIR}/scripts/abi-check.sh
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/abi -DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/abi
      -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/run_abi_checker.cmake)
  set_tests_properties(packaging/abi_checker PROPERTIES LABELS packaging)
  add_test(NAME packaging/abi_check
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/abi-check.sh
      ${PROJECT_SOURCE_DIR}/abi/libhotrack-${HOTRACK_ABI_BASELINE}.abi.xz $<TARGET_FILE:hotrack>
      ${PROJECT_SOURCE_DIR}/include/hotrack)
  set_tests_properties(packaging/abi_check PROPERTIES LABELS packaging)
else()
  message(STATUS "hotrack: abidiff/abidw not found or HOTRACK_ABI_DEBUG_INFO off: no ABI check "
                 "(scripts/setup.sh installs abigail-tools)")
endif()
