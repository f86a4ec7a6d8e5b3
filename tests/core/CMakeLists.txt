hotrack_add_module_tests(core LINK hotrack)

# [[nodiscard]] on Status and Expected, checked by the compiler itself (nodiscard_check.cc): a
# dropped Status and a dropped Expected must each be diagnosed, and the file using them must
# compile under -Werror (so that the first two cannot pass on some unrelated error).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(_nodiscard_command ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -Wall -Werror
      -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_BINARY_DIR}/include
      ${CMAKE_CURRENT_SOURCE_DIR}/nodiscard_check.cc)
  # GCC: "ignoring returned value of type 'hotrack::v0_3::Status', declared with attribute
  # 'nodiscard'"; Clang: "ignoring return value of function declared with 'nodiscard' attribute"
  # (whose note names the type).
  foreach(_kind Status Expected)
    string(TOUPPER ${_kind} _upper)
    add_test(NAME core/status_nodiscard_drops_${_kind}
             COMMAND ${_nodiscard_command} -DHOTRACK_DROP_${_upper})
    set_tests_properties(core/status_nodiscard_drops_${_kind} PROPERTIES LABELS core
      PASS_REGULAR_EXPRESSION
        "${_kind}[^\n]*declared with attribute[^\n]*nodiscard|declared with .nodiscard. attribute")
  endforeach()
  add_test(NAME core/status_nodiscard_used COMMAND ${_nodiscard_command})
  set_tests_properties(core/status_nodiscard_used PROPERTIES LABELS core)
endif()
