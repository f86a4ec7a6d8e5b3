# The ABI checker (scripts/abi-check.sh) must fail when it should: a struct that grew under the
# release's SONAME fails; the release itself, the release grown by a function, and the changed
# library under a new SONAME pass.
# -DCHECKER= -DSOURCE_DIR= -DBINARY_DIR= -DCXX=
file(REMOVE_RECURSE ${BINARY_DIR})
file(MAKE_DIRECTORY ${BINARY_DIR})
function(build_lib name soname defs)
  execute_process(
    COMMAND ${CXX} -shared -fPIC -g -O2 -fvisibility=hidden ${defs} -Wl,-soname,${soname}
            -o ${BINARY_DIR}/${name} ${SOURCE_DIR}/api.cc
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building ${name}: ${err}")
  endif()
endfunction()
build_lib(release.so libabi.so.0.1 "")
build_lib(grown.so libabi.so.0.1 "-DABI_GREW")
build_lib(changed.so libabi.so.0.1 "-DABI_CHANGED")
build_lib(bumped.so libabi.so.0.2 "-DABI_CHANGED")
execute_process(
  COMMAND abidw --headers-dir ${SOURCE_DIR} --no-corpus-path --no-comp-dir-path --no-show-locs
          ${BINARY_DIR}/release.so
  OUTPUT_FILE ${BINARY_DIR}/release.abi RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "abidw failed: ${rc}")
endif()

function(expect lib want)
  execute_process(COMMAND bash ${CHECKER} ${BINARY_DIR}/release.abi ${BINARY_DIR}/${lib} ${SOURCE_DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${lib}: exit ${rc}\n${out}${err}")
  if(NOT rc EQUAL want)
    message(FATAL_ERROR "abi-check on ${lib}: exit ${rc}, expected ${want}")
  endif()
endfunction()
expect(release.so 0)
expect(grown.so 0)
expect(changed.so 1)
expect(bumped.so 0)
