# The OpenNI2 capture adapter (docs/openni2.md): OpenNi2Source, track_openni2 and openni2_record,
# built into the build tree's examples/openni2/ when OpenNI2 is found (Debian libopenni2-dev:
# /usr/include/openni2/OpenNI.h and libOpenNI2.so; elsewhere the pkg-config module libopenni2,
# or OPENNI2_INCLUDE_DIR / OPENNI2_LIBRARY given by hand).
find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
find_library(OPENNI2_LIBRARY OpenNI2)
if(NOT OPENNI2_INCLUDE_DIR OR NOT OPENNI2_LIBRARY)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(OPENNI2_PC QUIET libopenni2)
    if(OPENNI2_PC_FOUND)
      find_path(OPENNI2_INCLUDE_DIR OpenNI.h HINTS ${OPENNI2_PC_INCLUDE_DIRS})
      find_library(OPENNI2_LIBRARY NAMES OpenNI2 HINTS ${OPENNI2_PC_LIBRARY_DIRS})
    endif()
  endif()
endif()
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs highgui)
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
endif()

if(NOT OPENNI2_INCLUDE_DIR OR NOT OPENNI2_LIBRARY)
  message(STATUS "hotrack examples: openni2 skipped (OpenNI2 not found: install libopenni2-dev)")
  return()
endif()
if(NOT OpenCV_FOUND OR NOT (TARGET CLI11::CLI11 OR CLI11_INCLUDE_DIR))
  message(STATUS "hotrack examples: openni2 skipped (needs OpenCV highgui and CLI11)")
  return()
endif()
message(STATUS "hotrack examples: openni2 with ${OPENNI2_LIBRARY}")

# The adapter, compiled once for the two programs and the test.
add_library(hotrack_openni2 STATIC openni2_source.cc source_flags.cc)
target_include_directories(hotrack_openni2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                           PRIVATE ${OPENNI2_INCLUDE_DIR})
target_link_libraries(hotrack_openni2 PUBLIC hotrack::hotrack ${OPENNI2_LIBRARY}
                                             opencv_core opencv_imgproc
                                      PRIVATE hotrack_example_flags)
if(TARGET CLI11::CLI11)
  target_link_libraries(hotrack_openni2 PUBLIC CLI11::CLI11)
else()
  target_include_directories(hotrack_openni2 PUBLIC ${CLI11_INCLUDE_DIR})
endif()

hotrack_add_example(track_openni2 track_main.cc INSTALL
                    LINK hotrack_openni2 opencv_highgui opencv_imgcodecs)
hotrack_add_example(openni2_record record_main.cc INSTALL LINK hotrack_openni2)

if(NOT HOTRACK_EXAMPLES_WITH_TESTS)
  return()
endif()

# The programs' own error paths: exit code 1 and a message naming the problem, no crash.
function(_openni2_error_test name pattern)
  add_test(NAME examples/${name}
           COMMAND sh -c "out=$(\"$@\" 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && echo \"$out\" | grep -q '${pattern}'"
                   sh ${ARGN})
  set_tests_properties(examples/${name} PROPERTIES LABELS "examples;openni2")
endfunction()
_openni2_error_test(openni2_record_missing_file "no such file"
                    $<TARGET_FILE:openni2_record> ${CMAKE_CURRENT_BINARY_DIR}/missing.oni
                    ${CMAKE_CURRENT_BINARY_DIR}/missing_out)
_openni2_error_test(track_openni2_unknown_device "no OpenNI2 device"
                    $<TARGET_FILE:track_openni2> nodevice://0 --display off --frames 1)

# The adapter's error paths, live capture and playback (openni2_source_test.cc): no camera
# needed, they use the Dummy driver Debian ships with OpenNI2.
find_package(GTest QUIET)
if(TARGET GTest::gtest_main)
  add_executable(openni2_source_test openni2_source_test.cc)
  target_include_directories(openni2_source_test PRIVATE ${OPENNI2_INCLUDE_DIR})
  target_link_libraries(openni2_source_test PRIVATE hotrack_openni2 GTest::gtest_main
                                                    hotrack_example_flags)
  set_target_properties(openni2_source_test PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME examples/openni2_source_test COMMAND openni2_source_test --gtest_brief=1)
  set_tests_properties(examples/openni2_source_test PROPERTIES LABELS "examples;openni2"
                       TIMEOUT 120)
endif()
