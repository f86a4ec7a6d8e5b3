# The `hotrack` command-line tool. It links the shared library and uses the public API only,
# as any user's program would.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # summary.json, eval --json
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(hotrack_cli ${_cli_sources})
target_include_directories(hotrack_cli PRIVATE ${CLI11_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hotrack_cli PRIVATE hotrack opencv_imgproc opencv_imgcodecs opencv_videoio
                                          nlohmann_json::nlohmann_json Threads::Threads hotrack_warnings)
set_target_properties(hotrack_cli PROPERTIES
  OUTPUT_NAME hotrack
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS hotrack_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
