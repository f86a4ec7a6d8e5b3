# Examples. Each is a plain program over the public API (link hotrack::hotrack only).
add_executable(write_sequence write_sequence/main.cc)
target_link_libraries(write_sequence PRIVATE hotrack::hotrack hotrack_warnings)
set_target_properties(write_sequence PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
