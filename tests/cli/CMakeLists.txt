# Tests that run the `hotrack` tool as a process; each learns the tool's path from
# HOTRACK_CLI_PATH.
if(TARGET hotrack_cli)
  hotrack_add_module_tests(cli LINK hotrack)
  file(GLOB _cli_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
  foreach(_src IN LISTS _cli_tests)
    get_filename_component(_name ${_src} NAME_WE)
    target_compile_definitions(cli_${_name} PRIVATE HOTRACK_CLI_PATH="$<TARGET_FILE:hotrack_cli>")
    add_dependencies(cli_${_name} hotrack_cli)
  endforeach()
  # eval_test and track_test read JSON reports.
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(cli_eval_test PRIVATE nlohmann_json::nlohmann_json)
  target_link_libraries(cli_track_test PRIVATE nlohmann_json::nlohmann_json)
endif()
