# The `hotrack` command-line tool. It links the static twin (hotrack_internal), as the tests of
# private code do: `hotrack train-forest` drives the forest training (src/forest), which is not
# public API, and exporting it from libhotrack.so for the tool alone put internals into the
# shared library's ABI. Every other command uses the public API only.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # summary.json, eval --json
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(hotrack_cli ${_cli_sources})
target_include_directories(hotrack_cli PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(hotrack_cli PRIVATE hotrack_internal opencv_imgproc opencv_imgcodecs opencv_videoio
                                          nlohmann_json::nlohmann_json Threads::Threads hotrack_warnings)
set_target_properties(hotrack_cli PROPERTIES
  OUTPUT_NAME hotrack
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS hotrack_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
